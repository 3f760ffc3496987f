"""The bridges' pure layers: VISCA-over-IP framing and commands, FreeD D1, OSC arguments,
gamepad mapping. No sockets; the end-to-end tests are in the sibling modules."""

from __future__ import annotations

import itertools
import json
import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from djir.bridges import freed_protocol as fd
from djir.bridges import visca_protocol as vp
from djir.bridges.gamepad_mapping import (
    EV_ABS,
    EV_KEY,
    Action,
    GamepadMapper,
    GamepadMapping,
    MappingError,
    Speed,
    load_mapping,
    shape,
)
from djir.bridges.osc_protocol import ADDRESSES, OscArgError, check_args
from djir.errors import FieldRangeError

# --- VISCA over IP framing ------------------------------------------------------------------


def test_packet_round_trip_and_header_layout() -> None:
    raw = vp.encode_packet(vp.PayloadType.COMMAND, 0x01020304, bytes.fromhex("81 01 06 04 ff"))
    assert raw.hex(" ") == "01 00 00 05 01 02 03 04 81 01 06 04 ff"
    pkt = vp.parse_packet(raw)
    assert pkt == vp.IpPacket(vp.PayloadType.COMMAND, 0x01020304, bytes.fromhex("81 01 06 04 ff"))


@pytest.mark.parametrize(
    ("data", "reason", "seq"),
    [
        (b"", "short_header", None),
        (bytes.fromhex("01 00 00 05 00 00 00"), "short_header", None),
        (bytes.fromhex("01 00 00 06 00 00 00 07 81 01 06 04 ff"), "length_mismatch", 7),
        (bytes.fromhex("01 00 00 04 00 00 00 07 81 01 06 04 ff"), "length_mismatch", 7),
        (bytes.fromhex("01 00 00 00 00 00 00 07"), "bad_length", 7),
        (bytes.fromhex("01 00 00 11 00 00 00 07") + bytes(17), "bad_length", 7),
        (bytes.fromhex("03 00 00 01 00 00 00 09 01"), "unknown_payload_type", 9),
    ],
)
def test_malformed_packets_name_their_fault(data: bytes, reason: str, seq: int | None) -> None:
    with pytest.raises(vp.ViscaFrameError) as info:
        vp.parse_packet(data)
    assert info.value.reason == reason
    assert info.value.sequence == seq


@given(st.binary(max_size=40))
def test_parse_packet_never_raises_anything_else(data: bytes) -> None:
    try:
        pkt = vp.parse_packet(data)
    except vp.ViscaFrameError:
        return
    try:
        vp.parse_message(pkt.payload)
    except vp.ViscaSyntaxError:
        pass


def test_reply_messages() -> None:
    assert vp.ack(1).hex(" ") == "90 41 ff"
    assert vp.completion(2).hex(" ") == "90 52 ff"
    assert vp.completion(0, b"\x02").hex(" ") == "90 50 02 ff"
    assert vp.error(vp.ErrorCode.SYNTAX).hex(" ") == "90 60 02 ff"
    assert vp.error(vp.ErrorCode.NOT_EXECUTABLE, 1).hex(" ") == "90 61 41 ff"
    assert vp.ack(1, address=2).hex(" ") == "a0 41 ff"


# --- VISCA messages -------------------------------------------------------------------------


def msg(hexstr: str) -> vp.ViscaCommand:
    return vp.parse_message(bytes.fromhex(hexstr))[1]


def test_pan_tilt_drive_directions() -> None:
    assert msg("81 01 06 01 05 07 01 03 ff") == vp.PanTiltDrive(5, 7, -1, 0)  # left
    assert msg("81 01 06 01 05 07 02 01 ff") == vp.PanTiltDrive(5, 7, 1, 1)  # right up
    assert msg("81 01 06 01 18 18 03 02 ff") == vp.PanTiltDrive(24, 24, 0, -1)  # down
    # stop with speed bytes 00 (many controllers send that)
    assert msg("81 01 06 01 00 00 03 03 ff") == vp.PanTiltDrive(1, 1, 0, 0)


@pytest.mark.parametrize(
    "hexstr",
    [
        "81 01 06 01 00 05 01 03 ff",  # moving pan with speed 0
        "81 01 06 01 19 05 01 03 ff",  # speed above 0x18
        "81 01 06 01 05 05 04 03 ff",  # direction 04
        "81 01 04 3f 03 01 ff",  # memory action 03
        "81 01 06 02 05 05 10 00 00 00 00 00 00 00 ff",  # nibble byte 0x10
        "81 01 04 08 48 ff",  # focus drive byte
    ],
)
def test_bad_parameters_are_syntax_errors(hexstr: str) -> None:
    with pytest.raises(vp.ViscaSyntaxError) as info:
        msg(hexstr)
    assert info.value.reason == "bad_parameter"


@pytest.mark.parametrize(
    ("hexstr", "reason"),
    [
        ("81 01 04 38 02 ff", "unsupported"),  # focus mode: not implemented
        ("81 01 06 01 05 ff", "unsupported"),  # truncated drive
        ("88 30 01 ff", "unsupported"),  # address set broadcast
        ("81 01 06 04", "not_a_message"),  # no terminator
        ("01 01 06 04 ff", "not_a_message"),
        ("81 01 ff 04 ff", "not_a_message"),
    ],
)
def test_unsupported_and_garbage(hexstr: str, reason: str) -> None:
    with pytest.raises(vp.ViscaSyntaxError) as info:
        msg(hexstr)
    assert info.value.reason == reason


def test_positions_memory_lens_inquiries() -> None:
    # absolute pan -12.3 deg (= -123 units = 0xFF85), tilt +4.5 (= 45 = 0x002D)
    assert msg("81 01 06 02 10 08 0f 0f 08 05 00 00 02 0d ff") == vp.PanTiltPosition(16, 8, -123, 45, False)
    assert msg("81 01 06 03 01 01 00 00 00 0a 00 00 00 00 ff").relative is True  # type: ignore[union-attr]
    assert msg("81 01 06 04 ff") == vp.PanTiltHome()
    assert msg("81 01 06 05 ff") == vp.PanTiltHome(reset=True)
    assert msg("81 01 04 3f 01 07 ff") == vp.Memory("set", 7)
    assert msg("81 01 04 3f 00 10 ff") == vp.Memory("reset", 16)
    assert msg("81 01 04 08 00 ff") == vp.LensDrive("focus", 0, 0)
    assert msg("81 01 04 08 02 ff") == vp.LensDrive("focus", 1, 3)
    assert msg("81 01 04 08 37 ff") == vp.LensDrive("focus", -1, 7)
    assert msg("81 01 04 07 25 ff") == vp.LensDrive("zoom", 1, 5)
    assert msg("81 01 04 48 00 0f 0f 0f ff") == vp.FocusDirect(0x0FFF)
    assert msg("81 09 06 12 ff") == vp.Inquiry("pantilt_position")
    assert msg("81 09 04 48 ff") == vp.Inquiry("focus_position")
    assert msg("81 09 04 00 ff") == vp.Inquiry("power")
    assert msg("81 01 00 01 ff") == vp.IfClear()
    assert msg("81 22 ff") == vp.Cancel(2)


def test_payload_type_must_match_message_kind() -> None:
    with pytest.raises(vp.ViscaSyntaxError):
        vp.parse_message(bytes.fromhex("81 09 06 12 ff"), inquiry=False)
    with pytest.raises(vp.ViscaSyntaxError):
        vp.parse_message(bytes.fromhex("81 01 06 04 ff"), inquiry=True)


@given(st.integers(-0x8000, 0x7FFF))
def test_nibbles_round_trip(v: int) -> None:
    assert vp.decode_nibbles(vp.encode_nibbles(v)) == v


def test_nibbles_match_third_party_encoder() -> None:
    # visca-over-ip's Camera.pantilt encodes positions as "0n" per nibble of int16 big-endian
    for v in (-1, -123, 0, 45, 0x7FFF, -0x8000):
        theirs = bytes.fromhex(" ".join("0" + c for c in v.to_bytes(2, "big", signed=True).hex()))
        assert vp.encode_nibbles(v) == theirs


def test_speed_table_monotonic_and_bounded() -> None:
    table = [vp.speed_byte_to_dps(b, 120.0) for b in range(1, 25)]
    assert table[0] == 0.5 and table[-1] == 120.0
    assert all(a < b for a, b in itertools.pairwise(table))
    for b in range(1, 25):
        assert vp.dps_to_speed_byte(vp.speed_byte_to_dps(b, 120.0), 120.0) == b
    with pytest.raises(ValueError):
        vp.speed_byte_to_dps(0, 120.0)


def test_degree_units() -> None:
    assert vp.degrees_to_units(-12.3) == -123
    assert vp.units_to_degrees(45) == 4.5
    assert vp.degrees_to_units(1e6) == 0x7FFF


# --- FreeD D1 -------------------------------------------------------------------------------


def test_freed_d1_layout_known_answer() -> None:
    raw = fd.encode_d1(fd.FreedD1(camera_id=3, pan=90.0, tilt=-45.0, roll=1.5, focus=2048))
    assert len(raw) == 29
    assert raw[0] == 0xD1 and raw[1] == 3
    assert raw[2:5] == (90 * 32768).to_bytes(3, "big")
    assert raw[5:8] == ((-45 * 32768) & 0xFFFFFF).to_bytes(3, "big")
    assert raw[8:11] == int(1.5 * 32768).to_bytes(3, "big")
    assert raw[11:20] == bytes(9)
    assert raw[20:23] == bytes(3)
    assert raw[23:26] == (2048).to_bytes(3, "big")
    assert (sum(raw[:28]) + raw[28]) & 0xFF == 0x40


@given(
    st.floats(-255.9, 255.9),
    st.floats(-255.9, 255.9),
    st.floats(-255.9, 255.9),
    st.integers(0, 255),
    st.integers(0, 4095),
)
def test_freed_round_trip_within_one_lsb(pan: float, tilt: float, roll: float, cam: int, focus: int) -> None:
    back = fd.decode_d1(fd.encode_d1(fd.FreedD1(cam, pan, tilt, roll, focus=focus)))
    lsb = 1 / 32768
    assert abs(back.pan - pan) <= lsb / 2 + 1e-12
    assert abs(back.tilt - tilt) <= lsb / 2 + 1e-12
    assert abs(back.roll - roll) <= lsb / 2 + 1e-12
    assert back.camera_id == cam and back.focus == focus


def test_freed_rejects_out_of_range_and_bad_checksum() -> None:
    with pytest.raises(FieldRangeError, match="pan"):
        fd.encode_d1(fd.FreedD1(1, 300.0, 0, 0))
    with pytest.raises(FieldRangeError, match="camera_id"):
        fd.encode_d1(fd.FreedD1(256, 0, 0, 0))
    raw = bytearray(fd.encode_d1(fd.FreedD1(1, 1, 2, 3)))
    raw[28] ^= 1
    with pytest.raises(ValueError, match="checksum"):
        fd.decode_d1(bytes(raw))


# --- OSC arguments --------------------------------------------------------------------------


def test_osc_arguments_accept_the_documented_shapes() -> None:
    assert check_args("/djir/move", [1, 2.5, 0, 2]) == (1.0, 2.5, 0.0, 2.0)
    assert check_args("/djir/speed", [10.0, 0.0, 0.0]) == (10.0, 0.0, 0.0)
    assert check_args("/djir/preset/goto", ["wide"]) == ("wide",)
    assert check_args("/djir/preset/goto", ["wide", 3]) == ("wide", 3.0)
    assert check_args("/djir/record", ["start"]) == ("start",)
    assert check_args("/djir/focus", [2048]) == (2048,)
    assert check_args("/djir/focus", [2048.0]) == (2048,)
    assert check_args("/djir/recenter", []) == ()
    assert set(ADDRESSES) >= {"/djir/move", "/djir/speed", "/djir/recenter", "/djir/preset/goto", "/djir/shutter"}


@pytest.mark.parametrize(
    ("address", "args", "match"),
    [
        ("/djir/move", [1, 2, 3], "takes 4"),
        ("/djir/move", [1, 2, 3, "x"], "time must be a finite number"),
        ("/djir/speed", [True, 0, 0], "yaw must be"),
        ("/djir/speed", [float("nan"), 0, 0], "yaw must be"),
        ("/djir/record", ["pause"], "start|stop"),
        ("/djir/focus", [1.5], "integer"),
        ("/djir/recenter", [1], "takes 0"),
        ("/djir/nope", [], "unknown address"),
    ],
)
def test_osc_wrong_arguments(address: str, args: list[object], match: str) -> None:
    with pytest.raises(OscArgError, match=match):
        check_args(address, args)


# --- gamepad mapping ------------------------------------------------------------------------


class Ev:
    def __init__(self, type_: int, code: int, value: int) -> None:
        self.type, self.code, self.value = type_, code, value


def test_shape_deadzone_and_expo() -> None:
    assert shape(0.05, 0.1, 0.5) == 0.0
    assert shape(1.0, 0.1, 0.5) == 1.0
    assert shape(-1.0, 0.1, 0.0) == -1.0
    assert shape(0.55, 0.1, 0.0) == pytest.approx(0.5)
    # expo makes the middle slower, ends unchanged
    assert shape(0.55, 0.1, 1.0) == pytest.approx(0.125)
    assert shape(0.1001, 0.1, 0.5) == pytest.approx(0.0, abs=1e-3)  # no jump at the edge


def test_mapper_sticks_and_buttons() -> None:
    m = GamepadMapper(GamepadMapping.from_dict({"expo": 0.0, "deadzone": 0.0}))
    out = m.feed(Ev(EV_ABS, 0x00, 32767))  # full right
    assert out == [Speed(90.0, 0.0, 0.0)]
    out = m.feed(Ev(EV_ABS, 0x01, -32768))  # full up (Y axis inverted by default)
    assert out == [Speed(90.0, 60.0, 0.0)]
    assert m.feed(Ev(EV_KEY, 0x130, 1)) == [Action("recenter")]
    assert m.feed(Ev(EV_KEY, 0x130, 0)) == []  # release does nothing
    assert m.feed(Ev(EV_KEY, 0x136, 1)) == [Action("preset", "1")]
    # trigger: once when crossing half travel
    assert m.feed(Ev(EV_ABS, 0x05, 100)) == []
    assert m.feed(Ev(EV_ABS, 0x05, 700)) == [Action("shutter")]
    assert m.feed(Ev(EV_ABS, 0x05, 900)) == []
    assert m.feed(Ev(EV_ABS, 0x05, 0)) == []
    assert m.feed(Ev(EV_KEY, 0x13B, 1)) == [] and m.ignored == 1
    m.feed(Ev(EV_ABS, 0x00, 0))
    out = m.feed(Ev(EV_ABS, 0x01, 0))
    assert out == [Speed(0.0, 0.0, 0.0)] and m.speed.zero


def test_mapping_file(tmp_path: object) -> None:
    from pathlib import Path

    p = Path(str(tmp_path)) / "pad.json"
    p.write_text(json.dumps({"axes": {"roll": {"code": "ABS_RX"}}, "buttons": {"BTN_NORTH": "save:wide"}}))
    mp = load_mapping(p)
    assert mp.axes["roll"] is not None and mp.axes["roll"].code == 0x03
    assert mp.buttons == {0x133: "save:wide"}
    for bad, match in [
        ({"speed": 1}, "unknown key"),
        ({"deadzone": 2}, "deadzone"),
        ({"buttons": {"BTN_SOUTH": "fly"}}, "not an action"),
        ({"axes": {"yaw": {"code": "KEY_A"}}}, "ABS_"),
        ({"max_speed": {"yaw": 0}}, "max_speed.yaw"),
    ]:
        with pytest.raises(MappingError, match=match):
            GamepadMapping.from_dict(bad)
    p.write_text("{nope")
    with pytest.raises(MappingError, match="not JSON"):
        load_mapping(p)


def test_struct_header_is_big_endian() -> None:
    assert struct.calcsize(">HHI") == vp.HEADER_SIZE == 8
