"""Messages in packets: CmdSet/CmdID, the two reply layouts, and turning packets into
typed messages (the layer between framing and the per-command codecs)."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ..errors import DecodeError, FieldRangeError
from .commands._base import Command, Reply, ReturnCode, StatusReply
from .packet import CMD_TYPE_NO_REPLY, CMD_TYPE_REPLY, CMD_TYPE_REPLY_FRAME, CMD_TYPE_REPLY_REQUIRED, Packet
from .registry import CMD_SETS, REGISTRY

__all__ = ["ReplyLayout", "command_packet", "reply_packet", "Decoded", "decode", "reply_layout"]


class ReplyLayout(str, enum.Enum):
    """Where a reply's body starts.

    ``LATEST`` (firmware since protocol 2.2.0.5): DATA = CmdSet, CmdID, body.
    ``LEGACY`` (older firmware, the v2.2 document's Figure 4): DATA = body.
    """

    LATEST = "latest"
    LEGACY = "legacy"


def command_packet(cmd: Command, seq: int, cmd_type: int | None = None) -> Packet:
    """Frame a command. ``cmd_type`` defaults to 0x03 (reply required) or 0x00 when the
    command is never answered."""
    if cmd_type is None:
        cmd_type = CMD_TYPE_REPLY_REQUIRED if cmd.expects_reply() else CMD_TYPE_NO_REPLY
    if isinstance(cmd_type, bool) or not isinstance(cmd_type, int) or not 0 <= cmd_type <= 0xFF:
        raise FieldRangeError("cmd_type", cmd_type, "integer 0..255 with bit 5 clear")
    if cmd_type & CMD_TYPE_REPLY_FRAME:
        raise FieldRangeError("cmd_type", cmd_type, "a command frame type (bit 5 clear)")
    return Packet(data=bytes([cmd.CMD_SET, cmd.CMD_ID]) + cmd.encode(), seq=seq, cmd_type=cmd_type)


def reply_packet(
    cmd_set: int,
    cmd_id: int,
    reply: Reply,
    seq: int,
    layout: ReplyLayout | str = ReplyLayout.LATEST,
    cmd_type: int = CMD_TYPE_REPLY,
) -> Packet:
    """Frame a reply to CmdSet/CmdID in either layout (the emulator produces both)."""
    try:
        layout = ReplyLayout(layout)
    except ValueError:
        raise FieldRangeError("layout", layout, "latest or legacy") from None
    for name, value in (("cmd_set", cmd_set), ("cmd_id", cmd_id)):
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 0xFF:
            raise FieldRangeError(name, value, "integer 0..255")
    if isinstance(cmd_type, bool) or not isinstance(cmd_type, int) or not cmd_type & CMD_TYPE_REPLY_FRAME:
        raise FieldRangeError("cmd_type", cmd_type, "a reply frame type (bit 5 set), normally 0x20")
    body = reply.encode()
    if layout is ReplyLayout.LEGACY:
        if body[0] in CMD_SETS:
            # A receiver would take the return code for a CmdSet and read the latest layout.
            raise FieldRangeError(
                "return_code", body[0], "not 0x0D or 0x0E in the legacy layout (it would read as a CmdSet)"
            )
        data = body
    else:
        data = bytes([cmd_set, cmd_id]) + body
    return Packet(data=data, seq=seq, cmd_type=cmd_type)


def reply_layout(data: bytes) -> ReplyLayout:
    """Tell the layout from the data: a legacy body starts with a return code
    (0x00, 0x01, 0x02, 0xFF), never with a CmdSet (0x0D, 0x0E)."""
    return ReplyLayout.LATEST if len(data) >= 2 and data[0] in CMD_SETS else ReplyLayout.LEGACY


@dataclass(slots=True)
class Decoded:
    """A packet read as a message (treat it as read-only).

    Not frozen on purpose: one is built per received packet, and a frozen dataclass's
    ``__init__`` costs about 0.8 µs more, a tenth of the whole decode path.

    ``error`` is None when ``message`` was decoded; otherwise one of ``encrypted``,
    ``unknown_command``, ``unpaired_reply`` or ``bad_payload``, and ``detail`` says why.
    """

    packet: Packet
    cmd_set: int | None
    cmd_id: int | None
    name: str | None
    layout: ReplyLayout | None
    payload: bytes
    message: Command | Reply | None
    error: str | None = None
    detail: str = ""

    @property
    def is_reply(self) -> bool:
        return self.packet.is_reply

    @property
    def is_push(self) -> bool:
        if self.cmd_set is None or self.cmd_id is None or self.is_reply:
            return False
        spec = REGISTRY.get((self.cmd_set, self.cmd_id))
        return spec is not None and spec.is_push


#: (cmd_set << 8 | cmd_id) to spec: an int key is cheaper than a tuple on the hot path.
_BY_KEY = {cs << 8 | ci: spec for (cs, ci), spec in REGISTRY.items()}
_spec_of = _BY_KEY.get
_SUCCESS = ReturnCode.SUCCESS
_LATEST = ReplyLayout.LATEST
_LEGACY = ReplyLayout.LEGACY


def decode(packet: Packet, request: tuple[int, int] | None = None) -> Decoded:
    """Read a packet as a command or reply.

    ``request`` gives (CmdSet, CmdID) of the command this reply answers, when known;
    a legacy reply cannot be decoded without it.
    """
    data = packet.data
    if packet.enc:  # Packet.is_encrypted, inlined: this runs for every packet
        return Decoded(packet, None, None, None, None, data, None, "encrypted", "ENC is not 0")
    layout: ReplyLayout | None = None
    is_reply = packet.cmd_type & CMD_TYPE_REPLY_FRAME
    if is_reply:
        # reply_layout(), inlined
        if len(data) >= 2 and data[0] in CMD_SETS:
            layout = _LATEST
            cmd_set, cmd_id, payload = data[0], data[1], data[2:]
        elif request is not None:
            layout = _LEGACY
            (cmd_set, cmd_id), payload = request, data
        else:
            return Decoded(
                packet, None, None, None, _LEGACY, data, None, "unpaired_reply", "no command seen for this SEQ"
            )
    else:
        if len(data) < 2:
            return Decoded(
                packet, None, None, None, None, data, None, "bad_payload", "command shorter than CmdSet/CmdID"
            )
        cmd_set, cmd_id, payload = data[0], data[1], data[2:]
    spec = _spec_of(cmd_set << 8 | cmd_id)
    if spec is None:
        return Decoded(packet, cmd_set, cmd_id, None, layout, payload, None, "unknown_command", "not in the registry")
    message: Command | Reply
    if is_reply:
        decoder = spec.decode_reply_body
        if decoder is None:
            detail = f"{spec.name} is never answered, yet a reply arrived"
            return Decoded(packet, cmd_set, cmd_id, spec.name, layout, payload, None, "bad_payload", detail)
        try:
            message = decoder(payload)
        except DecodeError as exc:
            # decode_reply_of(), inlined: a failed reply may be cut short.
            if payload and payload[0] != _SUCCESS:
                message = StatusReply(return_code=ReturnCode(payload[0]))
            else:
                return Decoded(packet, cmd_set, cmd_id, spec.name, layout, payload, None, "bad_payload", str(exc))
    else:
        try:
            message = spec.decode_command(payload)
        except DecodeError as exc:
            return Decoded(packet, cmd_set, cmd_id, spec.name, layout, payload, None, "bad_payload", str(exc))
    return Decoded(packet, cmd_set, cmd_id, spec.name, layout, payload, message)
