"""CRC16 and CRC32 with the DJI R SDK parameters.

The document gives Rocksoft-model parameters with the init value *before* reflection
(CRC16 init 0xC55C, CRC32 init 0xC55C0000). A reflected (LSB-first) implementation must
start from the reflected init, 0x3AA3, for both; starting from 0xC55C yields CRCs that a
gimbal silently drops.
"""

from __future__ import annotations

import struct
import zlib

__all__ = ["CRC16_INIT", "CRC32_INIT", "crc16", "crc16_header", "crc32"]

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


def _make_crc16_table2() -> list[int]:
    # Two bytes at a time: for a 16-bit register, feeding bytes b0, b1 depends only on
    # x = crc ^ (b0 | b1 << 8), so one lookup in a 64 Ki-entry table replaces two steps.
    # The step is linear over GF(2), so entry (hi << 8 | lo) is entry (hi << 8) xor entry
    # lo: 512 two-step computations and 64 Ki xors in comprehensions (about 2 ms, not 10).
    t = _CRC16_TABLE

    def step2(x: int) -> int:
        lo = t[x & 0xFF]
        return (lo >> 8) ^ t[((x >> 8) ^ lo) & 0xFF]

    low = [step2(x) for x in range(256)]
    out: list[int] = []
    for hi in range(256):
        h = step2(hi << 8)
        out += [h ^ v for v in low]
    return out


#: Built at import.
_CRC16_TABLE2 = _make_crc16_table2()
_HEADER_WORDS = struct.Struct("<5H")


def crc16(data: bytes | bytearray | memoryview, crc: int = CRC16_INIT) -> int:
    """CRC16 (poly 0x8005 reflected, init 0xC55C, xorout 0) of ``data``.

    Pure Python, so it is the reassembler's hot spot: it works two bytes per step.
    """
    n = len(data)
    if n >= 2:
        t2 = _CRC16_TABLE2
        for w in struct.unpack_from(f"<{n >> 1}H", data):
            crc = t2[crc ^ w]
    if n & 1:
        crc = (crc >> 8) ^ _CRC16_TABLE[(crc ^ data[n - 1]) & 0xFF]
    return crc


def crc16_header(buf: bytes | bytearray | memoryview, offset: int = 0) -> int:
    """CRC16 of the 10 header bytes at ``buf[offset:offset + 10]`` (no copy, 5 lookups)."""
    t2 = _CRC16_TABLE2
    words: tuple[int, int, int, int, int] = _HEADER_WORDS.unpack_from(buf, offset)
    a, b, c, d, e = words
    crc = t2[CRC16_INIT ^ a]
    crc = t2[crc ^ b]
    crc = t2[crc ^ c]
    crc = t2[crc ^ d]
    return t2[crc ^ e]


def crc32(data: bytes | bytearray | memoryview, crc: int = CRC32_INIT) -> int:
    """CRC32 (poly 0x04C11DB7 reflected, init 0xC55C0000, xorout 0) of ``data``.

    zlib computes the standard CRC-32 (init and xorout 0xFFFFFFFF); pre- and
    post-inverting turns it into this variant at C speed.
    """
    return zlib.crc32(data, crc ^ 0xFFFFFFFF) ^ 0xFFFFFFFF
