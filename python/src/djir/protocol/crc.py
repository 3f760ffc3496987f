"""CRC16 and CRC32 with the DJI R SDK parameters.

The document gives Rocksoft-model parameters with the init value *before* reflection
(CRC16 init 0xC55C, CRC32 init 0xC55C0000). A reflected (LSB-first) implementation must
start from the reflected init, 0x3AA3, for both; starting from 0xC55C yields CRCs that a
gimbal silently drops.
"""

from __future__ import annotations

import zlib

__all__ = ["CRC16_INIT", "CRC32_INIT", "crc16", "crc32"]

#: Reflected start value of both CRCs (the document's init, bit-reversed).
CRC16_INIT = 0x3AA3
CRC32_INIT = 0x00003AA3


def _make_crc16_table() -> tuple[int, ...]:
    table = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0xA001 if c & 1 else c >> 1
        table.append(c)
    return tuple(table)


_CRC16_TABLE = _make_crc16_table()


def crc16(data: bytes | bytearray | memoryview, crc: int = CRC16_INIT) -> int:
    """CRC16 (poly 0x8005 reflected, init 0xC55C, xorout 0) of ``data``."""
    table = _CRC16_TABLE
    for b in data:
        crc = (crc >> 8) ^ table[(crc ^ b) & 0xFF]
    return crc


def crc32(data: bytes | bytearray | memoryview, crc: int = CRC32_INIT) -> int:
    """CRC32 (poly 0x04C11DB7 reflected, init 0xC55C0000, xorout 0) of ``data``.

    zlib computes the standard CRC-32 (init and xorout 0xFFFFFFFF); pre- and
    post-inverting turns it into this variant at C speed.
    """
    return zlib.crc32(data, crc ^ 0xFFFFFFFF) ^ 0xFFFFFFFF
