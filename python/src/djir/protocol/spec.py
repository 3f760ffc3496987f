"""The declaration: every message of the protocol, written down once.

This module is data. It says, for every command, reply and push, its wire layout (fields in
wire order, wire types, scale, ranges, enumerations, bit fields, fixed bytes and
discriminators), which replies answer it, whether it is a read (safe to repeat), and the
narrower ranges that newer firmware applies itself. Everything else is derived from it:

* ``python/tools/codegen.py`` writes the Python codecs of the plain messages
  (:mod:`djir.protocol.commands._generated`: enums, dataclasses, ``__post_init__``
  validation, ``encode`` and the fast ``decode`` with precompiled :class:`struct.Struct`),
  the C enumeration and length macros, the C name tables, the registry tables of the C
  test and fuzz tools and the field tables of ``vectors/README.md``;
* ``tools/wireshark/gen_fields.py`` writes the Wireshark dissector's message table;
* :mod:`djir.protocol.registry` builds the CmdSet/CmdID table from :data:`COMMANDS`;
* the CLI and the client read ranges and enumerations through :func:`field_info`.

Messages with ``special`` set keep a hand-written codec (the text says where and why);
they are declared here all the same, so tables and tools still see their fields, and a
test checks that each hand-written class has exactly the declared fields.

Importing this module imports nothing but the standard library's :mod:`dataclasses`.

Units: ranges (``lo``/``hi``) are in **wire units** (tenths of a degree for a field with
``scale=10``); the Python value is ``raw / scale``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

__all__ = [
    "WIRE_TYPES",
    "EnumSpec",
    "Field",
    "Bit",
    "Bits",
    "Const",
    "Part",
    "MessageSpec",
    "CommandEntry",
    "FirmwareRange",
    "ENUMS",
    "MESSAGES",
    "COMMANDS",
    "enum_spec",
    "message_spec",
    "command_entry",
    "field_info",
    "firmware_ranges",
    "FieldInfo",
]

#: Wire type -> (struct format character, size in bytes, lowest, highest value).
WIRE_TYPES: dict[str, tuple[str, int, int, int]] = {
    "u8": ("B", 1, 0, 0xFF),
    "i16": ("h", 2, -0x8000, 0x7FFF),
    "u16": ("H", 2, 0, 0xFFFF),
    "u32": ("I", 4, 0, 0xFFFFFFFF),
}

Wire = Literal["u8", "i16", "u16", "u32"]


@dataclass(frozen=True, slots=True)
class EnumSpec:
    """An enumeration: ``values`` are (UPPER_NAME, value); JSON uses the lower-case name."""

    name: str
    values: tuple[tuple[str, int], ...]
    #: The C macro prefix (``DJIR_ANGLE_QUERY_``).
    c_prefix: str
    #: The largest value the wire field can carry (decoders keep unknown values up to it).
    max_value: int = 0xFF
    doc: str = ""
    #: Hand-written Python class (``"_base"``: :class:`~djir.protocol.commands.ReturnCode`).
    python: str | None = None


@dataclass(frozen=True, slots=True)
class FirmwareRange:
    """A narrower range a firmware applies itself (the codec accepts the document's)."""

    firmware: str
    lo: int
    hi: int
    note: str = ""


@dataclass(frozen=True, slots=True)
class Field:
    """One whole-byte field on the wire and one attribute of the codec class."""

    name: str
    wire: Wire
    #: Range in wire units; None means the whole wire type.
    lo: int | None = None
    hi: int | None = None
    #: 10: the attribute is a float, raw / 10 (tenths of a degree, degree/s, second).
    scale: int = 1
    #: Unit of the Python value (``degrees``, ``degrees/s``, ``seconds``, ``percent``).
    unit: str = ""
    #: Whether the unit is named in range errors of integer fields (historic wording).
    unit_in_error: bool = True
    #: Name of an :class:`EnumSpec`: the attribute is that enum.
    enum: str | None = None
    #: A discriminator: the attribute must hold this value (one layout of a multi-layout
    #: CmdID: 0E/0A's device_type, 0E/12's sub_command). Not a member of the C struct.
    const: int | None = None
    #: How a wrong discriminator is worded in the range error.
    const_allowed: str = ""
    #: Default of the attribute (wire units for plain integers; enum member name for enums).
    default: int | str | None = 0
    #: ``"version"``: a uint32 0xAABBCCDD printed ``"AA.BB.CC.DD"`` in JSON.
    fmt: str | None = None
    #: C's pack writes the default (the layout's sub-command) whatever the struct holds.
    c_fixed: bool = False
    firmware: tuple[FirmwareRange, ...] = ()
    doc: str = ""

    @property
    def range(self) -> tuple[int, int]:
        """(lo, hi) in wire units, defaulting to the wire type's range."""
        _, _, wlo, whi = WIRE_TYPES[self.wire]
        return (wlo if self.lo is None else self.lo, whi if self.hi is None else self.hi)

    @property
    def size(self) -> int:
        return WIRE_TYPES[self.wire][1]


@dataclass(frozen=True, slots=True)
class Bit:
    """A bit field inside a :class:`Bits` byte: a bool (``width`` 1, no enum) or a small
    integer / enum."""

    name: str
    shift: int
    width: int = 1
    enum: str | None = None
    default: bool | int | str = False
    doc: str = ""

    @property
    def mask(self) -> int:
        return ((1 << self.width) - 1) << self.shift


@dataclass(frozen=True, slots=True)
class Bits:
    """One byte on the wire split into :class:`Bit` fields (each an attribute)."""

    name: str
    bits: tuple[Bit, ...]
    #: ``"zero"``: other bits must be 0 on decode (``reserved_error`` says so, formatted
    #: with ``v``, the byte); ``"ignore"``: other bits are dropped.
    reserved: Literal["zero", "ignore"] = "zero"
    reserved_error: str = ""

    @property
    def reserved_mask(self) -> int:
        used = 0
        for b in self.bits:
            used |= b.mask
        return 0xFF & ~used


@dataclass(frozen=True, slots=True)
class Const:
    """Fixed bytes (a TLV header, the rest of a sub-command prefix): no attribute."""

    value: bytes
    doc: str = ""


Part = Field | Bits | Const


@dataclass(frozen=True, slots=True)
class MessageSpec:
    """One codec class: a command/push payload (after CmdSet/CmdID) or a reply body."""

    cls: str
    kind: Literal["command", "reply", "push"]
    #: Registry name of the CmdSet/CmdID it belongs to.
    name: str
    cmd_set: int
    cmd_id: int
    parts: tuple[Part, ...]
    doc: str
    #: C struct base name (``djir_<c>_t``).
    c: str
    #: Python module the class belongs to (``gimbal``, ``camera``, ``user_params``).
    module: str = "gimbal"
    #: Whether the gimbal answers this layout.
    has_reply: bool = True
    #: The fixed leading bytes (discriminator and :class:`Const`) must match; on decode a
    #: mismatch is ``f"{name}: {prefix_error}, got <hex>"``.
    prefix_error: str | None = None
    #: None: plain, its codec is generated. Otherwise where its hand-written codec lives and why.
    special: str | None = None

    @property
    def fields(self) -> tuple[Field | Bit, ...]:
        """The attributes of the class, in order."""
        out: list[Field | Bit] = []
        for p in self.parts:
            if isinstance(p, Field):
                out.append(p)
            elif isinstance(p, Bits):
                out.extend(p.bits)
        return tuple(out)

    @property
    def wire_len(self) -> int | None:
        """Fixed payload length, or None for variable-length (special) messages."""
        if self.special is not None and self.cls not in _FIXED_SPECIALS:
            return None
        n = 0
        for p in self.parts:
            n += p.size if isinstance(p, Field) else len(p.value) if isinstance(p, Const) else 1
        return n

    @property
    def allow_unknown(self) -> bool:
        return self.kind != "command"


#: Special codecs that still have one fixed length (the C ``_LEN`` macro): 0D/00 packs 2.
_FIXED_SPECIALS = {"RecenterSelfieFollow", "StatusReply", "CameraControl"}


@dataclass(frozen=True, slots=True)
class CommandEntry:
    """One CmdSet/CmdID of the registry."""

    cmd_set: int
    cmd_id: int
    name: str
    summary: str
    #: Codec classes of the command/push (several when a leading byte selects the layout).
    commands: tuple[str, ...]
    #: Reply classes (empty: never answered). ``StatusReply`` alone: the answer is a return code.
    replies: tuple[str, ...] = ("StatusReply",)
    push: bool = False
    #: A read: sending it twice has the effect of sending it once (safe to retry).
    read: bool = False
    #: Hand-written decoder of a multi-layout command (a function of the command's module).
    decoder: str | None = None
    #: Hand-written decoder of a multi-layout reply.
    reply_decoder: str | None = None
    #: C constant of the CmdID (``DJIR_CMD_<c>``).
    c: str = ""
    #: C union member / type of a multi-layout reply (``focus_reply``).
    c_reply: str = ""

    @property
    def key(self) -> tuple[int, int]:
        return (self.cmd_set, self.cmd_id)


def _e(name: str, c_prefix: str, *values: tuple[str, int], max_value: int = 0xFF, doc: str = "") -> EnumSpec:
    return EnumSpec(name, tuple(values), c_prefix, max_value, doc)


ENUMS: tuple[EnumSpec, ...] = (
    EnumSpec(
        "ReturnCode",
        (("SUCCESS", 0x00), ("PARSE_ERROR", 0x01), ("EXECUTION_FAILED", 0x02), ("UNDEFINED_ERROR", 0xFF)),
        "DJIR_RETURN_",
        doc="Return codes of the document's section 2.3.2.",
        python="_base",
    ),
    _e("AngleQuery", "DJIR_ANGLE_QUERY_", ("NONE", 0), ("ATTITUDE", 1), ("JOINT", 2)),
    _e("AngleType", "DJIR_ANGLE_TYPE_", ("NOT_READY", 0), ("ATTITUDE", 1), ("JOINT", 2)),
    _e("PushAction", "DJIR_PUSH_ACTION_", ("NONE", 0), ("ENABLE", 1), ("DISABLE", 2)),
    _e("ControllerType", "DJIR_CONTROLLER_", ("UNKNOWN", 0), ("JOYSTICK", 1), ("DIAL", 2)),
    _e(
        "Orientation",
        "DJIR_ORIENTATION_",
        ("NONE", 0x00),
        ("LANDSCAPE", 0x01),
        ("LANDSCAPE_180", 0x02),
        ("PORTRAIT_90", 0x03),
        ("PORTRAIT_MINUS_90", 0x04),
        ("TOGGLE", 0x05),
        ("DEFAULT", 0xFF),
    ),
    _e("FollowMode", "DJIR_FOLLOW_MODE_", ("LOCK", 0x00), ("YAW_FOLLOW", 0x02), ("SPORT", 0x03), ("UNCHANGED", 0xFE)),
    _e("ModeAction", "DJIR_MODE_ACTION_", ("NONE", 0), ("RECENTER", 1), ("SELFIE", 2)),
    _e(
        "AutoTuneType",
        "DJIR_AUTO_TUNE_TYPE_",
        ("DEFAULT", 0),
        ("SINGLE_ATTITUDE", 1),
        max_value=0x7F,
        doc="bits 7..1 of the TLV value",
    ),
    _e("AutoTuneState", "DJIR_AUTO_TUNE_STATE_", ("NONE", 0), ("RUNNING", 1), ("DONE", 2), ("ERROR", 3)),
    _e("TrackAction", "DJIR_TRACK_ACTION_", ("TOGGLE", 0x03)),
    _e("FocusSubCommand", "DJIR_FOCUS_", ("SET_POSITION", 0x01), ("CALIBRATE", 0x02), ("GET_POSITION", 0x15)),
    _e(
        "FocusCalibration",
        "DJIR_FOCUS_CALIBRATION_",
        ("NONE", 0),
        ("AUTO", 1),
        ("MANUAL", 2),
        ("SET_MIN", 4),
        ("SET_MAX", 5),
        ("STOP", 6),
    ),
    _e("FocusResult", "DJIR_FOCUS_RESULT_", ("OK", 0), ("FAILED", 1)),
    _e("FocusCalibrationState", "DJIR_FOCUS_CALIBRATION_STATE_", ("NONE", 1), ("CALIBRATING", 2), ("DONE", 3)),
    _e(
        "CameraCommand",
        "DJIR_CAMERA_",
        ("SHUTTER", 0x0001),
        ("STOP_SHUTTER", 0x0002),
        ("START_RECORDING", 0x0003),
        ("STOP_RECORDING", 0x0004),
        ("CENTER_FOCUS", 0x0005),
        ("END_CENTER_FOCUS", 0x000B),
        max_value=0xFFFF,
        doc="uint16 LE on the wire",
    ),
    _e("CameraStatusQuery", "DJIR_CAMERA_STATUS_QUERY_", ("RECORDING_STATE", 0x01)),
    _e("RecordingState", "DJIR_RECORDING_STATE_", ("NOT_RECORDING", 0x00), ("RECORDING", 0x02)),
    _e(
        "RollMode",
        "DJIR_ROLL_MODE_",
        ("THREE_AXIS", 0),
        ("TWO_AXIS", 1),
        ("ROLL_360", 2),
        ("ROLL_360_3D", 3),
        max_value=7,
        doc="bits 5..3 of TLV 0x22",
    ),
)

GIMBAL = 0x0E
CAMERA = 0x0D

_RC = Field("return_code", "u8", enum="ReturnCode", default="SUCCESS")
_ANGLE = 1800  # ±180.0° in tenths
_SPEED = 3600  # ±360.0 °/s in tenths


def _deg(name: str, lo: int | None = None, hi: int | None = None, **kw: object) -> Field:
    return Field(name, "i16", lo, hi, scale=10, unit="degrees", default=0, **kw)  # type: ignore[arg-type]


def _u8(name: str, lo: int = 0, hi: int = 0xFF, unit: str = "", **kw: object) -> Field:
    return Field(name, "u8", lo, hi, unit=unit, **kw)  # type: ignore[arg-type]


_LIMIT_NAMES = ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")
_V25_LIMITS = {
    "pitch_max": FirmwareRange("v2.5", 0, 145),
    "pitch_min": FirmwareRange("v2.5", 0, 55),
    "yaw_max": FirmwareRange("v2.5", 0, 179),
    "yaw_min": FirmwareRange("v2.5", 0, 179),
    "roll_max": FirmwareRange("v2.5", 0, 30),
    "roll_min": FirmwareRange("v2.5", 0, 30),
}
_LIMIT_DEFAULTS = {"pitch_max": 145, "pitch_min": 55, "yaw_max": 179, "yaw_min": 179, "roll_max": 30, "roll_min": 30}

_QUERY_CTRL = "ctrl byte 0x{v:02x} is neither 0x00 nor 0x01"


def _ctrl01(attr: str) -> Bits:
    return Bits("ctrl", (Bit(attr, 0, default=True),), "zero", _QUERY_CTRL)


MESSAGES: tuple[MessageSpec, ...] = (
    # --- 0E/00 position control ------------------------------------------------------
    MessageSpec(
        "PositionControl",
        "command",
        "position_control",
        GIMBAL,
        0x00,
        (
            _deg("yaw", -_ANGLE, _ANGLE),
            _deg(
                "roll",
                -_ANGLE,
                _ANGLE,
                firmware=(FirmwareRange("v2.5", -300, 300, "roll ±30°, refused by the gimbal itself"),),
            ),
            _deg(
                "pitch",
                -_ANGLE,
                _ANGLE,
                firmware=(FirmwareRange("v2.5", -560, 1460, "pitch -56..+146°, refused by the gimbal itself"),),
            ),
            Bits(
                "ctrl",
                (
                    Bit("absolute", 0, default=True, doc="absolute (else incremental)"),
                    Bit("ignore_yaw", 1),
                    Bit("ignore_roll", 2),
                    Bit("ignore_pitch", 3),
                ),
                "zero",
                "ctrl 0x{v:02x} has reserved bits 7..4 set",
            ),
            Field("time_for_action", "u8", 0, 255, scale=10, unit="seconds", default=10),
        ),
        """0E/00. ``yaw, roll, pitch: int16 0.1° | ctrl | time_for_action: uint8 0.1 s``.

ctrl bit0 absolute (else incremental), bits 1..3 ignore yaw / roll / pitch. The codec
accepts ±180° on every axis (v2.2); v2.5 firmware narrows roll to ±30° and pitch to
-56..+146° and refuses the rest itself.""",
        "position_control",
    ),
    # --- 0E/01 speed control ---------------------------------------------------------
    MessageSpec(
        "SpeedControl",
        "command",
        "speed_control",
        GIMBAL,
        0x01,
        (
            Field("yaw_speed", "i16", -_SPEED, _SPEED, scale=10, unit="degrees/s"),
            Field("roll_speed", "i16", -_SPEED, _SPEED, scale=10, unit="degrees/s"),
            Field("pitch_speed", "i16", -_SPEED, _SPEED, scale=10, unit="degrees/s"),
            Bits(
                "ctrl",
                (
                    Bit("take_control", 7, default=True, doc="take over (1) or release (0)"),
                    Bit("ignore_focal_length", 3, default=True),
                ),
                "zero",
                "ctrl 0x{v:02x} has reserved bits set",
            ),
        ),
        """0E/01. ``yaw_speed, roll_speed, pitch_speed: int16 0.1 °/s | ctrl``.

Signed in practice (±360 °/s, the text prints it unsigned). ctrl bit7 take over (1) or
release (0); bit3 ignore focal length. Hosts send 0x80 or 0x88; the gimbal drops
control 0.5 s after the last command, so stream it.""",
        "speed_control",
    ),
    # --- 0E/02 angles ----------------------------------------------------------------
    MessageSpec(
        "GetAngles",
        "command",
        "get_angles",
        GIMBAL,
        0x02,
        (Field("query", "u8", enum="AngleQuery", default="ATTITUDE"),),
        "0E/02. ``query: uint8`` (1 attitude, 2 joint).",
        "get_angles",
    ),
    MessageSpec(
        "AnglesReply",
        "reply",
        "get_angles",
        GIMBAL,
        0x02,
        (
            _RC,
            Field("data_type", "u8", enum="AngleType", default="ATTITUDE"),
            _deg("yaw"),
            _deg("roll"),
            _deg("pitch"),
        ),
        "Reply to 0E/02. ``return_code | data_type | yaw, roll, pitch: int16 0.1°``.",
        "angles_reply",
    ),
    # --- 0E/03, 0E/04 angle limits ---------------------------------------------------
    MessageSpec(
        "SetAngleLimits",
        "command",
        "set_angle_limits",
        GIMBAL,
        0x03,
        (
            Bits("ctrl", (Bit("apply", 0, default=True, doc="1 = set"),), "zero", _QUERY_CTRL),
            *(_u8(n, 0, 179, "degrees", default=_LIMIT_DEFAULTS[n], firmware=(_V25_LIMITS[n],)) for n in _LIMIT_NAMES),
        ),
        """0E/03. ``ctrl (1 = set) | pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min: uint8 °``.

Limits are magnitudes 0..179° (v2.2). v2.5 firmware accepts pitch max 0..145, pitch
min 0..55, yaw 0..179, roll 0..30.""",
        "set_angle_limits",
    ),
    MessageSpec(
        "GetAngleLimits",
        "command",
        "get_angle_limits",
        GIMBAL,
        0x04,
        (_ctrl01("query"),),
        "0E/04. ``ctrl (1 = get)``.",
        "get_angle_limits",
    ),
    MessageSpec(
        "AngleLimitsReply",
        "reply",
        "get_angle_limits",
        GIMBAL,
        0x04,
        (_RC, *(_u8(n, unit="degrees") for n in _LIMIT_NAMES)),
        "Reply to 0E/04. ``return_code | pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min``.",
        "angle_limits_reply",
    ),
    # --- 0E/05, 0E/06 motor stiffness ------------------------------------------------
    MessageSpec(
        "SetMotorStiffness",
        "command",
        "set_motor_stiffness",
        GIMBAL,
        0x05,
        (
            Bits("ctrl", (Bit("apply", 0, default=True, doc="1 = set"),), "zero", _QUERY_CTRL),
            _u8("pitch", 0, 100),
            _u8("roll", 0, 100),
            _u8("yaw", 0, 100),
        ),
        """0E/05. ``ctrl (1 = set) | pitch, roll, yaw: uint8 0..100``.

Mind the order: set is pitch, roll, yaw; the get reply and the push are pitch, yaw, roll.""",
        "set_motor_stiffness",
    ),
    MessageSpec(
        "GetMotorStiffness",
        "command",
        "get_motor_stiffness",
        GIMBAL,
        0x06,
        (_ctrl01("query"),),
        "0E/06. ``ctrl (1 = get)``.",
        "get_motor_stiffness",
    ),
    MessageSpec(
        "MotorStiffnessReply",
        "reply",
        "get_motor_stiffness",
        GIMBAL,
        0x06,
        (_RC, _u8("pitch"), _u8("yaw"), _u8("roll")),
        "Reply to 0E/06. ``return_code | pitch, yaw, roll: uint8``.",
        "motor_stiffness_reply",
    ),
    # --- 0E/07 push settings, 0E/08 parameter push -----------------------------------
    MessageSpec(
        "SetPush",
        "command",
        "set_push",
        GIMBAL,
        0x07,
        (Field("action", "u8", enum="PushAction", default="ENABLE"),),
        "0E/07. ``ctrl``: 1 enable, 2 disable the 0E/08 parameter push.",
        "set_push",
    ),
    MessageSpec(
        "ParameterPush",
        "push",
        "parameter_push",
        GIMBAL,
        0x08,
        (
            Bits(
                "flags",
                (
                    Bit("angles_valid", 0, default=True),
                    Bit("limits_valid", 1, default=True),
                    Bit("stiffness_valid", 2, default=True),
                ),
                "ignore",
            ),
            _deg("yaw"),
            _deg("roll"),
            _deg("pitch"),
            _deg("joint_yaw"),
            _deg("joint_roll"),
            _deg("joint_pitch"),
            *(_u8(n, unit="degrees", unit_in_error=False) for n in _LIMIT_NAMES),
            _u8("pitch_stiffness"),
            _u8("yaw_stiffness"),
            _u8("roll_stiffness"),
        ),
        """0E/08, gimbal to host. 22 bytes:

``flags | yaw, roll, pitch | joint_yaw, joint_roll, joint_pitch (int16 0.1°) |
pitch_max, pitch_min, yaw_max, yaw_min, roll_max, roll_min | pitch, yaw, roll stiffness``.
flags bit0 angles valid, bit1 limits valid, bit2 stiffness valid.""",
        "parameter_push",
        has_reply=False,
    ),
    # --- 0E/09 module version --------------------------------------------------------
    MessageSpec(
        "ModuleVersion",
        "command",
        "module_version",
        GIMBAL,
        0x09,
        (Field("device_id", "u32", default=1), Field("version", "u32", default=None, fmt="version")),
        "0E/09. ``device_id: uint32 [| version: uint32]``.",
        "module_version",
        special="commands/gimbal.py: the version is optional (4 bytes: a query, answered; 8 bytes: "
        "the v2.5 host announcement, never answered)",
    ),
    MessageSpec(
        "ModuleVersionReply",
        "reply",
        "module_version",
        GIMBAL,
        0x09,
        (_RC, Field("device_id", "u32", default=1), Field("version", "u32", default=0, fmt="version")),
        "Reply to 0E/09. ``return_code | device_id: uint32 | version: uint32 (0xAABBCCDD)``.",
        "module_version_reply",
    ),
    # --- 0E/0A external controller ---------------------------------------------------
    MessageSpec(
        "JoystickControl",
        "command",
        "external_control",
        GIMBAL,
        0x0A,
        (
            Field(
                "device_type",
                "u8",
                enum="ControllerType",
                const=0x01,
                const_allowed="joystick (0x01)",
                default="JOYSTICK",
            ),
            Field("pitch_speed", "i16", -15000, 15000),
            Field("roll_speed", "i16", -15000, 15000),
            Field("yaw_speed", "i16", -15000, 15000),
        ),
        """0E/0A, joystick. ``device_type = 0x01 | pitch_speed, roll_speed, yaw_speed: int16 ±15000``.

value = (adc - middle) / range x 15000. No reply.""",
        "joystick_control",
        has_reply=False,
    ),
    MessageSpec(
        "DialControl",
        "command",
        "external_control",
        GIMBAL,
        0x0A,
        (
            Field("device_type", "u8", enum="ControllerType", const=0x02, const_allowed="dial (0x02)", default="DIAL"),
            Field("dial_speed", "i16", -2048, 2048),
        ),
        "0E/0A, dial. ``device_type = 0x02 | dial_speed: int16 ±2048``. No reply.",
        "dial_control",
        has_reply=False,
    ),
    # --- 0E/0B, 0E/0C user parameters (TLV lists) ------------------------------------
    MessageSpec(
        "GetUserParams",
        "command",
        "get_user_params",
        GIMBAL,
        0x0B,
        (),
        "0E/0B. ``ids: uint8[1..N]``: the parameter IDs to read.",
        "get_user_params",
        module="user_params",
        special="commands/user_params.py: a list of parameter IDs (variable length)",
    ),
    MessageSpec(
        "SetUserParams",
        "command",
        "set_user_params",
        GIMBAL,
        0x0C,
        (),
        "0E/0C. A TLV list of parameters to write (at least one).",
        "set_user_params",
        module="user_params",
        special="commands/user_params.py: a TLV list",
    ),
    MessageSpec(
        "UserParamsReply",
        "reply",
        "user_params",
        GIMBAL,
        0x0B,
        (_RC,),
        "Reply to 0E/0B and 0E/0C. ``return_code | TLV list``.",
        "user_params_reply",
        module="user_params",
        special="commands/user_params.py: return code and a TLV list",
    ),
    # --- 0E/0D operating mode, 0E/0E recenter / selfie / follow ----------------------
    MessageSpec(
        "SetOperatingMode",
        "command",
        "set_operating_mode",
        GIMBAL,
        0x0D,
        (
            Field("operating_mode", "u8", 0xFE, 0xFE, default=0xFE, doc="0xFE: unchanged (the only value)"),
            Field("orientation", "u8", enum="Orientation", default="NONE"),
        ),
        "0E/0D. ``operating_mode = 0xFE (unchanged) | orientation``.",
        "set_operating_mode",
    ),
    MessageSpec(
        "RecenterSelfieFollow",
        "command",
        "recenter_selfie_follow",
        GIMBAL,
        0x0E,
        (
            Field("mode", "u8", enum="FollowMode", default="UNCHANGED"),
            Field("action", "u8", enum="ModeAction", default="RECENTER"),
        ),
        """0E/0E. ``mode | action``: ``FE 01`` recenter, ``FE 02`` selfie, or a follow mode
(``00`` lock, ``02`` yaw follow, ``03`` sport) with action ``00``.""",
        "recenter_selfie_follow",
        special="commands/gimbal.py: a cross-field rule (mode unchanged needs recenter or selfie; "
        "a follow mode needs action none)",
    ),
    # --- 0E/0F auto-tune, 0E/10 auto-tune status -------------------------------------
    MessageSpec(
        "AutoTune",
        "command",
        "auto_tune",
        GIMBAL,
        0x0F,
        (
            Const(b"\x00\x01", "TLV id 0x00, length 1"),
            Bits(
                "value",
                (
                    Bit("start", 0, default=True, doc="start (1) / stop (0)"),
                    Bit("tune_type", 1, 7, enum="AutoTuneType", default="DEFAULT"),
                ),
                "zero",
            ),
        ),
        "0E/0F. TLV ``00 01 <v>``: v bit0 start (1) / stop (0), bits 7..1 tune type.",
        "auto_tune",
        prefix_error="expected TLV id 0x00 length 1",
    ),
    MessageSpec(
        "AutoTuneStatus",
        "push",
        "auto_tune_status",
        GIMBAL,
        0x10,
        (
            Const(b"\x00\x06", "TLV id 0x00, length 6"),
            Field("status", "u8", enum="AutoTuneState", default="NONE"),
            _u8("progress", 0, 100, "percent"),
            Field("error_code", "u32"),
        ),
        "0E/10, gimbal to host. TLV ``00 06 | status | progress 0..100 | error: uint32``.",
        "auto_tune_status",
        has_reply=False,
        prefix_error="expected TLV id 0x00 length 6",
    ),
    # --- 0E/11 ActiveTrack -----------------------------------------------------------
    MessageSpec(
        "ActiveTrack",
        "command",
        "active_track",
        GIMBAL,
        0x11,
        (Field("action", "u8", enum="TrackAction", default="TOGGLE"),),
        "0E/11. ``03`` toggles ActiveTrack.",
        "active_track",
    ),
    # --- 0E/12 focus motor (v2.5) ----------------------------------------------------
    MessageSpec(
        "FocusSetPosition",
        "command",
        "focus_motor",
        GIMBAL,
        0x12,
        (
            Field(
                "sub_command",
                "u8",
                enum="FocusSubCommand",
                const=0x01,
                const_allowed="set_position",
                default="SET_POSITION",
            ),
            Const(b"\x00\x02"),
            Field("position", "u16", 0, 4095),
        ),
        "0E/12 sub 0x01. ``01 00 02 | position: uint16 0..4095``. No reply; may be streamed.",
        "focus_set_position",
        has_reply=False,
        prefix_error="set_position must start 010002",
    ),
    MessageSpec(
        "FocusCalibrate",
        "command",
        "focus_motor",
        GIMBAL,
        0x12,
        (
            Field(
                "sub_command", "u8", enum="FocusSubCommand", const=0x02, const_allowed="calibrate", default="CALIBRATE"
            ),
            Const(b"\x00"),
            Field("operation", "u8", enum="FocusCalibration", default="AUTO"),
        ),
        "0E/12 sub 0x02. ``02 00 | operation``.",
        "focus_calibrate",
        prefix_error="calibrate must start 0200",
    ),
    MessageSpec(
        "FocusGetPosition",
        "command",
        "focus_motor",
        GIMBAL,
        0x12,
        (
            Field(
                "sub_command",
                "u8",
                enum="FocusSubCommand",
                const=0x15,
                const_allowed="get_position",
                default="GET_POSITION",
            ),
            Const(b"\x00"),
        ),
        "0E/12 sub 0x15. ``15 00``.",
        "focus_get_position",
        prefix_error="get_position must be 1500",
    ),
    MessageSpec(
        "FocusCalibrateReply",
        "reply",
        "focus_motor",
        GIMBAL,
        0x12,
        (
            _RC,
            Field("sub_command", "u8", enum="FocusSubCommand", default="CALIBRATE", c_fixed=True),
            _u8("motor_type"),
            Field("result", "u8", enum="FocusResult", default="OK"),
        ),
        "Reply to 0E/12 calibrate. ``return_code | sub_command | motor_type | result``.",
        "focus_calibrate_reply",
    ),
    MessageSpec(
        "FocusPositionReply",
        "reply",
        "focus_motor",
        GIMBAL,
        0x12,
        (
            _RC,
            Field("sub_command", "u8", enum="FocusSubCommand", default="GET_POSITION", c_fixed=True),
            _u8("motor_type"),
            Field("calibration", "u8", enum="FocusCalibrationState", default="DONE"),
            Field("position", "u32"),
        ),
        """Reply to 0E/12 get_position.
``return_code | sub_command | motor_type | calibration | position: uint32 0..4095``.""",
        "focus_position_reply",
    ),
    # --- 0D camera -------------------------------------------------------------------
    MessageSpec(
        "CameraControl",
        "command",
        "camera_control",
        CAMERA,
        0x00,
        (Field("command", "u16", enum="CameraCommand", default="SHUTTER"),),
        """0D/00. ``command: uint16 LE``.

DJI's demo sends a single byte; working peers and the table send two. Both decode; we
always send two.""",
        "camera_control",
        module="camera",
        special="commands/camera.py: two payload lengths (1 byte from DJI's demo, 2 bytes LE)",
    ),
    MessageSpec(
        "GetCameraStatus",
        "command",
        "camera_status",
        CAMERA,
        0x01,
        (Field("query", "u8", enum="CameraStatusQuery", default="RECORDING_STATE"),),
        "0D/01. ``01`` asks for the recording state.",
        "get_camera_status",
        module="camera",
    ),
    MessageSpec(
        "CameraStatusReply",
        "reply",
        "camera_status",
        CAMERA,
        0x01,
        (_RC, Field("status", "u8", enum="RecordingState", default="NOT_RECORDING")),
        "Reply to 0D/01. ``return_code | status`` (0x00 not recording, 0x02 recording).",
        "camera_status_reply",
        module="camera",
    ),
    # --- any CmdSet/CmdID ------------------------------------------------------------
    MessageSpec(
        "StatusReply",
        "reply",
        "status",
        0,
        0,
        (_RC,),
        "A reply that is only a return code (and the form any failed reply may take).",
        "status_reply",
        module="_base",
        special="commands/_base.py: the base every codec builds on",
    ),
)

COMMANDS: tuple[CommandEntry, ...] = (
    CommandEntry(
        GIMBAL,
        0x00,
        "position_control",
        "move to angles (absolute or incremental) over a time",
        ("PositionControl",),
        c="POSITION_CONTROL",
    ),
    CommandEntry(
        GIMBAL,
        0x01,
        "speed_control",
        "rotate at speeds; control lapses 0.5 s after the last command",
        ("SpeedControl",),
        c="SPEED_CONTROL",
    ),
    CommandEntry(
        GIMBAL,
        0x02,
        "get_angles",
        "read attitude or joint angles",
        ("GetAngles",),
        ("AnglesReply",),
        read=True,
        c="GET_ANGLES",
    ),
    CommandEntry(
        GIMBAL, 0x03, "set_angle_limits", "set angle limits", ("SetAngleLimits",), read=False, c="SET_ANGLE_LIMITS"
    ),
    CommandEntry(
        GIMBAL,
        0x04,
        "get_angle_limits",
        "read angle limits",
        ("GetAngleLimits",),
        ("AngleLimitsReply",),
        read=True,
        c="GET_ANGLE_LIMITS",
    ),
    CommandEntry(
        GIMBAL,
        0x05,
        "set_motor_stiffness",
        "set motor stiffness (pitch, roll, yaw)",
        ("SetMotorStiffness",),
        c="SET_MOTOR_STIFFNESS",
    ),
    CommandEntry(
        GIMBAL,
        0x06,
        "get_motor_stiffness",
        "read motor stiffness (pitch, yaw, roll)",
        ("GetMotorStiffness",),
        ("MotorStiffnessReply",),
        read=True,
        c="GET_MOTOR_STIFFNESS",
    ),
    CommandEntry(GIMBAL, 0x07, "set_push", "enable or disable the parameter push", ("SetPush",), c="SET_PUSH"),
    CommandEntry(
        GIMBAL,
        0x08,
        "parameter_push",
        "parameter push from the gimbal",
        ("ParameterPush",),
        (),
        push=True,
        c="PARAMETER_PUSH",
    ),
    CommandEntry(
        GIMBAL,
        0x09,
        "module_version",
        "read a module's version (or announce the host's)",
        ("ModuleVersion",),
        ("ModuleVersionReply",),
        read=True,
        c="MODULE_VERSION",
    ),
    CommandEntry(
        GIMBAL,
        0x0A,
        "external_control",
        "joystick or dial input",
        ("JoystickControl", "DialControl"),
        (),
        decoder="decode_external_control",
        c="EXTERNAL_CONTROL",
    ),
    CommandEntry(
        GIMBAL,
        0x0B,
        "get_user_params",
        "read user parameters (TLV)",
        ("GetUserParams",),
        ("UserParamsReply",),
        read=True,
        c="GET_USER_PARAMS",
    ),
    CommandEntry(
        GIMBAL,
        0x0C,
        "set_user_params",
        "write user parameters (TLV)",
        ("SetUserParams",),
        ("UserParamsReply",),
        c="SET_USER_PARAMS",
    ),
    CommandEntry(
        GIMBAL,
        0x0D,
        "set_operating_mode",
        "set landscape/portrait orientation",
        ("SetOperatingMode",),
        c="SET_OPERATING_MODE",
    ),
    CommandEntry(
        GIMBAL,
        0x0E,
        "recenter_selfie_follow",
        "recenter, selfie, or set a follow mode",
        ("RecenterSelfieFollow",),
        c="RECENTER_SELFIE_FOLLOW",
    ),
    CommandEntry(GIMBAL, 0x0F, "auto_tune", "start or stop auto-tune", ("AutoTune",), c="AUTO_TUNE"),
    CommandEntry(
        GIMBAL,
        0x10,
        "auto_tune_status",
        "auto-tune progress push from the gimbal",
        ("AutoTuneStatus",),
        (),
        push=True,
        c="AUTO_TUNE_STATUS",
    ),
    CommandEntry(GIMBAL, 0x11, "active_track", "toggle ActiveTrack", ("ActiveTrack",), c="ACTIVE_TRACK"),
    CommandEntry(
        GIMBAL,
        0x12,
        "focus_motor",
        "focus motor: set position, calibrate, read position",
        ("FocusCalibrate", "FocusSetPosition", "FocusGetPosition"),
        ("FocusCalibrateReply", "FocusPositionReply"),
        decoder="decode_focus_motor",
        reply_decoder="decode_focus_reply",
        c="FOCUS_MOTOR",
        c_reply="focus_reply",
    ),
    CommandEntry(
        CAMERA,
        0x00,
        "camera_control",
        "camera shutter, recording, centre focus",
        ("CameraControl",),
        c="CAMERA_CONTROL",
    ),
    CommandEntry(
        CAMERA,
        0x01,
        "camera_status",
        "camera recording state",
        ("GetCameraStatus",),
        ("CameraStatusReply",),
        read=True,
        c="CAMERA_STATUS",
    ),
)

_ENUMS = {e.name: e for e in ENUMS}
_MESSAGES = {m.cls: m for m in MESSAGES}
_COMMANDS = {c.name: c for c in COMMANDS}


def enum_spec(name: str) -> EnumSpec:
    return _ENUMS[name]


def message_spec(cls_name: str) -> MessageSpec:
    return _MESSAGES[cls_name]


def command_entry(name: str) -> CommandEntry:
    return _COMMANDS[name]


@dataclass(frozen=True, slots=True)
class FieldInfo:
    """What a front end (CLI option, web form, config validator) needs about one field,
    in the units of the Python attribute (degrees, not tenths)."""

    name: str
    kind: Literal["float", "int", "bool", "enum"]
    lo: float | None
    hi: float | None
    unit: str
    #: Lower-case JSON names of an enum field.
    choices: tuple[str, ...] = ()
    default: object = None
    #: Narrower ranges firmware applies itself, in attribute units: (firmware, lo, hi).
    firmware: tuple[tuple[str, float, float], ...] = ()
    doc: str = field(default="")


def firmware_ranges(cls_name: str, firmware: str = "v2.5") -> dict[str, tuple[float, float]]:
    """Each numeric field's range in real units as ``firmware`` applies it: the protocol's
    range narrowed by that firmware's own (where the declaration gives one).

    >>> firmware_ranges("PositionControl")["pitch"]
    (-56.0, 146.0)
    """
    out: dict[str, tuple[float, float]] = {}
    for info in field_info(cls_name):
        if info.lo is None or info.hi is None:
            continue
        lo, hi = float(info.lo), float(info.hi)
        for name, flo, fhi in info.firmware:
            if name == firmware:
                lo, hi = max(lo, flo), min(hi, fhi)
        out[info.name] = (lo, hi)
    return out


def field_info(cls_name: str) -> tuple[FieldInfo, ...]:
    """The attributes of codec class ``cls_name`` with their ranges in real units.

    >>> [f"{i.name} {i.lo}..{i.hi} {i.unit}" for i in field_info("SpeedControl")][0]
    'yaw_speed -360.0..360.0 degrees/s'
    """
    out: list[FieldInfo] = []
    for f in message_spec(cls_name).fields:
        if isinstance(f, Bit):
            if f.enum is not None:
                e = enum_spec(f.enum)
                out.append(
                    FieldInfo(
                        f.name,
                        "enum",
                        None,
                        None,
                        "",
                        tuple(n.lower() for n, _ in e.values),
                        str(f.default).lower(),
                        doc=f.doc,
                    )
                )
            elif f.width == 1:
                out.append(FieldInfo(f.name, "bool", None, None, "", (), bool(f.default), doc=f.doc))
            else:
                out.append(FieldInfo(f.name, "int", 0, (1 << f.width) - 1, "", (), f.default, doc=f.doc))
            continue
        if f.enum is not None:
            e = enum_spec(f.enum)
            choices = tuple(n.lower() for n, v in e.values if f.const is None or v == f.const)
            out.append(FieldInfo(f.name, "enum", None, None, f.unit, choices, str(f.default).lower(), doc=f.doc))
            continue
        lo, hi = f.range
        fw = tuple((r.firmware, r.lo / f.scale, r.hi / f.scale) for r in f.firmware)
        if f.scale != 1:
            default = None if f.default is None else int(f.default) / f.scale
            out.append(FieldInfo(f.name, "float", lo / f.scale, hi / f.scale, f.unit, (), default, fw, f.doc))
        else:
            out.append(FieldInfo(f.name, "int", lo, hi, f.unit, (), f.default, fw, f.doc))
    return tuple(out)
