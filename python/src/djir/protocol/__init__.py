"""The DJI R SDK protocol, pure and without I/O, layer by layer:

:mod:`.crc` → :mod:`.packet` (framing) → :mod:`.stream` (reassembly) →
:mod:`.segmentation` (CAN frames) ; :mod:`.commands` (per-command codecs) →
:mod:`.registry` (CmdSet/CmdID table) → :mod:`.message` (messages in packets).
"""

from .commands import *
from .commands import __all__ as _commands_all
from .crc import crc16, crc32
from .message import Decoded, ReplyLayout, command_packet, decode, reply_layout, reply_packet
from .packet import Packet, decode_packet, encode_packet
from .registry import (
    BY_NAME,
    REGISTRY,
    CommandSpec,
    command_from_fields,
    decode_command,
    decode_reply,
    lookup,
    reply_from_fields,
)
from .segmentation import GIMBAL_TX_ID, HOST_TX_ID, FrameReceiver, segment
from .stream import Reassembler, StreamError, StreamStats

__all__ = [
    *_commands_all,
    "crc16",
    "crc32",
    "Decoded",
    "ReplyLayout",
    "command_packet",
    "decode",
    "reply_layout",
    "reply_packet",
    "Packet",
    "decode_packet",
    "encode_packet",
    "BY_NAME",
    "REGISTRY",
    "CommandSpec",
    "command_from_fields",
    "reply_from_fields",
    "decode_command",
    "decode_reply",
    "lookup",
    "GIMBAL_TX_ID",
    "HOST_TX_ID",
    "FrameReceiver",
    "segment",
    "Reassembler",
    "StreamError",
    "StreamStats",
]
