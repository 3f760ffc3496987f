"""One test per protocol bug found in review; each failed before its fix."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from djir import protocol
from djir.errors import FieldRangeError
from djir.protocol import (
    Packet,
    PositionControl,
    ReplyLayout,
    ReturnCode,
    SetUserParams,
    StatusReply,
    command_from_fields,
    command_packet,
    decode,
    decode_packet,
    encode_packet,
    reply_packet,
)
from djir.protocol import commands as c
from djir.protocol.message import reply_layout


def test_empty_data_is_refused_instead_of_framing_a_16_byte_packet() -> None:
    # Was accepted and framed to 16 bytes, below the minimum length: undecodable.
    with pytest.raises(FieldRangeError) as info:
        Packet(data=b"")
    assert info.value.field == "data"


def test_data_must_be_bytes() -> None:
    # A str was accepted and failed later with a TypeError in the middle of encoding.
    with pytest.raises(FieldRangeError) as info:
        Packet(data="0e00")  # type: ignore[arg-type]
    assert info.value.field == "data"


def test_enc_padding_bits_alone_mark_a_packet_encrypted() -> None:
    # ENC 0x05 (type 0, 5 padding bytes) was decoded as if plain; vectors/README.md says
    # any ENC != 0 is reported as encrypted, never guessed at.
    raw = encode_packet(Packet(data=b"\x0e\x02\x01", seq=7, enc=0x05))
    d = decode(decode_packet(raw))
    assert d.error == "encrypted"
    assert d.message is None and d.name is None


def test_huge_float_raises_field_range_error_not_overflow_error() -> None:
    # 1e308 * 10 is inf, and round(inf) raised OverflowError.
    for value in (1e308, -1e308):
        with pytest.raises(FieldRangeError) as info:
            PositionControl(yaw=value)
        assert info.value.field == "yaw"


def test_halves_round_away_from_zero_like_c() -> None:
    # round() rounds halves to even: 0.25° gave 2 tenths here and 3 in C (lround).
    assert PositionControl(yaw=0.25).yaw == 0.3
    assert PositionControl(yaw=-0.25).yaw == -0.3
    assert PositionControl(yaw=0.35).yaw == 0.4


def test_unknown_follow_roll_mode_in_a_reply_decodes() -> None:
    # Roll mode bits 5..3 = 4 raised FieldRangeError *out of decode()* (a crash for the
    # decode driver) because FollowFunction refused values without a name.
    body = b"\x0e\x0b\x00\x22\x01\x20"
    d = decode(Packet(data=body, seq=1, cmd_type=0x20))
    assert d.error is None
    assert d.message is not None
    param = d.message.to_fields()["params"][0]
    assert param["roll_mode"] == "unknown_0x04" and param["raw"] == "20"


def test_tlv_lists_are_limited_by_the_packet_not_by_200_bytes() -> None:
    # A 300-byte TLV list was refused ("at most 200 bytes") though a packet holds 1005.
    big = SetUserParams([c.RawParam(0x14, bytes(148)), c.RawParam(0x15, bytes(148))])
    raw = command_packet(big, 1).encode()
    assert decode(decode_packet(raw)).message == big
    with pytest.raises(FieldRangeError) as info:
        SetUserParams([c.RawParam(i, bytes(250)) for i in range(5)])
    assert info.value.field == "params"


def test_raw_param_of_a_known_id_is_normalised() -> None:
    # RawParam(0x00, b"\x01") encoded fine but decoded to ParameterTable(1), so
    # decode(encode(x)) != x.
    cmd = SetUserParams([c.RawParam(0x00, b"\x01")])
    assert cmd.params == (c.ParameterTable(1),)
    assert decode(decode_packet(command_packet(cmd, 2).encode())).message == cmd


def test_external_control_without_device_type_names_device_type() -> None:
    # The error named "sub_command", a field external_control does not have.
    with pytest.raises(FieldRangeError) as info:
        command_from_fields("external_control", {"pitch_speed": 1})
    assert info.value.field == "device_type"


def test_reply_packet_refuses_a_command_frame_type() -> None:
    # cmd_type=0x00 produced a "reply" with bit 5 clear, which every receiver reads as a command.
    with pytest.raises(FieldRangeError) as info:
        reply_packet(0x0E, 0x00, StatusReply(), 1, cmd_type=0x00)
    assert info.value.field == "cmd_type"


def test_legacy_reply_cannot_start_with_a_cmd_set_byte() -> None:
    # A legacy body starting 0x0E was framed, then read back as a latest-layout reply.
    with pytest.raises(FieldRangeError) as info:
        reply_packet(0x0E, 0x00, StatusReply(ReturnCode(0x0E)), 1, ReplyLayout.LEGACY)
    assert info.value.field == "return_code"
    # The latest layout carries it fine.
    raw = reply_packet(0x0E, 0x00, StatusReply(ReturnCode(0x0E)), 1).encode()
    assert decode(decode_packet(raw)).message == StatusReply(ReturnCode(0x0E))


def test_reply_packet_checks_cmd_set_and_cmd_id() -> None:
    # 256 raised a bare ValueError from bytes() instead of naming the field.
    with pytest.raises(FieldRangeError) as info:
        reply_packet(0x0E, 256, StatusReply(), 1)
    assert info.value.field == "cmd_id"


def test_one_byte_reply_starting_with_a_cmd_set_is_legacy() -> None:
    # The README rule: latest needs at least CmdSet and CmdID.
    assert reply_layout(b"\x0e") is ReplyLayout.LEGACY
    assert reply_layout(b"\x0e\x00") is ReplyLayout.LATEST


def test_commands_all_is_a_literal_list() -> None:
    # A computed __all__ (a comprehension over dir()) hid every re-export from mypy
    # --strict, failing other layers' type checks ("does not explicitly export").
    source = Path(c.__file__).read_text(encoding="utf-8")
    tree = ast.parse(source)
    value = next(
        node.value
        for node in tree.body
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)
    )
    assert isinstance(value, ast.List)
    names = {elt.value for elt in value.elts if isinstance(elt, ast.Constant)}
    assert {"SpeedControl", "FocusSetPosition", "RecordingState", "format_version"} <= names
    assert names <= set(dir(c)) and names <= set(dir(protocol))


def test_unknown_enum_values_are_limited_to_the_field_width() -> None:
    # "unknown_0x100" was accepted as a return code and failed at encode time with a bare
    # ValueError from bytes(); roll mode 8 overflowed its 3 bits the same way.
    from djir.protocol.registry import reply_from_fields

    with pytest.raises(FieldRangeError) as info:
        reply_from_fields("position_control", {"return_code": "unknown_0x100"})
    assert info.value.field == "return_code"
    with pytest.raises(FieldRangeError) as info:
        c.FollowFunction(roll_mode=8)
    assert info.value.field == "roll_mode"
    assert c.FollowFunction(roll_mode=7).value == b"\x38"
    assert reply_from_fields("position_control", {"return_code": "unknown_0xfe"}).encode() == b"\xfe"


def test_driver_accepts_ascii_digits_and_spaces_only() -> None:
    # \d and \s matched Unicode digits and spaces, so a candump line with Arabic-Indic digits was decoded
    # here while the C driver (isdigit/isspace) calls it a bad line.
    from djir.decode import decode_lines

    lines = ["(\u0661\u0667) can0 222#AA", "aa\u2003bb", "\u00a0aa1a"]
    out = list(decode_lines(lines))
    assert out == [f'{{"error":"bad_line","line":{n}}}' for n in (1, 2, 3)]
    # Whitespace is space, TAB, LF, VT, FF, CR; 0x1C..0x1F (str.isspace) is not.
    assert list(decode_lines(["\v(1) can0 223#\t\r"])) == []
    assert list(decode_lines(["\x1c(1) can0 223#"])) == ['{"error":"bad_line","line":1}']


def test_a_huge_chunk_is_not_buffered_whole() -> None:
    # feed() appended the whole input to its buffer before scanning: 20 MB in, 20 MB held.
    import tracemalloc

    from djir.protocol import Reassembler

    packet = command_packet(PositionControl(yaw=1.0), 5).encode()
    data = bytes(10_000_000) + packet + bytes(10_000_000)
    r = Reassembler()
    tracemalloc.start()
    try:
        events = r.feed(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1_000_000
    assert [e for e in events if isinstance(e, Packet)] == [decode_packet(packet)]
    assert r.buffered == 0
