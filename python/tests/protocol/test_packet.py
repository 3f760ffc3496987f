"""Framing and CRC known answers from the document (section 3.3)."""

import pytest

from djir.errors import FieldRangeError, FramingError
from djir.protocol import PositionControl, command_packet, crc16, crc32, decode, decode_packet

SAMPLE = bytes.fromhex("AA1A000300000000 2211 A242 0E00 2000 3000 4000 01 14 7B4097BE".replace(" ", ""))


def test_document_sample_crcs() -> None:
    assert crc16(SAMPLE[:10]) == 0x42A2
    assert crc32(SAMPLE[:-4]) == 0xBE97407B


def test_document_sample_encodes_byte_for_byte() -> None:
    cmd = PositionControl(yaw=3.2, roll=4.8, pitch=6.4, absolute=True, time_for_action=2.0)
    assert command_packet(cmd, seq=0x1122).encode() == SAMPLE


def test_document_sample_decodes() -> None:
    d = decode(decode_packet(SAMPLE))
    assert d.name == "position_control"
    assert d.message == PositionControl(yaw=3.2, roll=4.8, pitch=6.4, time_for_action=2.0)


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda b: b[:-1], "length field"),
        (lambda b: b"\x55" + b[1:], "SOF"),
        (lambda b: b[:10] + b"\x00\x00" + b[12:], "CRC16"),
        (lambda b: b[:-1] + b"\x00", "CRC32"),
        (lambda b: b[:5], "shorter"),
    ],
)
def test_framing_errors_name_the_problem(mutate, match) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(FramingError, match=match):
        decode_packet(mutate(SAMPLE))


def test_out_of_range_raises_before_encoding() -> None:
    with pytest.raises(FieldRangeError) as info:
        PositionControl(yaw=180.1)
    assert info.value.field == "yaw"
    assert "-180.0..180.0" in str(info.value)
