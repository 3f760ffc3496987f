"""CmdSet 0x0E: the gimbal command set (document section 2.3.4, docs/protocol.md).

Every message is declared once in :mod:`djir.protocol.spec`; the codecs of the plain ones
are generated into :mod:`._generated` (``python/tools/codegen.py``) and re-exported here.
This module holds what stays hand-written, and why:

* :class:`ModuleVersion` (0E/09): its version is optional (a 4-byte query or the 8-byte
  v2.5 host announcement, which is never answered);
* :func:`decode_external_control` (0E/0A): two layouts, told apart by the first byte;
* :class:`RecenterSelfieFollow` (0E/0E): a rule across its two fields;
* :func:`decode_focus_motor`, :func:`decode_focus_reply` (0E/12): three command and two
  reply layouts, told apart by the sub-command byte.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import Any, ClassVar

from ...errors import DecodeError, FieldRangeError
from ._base import (
    Command,
    Reply,
    check_int,
    enum_field,
    format_version,
    need_len,
    parse_version,
    set_field,
)

# <codegen:imports> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
from ._generated import (
    ActiveTrack,
    AngleLimitsReply,
    AngleQuery,
    AnglesReply,
    AngleType,
    AutoTune,
    AutoTuneState,
    AutoTuneStatus,
    AutoTuneType,
    ControllerType,
    DialControl,
    FocusCalibrate,
    FocusCalibrateReply,
    FocusCalibration,
    FocusCalibrationState,
    FocusGetPosition,
    FocusPositionReply,
    FocusResult,
    FocusSetPosition,
    FocusSubCommand,
    FollowMode,
    GetAngleLimits,
    GetAngles,
    GetMotorStiffness,
    JoystickControl,
    ModeAction,
    ModuleVersionReply,
    MotorStiffnessReply,
    Orientation,
    ParameterPush,
    PositionControl,
    PushAction,
    SetAngleLimits,
    SetMotorStiffness,
    SetOperatingMode,
    SetPush,
    SpeedControl,
    TrackAction,
)

# </codegen:imports>

__all__ = [
    # <codegen:all> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
    "ActiveTrack",
    "AngleLimitsReply",
    "AngleQuery",
    "AnglesReply",
    "AngleType",
    "AutoTune",
    "AutoTuneState",
    "AutoTuneStatus",
    "AutoTuneType",
    "ControllerType",
    "DialControl",
    "FocusCalibrate",
    "FocusCalibrateReply",
    "FocusCalibration",
    "FocusCalibrationState",
    "FocusGetPosition",
    "FocusPositionReply",
    "FocusResult",
    "FocusSetPosition",
    "FocusSubCommand",
    "FollowMode",
    "GetAngleLimits",
    "GetAngles",
    "GetMotorStiffness",
    "JoystickControl",
    "ModeAction",
    "ModuleVersionReply",
    "MotorStiffnessReply",
    "Orientation",
    "ParameterPush",
    "PositionControl",
    "PushAction",
    "SetAngleLimits",
    "SetMotorStiffness",
    "SetOperatingMode",
    "SetPush",
    "SpeedControl",
    "TrackAction",
    # </codegen:all>
    "DEVICE_ID_REMOTE_CONTROLLER",
    "DEVICE_ID_SDK",
    "DIAL_FULL_SCALE",
    "FOCUS_MAX",
    "JOYSTICK_FULL_SCALE",
    "GIMBAL",
    "MODE_UNCHANGED",
    "ModuleVersion",
    "RecenterSelfieFollow",
    "decode_external_control",
    "decode_focus_motor",
    "decode_focus_reply",
    "format_version",
    "parse_version",
]

GIMBAL = 0x0E

#: Device IDs of the document's section 2.3.3.
DEVICE_ID_SDK = 0x00000001
DEVICE_ID_REMOTE_CONTROLLER = 0x00000002

#: 0E/0D and 0E/0E byte 0: "operating mode remains unchanged".
MODE_UNCHANGED = 0xFE

#: Largest focus-motor position (0E/12), and the 0E/0A full scales: a joystick axis runs
#: -15000..15000, the dial -2048..2048. The declaration's ranges; a test keeps them equal.
FOCUS_MAX = 4095
JOYSTICK_FULL_SCALE = 15000
DIAL_FULL_SCALE = 2048


# --- 0E/09 module version (optional version) ----------------------------------------------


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


# --- 0E/0A external controller (two layouts) ----------------------------------------------


def decode_external_control(data: bytes) -> JoystickControl | DialControl:
    """0E/0A carries one of two layouts, told apart by the first byte."""
    if not data:
        raise DecodeError("external_control: empty payload")
    if data[0] == ControllerType.JOYSTICK:
        return JoystickControl.decode(data)
    if data[0] == ControllerType.DIAL:
        return DialControl.decode(data)
    raise DecodeError(f"external_control: device_type 0x{data[0]:02x} is neither joystick (1) nor dial (2)")


# --- 0E/0E recenter, selfie, follow modes (cross-field rule) ------------------------------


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


# --- 0E/12 focus motor (three layouts, two replies) --------------------------------------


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
