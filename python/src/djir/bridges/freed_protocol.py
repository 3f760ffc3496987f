"""FreeD type D1 (camera position/orientation) messages. Pure encoder and decoder.

29 bytes, multi-byte fields big-endian, angles and positions two's complement::

    off size field
    0   1    message type   0xD1
    1   1    camera ID      0..255 (0xFF = all cameras)
    2   3    pan            int24, 1/32768 degree (positive: pan right, clockwise from above)
    5   3    tilt           int24, 1/32768 degree (positive: tilt up)
    8   3    roll           int24, 1/32768 degree (positive: clockwise, seen from behind)
    11  3    X              int24, 1/64 mm   (djir: 0)
    14  3    Y              int24, 1/64 mm   (djir: 0)
    17  3    Z (height)     int24, 1/64 mm   (djir: 0)
    20  3    zoom           uint24 lens encoder count (djir: 0, the gimbal has no zoom)
    23  3    focus          uint24 lens encoder count (djir: the focus motor 0..4095, or 0)
    26  2    spare / user   (djir: 0)
    28  1    checksum       (0x40 - sum of bytes 0..27) mod 256

Angles must fit int24: +-255.99997 degrees. Sources: the Vinten Radamec free-d protocol
description (its appendix on camera positioning parameters defines the axes and signs),
Epic Games' Live Link FreeD packet definition, and Z CAM's FreeD D1 notes; see docs/freed.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import FieldRangeError

__all__ = [
    "D1",
    "D1_SIZE",
    "ANGLE_UNITS_PER_DEGREE",
    "POSITION_UNITS_PER_MM",
    "FreedD1",
    "checksum",
    "encode_d1",
    "decode_d1",
    "angle_to_units",
]

D1 = 0xD1
D1_SIZE = 29
ANGLE_UNITS_PER_DEGREE = 32768
POSITION_UNITS_PER_MM = 64
_I24_MIN, _I24_MAX = -(1 << 23), (1 << 23) - 1


@dataclass(frozen=True)
class FreedD1:
    camera_id: int
    pan: float  # degrees
    tilt: float
    roll: float
    x: float = 0.0  # mm
    y: float = 0.0
    z: float = 0.0
    zoom: int = 0
    focus: int = 0
    spare: int = 0


def checksum(data: bytes) -> int:
    return (0x40 - sum(data)) & 0xFF


def angle_to_units(deg: float, field: str = "angle") -> int:
    units = round(deg * ANGLE_UNITS_PER_DEGREE)
    if not _I24_MIN <= units <= _I24_MAX:
        raise FieldRangeError(field, deg, "-256..+256 degrees (int24 of 1/32768 degree)")
    return units


def _i24(value: int, field: str) -> bytes:
    if not _I24_MIN <= value <= _I24_MAX:
        raise FieldRangeError(field, value, f"{_I24_MIN}..{_I24_MAX}")
    return (value & 0xFFFFFF).to_bytes(3, "big")


def _u24(value: int, field: str) -> bytes:
    if not 0 <= value <= 0xFFFFFF:
        raise FieldRangeError(field, value, "0..16777215")
    return value.to_bytes(3, "big")


def encode_d1(msg: FreedD1) -> bytes:
    """:class:`FreedD1` -> 29 bytes. Raises FieldRangeError naming the field that does not fit."""
    if not 0 <= msg.camera_id <= 0xFF:
        raise FieldRangeError("camera_id", msg.camera_id, "0..255")
    if not 0 <= msg.spare <= 0xFFFF:
        raise FieldRangeError("spare", msg.spare, "0..65535")
    body = (
        bytes((D1, msg.camera_id))
        + _i24(angle_to_units(msg.pan, "pan"), "pan")
        + _i24(angle_to_units(msg.tilt, "tilt"), "tilt")
        + _i24(angle_to_units(msg.roll, "roll"), "roll")
        + _i24(round(msg.x * POSITION_UNITS_PER_MM), "x")
        + _i24(round(msg.y * POSITION_UNITS_PER_MM), "y")
        + _i24(round(msg.z * POSITION_UNITS_PER_MM), "z")
        + _u24(msg.zoom, "zoom")
        + _u24(msg.focus, "focus")
        + msg.spare.to_bytes(2, "big")
    )
    return body + bytes((checksum(body),))


def decode_d1(data: bytes) -> FreedD1:
    """29 bytes -> :class:`FreedD1`; ValueError on a wrong size, type or checksum."""
    if len(data) != D1_SIZE:
        raise ValueError(f"FreeD D1 is {D1_SIZE} bytes, got {len(data)}")
    if data[0] != D1:
        raise ValueError(f"message type 0x{data[0]:02X} is not D1")
    if checksum(data[:28]) != data[28]:
        raise ValueError(f"checksum 0x{data[28]:02X} != 0x{checksum(data[:28]):02X}")

    def i24(off: int) -> int:
        return int.from_bytes(data[off : off + 3], "big", signed=True)

    def u24(off: int) -> int:
        return int.from_bytes(data[off : off + 3], "big")

    a, p = ANGLE_UNITS_PER_DEGREE, POSITION_UNITS_PER_MM
    return FreedD1(
        camera_id=data[1],
        pan=i24(2) / a,
        tilt=i24(5) / a,
        roll=i24(8) / a,
        x=i24(11) / p,
        y=i24(14) / p,
        z=i24(17) / p,
        zoom=u24(20),
        focus=u24(23),
        spare=int.from_bytes(data[26:28], "big"),
    )
