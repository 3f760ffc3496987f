"""The one table: what is CmdSet X / CmdID Y, how is its command encoded, how is its reply decoded.

Built from the declaration (:data:`djir.protocol.spec.COMMANDS`). Code that needs to
dispatch on CmdSet/CmdID (the decode driver, the emulator, the client) looks it up here and
nowhere else.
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
from .commands._generated import REGISTRY_ROWS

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
    #: A read: sending it twice has the effect of sending it once (safe to retry).
    read: bool = False

    @property
    def key(self) -> tuple[int, int]:
        return (self.cmd_set, self.cmd_id)


def _codec(name: str) -> Any:
    for module in (g, up, cam):
        if hasattr(module, name):
            return getattr(module, name)
    if name == "StatusReply":
        return StatusReply
    raise LookupError(f"the declaration names {name}, which no codec module defines")


def _from_declaration(row: tuple[Any, ...]) -> CommandSpec:
    cmd_set, cmd_id, name, summary, command_names, reply_names, push, read, decoder_name, reply_decoder_name = row
    commands = tuple(_codec(c) for c in command_names)
    module = next(m for m in (g, up, cam) if hasattr(m, command_names[0]))
    replies: tuple[type[Reply], ...] = tuple(_codec(r) for r in reply_names)
    if reply_decoder_name is not None:
        reply_decoder: Callable[[bytes], Reply] | None = getattr(module, reply_decoder_name)
    elif replies:
        reply_decoder = replies[0].decode
    else:
        reply_decoder = None
    decoder = getattr(module, decoder_name) if decoder_name is not None else commands[0].decode
    return CommandSpec(cmd_set, cmd_id, name, summary, commands, decoder, reply_decoder, push, replies, read)


#: One entry per CmdSet/CmdID of the declaration (:data:`djir.protocol.spec.COMMANDS`, as
#: generated into ``REGISTRY_ROWS``: the declaration itself is not imported at run time).
_SPECS = [_from_declaration(row) for row in REGISTRY_ROWS]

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
