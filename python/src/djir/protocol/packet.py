"""Packet framing: the 12-byte header, CRC16, DATA and CRC32.

``SOF | ver/len (u16 LE) | CmdType | ENC | RES[3] | SEQ (u16 LE) | CRC16 (LE) | DATA | CRC32 (LE)``

The 10-bit length counts the whole packet. This layer knows nothing of commands: DATA is
opaque here (CmdSet/CmdID live in :mod:`djir.protocol.commands`).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from ..errors import FieldRangeError, FramingError
from .crc import crc16, crc16_header, crc32

__all__ = [
    "SOF",
    "HEADER_LEN",
    "CRC32_LEN",
    "MIN_PACKET_LEN",
    "MAX_PACKET_LEN",
    "MAX_DATA_LEN",
    "CMD_TYPE_REPLY_FRAME",
    "CMD_TYPE_NO_REPLY",
    "CMD_TYPE_REPLY_REQUIRED",
    "CMD_TYPE_REPLY",
    "Packet",
    "encode_packet",
    "decode_packet",
]

SOF = 0xAA
HEADER_LEN = 12
CRC32_LEN = 4
#: Header, one data byte (a legacy reply's return code), CRC32.
MIN_PACKET_LEN = HEADER_LEN + 1 + CRC32_LEN
#: The length field has 10 bits.
MAX_PACKET_LEN = 0x3FF
MAX_DATA_LEN = MAX_PACKET_LEN - HEADER_LEN - CRC32_LEN

#: CmdType bit 5: 1 = reply frame.
CMD_TYPE_REPLY_FRAME = 0x20
#: What hosts send for fire-and-forget commands.
CMD_TYPE_NO_REPLY = 0x00
#: What hosts send when they want a reply (any of 2..31 means "reply required").
CMD_TYPE_REPLY_REQUIRED = 0x03
#: What gimbals send in replies.
CMD_TYPE_REPLY = 0x20

_HEADER = struct.Struct("<BHBB3sH")


@dataclass(frozen=True)
class Packet:
    """One framed packet. ``data`` is everything between the CRC16 and the CRC32.

    (Not ``slots``: :func:`packet_from_wire` and the reassembler build one per received
    packet by storing into its ``__dict__``, far cheaper than six frozen slot writes.)
    """

    data: bytes
    seq: int = 0
    cmd_type: int = CMD_TYPE_REPLY_REQUIRED
    enc: int = 0
    version: int = 0
    reserved: bytes = b"\x00\x00\x00"

    def __post_init__(self) -> None:
        if not isinstance(self.data, (bytes, bytearray, memoryview)):
            raise FieldRangeError("data", self.data, "bytes")
        if not isinstance(self.data, bytes):
            object.__setattr__(self, "data", bytes(self.data))
        if not isinstance(self.reserved, (bytes, bytearray)):
            raise FieldRangeError("reserved", self.reserved, "exactly 3 bytes")
        _check("seq", self.seq, 0, 0xFFFF)
        _check("cmd_type", self.cmd_type, 0, 0xFF)
        _check("enc", self.enc, 0, 0xFF)
        _check("version", self.version, 0, 0x3F)
        if len(self.reserved) != 3:
            raise FieldRangeError("reserved", self.reserved, "exactly 3 bytes")
        if not 1 <= len(self.data) <= MAX_DATA_LEN:
            # A packet always carries at least one data byte (a legacy reply's return
            # code); an empty one would frame to 16 bytes, below the minimum length.
            raise FieldRangeError("data", f"{len(self.data)} bytes", f"1..{MAX_DATA_LEN} bytes")

    @property
    def is_reply(self) -> bool:
        """CmdType bit 5: this is a reply frame."""
        return bool(self.cmd_type & CMD_TYPE_REPLY_FRAME)

    @property
    def reply_type(self) -> int:
        """CmdType bits 4..0: 0 no reply, 1 reply optional, 2..31 reply required."""
        return self.cmd_type & 0x1F

    @property
    def encryption(self) -> int:
        """ENC bits 7..5: 0 unencrypted, 1 AES-256."""
        return self.enc >> 5

    @property
    def is_encrypted(self) -> bool:
        """ENC is not 0: an encryption type (bits 7..5) or a padding length (bits 4..0,
        which only encryption uses). Such data is not plain and is never guessed at."""
        return self.enc != 0

    def encode(self) -> bytes:
        return encode_packet(self)


_new = object.__new__


def packet_from_wire(data: bytes, seq: int, cmd_type: int, enc: int, version: int, reserved: bytes) -> Packet:
    """Build a :class:`Packet` from fields just parsed out of checked bytes.

    Every field is in range by construction (one byte, two bytes, the 6 version bits,
    1..1007 data bytes), so the validation of ``__post_init__`` is skipped: this is the
    reassembler's hot path.
    """
    p: Packet = _new(Packet)
    d = p.__dict__
    d["data"] = data
    d["seq"] = seq
    d["cmd_type"] = cmd_type
    d["enc"] = enc
    d["version"] = version
    d["reserved"] = reserved
    return p


def _check(name: str, value: int, lo: int, hi: int) -> None:
    if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
        raise FieldRangeError(name, value, f"integer {lo}..{hi}")


def encode_packet(packet: Packet) -> bytes:
    """Frame ``packet``: header with CRC16, data, CRC32."""
    length = HEADER_LEN + len(packet.data) + CRC32_LEN
    head = _HEADER.pack(
        SOF,
        (packet.version << 10) | length,
        packet.cmd_type,
        packet.enc,
        packet.reserved,
        packet.seq,
    )
    head += crc16(head).to_bytes(2, "little")
    body = head + packet.data
    return body + crc32(body).to_bytes(4, "little")


def decode_packet(raw: bytes | bytearray | memoryview, max_len: int = MAX_PACKET_LEN) -> Packet:
    """Parse exactly one packet; raise :class:`FramingError` naming what is wrong."""
    raw = bytes(raw)
    if len(raw) < MIN_PACKET_LEN:
        raise FramingError(f"packet is {len(raw)} bytes, shorter than the minimum {MIN_PACKET_LEN}")
    if raw[0] != SOF:
        raise FramingError(f"first byte is 0x{raw[0]:02x}, not SOF 0xaa")
    _sof, verlen, cmd_type, enc, reserved, seq = _HEADER.unpack_from(raw)
    length = verlen & 0x3FF
    if not MIN_PACKET_LEN <= length <= max_len:
        raise FramingError(f"length field {length} outside {MIN_PACKET_LEN}..{max_len}")
    if length != len(raw):
        raise FramingError(f"length field says {length} bytes, got {len(raw)}")
    got16 = int.from_bytes(raw[10:12], "little")
    want16 = crc16_header(raw)
    if got16 != want16:
        raise FramingError(f"CRC16 0x{got16:04x} does not match header (0x{want16:04x})")
    got32 = int.from_bytes(raw[-4:], "little")
    want32 = crc32(raw[:-4])
    if got32 != want32:
        raise FramingError(f"CRC32 0x{got32:08x} does not match packet (0x{want32:08x})")
    return Packet(
        data=raw[HEADER_LEN:-CRC32_LEN],
        seq=seq,
        cmd_type=cmd_type,
        enc=enc,
        version=verlen >> 10,
        reserved=reserved,
    )
