"""VISCA over IP: Sony's UDP framing and the VISCA commands djir understands. Pure codecs.

No sockets, no gimbal here: :mod:`djir.bridges.visca` is the server built on it.

Framing (every datagram; big-endian)::

    off size field
    0   2    payload type   0x0100 VISCA command, 0x0110 VISCA inquiry, 0x0111 VISCA reply,
                            0x0120 VISCA device setting command,
                            0x0200 control command, 0x0201 control reply
    2   2    payload length 1..16, the number of bytes after the header
    4   4    sequence number  uint32, echoed in the reply
    8   n    payload        a VISCA message (8x .. FF) or a control payload

Control payloads: ``01`` = RESET (the sequence number restarts; reply ``01``); an error reply
is ``0F 01`` (sequence number abnormal) or ``0F 02`` (message abnormal, e.g. an unknown payload
type).

VISCA messages start with ``8x`` (x = camera address 1..7) and end with ``FF``. Replies start
with ``z0``, z = address + 8 (``90`` for camera 1)::

    z0 4y FF       ACK (y = socket number)            z0 5y FF         completion
    z0 50 .. FF    inquiry completion with data       z0 6y ee FF      error ee:
    01 message length  02 syntax  03 buffer full  04 command cancelled  05 no socket
    41 command not executable

Commands decoded here (``8x 01 ..`` command, ``8x 09 ..`` inquiry)::

    00 01                           IF_Clear                       reply z0 50 FF, no ACK
    06 01 VV WW 0p 0q               pan-tilt drive  VV pan speed 01..18, WW tilt speed 01..18,
                                    p 1 left 2 right 3 stop, q 1 up 2 down 3 stop
    06 02 VV WW 0Y 0Y 0Y 0Y 0Z 0Z 0Z 0Z   absolute position  (Y pan, Z tilt: int16 in nibbles)
    06 03 VV WW 0Y 0Y 0Y 0Y 0Z 0Z 0Z 0Z   relative position
    06 04                           home                            06 05 reset (= home here)
    04 3F 0a pp                     memory a: 0 reset, 1 set, 2 recall; pp preset 00..FF
    04 07 0p / 2p / 3p              zoom stop / tele / wide (p speed 0..7; 02, 03 = standard)
    04 08 0p / 2p / 3p              focus stop / far / near (p speed 0..7; 02, 03 = standard)
    04 48 0p 0q 0r 0s               focus direct (16 bits in nibbles)
    8x 2p FF                        cancel socket p
    inquiries: 06 12 pan-tilt position -> y0 50 0w 0w 0w 0w 0z 0z 0z 0z FF
               04 48 focus position -> y0 50 0p 0q 0r 0s FF,   04 47 zoom position (0),
               04 00 power -> y0 50 02 FF (on)

Sources: Sony's VISCA command/ACK protocol tables (EVI-H100S, EVI-D100, BRC-Z300 and
ILME-FR7 manuals), Sony's VISCA over IP header description (SRG/BRC series technical
manuals), cross-checked with the ``visca-over-ip`` package on PyPI. See docs/visca.md.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from enum import IntEnum

__all__ = [
    "PayloadType",
    "ErrorCode",
    "ViscaFrameError",
    "ViscaSyntaxError",
    "IpPacket",
    "HEADER_SIZE",
    "MAX_PAYLOAD",
    "parse_packet",
    "encode_packet",
    "ack",
    "completion",
    "error",
    "CONTROL_RESET",
    "CONTROL_ERROR_SEQUENCE",
    "CONTROL_ERROR_MESSAGE",
    "IfClear",
    "Cancel",
    "PanTiltDrive",
    "PanTiltPosition",
    "PanTiltHome",
    "Memory",
    "LensDrive",
    "FocusDirect",
    "Inquiry",
    "ViscaCommand",
    "parse_message",
    "encode_nibbles",
    "decode_nibbles",
    "MAX_PAN_SPEED_BYTE",
    "MAX_TILT_SPEED_BYTE",
    "speed_byte_to_dps",
    "dps_to_speed_byte",
    "UNITS_PER_DEGREE",
    "degrees_to_units",
    "units_to_degrees",
]

HEADER = struct.Struct(">HHI")
HEADER_SIZE = HEADER.size
#: VISCA messages are 3..16 bytes; Sony's header allows a payload of up to 16 bytes.
MAX_PAYLOAD = 16


class PayloadType(IntEnum):
    COMMAND = 0x0100
    INQUIRY = 0x0110
    REPLY = 0x0111
    DEVICE_SETTING = 0x0120
    CONTROL = 0x0200
    CONTROL_REPLY = 0x0201


class ErrorCode(IntEnum):
    MESSAGE_LENGTH = 0x01
    SYNTAX = 0x02
    BUFFER_FULL = 0x03
    CANCELLED = 0x04
    NO_SOCKET = 0x05
    NOT_EXECUTABLE = 0x41


CONTROL_RESET = b"\x01"
CONTROL_ERROR_SEQUENCE = b"\x0f\x01"
CONTROL_ERROR_MESSAGE = b"\x0f\x02"


class ViscaFrameError(ValueError):
    """A datagram is not a well-formed VISCA-over-IP packet.

    ``reason`` is a short stable name used as a counter key: ``short_header``,
    ``length_mismatch``, ``bad_length``, ``unknown_payload_type``. ``sequence`` is the
    sequence number when the header could be read (so a reply can carry it), else None.
    """

    def __init__(self, reason: str, detail: str, sequence: int | None = None) -> None:
        self.reason = reason
        self.sequence = sequence
        super().__init__(f"VISCA over IP: {detail}")


class ViscaSyntaxError(ValueError):
    """A VISCA message is not one djir understands (-> ``z0 6y 02 FF`` syntax error).

    ``reason``: ``not_a_message`` (no 8x address / FF terminator), ``unsupported`` (a valid
    VISCA shape djir does not implement), ``bad_parameter`` (a speed or a value out of range).
    """

    def __init__(self, reason: str, detail: str) -> None:
        self.reason = reason
        super().__init__(detail)


@dataclass(frozen=True)
class IpPacket:
    payload_type: PayloadType
    sequence: int
    payload: bytes


def parse_packet(data: bytes) -> IpPacket:
    """One datagram -> :class:`IpPacket`; raises :class:`ViscaFrameError` naming the fault."""
    if len(data) < HEADER_SIZE:
        raise ViscaFrameError("short_header", f"datagram of {len(data)} bytes is shorter than the 8-byte header")
    ptype, length, seq = HEADER.unpack_from(data)
    body = data[HEADER_SIZE:]
    if length < 1 or length > MAX_PAYLOAD:
        raise ViscaFrameError("bad_length", f"payload length field {length} is outside 1..{MAX_PAYLOAD}", seq)
    if length != len(body):
        raise ViscaFrameError(
            "length_mismatch", f"payload length field says {length} bytes but {len(body)} follow the header", seq
        )
    try:
        pt = PayloadType(ptype)
    except ValueError:
        raise ViscaFrameError("unknown_payload_type", f"unknown payload type 0x{ptype:04X}", seq) from None
    return IpPacket(pt, seq, bytes(body))


def encode_packet(payload_type: int, sequence: int, payload: bytes) -> bytes:
    if not 1 <= len(payload) <= MAX_PAYLOAD:
        raise ValueError(f"payload of {len(payload)} bytes is outside 1..{MAX_PAYLOAD}")
    return HEADER.pack(payload_type, len(payload), sequence & 0xFFFFFFFF) + payload


def _reply_address(address: int) -> int:
    return (address + 8) << 4


def ack(socket: int = 1, address: int = 1) -> bytes:
    return bytes((_reply_address(address), 0x40 | socket, 0xFF))


def completion(socket: int = 1, data: bytes = b"", address: int = 1) -> bytes:
    return bytes((_reply_address(address), 0x50 | socket)) + data + b"\xff"


def error(code: ErrorCode, socket: int = 0, address: int = 1) -> bytes:
    return bytes((_reply_address(address), 0x60 | socket, int(code), 0xFF))


# --- units ----------------------------------------------------------------------------------

#: VISCA position units per degree. 10 = the gimbal's own 0.1 degree resolution, so a
#: position survives VISCA -> gimbal -> VISCA without rounding.
UNITS_PER_DEGREE = 10
MAX_PAN_SPEED_BYTE = 0x18
MAX_TILT_SPEED_BYTE = 0x18  # Sony heads stop at 0x14..0x17; controllers send up to 0x18
MIN_SPEED_DPS = 0.5


def speed_byte_to_dps(byte: int, max_dps: float) -> float:
    """Speed byte 1..24 -> deg/s on a geometric scale from 0.5 deg/s to ``max_dps``.

    Geometric like Sony's heads: fine control at the slow end, each step about 27 % faster
    than the one below at 120 deg/s. Rounded to the gimbal's 0.1 deg/s.
    """
    if not 1 <= byte <= MAX_PAN_SPEED_BYTE:
        raise ValueError(f"speed byte {byte} is outside 1..{MAX_PAN_SPEED_BYTE}")
    if max_dps <= MIN_SPEED_DPS:
        return round(max_dps, 1)
    ratio = max_dps / MIN_SPEED_DPS
    return round(MIN_SPEED_DPS * float(ratio ** ((byte - 1) / (MAX_PAN_SPEED_BYTE - 1))), 1)


def dps_to_speed_byte(dps: float, max_dps: float) -> int:
    """Inverse of :func:`speed_byte_to_dps` (nearest byte; 0 deg/s -> 1)."""
    dps = abs(dps)
    if dps <= MIN_SPEED_DPS or max_dps <= MIN_SPEED_DPS:
        return 1
    step = math.log(dps / MIN_SPEED_DPS) / math.log(max_dps / MIN_SPEED_DPS) * (MAX_PAN_SPEED_BYTE - 1)
    return max(1, min(MAX_PAN_SPEED_BYTE, round(step) + 1))


def degrees_to_units(deg: float) -> int:
    units = round(deg * UNITS_PER_DEGREE)
    return max(-0x8000, min(0x7FFF, units))


def units_to_degrees(units: int) -> float:
    return units / UNITS_PER_DEGREE


def encode_nibbles(value: int, count: int = 4, *, signed: bool = True) -> bytes:
    """``0x1234`` -> ``01 02 03 04`` (two's complement over ``count`` nibbles if signed)."""
    bits = 4 * count
    if signed:
        if not -(1 << (bits - 1)) <= value < (1 << (bits - 1)):
            raise ValueError(f"{value} does not fit {count} signed nibbles")
        value &= (1 << bits) - 1
    elif not 0 <= value < (1 << bits):
        raise ValueError(f"{value} does not fit {count} unsigned nibbles")
    return bytes((value >> (4 * (count - 1 - i))) & 0x0F for i in range(count))


def decode_nibbles(data: bytes, *, signed: bool = True) -> int:
    """``01 02 03 04`` -> ``0x1234``; each byte must be ``0x``; raises ViscaSyntaxError."""
    value = 0
    for b in data:
        if b > 0x0F:
            raise ViscaSyntaxError("bad_parameter", f"position byte 0x{b:02X} is not of the form 0x0n")
        value = (value << 4) | b
    bits = 4 * len(data)
    if signed and value >= 1 << (bits - 1):
        value -= 1 << bits
    return value


# --- decoded messages -----------------------------------------------------------------------


@dataclass(frozen=True)
class IfClear:
    pass


@dataclass(frozen=True)
class Cancel:
    socket: int


@dataclass(frozen=True)
class PanTiltDrive:
    """``pan``: -1 left, 0 stop, +1 right. ``tilt``: -1 down, 0 stop, +1 up. Speeds 1..24."""

    pan_speed: int
    tilt_speed: int
    pan: int
    tilt: int


@dataclass(frozen=True)
class PanTiltPosition:
    """Absolute (``relative`` False) or relative position, in VISCA units (int16)."""

    pan_speed: int
    tilt_speed: int
    pan: int
    tilt: int
    relative: bool


@dataclass(frozen=True)
class PanTiltHome:
    reset: bool = False


@dataclass(frozen=True)
class Memory:
    action: str  # "reset" | "set" | "recall"
    number: int


@dataclass(frozen=True)
class LensDrive:
    """Zoom or focus drive. ``direction``: 0 stop, +1 tele/far, -1 wide/near; speed 0..7."""

    lens: str  # "zoom" | "focus"
    direction: int
    speed: int


@dataclass(frozen=True)
class FocusDirect:
    position: int


@dataclass(frozen=True)
class Inquiry:
    what: str  # "pantilt_position" | "focus_position" | "zoom_position" | "power"


ViscaCommand = (
    IfClear | Cancel | PanTiltDrive | PanTiltPosition | PanTiltHome | Memory | LensDrive | FocusDirect | Inquiry
)

_PAN_DIR = {1: -1, 2: 1, 3: 0}
_TILT_DIR = {1: 1, 2: -1, 3: 0}
_MEMORY = {0: "reset", 1: "set", 2: "recall"}
_INQUIRIES = {b"\x06\x12": "pantilt_position", b"\x04\x48": "focus_position", b"\x04\x47": "zoom_position"}
_INQUIRIES[b"\x04\x00"] = "power"


def _speed(byte: int, axis: str, limit: int) -> int:
    if not 1 <= byte <= limit:
        raise ViscaSyntaxError("bad_parameter", f"{axis} speed byte 0x{byte:02X} is outside 0x01..0x{limit:02X}")
    return byte


def parse_message(payload: bytes, *, inquiry: bool | None = None) -> tuple[int, ViscaCommand]:
    """A VISCA message (``8x .. FF``) -> ``(address, command)``.

    ``inquiry``: the payload type said inquiry (True) or command (False); None accepts both
    (the ``8x 09`` / ``8x 01`` byte decides). Raises :class:`ViscaSyntaxError`.
    """
    if len(payload) < 3 or payload[-1] != 0xFF or payload[0] & 0xF0 != 0x80:
        raise ViscaSyntaxError("not_a_message", "not a VISCA message (8x .. FF): " + payload.hex(" "))
    address = payload[0] & 0x0F
    if not 1 <= address <= 7:
        raise ViscaSyntaxError("unsupported", f"address byte 0x{payload[0]:02X} (broadcast/address set unsupported)")
    body = payload[1:-1]
    if 0xFF in body:
        raise ViscaSyntaxError("not_a_message", "terminator FF inside the message: " + payload.hex(" "))
    if len(body) == 1 and body[0] & 0xF0 == 0x20:
        return address, Cancel(body[0] & 0x0F)
    kind, rest = body[0], body[1:]
    if kind == 0x09:
        if inquiry is False:
            raise ViscaSyntaxError("unsupported", "inquiry (8x 09) sent with the command payload type")
        what = _INQUIRIES.get(bytes(rest))
        if what is None:
            raise ViscaSyntaxError("unsupported", "unsupported inquiry " + payload.hex(" "))
        return address, Inquiry(what)
    if kind != 0x01:
        raise ViscaSyntaxError("unsupported", "unsupported message " + payload.hex(" "))
    if inquiry is True:
        raise ViscaSyntaxError("unsupported", "command (8x 01) sent with the inquiry payload type")
    return address, _parse_command(bytes(rest), payload)


def _parse_command(rest: bytes, payload: bytes) -> ViscaCommand:
    n = len(rest)
    if rest == b"\x00\x01":
        return IfClear()
    if n >= 2 and rest[0] == 0x06:
        sub = rest[1]
        if sub == 0x01 and n == 6:
            pan = _PAN_DIR.get(rest[4])
            tilt = _TILT_DIR.get(rest[5])
            if pan is None or tilt is None:
                raise ViscaSyntaxError("bad_parameter", "pan-tilt drive direction bytes must be 01, 02 or 03")
            # Speed bytes only matter for a moving axis; many controllers send 00 with stop.
            vv = _speed(rest[2], "pan", MAX_PAN_SPEED_BYTE) if pan else max(1, min(rest[2], MAX_PAN_SPEED_BYTE))
            ww = _speed(rest[3], "tilt", MAX_TILT_SPEED_BYTE) if tilt else max(1, min(rest[3], MAX_TILT_SPEED_BYTE))
            return PanTiltDrive(vv, ww, pan, tilt)
        if sub in (0x02, 0x03) and n == 12:
            vv = _speed(rest[2], "pan", MAX_PAN_SPEED_BYTE)
            ww = _speed(rest[3], "tilt", MAX_TILT_SPEED_BYTE)
            return PanTiltPosition(vv, ww, decode_nibbles(rest[4:8]), decode_nibbles(rest[8:12]), sub == 0x03)
        if sub in (0x04, 0x05) and n == 2:
            return PanTiltHome(reset=sub == 0x05)
    if n >= 2 and rest[0] == 0x04:
        sub = rest[1]
        if sub == 0x3F and n == 4:
            action = _MEMORY.get(rest[2])
            if action is None:
                raise ViscaSyntaxError("bad_parameter", f"memory action 0x{rest[2]:02X} is not 00, 01 or 02")
            return Memory(action, rest[3])
        if sub in (0x07, 0x08) and n == 3:
            lens = "zoom" if sub == 0x07 else "focus"
            b = rest[2]
            if b == 0x00:
                return LensDrive(lens, 0, 0)
            if b in (0x02, 0x03):
                return LensDrive(lens, 1 if b == 0x02 else -1, 3)
            if b & 0xF0 in (0x20, 0x30) and b & 0x0F <= 7:
                return LensDrive(lens, 1 if b & 0xF0 == 0x20 else -1, b & 0x0F)
            raise ViscaSyntaxError("bad_parameter", f"{lens} drive byte 0x{b:02X} is not 00, 02, 03, 2p or 3p (p 0..7)")
        if sub == 0x48 and n == 6:
            return FocusDirect(decode_nibbles(rest[2:6], signed=False))
    raise ViscaSyntaxError("unsupported", "unsupported command " + payload.hex(" "))
