"""CmdSet 0x0E: the gimbal command set (document section 2.3.4, docs/protocol.md).

One class per command, reply and push, in CmdID order. Each says its wire layout in its
docstring; ``encode``/``decode`` are the whole codec.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar

from ...errors import DecodeError, FieldRangeError
from ._base import (
    Command,
    DjirEnum,
    Push,
    Reply,
    ReturnCode,
    check_bool,
    check_int,
    enum_field,
    need_len,
    raw_tenths,
    set_field,
    tenths,
    to_json,
)

GIMBAL = 0x0E

_ANGLE = 1800  # ±180.0°
_SPEED = 3600  # ±360.0 °/s
_I16 = 32767


# --- 0E/00 position control ---------------------------------------------------------------


@dataclass(frozen=True)
class PositionControl(Command):
    """0E/00. ``yaw, roll, pitch: int16 0.1° | ctrl | time_for_action: uint8 0.1 s``.

    ctrl bit0 absolute (else incremental), bits 1..3 ignore yaw / roll / pitch. The codec
    accepts ±180° on every axis (v2.2); v2.5 firmware narrows roll to ±30° and pitch to
    -56..+146° and refuses the rest itself.
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x00
    NAME: ClassVar[str] = "position_control"

    yaw: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    absolute: bool = True
    ignore_yaw: bool = False
    ignore_roll: bool = False
    ignore_pitch: bool = False
    time_for_action: float = 1.0

    def __post_init__(self) -> None:
        for axis in ("yaw", "roll", "pitch"):
            tenths(axis, self, -_ANGLE, _ANGLE, "degrees")
        for flag in ("absolute", "ignore_yaw", "ignore_roll", "ignore_pitch"):
            check_bool(flag, getattr(self, flag))
        tenths("time_for_action", self, 0, 255, "seconds")

    @property
    def ctrl(self) -> int:
        return int(self.absolute) | int(self.ignore_yaw) << 1 | int(self.ignore_roll) << 2 | int(self.ignore_pitch) << 3

    def encode(self) -> bytes:
        return struct.pack(
            "<hhhBB",
            raw_tenths(self.yaw),
            raw_tenths(self.roll),
            raw_tenths(self.pitch),
            self.ctrl,
            raw_tenths(self.time_for_action),
        )

    @classmethod
    def decode(cls, data: bytes) -> PositionControl:
        need_len(cls.NAME, data, 8)
        yaw, roll, pitch, ctrl, t = struct.unpack("<hhhBB", data)
        if ctrl & 0xF0:
            raise DecodeError(f"{cls.NAME}: ctrl 0x{ctrl:02x} has reserved bits 7..4 set")
        return cls._build(
            yaw=yaw / 10,
            roll=roll / 10,
            pitch=pitch / 10,
            absolute=bool(ctrl & 1),
            ignore_yaw=bool(ctrl & 2),
            ignore_roll=bool(ctrl & 4),
            ignore_pitch=bool(ctrl & 8),
            time_for_action=t / 10,
        )


# --- 0E/01 speed control ------------------------------------------------------------------


@dataclass(frozen=True)
class SpeedControl(Command):
    """0E/01. ``yaw_speed, roll_speed, pitch_speed: int16 0.1 °/s | ctrl``.

    Signed in practice (±360 °/s, the text prints it unsigned). ctrl bit7 take over (1) or
    release (0); bit3 ignore focal length. Hosts send 0x80 or 0x88; the gimbal drops
    control 0.5 s after the last command, so stream it.
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x01
    NAME: ClassVar[str] = "speed_control"

    yaw_speed: float = 0.0
    roll_speed: float = 0.0
    pitch_speed: float = 0.0
    take_control: bool = True
    ignore_focal_length: bool = True

    def __post_init__(self) -> None:
        for axis in ("yaw_speed", "roll_speed", "pitch_speed"):
            tenths(axis, self, -_SPEED, _SPEED, "degrees/s")
        check_bool("take_control", self.take_control)
        check_bool("ignore_focal_length", self.ignore_focal_length)

    @property
    def ctrl(self) -> int:
        return int(self.take_control) << 7 | int(self.ignore_focal_length) << 3

    def encode(self) -> bytes:
        return struct.pack(
            "<hhhB",
            raw_tenths(self.yaw_speed),
            raw_tenths(self.roll_speed),
            raw_tenths(self.pitch_speed),
            self.ctrl,
        )

    @classmethod
    def decode(cls, data: bytes) -> SpeedControl:
        need_len(cls.NAME, data, 7)
        yaw, roll, pitch, ctrl = struct.unpack("<hhhB", data)
        if ctrl & 0x77:
            raise DecodeError(f"{cls.NAME}: ctrl 0x{ctrl:02x} has reserved bits set")
        return cls._build(
            yaw_speed=yaw / 10,
            roll_speed=roll / 10,
            pitch_speed=pitch / 10,
            take_control=bool(ctrl & 0x80),
            ignore_focal_length=bool(ctrl & 0x08),
        )


# --- 0E/02 angles -------------------------------------------------------------------------


class AngleQuery(DjirEnum):
    NONE = 0x00
    ATTITUDE = 0x01
    JOINT = 0x02


class AngleType(DjirEnum):
    NOT_READY = 0x00
    ATTITUDE = 0x01
    JOINT = 0x02


@dataclass(frozen=True)
class GetAngles(Command):
    """0E/02. ``query: uint8`` (1 attitude, 2 joint)."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x02
    NAME: ClassVar[str] = "get_angles"

    query: AngleQuery = AngleQuery.ATTITUDE

    def __post_init__(self) -> None:
        enum_field(self, "query", AngleQuery)

    def encode(self) -> bytes:
        return bytes([self.query])

    @classmethod
    def decode(cls, data: bytes) -> GetAngles:
        need_len(cls.NAME, data, 1)
        return cls._build(query=data[0])


@dataclass(frozen=True)
class AnglesReply(Reply):
    """Reply to 0E/02. ``return_code | data_type | yaw, roll, pitch: int16 0.1°``."""

    NAME: ClassVar[str] = "get_angles"

    return_code: ReturnCode = ReturnCode.SUCCESS
    data_type: AngleType = AngleType.ATTITUDE
    yaw: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        enum_field(self, "data_type", AngleType)
        for axis in ("yaw", "roll", "pitch"):
            tenths(axis, self, -_I16 - 1, _I16, "degrees")

    def encode(self) -> bytes:
        return struct.pack(
            "<BBhhh",
            self.return_code,
            self.data_type,
            raw_tenths(self.yaw),
            raw_tenths(self.roll),
            raw_tenths(self.pitch),
        )

    @classmethod
    def decode(cls, data: bytes) -> AnglesReply:
        need_len(cls.NAME, data, 8)
        rc, dt, yaw, roll, pitch = struct.unpack("<BBhhh", data)
        return cls._build(return_code=rc, data_type=dt, yaw=yaw / 10, roll=roll / 10, pitch=pitch / 10)


# --- 0E/03, 0E/04 angle limits ------------------------------------------------------------

_LIMITS = ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")


Q = TypeVar("Q", bound="_QueryCommand")


def _ctrl_flag(name: str, data: bytes) -> bool:
    if data[0] > 1:
        raise DecodeError(f"{name}: ctrl byte 0x{data[0]:02x} is neither 0x00 nor 0x01")
    return data[0] == 1


@dataclass(frozen=True)
class SetAngleLimits(Command):
    """0E/03. ``ctrl (1 = set) | pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min: uint8 °``.

    Limits are magnitudes 0..179° (v2.2). v2.5 firmware accepts pitch max 0..145, pitch
    min 0..55, yaw 0..179, roll 0..30.
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x03
    NAME: ClassVar[str] = "set_angle_limits"

    apply: bool = True
    pitch_max: int = 145
    pitch_min: int = 55
    yaw_max: int = 179
    yaw_min: int = 179
    roll_max: int = 30
    roll_min: int = 30

    def __post_init__(self) -> None:
        check_bool("apply", self.apply)
        for name in _LIMITS:
            set_field(self, name, check_int(name, getattr(self, name), 0, 179, " degrees"))

    def encode(self) -> bytes:
        return bytes([int(self.apply), *(getattr(self, n) for n in _LIMITS)])

    @classmethod
    def decode(cls, data: bytes) -> SetAngleLimits:
        need_len(cls.NAME, data, 7)
        return cls._build(apply=_ctrl_flag(cls.NAME, data), **dict(zip(_LIMITS, data[1:], strict=False)))


@dataclass(frozen=True)
class _QueryCommand(Command):
    """A read command whose only payload is a ctrl byte: 0x01 = read, 0x00 = no operation."""

    query: bool = True

    def __post_init__(self) -> None:
        check_bool("query", self.query)

    def encode(self) -> bytes:
        return bytes([int(self.query)])

    @classmethod
    def decode(cls: type[Q], data: bytes) -> Q:
        need_len(cls.NAME, data, 1)
        return cls._build(query=_ctrl_flag(cls.NAME, data))


@dataclass(frozen=True)
class GetAngleLimits(_QueryCommand):
    """0E/04. ``ctrl (1 = get)``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x04
    NAME: ClassVar[str] = "get_angle_limits"


@dataclass(frozen=True)
class AngleLimitsReply(Reply):
    """Reply to 0E/04. ``return_code | pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min``."""

    NAME: ClassVar[str] = "get_angle_limits"

    return_code: ReturnCode = ReturnCode.SUCCESS
    pitch_max: int = 0
    pitch_min: int = 0
    yaw_max: int = 0
    yaw_min: int = 0
    roll_max: int = 0
    roll_min: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        for name in _LIMITS:
            set_field(self, name, check_int(name, getattr(self, name), 0, 255, " degrees"))

    def encode(self) -> bytes:
        return bytes([self.return_code, *(getattr(self, n) for n in _LIMITS)])

    @classmethod
    def decode(cls, data: bytes) -> AngleLimitsReply:
        need_len(cls.NAME, data, 7)
        return cls._build(return_code=data[0], **dict(zip(_LIMITS, data[1:], strict=False)))


# --- 0E/05, 0E/06 motor stiffness ---------------------------------------------------------


@dataclass(frozen=True)
class SetMotorStiffness(Command):
    """0E/05. ``ctrl (1 = set) | pitch, roll, yaw: uint8 0..100``.

    Mind the order: set is pitch, roll, yaw; the get reply and the push are pitch, yaw, roll.
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x05
    NAME: ClassVar[str] = "set_motor_stiffness"

    apply: bool = True
    pitch: int = 0
    roll: int = 0
    yaw: int = 0

    def __post_init__(self) -> None:
        check_bool("apply", self.apply)
        for name in ("pitch", "roll", "yaw"):
            set_field(self, name, check_int(name, getattr(self, name), 0, 100))

    def encode(self) -> bytes:
        return bytes([int(self.apply), self.pitch, self.roll, self.yaw])

    @classmethod
    def decode(cls, data: bytes) -> SetMotorStiffness:
        need_len(cls.NAME, data, 4)
        return cls._build(apply=_ctrl_flag(cls.NAME, data), pitch=data[1], roll=data[2], yaw=data[3])


@dataclass(frozen=True)
class GetMotorStiffness(_QueryCommand):
    """0E/06. ``ctrl (1 = get)``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x06
    NAME: ClassVar[str] = "get_motor_stiffness"


@dataclass(frozen=True)
class MotorStiffnessReply(Reply):
    """Reply to 0E/06. ``return_code | pitch, yaw, roll: uint8``."""

    NAME: ClassVar[str] = "get_motor_stiffness"

    return_code: ReturnCode = ReturnCode.SUCCESS
    pitch: int = 0
    yaw: int = 0
    roll: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        for name in ("pitch", "yaw", "roll"):
            set_field(self, name, check_int(name, getattr(self, name), 0, 255))

    def encode(self) -> bytes:
        return bytes([self.return_code, self.pitch, self.yaw, self.roll])

    @classmethod
    def decode(cls, data: bytes) -> MotorStiffnessReply:
        need_len(cls.NAME, data, 4)
        return cls._build(return_code=data[0], pitch=data[1], yaw=data[2], roll=data[3])


# --- 0E/07 push settings, 0E/08 parameter push --------------------------------------------


class PushAction(DjirEnum):
    NONE = 0x00
    ENABLE = 0x01
    DISABLE = 0x02


@dataclass(frozen=True)
class SetPush(Command):
    """0E/07. ``ctrl``: 1 enable, 2 disable the 0E/08 parameter push."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x07
    NAME: ClassVar[str] = "set_push"

    action: PushAction = PushAction.ENABLE

    def __post_init__(self) -> None:
        enum_field(self, "action", PushAction)

    def encode(self) -> bytes:
        return bytes([self.action])

    @classmethod
    def decode(cls, data: bytes) -> SetPush:
        need_len(cls.NAME, data, 1)
        return cls._build(action=data[0])


_PUSH = struct.Struct("<BhhhhhhBBBBBBBBB")


@dataclass(frozen=True)
class ParameterPush(Push):
    """0E/08, gimbal to host. 22 bytes:

    ``flags | yaw, roll, pitch | joint_yaw, joint_roll, joint_pitch (int16 0.1°) |
    pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min | pitch, yaw, roll stiffness``.
    flags bit0 angles valid, bit1 limits valid, bit2 stiffness valid.
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x08
    NAME: ClassVar[str] = "parameter_push"

    angles_valid: bool = True
    limits_valid: bool = True
    stiffness_valid: bool = True
    yaw: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    joint_yaw: float = 0.0
    joint_roll: float = 0.0
    joint_pitch: float = 0.0
    pitch_max: int = 0
    pitch_min: int = 0
    yaw_max: int = 0
    yaw_min: int = 0
    roll_max: int = 0
    roll_min: int = 0
    pitch_stiffness: int = 0
    yaw_stiffness: int = 0
    roll_stiffness: int = 0

    def __post_init__(self) -> None:
        for flag in ("angles_valid", "limits_valid", "stiffness_valid"):
            check_bool(flag, getattr(self, flag))
        for axis in ("yaw", "roll", "pitch", "joint_yaw", "joint_roll", "joint_pitch"):
            tenths(axis, self, -_I16 - 1, _I16, "degrees")
        for name in (*_LIMITS, "pitch_stiffness", "yaw_stiffness", "roll_stiffness"):
            set_field(self, name, check_int(name, getattr(self, name), 0, 255))

    def encode(self) -> bytes:
        flags = int(self.angles_valid) | int(self.limits_valid) << 1 | int(self.stiffness_valid) << 2
        return _PUSH.pack(
            flags,
            *(raw_tenths(getattr(self, a)) for a in ("yaw", "roll", "pitch", "joint_yaw", "joint_roll", "joint_pitch")),
            *(getattr(self, n) for n in _LIMITS),
            self.pitch_stiffness,
            self.yaw_stiffness,
            self.roll_stiffness,
        )

    @classmethod
    def decode(cls, data: bytes) -> ParameterPush:
        need_len(cls.NAME, data, 22)
        v = _PUSH.unpack(data)
        angles = ("yaw", "roll", "pitch", "joint_yaw", "joint_roll", "joint_pitch")
        return cls._build(
            angles_valid=bool(v[0] & 1),
            limits_valid=bool(v[0] & 2),
            stiffness_valid=bool(v[0] & 4),
            **{a: x / 10 for a, x in zip(angles, v[1:7], strict=False)},
            **dict(zip(_LIMITS, v[7:13], strict=False)),
            pitch_stiffness=v[13],
            yaw_stiffness=v[14],
            roll_stiffness=v[15],
        )


# --- 0E/09 module version -----------------------------------------------------------------

#: Device IDs of the document's section 2.3.3.
DEVICE_ID_SDK = 0x00000001
DEVICE_ID_REMOTE_CONTROLLER = 0x00000002


def format_version(version: int) -> str:
    """0xAABBCCDD as ``"AA.BB.CC.DD"`` (each byte in two decimal digits)."""
    return ".".join(f"{b:02d}" for b in version.to_bytes(4, "big"))


def parse_version(field: str, value: object) -> int:
    """Accept an integer or an ``"AA.BB.CC.DD"`` string."""
    if isinstance(value, str):
        parts = value.split(".")
        try:
            nums = [int(p, 10) for p in parts]
        except ValueError:
            nums = []
        if len(nums) != 4 or not all(0 <= n <= 255 for n in nums):
            raise FieldRangeError(field, value, "AA.BB.CC.DD with each part 0..255")
        return int.from_bytes(bytes(nums), "big")
    return check_int(field, value, 0, 0xFFFFFFFF)


@dataclass(frozen=True)
class ModuleVersion(Command):
    """0E/09. ``device_id: uint32`` asks for a version.

    With ``version`` set it is the v2.5 host announcement (``device_id | version: uint32``,
    sent at 1 Hz by the host, no reply).
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x09
    NAME: ClassVar[str] = "module_version"

    device_id: int = DEVICE_ID_SDK
    version: int | None = None

    def __post_init__(self) -> None:
        set_field(self, "device_id", check_int("device_id", self.device_id, 0, 0xFFFFFFFF))
        if self.version is not None:
            set_field(self, "version", parse_version("version", self.version))

    def expects_reply(self) -> bool:
        # The v2.5 host announcement (with a version) is never answered.
        return self.version is None

    def encode(self) -> bytes:
        if self.version is None:
            return struct.pack("<I", self.device_id)
        return struct.pack("<II", self.device_id, self.version)

    @classmethod
    def decode(cls, data: bytes) -> ModuleVersion:
        need_len(cls.NAME, data, 4, 8)
        if len(data) == 4:
            return cls._build(device_id=struct.unpack("<I", data)[0])
        dev, ver = struct.unpack("<II", data)
        return cls._build(device_id=dev, version=ver)

    def to_fields(self) -> dict[str, Any]:
        return {
            "device_id": self.device_id,
            "version": None if self.version is None else format_version(self.version),
        }


@dataclass(frozen=True)
class ModuleVersionReply(Reply):
    """Reply to 0E/09. ``return_code | device_id: uint32 | version: uint32 (0xAABBCCDD)``."""

    NAME: ClassVar[str] = "module_version"

    return_code: ReturnCode = ReturnCode.SUCCESS
    device_id: int = DEVICE_ID_SDK
    version: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        set_field(self, "device_id", check_int("device_id", self.device_id, 0, 0xFFFFFFFF))
        set_field(self, "version", parse_version("version", self.version))

    @property
    def version_string(self) -> str:
        return format_version(self.version)

    def encode(self) -> bytes:
        return struct.pack("<BII", self.return_code, self.device_id, self.version)

    @classmethod
    def decode(cls, data: bytes) -> ModuleVersionReply:
        need_len(cls.NAME, data, 9)
        rc, dev, ver = struct.unpack("<BII", data)
        return cls._build(return_code=rc, device_id=dev, version=ver)

    def to_fields(self) -> dict[str, Any]:
        return {
            "return_code": to_json(self.return_code),
            "device_id": self.device_id,
            "version": format_version(self.version),
        }


# --- 0E/0A external controller ------------------------------------------------------------


class ControllerType(DjirEnum):
    UNKNOWN = 0x00
    JOYSTICK = 0x01
    DIAL = 0x02


@dataclass(frozen=True)
class JoystickControl(Command):
    """0E/0A, joystick. ``device_type = 0x01 | pitch_speed, roll_speed, yaw_speed: int16 ±15000``.

    value = (adc - middle) / range x 15000. No reply.
    """

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0A
    NAME: ClassVar[str] = "external_control"
    HAS_REPLY: ClassVar[bool] = False

    device_type: ControllerType = ControllerType.JOYSTICK
    pitch_speed: int = 0
    roll_speed: int = 0
    yaw_speed: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "device_type", ControllerType)
        if self.device_type != ControllerType.JOYSTICK:
            raise FieldRangeError("device_type", self.device_type, "joystick (0x01)")
        for axis in ("pitch_speed", "roll_speed", "yaw_speed"):
            set_field(self, axis, check_int(axis, getattr(self, axis), -15000, 15000))

    def encode(self) -> bytes:
        return struct.pack("<Bhhh", self.device_type, self.pitch_speed, self.roll_speed, self.yaw_speed)

    @classmethod
    def decode(cls, data: bytes) -> JoystickControl:
        need_len(cls.NAME, data, 7)
        t, p, r, y = struct.unpack("<Bhhh", data)
        return cls._build(device_type=t, pitch_speed=p, roll_speed=r, yaw_speed=y)


@dataclass(frozen=True)
class DialControl(Command):
    """0E/0A, dial. ``device_type = 0x02 | dial_speed: int16 ±2048``. No reply."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0A
    NAME: ClassVar[str] = "external_control"
    HAS_REPLY: ClassVar[bool] = False

    device_type: ControllerType = ControllerType.DIAL
    dial_speed: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "device_type", ControllerType)
        if self.device_type != ControllerType.DIAL:
            raise FieldRangeError("device_type", self.device_type, "dial (0x02)")
        set_field(self, "dial_speed", check_int("dial_speed", self.dial_speed, -2048, 2048))

    def encode(self) -> bytes:
        return struct.pack("<Bh", self.device_type, self.dial_speed)

    @classmethod
    def decode(cls, data: bytes) -> DialControl:
        need_len(cls.NAME, data, 3)
        t, s = struct.unpack("<Bh", data)
        return cls._build(device_type=t, dial_speed=s)


def decode_external_control(data: bytes) -> JoystickControl | DialControl:
    """0E/0A carries one of two layouts, told apart by the first byte."""
    if not data:
        raise DecodeError("external_control: empty payload")
    if data[0] == ControllerType.JOYSTICK:
        return JoystickControl.decode(data)
    if data[0] == ControllerType.DIAL:
        return DialControl.decode(data)
    raise DecodeError(f"external_control: device_type 0x{data[0]:02x} is neither joystick (1) nor dial (2)")


# --- 0E/0D operating mode -----------------------------------------------------------------


class Orientation(DjirEnum):
    NONE = 0x00
    LANDSCAPE = 0x01
    LANDSCAPE_180 = 0x02
    PORTRAIT_90 = 0x03
    PORTRAIT_MINUS_90 = 0x04
    TOGGLE = 0x05
    DEFAULT = 0xFF


#: 0E/0D and 0E/0E byte 0: "operating mode remains unchanged".
MODE_UNCHANGED = 0xFE


@dataclass(frozen=True)
class SetOperatingMode(Command):
    """0E/0D. ``operating_mode = 0xFE (unchanged) | orientation``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0D
    NAME: ClassVar[str] = "set_operating_mode"

    operating_mode: int = MODE_UNCHANGED
    orientation: Orientation = Orientation.NONE

    def __post_init__(self) -> None:
        set_field(
            self, "operating_mode", check_int("operating_mode", self.operating_mode, MODE_UNCHANGED, MODE_UNCHANGED)
        )
        enum_field(self, "orientation", Orientation)

    def encode(self) -> bytes:
        return bytes([self.operating_mode, self.orientation])

    @classmethod
    def decode(cls, data: bytes) -> SetOperatingMode:
        need_len(cls.NAME, data, 2)
        return cls._build(operating_mode=data[0], orientation=data[1])


# --- 0E/0E recenter, selfie, follow modes -------------------------------------------------


class FollowMode(DjirEnum):
    LOCK = 0x00
    YAW_FOLLOW = 0x02
    SPORT = 0x03
    UNCHANGED = 0xFE


class ModeAction(DjirEnum):
    NONE = 0x00
    RECENTER = 0x01
    SELFIE = 0x02


@dataclass(frozen=True)
class RecenterSelfieFollow(Command):
    """0E/0E. ``mode | action``: ``FE 01`` recenter, ``FE 02`` selfie, or a follow mode
    (``00`` lock, ``02`` yaw follow, ``03`` sport) with action ``00``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0E
    NAME: ClassVar[str] = "recenter_selfie_follow"

    mode: FollowMode = FollowMode.UNCHANGED
    action: ModeAction = ModeAction.RECENTER

    def __post_init__(self) -> None:
        enum_field(self, "mode", FollowMode)
        enum_field(self, "action", ModeAction)
        if self.mode == FollowMode.UNCHANGED and self.action == ModeAction.NONE:
            raise FieldRangeError("action", "none", "recenter or selfie when mode is unchanged")
        if self.mode != FollowMode.UNCHANGED and self.action != ModeAction.NONE:
            raise FieldRangeError("action", self.action.name.lower(), "none when a follow mode is set")

    def encode(self) -> bytes:
        return bytes([self.mode, self.action])

    @classmethod
    def decode(cls, data: bytes) -> RecenterSelfieFollow:
        need_len(cls.NAME, data, 2)
        return cls._build(mode=data[0], action=data[1])


# --- 0E/0F auto-tune, 0E/10 auto-tune status ----------------------------------------------


class AutoTuneType(DjirEnum):
    DEFAULT = 0
    SINGLE_ATTITUDE = 1

    @classmethod
    def max_value(cls) -> int:
        return 0x7F  # bits 7..1 of the TLV value


@dataclass(frozen=True)
class AutoTune(Command):
    """0E/0F. TLV ``00 01 <v>``: v bit0 start (1) / stop (0), bits 7..1 tune type."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0F
    NAME: ClassVar[str] = "auto_tune"

    start: bool = True
    tune_type: AutoTuneType = AutoTuneType.DEFAULT

    def __post_init__(self) -> None:
        check_bool("start", self.start)
        enum_field(self, "tune_type", AutoTuneType)

    def encode(self) -> bytes:
        return bytes([0x00, 0x01, int(self.start) | self.tune_type << 1])

    @classmethod
    def decode(cls, data: bytes) -> AutoTune:
        need_len(cls.NAME, data, 3)
        if data[0] != 0x00 or data[1] != 0x01:
            raise DecodeError(f"{cls.NAME}: expected TLV id 0x00 length 1, got {data[:2].hex()}")
        return cls._build(start=bool(data[2] & 1), tune_type=data[2] >> 1)


class AutoTuneState(DjirEnum):
    NONE = 0
    RUNNING = 1
    DONE = 2
    ERROR = 3


@dataclass(frozen=True)
class AutoTuneStatus(Push):
    """0E/10, gimbal to host. TLV ``00 06 | status | progress 0..100 | error: uint32``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x10
    NAME: ClassVar[str] = "auto_tune_status"

    status: AutoTuneState = AutoTuneState.NONE
    progress: int = 0
    error_code: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "status", AutoTuneState)
        set_field(self, "progress", check_int("progress", self.progress, 0, 100, " percent"))
        set_field(self, "error_code", check_int("error_code", self.error_code, 0, 0xFFFFFFFF))

    def encode(self) -> bytes:
        return struct.pack("<BBBBI", 0x00, 0x06, self.status, self.progress, self.error_code)

    @classmethod
    def decode(cls, data: bytes) -> AutoTuneStatus:
        need_len(cls.NAME, data, 8)
        tid, tlen, status, progress, err = struct.unpack("<BBBBI", data)
        if tid != 0x00 or tlen != 0x06:
            raise DecodeError(f"{cls.NAME}: expected TLV id 0x00 length 6, got {data[:2].hex()}")
        return cls._build(status=status, progress=progress, error_code=err)


# --- 0E/11 ActiveTrack --------------------------------------------------------------------


class TrackAction(DjirEnum):
    TOGGLE = 0x03


@dataclass(frozen=True)
class ActiveTrack(Command):
    """0E/11. ``03`` toggles ActiveTrack."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x11
    NAME: ClassVar[str] = "active_track"

    action: TrackAction = TrackAction.TOGGLE

    def __post_init__(self) -> None:
        enum_field(self, "action", TrackAction)

    def encode(self) -> bytes:
        return bytes([self.action])

    @classmethod
    def decode(cls, data: bytes) -> ActiveTrack:
        need_len(cls.NAME, data, 1)
        return cls._build(action=data[0])


# --- 0E/12 focus motor (v2.5) -------------------------------------------------------------


class FocusSubCommand(DjirEnum):
    SET_POSITION = 0x01
    CALIBRATE = 0x02
    GET_POSITION = 0x15


class FocusCalibration(DjirEnum):
    NONE = 0
    AUTO = 1
    MANUAL = 2
    SET_MIN = 4
    SET_MAX = 5
    STOP = 6


class FocusResult(DjirEnum):
    OK = 0
    FAILED = 1


class FocusCalibrationState(DjirEnum):
    NONE = 1
    CALIBRATING = 2
    DONE = 3


FOCUS_MAX = 4095


@dataclass(frozen=True)
class FocusSetPosition(Command):
    """0E/12 sub 0x01. ``01 00 02 | position: uint16 0..4095``. No reply; may be streamed."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x12
    NAME: ClassVar[str] = "focus_motor"
    HAS_REPLY: ClassVar[bool] = False

    sub_command: FocusSubCommand = FocusSubCommand.SET_POSITION
    position: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "sub_command", FocusSubCommand)
        if self.sub_command != FocusSubCommand.SET_POSITION:
            raise FieldRangeError("sub_command", self.sub_command.name.lower(), "set_position")
        set_field(self, "position", check_int("position", self.position, 0, FOCUS_MAX))

    def encode(self) -> bytes:
        return struct.pack("<BBBH", 0x01, 0x00, 0x02, self.position)

    @classmethod
    def decode(cls, data: bytes) -> FocusSetPosition:
        need_len(cls.NAME, data, 5)
        if data[:3] != b"\x01\x00\x02":
            raise DecodeError(f"{cls.NAME}: set_position must start 010002, got {data[:3].hex()}")
        return cls._build(position=struct.unpack_from("<H", data, 3)[0])


@dataclass(frozen=True)
class FocusCalibrate(Command):
    """0E/12 sub 0x02. ``02 00 | operation``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x12
    NAME: ClassVar[str] = "focus_motor"

    sub_command: FocusSubCommand = FocusSubCommand.CALIBRATE
    operation: FocusCalibration = FocusCalibration.AUTO

    def __post_init__(self) -> None:
        enum_field(self, "sub_command", FocusSubCommand)
        if self.sub_command != FocusSubCommand.CALIBRATE:
            raise FieldRangeError("sub_command", self.sub_command.name.lower(), "calibrate")
        enum_field(self, "operation", FocusCalibration)

    def encode(self) -> bytes:
        return bytes([0x02, 0x00, self.operation])

    @classmethod
    def decode(cls, data: bytes) -> FocusCalibrate:
        need_len(cls.NAME, data, 3)
        if data[:2] != b"\x02\x00":
            raise DecodeError(f"{cls.NAME}: calibrate must start 0200, got {data[:2].hex()}")
        return cls._build(operation=data[2])


@dataclass(frozen=True)
class FocusGetPosition(Command):
    """0E/12 sub 0x15. ``15 00``."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x12
    NAME: ClassVar[str] = "focus_motor"

    sub_command: FocusSubCommand = FocusSubCommand.GET_POSITION

    def __post_init__(self) -> None:
        enum_field(self, "sub_command", FocusSubCommand)
        if self.sub_command != FocusSubCommand.GET_POSITION:
            raise FieldRangeError("sub_command", self.sub_command.name.lower(), "get_position")

    def encode(self) -> bytes:
        return b"\x15\x00"

    @classmethod
    def decode(cls, data: bytes) -> FocusGetPosition:
        need_len(cls.NAME, data, 2)
        if data != b"\x15\x00":
            raise DecodeError(f"{cls.NAME}: get_position must be 1500, got {data.hex()}")
        return cls._build()


def decode_focus_motor(data: bytes) -> FocusSetPosition | FocusCalibrate | FocusGetPosition:
    """0E/12's first byte selects the sub-command."""
    if not data:
        raise DecodeError("focus_motor: empty payload")
    sub = data[0]
    if sub == FocusSubCommand.SET_POSITION:
        return FocusSetPosition.decode(data)
    if sub == FocusSubCommand.CALIBRATE:
        return FocusCalibrate.decode(data)
    if sub == FocusSubCommand.GET_POSITION:
        return FocusGetPosition.decode(data)
    raise DecodeError(f"focus_motor: unknown sub-command 0x{sub:02x}")


@dataclass(frozen=True)
class FocusCalibrateReply(Reply):
    """Reply to 0E/12 calibrate. ``return_code | sub_command | motor_type | result``."""

    NAME: ClassVar[str] = "focus_motor"

    return_code: ReturnCode = ReturnCode.SUCCESS
    sub_command: FocusSubCommand = FocusSubCommand.CALIBRATE
    motor_type: int = 0
    result: FocusResult = FocusResult.OK

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        enum_field(self, "sub_command", FocusSubCommand)
        set_field(self, "motor_type", check_int("motor_type", self.motor_type, 0, 255))
        enum_field(self, "result", FocusResult)

    def encode(self) -> bytes:
        return bytes([self.return_code, self.sub_command, self.motor_type, self.result])

    @classmethod
    def decode(cls, data: bytes) -> FocusCalibrateReply:
        need_len(cls.NAME, data, 4)
        return cls._build(return_code=data[0], sub_command=data[1], motor_type=data[2], result=data[3])


@dataclass(frozen=True)
class FocusPositionReply(Reply):
    """Reply to 0E/12 get_position.
    ``return_code | sub_command | motor_type | calibration | position: uint32 0..4095``."""

    NAME: ClassVar[str] = "focus_motor"

    return_code: ReturnCode = ReturnCode.SUCCESS
    sub_command: FocusSubCommand = FocusSubCommand.GET_POSITION
    motor_type: int = 0
    calibration: FocusCalibrationState = FocusCalibrationState.DONE
    position: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        enum_field(self, "sub_command", FocusSubCommand)
        set_field(self, "motor_type", check_int("motor_type", self.motor_type, 0, 255))
        enum_field(self, "calibration", FocusCalibrationState)
        set_field(self, "position", check_int("position", self.position, 0, 0xFFFFFFFF))

    def encode(self) -> bytes:
        return struct.pack(
            "<BBBBI", self.return_code, self.sub_command, self.motor_type, self.calibration, self.position
        )

    @classmethod
    def decode(cls, data: bytes) -> FocusPositionReply:
        need_len(cls.NAME, data, 8)
        rc, sub, mt, cal, pos = struct.unpack("<BBBBI", data)
        return cls._build(return_code=rc, sub_command=sub, motor_type=mt, calibration=cal, position=pos)


def decode_focus_reply(data: bytes) -> Reply:
    """0E/12 replies are told apart by their sub-command byte."""
    from ._base import StatusReply

    if len(data) >= 2 and data[1] == FocusSubCommand.CALIBRATE:
        return FocusCalibrateReply.decode(data)
    if len(data) >= 2 and data[1] == FocusSubCommand.GET_POSITION:
        return FocusPositionReply.decode(data)
    if len(data) == 1:
        return StatusReply.decode(data)
    raise DecodeError(f"focus_motor reply: cannot tell the sub-command of {data.hex()}")
