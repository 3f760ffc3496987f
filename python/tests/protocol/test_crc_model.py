"""The CRCs against a textbook Rocksoft-model implementation of the document's parameters.

The model below works bit by bit straight from section 3.2's table (poly, *unreflected*
init, refin/refout, xorout), so it shares nothing with the table-driven / zlib code under
test: agreement means the reflected start value 0x3AA3 is right.
"""

from __future__ import annotations

import random

import pytest

from djir.protocol import crc16, crc32


def _reflect(value: int, width: int) -> int:
    out = 0
    for i in range(width):
        if value & (1 << i):
            out |= 1 << (width - 1 - i)
    return out


def rocksoft(data: bytes, width: int, poly: int, init: int, refin: bool, refout: bool, xorout: int) -> int:
    top = 1 << (width - 1)
    mask = (1 << width) - 1
    reg = init
    for byte in data:
        if refin:
            byte = _reflect(byte, 8)
        reg ^= byte << (width - 8)
        for _ in range(8):
            reg = ((reg << 1) ^ poly) & mask if reg & top else (reg << 1) & mask
    if refout:
        reg = _reflect(reg, width)
    return reg ^ xorout


def model16(data: bytes) -> int:
    return rocksoft(data, 16, 0x8005, 0xC55C, True, True, 0x0000)


def model32(data: bytes) -> int:
    return rocksoft(data, 32, 0x04C11DB7, 0xC55C0000, True, True, 0x00000000)


SAMPLE = bytes.fromhex("aa1a0003000000002211a2420e0020003000400001147b4097be")


def test_model_reproduces_the_document_sample() -> None:
    assert model16(SAMPLE[:10]) == 0x42A2
    assert model32(SAMPLE[:-4]) == 0xBE97407B


@pytest.mark.parametrize("seed", range(8))
def test_implementation_matches_the_model(seed: int) -> None:
    rng = random.Random(seed)
    for length in (0, 1, 2, 7, 10, 31, 64):
        data = rng.randbytes(length)
        assert crc16(data) == model16(data)
        assert crc32(data) == model32(data)


def test_reflected_init_is_not_the_documents_raw_init() -> None:
    # The bug docs/protocol.md (Packets, CRCs) warns about: a reflected implementation started from 0xC55C.
    assert crc16(SAMPLE[:10], 0xC55C) != 0x42A2
    assert crc16(SAMPLE[:10]) == 0x42A2
