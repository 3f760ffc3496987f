"""``djir frame``: build any packet of the protocol offline, from real-unit options.

One subcommand per registry entry (``djir frame position_control --yaw 10``), with one
option per codec field, generated from the codec dataclasses so the CLI can never drift
from the protocol layer. Nothing here touches a bus: the output is the packet in hex (pipe it
into ``djir decode``), ``cansend``-style ``223#...`` lines with ``--can``, or JSON.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import typing
from collections.abc import Mapping, Sequence
from typing import Any

import click

from ..errors import FieldRangeError
from ..protocol.commands._base import Command, DjirEnum, Message, Reply, StatusReply
from ..protocol.commands.gimbal import FocusCalibrateReply, FocusPositionReply
from ..protocol.message import ReplyLayout, command_packet, decode, reply_packet
from ..protocol.packet import Packet, encode_packet
from ..protocol.registry import REGISTRY, CommandSpec
from ..protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID, segment
from ._exit import range_error, usage_error
from ._output import dumps
from ._settings import get_settings, global_options

__all__ = ["frame_group", "reply_classes", "field_options", "AUTO_INT"]


class _AutoInt(click.ParamType):  # type: ignore[type-arg]
    """An integer in decimal or with a 0x / 0b / 0o prefix (CAN people think in hex)."""

    name = "integer"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> int:
        if isinstance(value, int):
            return value
        try:
            return int(str(value), 0)
        except ValueError:
            self.fail(f"{value!r} is not an integer (decimal, or hex like 0x1122)", param, ctx)


AUTO_INT = _AutoInt()

#: Field name to option name where the plain ``--field-name`` would read badly.
OPTION_NAMES = {"ids": "--id", "params": "--param"}


def reply_classes(spec: CommandSpec) -> tuple[type[Reply], ...]:
    """The reply codecs of a registry entry (the registry stores only their decoders)."""
    if spec.decode_reply_body is None:
        return ()
    owner = getattr(spec.decode_reply_body, "__self__", None)
    if isinstance(owner, type) and issubclass(owner, Reply):
        return (owner,)
    if spec.name == "focus_motor":
        return (FocusCalibrateReply, FocusPositionReply)
    return (StatusReply,)


def _fields(cls: type[Message]) -> list[tuple[str, Any]]:
    hints = typing.get_type_hints(cls)
    return [(f.name, hints[f.name]) for f in dataclasses.fields(cls)]  # type: ignore[arg-type]


def _param_spec(text: str) -> dict[str, Any]:
    """``ID=HEX`` (``0x22=10``) as a TLV object; the value is raw bytes in hex."""
    key, sep, raw = text.partition("=")
    if not sep:
        raise FieldRangeError("params", text, "ID=HEX, e.g. 0x22=10")
    try:
        pid = int(key, 0)
    except ValueError:
        raise FieldRangeError("params", text, "ID=HEX with ID an integer 0..255") from None
    return {"id": pid, "raw": raw}


def _option_for(name: str, hint: Any) -> click.Option:
    opt = OPTION_NAMES.get(name, "--" + name.replace("_", "-"))
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if name == "params":
        return click.Option([opt, name], multiple=True, metavar="ID=HEX", help="A TLV to write (repeatable).")
    if name == "ids":
        return click.Option([opt, name], multiple=True, type=AUTO_INT, help="A parameter ID to read (repeatable).")
    if name == "version" or (origin is not None and type(None) in args):
        return click.Option([opt, name], metavar="AA.BB.CC.DD", help="A version number.")
    if hint is bool:
        flag = name.replace("_", "-")
        return click.Option([f"--{flag}/--no-{flag}", name], default=None, help=f"{name} flag.")
    if hint is float:
        unit = "degrees/s" if name.endswith("_speed") else "seconds" if name == "time_for_action" else "degrees"
        return click.Option([opt, name], type=float, metavar=unit.upper().replace("/", "_"), help=f"In {unit}.")
    if isinstance(hint, type) and issubclass(hint, DjirEnum):
        choices = [m.name.lower() for m in hint]
        return click.Option([opt, name], type=click.Choice(choices, case_sensitive=False))
    return click.Option([opt, name], type=AUTO_INT)


def field_options(classes: Sequence[type[Message]]) -> tuple[list[click.Option], dict[str, set[type[Message]]]]:
    """One option per distinct field name of ``classes``, and which classes have each field."""
    options: list[click.Option] = []
    owners: dict[str, set[type[Message]]] = {}
    for cls in classes:
        for name, hint in _fields(cls):
            if name not in owners:
                owners[name] = set()
                options.append(_option_for(name, hint))
            owners[name].add(cls)
    return options, owners


def _pick(classes: Sequence[type[Message]], given: Mapping[str, Any], selector: str | None) -> type[Message]:
    """The codec a set of options describes (0E/0A and 0E/12 have several layouts)."""
    if len(classes) == 1:
        return classes[0]
    if selector and selector in given:
        for cls in classes:
            default = {f.name: f.default for f in dataclasses.fields(cls)}.get(selector)  # type: ignore[arg-type]
            if isinstance(default, DjirEnum) and default.name.lower() == str(given[selector]).lower():
                return cls
    for cls in classes:
        names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        if set(given) <= names:
            return cls
    return classes[0]


def _selector(classes: Sequence[type[Message]]) -> str | None:
    for key in ("sub_command", "device_type"):
        if all(key in {f.name for f in dataclasses.fields(c)} for c in classes):  # type: ignore[arg-type]
            return key
    return None


def build_message(
    spec: CommandSpec, classes: Sequence[type[Message]], given: Mapping[str, Any]
) -> Command | Reply | None:
    """Construct the codec from given fields (validating them) or raise a usage error."""
    cls = _pick(classes, given, _selector(classes))
    names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    extra = [k for k in given if k not in names]
    if extra:
        opts = ", ".join(OPTION_NAMES.get(k, "--" + k.replace("_", "-")) for k in extra)
        raise usage_error(f"{opts} does not apply to {spec.name} ({cls.__name__}); see djir frame {spec.name} --help")
    fields = dict(given)
    if "params" in fields:
        fields["params"] = [p if isinstance(p, Mapping) else _param_spec(p) for p in fields["params"]]
    try:
        msg = cls.from_fields(fields)
    except FieldRangeError as exc:
        raise range_error(exc, OPTION_NAMES) from None
    except TypeError as exc:  # a field the codec's constructor refuses outright
        raise usage_error(f"{spec.name}: {exc}") from None
    assert isinstance(msg, (Command, Reply))
    return msg


def _make_command(spec: CommandSpec) -> click.Command:
    replies = reply_classes(spec)
    options, _owners = field_options([*spec.commands, *replies])
    kind = "push (gimbal to host)" if spec.is_push else "command"

    def run(**kwargs: Any) -> None:
        settings = get_settings()
        seq: int = kwargs.pop("seq")
        legacy: bool = kwargs.pop("legacy")
        as_can: bool = kwargs.pop("can")
        as_reply: bool = kwargs.pop("reply")
        cmd_type: int | None = kwargs.pop("cmd_type")
        fields_json: str | None = kwargs.pop("fields_json")
        given: dict[str, Any] = {}
        if fields_json:
            try:
                loaded = json.loads(fields_json)
            except json.JSONDecodeError as exc:
                raise usage_error(f"invalid value for --fields: not JSON ({exc})") from None
            if not isinstance(loaded, dict):
                raise usage_error("invalid value for --fields: a JSON object of codec fields is needed")
            given.update(loaded)
        for key, value in kwargs.items():
            if value is None or value == ():
                continue
            given[key] = list(value) if isinstance(value, tuple) else value
        if legacy and not as_reply:
            raise usage_error("--legacy is a reply layout: use it with --reply")
        if not 0 <= seq <= 0xFFFF:
            raise usage_error(f"invalid value for --seq: {seq} is out of range (allowed: 0..65535)")
        if cmd_type is not None and not 0 <= cmd_type <= 0xFF:
            raise usage_error(f"invalid value for --cmd-type: {cmd_type} is out of range (allowed: 0..255)")
        if as_reply:
            if not replies:
                raise usage_error(f"{spec.name} is never answered: it has no reply to frame")
            reply = build_message(spec, replies, given)
            assert isinstance(reply, Reply)
            layout = ReplyLayout.LEGACY if legacy else ReplyLayout.LATEST
            try:
                packet = reply_packet(spec.cmd_set, spec.cmd_id, reply, seq, layout, **_ct(cmd_type))
            except FieldRangeError as exc:
                raise range_error(exc) from None
            can_id = GIMBAL_TX_ID
        else:
            command = build_message(spec, spec.commands, given)
            assert isinstance(command, Command)
            try:
                packet = command_packet(command, seq, cmd_type)
            except FieldRangeError as exc:
                raise range_error(exc) from None
            # Pushes travel gimbal to host.
            can_id = GIMBAL_TX_ID if spec.is_push else HOST_TX_ID
        _print(settings.json, packet, can_id, as_can, (spec.cmd_set, spec.cmd_id))

    params: list[click.Parameter] = [
        *options,
        click.Option(
            ["--fields", "fields_json"],
            metavar="JSON",
            help="Codec fields as a JSON object (vectors/README.md names), e.g. '{\"yaw\": 10}'; options override it.",
        ),
        click.Option(["--reply"], is_flag=True, help="Frame the gimbal's reply instead of the command."),
        click.Option(["--legacy"], is_flag=True, help="With --reply: the old-firmware layout (no CmdSet/CmdID)."),
        click.Option(["--seq"], type=AUTO_INT, default=0, show_default=True, help="SEQ field, 0..65535."),
        click.Option(["--cmd-type"], type=AUTO_INT, help="Override the CmdType byte (default: 0x03, 0x00 or 0x20)."),
        click.Option(["--can"], is_flag=True, help="Print cansend-style ID#DATA lines, one per CAN frame."),
    ]
    name = spec.name
    cmd = click.Command(
        name,
        callback=run,
        params=params,
        help=f"0x{spec.cmd_set:02X}/0x{spec.cmd_id:02X} {kind}: {spec.summary}.",
        short_help=spec.summary,
        no_args_is_help=False,
    )
    return global_options(subcommand=True)(cmd)


def _ct(cmd_type: int | None) -> dict[str, int]:
    return {} if cmd_type is None else {"cmd_type": cmd_type}


def _print(as_json: bool, packet: Packet, can_id: int, as_can: bool, request: tuple[int, int]) -> None:
    raw = encode_packet(packet)
    frames = segment(raw)
    out = sys.stdout
    if as_json:
        d = decode(packet, request if packet.is_reply else None)
        obj = {
            "name": d.name,
            "seq": packet.seq,
            "cmd_type": packet.cmd_type,
            "is_reply": packet.is_reply,
            "layout": d.layout.value if d.layout is not None else None,
            "fields": d.message.to_fields() if d.message is not None else None,
            "hex": raw.hex(),
            "can_id": can_id,
            "frames": [f.hex() for f in frames],
        }
        out.write(dumps(obj) + "\n")
    elif as_can:
        for frame in frames:
            out.write(f"{can_id:03X}#{frame.hex().upper()}\n")
    else:
        out.write(raw.hex(" ") + "\n")


class _FrameGroup(click.Group):
    """Accepts ``position-control`` for ``position_control``."""

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        return super().get_command(ctx, cmd_name.replace("-", "_"))

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        name, cmd, rest = super().resolve_command(ctx, args)
        return (cmd.name if cmd else name), cmd, rest


def _build_group() -> click.Group:
    group = _FrameGroup(
        "frame",
        help=(
            "Build a packet offline and print it: hex (pipe it into `djir decode`), "
            "cansend-style lines with --can, or JSON with --json.\n\n"
            "Example: djir frame position_control --yaw 3.2 --roll 4.8 --pitch 6.4 "
            "--time-for-action 2 --seq 0x1122"
        ),
    )
    for spec in REGISTRY.values():
        group.add_command(_make_command(spec))
    return group


frame_group: click.Group = global_options(subcommand=True)(_build_group())
