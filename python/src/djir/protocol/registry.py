"""The one table: what is CmdSet X / CmdID Y, how is its command encoded, how is its reply decoded.

Every codec is listed here once. Code that needs to dispatch on CmdSet/CmdID (the decode
driver, the emulator, the client) looks it up here and nowhere else.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import DecodeError, FieldRangeError, UnknownCommandError
from .commands import camera as cam
from .commands import gimbal as g
from .commands import user_params as up
from .commands._base import Command, Reply, ReturnCode, StatusReply

__all__ = [
    "CommandSpec",
    "REGISTRY",
    "BY_NAME",
    "CMD_SETS",
    "lookup",
    "decode_command",
    "decode_reply",
    "command_from_fields",
    "reply_from_fields",
]


@dataclass(frozen=True)
class CommandSpec:
    cmd_set: int
    cmd_id: int
    name: str
    summary: str
    #: The codec classes of this CmdSet/CmdID (several when the first byte selects a layout).
    commands: tuple[type[Command], ...]
    #: Payload (bytes after CmdSet/CmdID) to command.
    decode_command: Callable[[bytes], Command]
    #: Reply body to reply, or None when the command is never answered.
    decode_reply_body: Callable[[bytes], Reply] | None
    #: A gimbal-to-host push (0E/08, 0E/10) rather than a host command.
    is_push: bool = False
    #: The reply codec classes (several when a byte of the body selects a layout); empty
    #: when the command is never answered.
    replies: tuple[type[Reply], ...] = ()

    @property
    def key(self) -> tuple[int, int]:
        return (self.cmd_set, self.cmd_id)


def _spec(
    cls: type[Command],
    summary: str,
    reply: Callable[[bytes], Reply] | None,
    *,
    decoder: Callable[[bytes], Command] | None = None,
    also: tuple[type[Command], ...] = (),
    push: bool = False,
    replies: tuple[type[Reply], ...] | None = None,
) -> CommandSpec:
    if replies is None:
        owner = getattr(reply, "__self__", None)
        replies = (owner,) if isinstance(owner, type) and issubclass(owner, Reply) else ()
    return CommandSpec(
        cls.CMD_SET,
        cls.CMD_ID,
        cls.NAME,
        summary,
        (cls, *also),
        decoder or cls.decode,
        reply,
        push,
        replies,
    )


_SPECS = [
    _spec(g.PositionControl, "move to angles (absolute or incremental) over a time", StatusReply.decode),
    _spec(g.SpeedControl, "rotate at speeds; control lapses 0.5 s after the last command", StatusReply.decode),
    _spec(g.GetAngles, "read attitude or joint angles", g.AnglesReply.decode),
    _spec(g.SetAngleLimits, "set angle limits", StatusReply.decode),
    _spec(g.GetAngleLimits, "read angle limits", g.AngleLimitsReply.decode),
    _spec(g.SetMotorStiffness, "set motor stiffness (pitch, roll, yaw)", StatusReply.decode),
    _spec(g.GetMotorStiffness, "read motor stiffness (pitch, yaw, roll)", g.MotorStiffnessReply.decode),
    _spec(g.SetPush, "enable or disable the parameter push", StatusReply.decode),
    _spec(g.ParameterPush, "parameter push from the gimbal", None, push=True),
    _spec(g.ModuleVersion, "read a module's version (or announce the host's)", g.ModuleVersionReply.decode),
    _spec(
        g.JoystickControl,
        "joystick or dial input",
        None,
        decoder=g.decode_external_control,
        also=(g.DialControl,),
    ),
    _spec(up.GetUserParams, "read user parameters (TLV)", up.UserParamsReply.decode),
    _spec(up.SetUserParams, "write user parameters (TLV)", up.UserParamsReply.decode),
    _spec(g.SetOperatingMode, "set landscape/portrait orientation", StatusReply.decode),
    _spec(g.RecenterSelfieFollow, "recenter, selfie, or set a follow mode", StatusReply.decode),
    _spec(g.AutoTune, "start or stop auto-tune", StatusReply.decode),
    _spec(g.AutoTuneStatus, "auto-tune progress push from the gimbal", None, push=True),
    _spec(g.ActiveTrack, "toggle ActiveTrack", StatusReply.decode),
    _spec(
        g.FocusCalibrate,
        "focus motor: set position, calibrate, read position",
        g.decode_focus_reply,
        decoder=g.decode_focus_motor,
        also=(g.FocusSetPosition, g.FocusGetPosition),
        replies=(g.FocusCalibrateReply, g.FocusPositionReply),
    ),
    _spec(cam.CameraControl, "camera shutter, recording, centre focus", StatusReply.decode),
    _spec(cam.GetCameraStatus, "camera recording state", cam.CameraStatusReply.decode),
]

#: (cmd_set, cmd_id) to spec.
REGISTRY: dict[tuple[int, int], CommandSpec] = {s.key: s for s in _SPECS}
#: Registry name (``"position_control"``) to spec.
BY_NAME: dict[str, CommandSpec] = {s.name: s for s in _SPECS}

#: The CmdSets this protocol knows; a reply whose first data byte is one of these uses
#: the latest layout (a legacy body starts with a return code, never 0x0D/0x0E).
CMD_SETS = frozenset(s.cmd_set for s in _SPECS)


def lookup(cmd_set: int, cmd_id: int) -> CommandSpec:
    try:
        return REGISTRY[(cmd_set, cmd_id)]
    except KeyError:
        raise UnknownCommandError(f"CmdSet 0x{cmd_set:02x} CmdID 0x{cmd_id:02x} is not in the registry") from None


def decode_command(cmd_set: int, cmd_id: int, payload: bytes) -> Command:
    """Decode a command (or push) payload; :class:`DecodeError` if it is not valid."""
    return lookup(cmd_set, cmd_id).decode_command(bytes(payload))


def decode_reply(cmd_set: int, cmd_id: int, body: bytes) -> Reply:
    """Decode a reply body. A failed reply may be cut short: then only its return code counts."""
    return decode_reply_of(lookup(cmd_set, cmd_id), bytes(body))


def decode_reply_of(spec: CommandSpec, body: bytes) -> Reply:
    """:func:`decode_reply` for a spec already looked up (the decode hot path)."""
    decoder = spec.decode_reply_body
    if decoder is None:
        raise DecodeError(f"{spec.name} is never answered, yet a reply arrived")
    try:
        return decoder(body)
    except DecodeError:
        if body and body[0] != ReturnCode.SUCCESS:
            return StatusReply(return_code=ReturnCode(body[0]))
        raise


def command_from_fields(name: str, fields: Mapping[str, Any]) -> Command:
    """Build a command from its registry name and JSON ``fields`` (``vectors/README.md``)."""
    spec = BY_NAME.get(name)
    if spec is None:
        raise UnknownCommandError(f"no command named {name!r}")
    if len(spec.commands) == 1:
        return spec.commands[0].from_fields(fields)
    # 0E/0A and 0E/12: the first field picks the layout.
    key = "device_type" if spec.key == (g.GIMBAL, 0x0A) else "sub_command"
    choices = {cls.__dataclass_fields__[key].default.name.lower(): cls for cls in spec.commands}  # type: ignore[attr-defined]
    cls = choices.get(str(fields.get(key)))
    if cls is None:
        raise FieldRangeError(key, fields.get(key), ", ".join(choices))
    return cls.from_fields(fields)


def reply_from_fields(name: str, fields: Mapping[str, Any]) -> Reply:
    """Build a reply to command ``name`` from its JSON ``fields`` (``vectors/README.md``).

    A reply given only a ``return_code`` is a :class:`StatusReply`: the whole reply of
    most commands, and the cut-short form a failed reply of any command may take.
    """
    spec = BY_NAME.get(name)
    if spec is None:
        raise UnknownCommandError(f"no command named {name!r}")
    if not spec.replies:
        raise FieldRangeError("name", name, "a command that is answered")
    if set(fields) == {"return_code"}:
        return StatusReply.from_fields(fields)
    if len(spec.replies) == 1:
        return spec.replies[0].from_fields(fields)
    # 0E/12: the sub-command picks the layout.
    choices = {cls.__dataclass_fields__["sub_command"].default.name.lower(): cls for cls in spec.replies}  # type: ignore[attr-defined]
    cls = choices.get(str(fields.get("sub_command")))
    if cls is None:
        raise FieldRangeError("sub_command", fields.get("sub_command"), ", ".join(choices))
    return cls.from_fields(fields)
