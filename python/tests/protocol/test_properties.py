"""Hypothesis properties of the protocol layers.

* decode(encode(x)) == x for every command, reply and push class over its whole valid
  range, through real packets and in both reply layouts; the JSON fields round-trip too;
* any split of a byte stream into chunks gives the same packets and errors;
* arbitrary bytes never raise from the reassembler, never yield a packet whose CRCs fail,
  and never leave more than ``max_len`` bytes buffered;
* out-of-range inputs always raise :class:`FieldRangeError` naming the field, before any
  byte exists.

Example counts are modest so the suite stays fast; ``DJIR_HYPOTHESIS_PROFILE=long`` runs
many more examples locally.
"""

from __future__ import annotations

import json
import os
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from djir.decode import decode_lines
from djir.errors import FieldRangeError
from djir.protocol import (
    REGISTRY,
    Packet,
    Reassembler,
    ReplyLayout,
    StreamError,
    command_from_fields,
    command_packet,
    decode,
    decode_packet,
    reply_packet,
)
from djir.protocol import commands as c
from djir.protocol.commands.user_params import parse_param
from djir.protocol.packet import MAX_PACKET_LEN, MIN_PACKET_LEN
from djir.protocol.registry import reply_from_fields

# Applied per test (not with settings.load_profile, which would change every other
# layer's hypothesis tests in the same run).
EXAMPLES = {"default": 60, "long": 2000}[os.environ.get("DJIR_HYPOTHESIS_PROFILE", "default")]
PROFILE = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])


# --- strategies ---------------------------------------------------------------------------


def tenths(lo: int, hi: int) -> st.SearchStrategy[float]:
    """Values of a 0.1-unit field over its whole wire range, as the codec stores them."""
    return st.integers(lo, hi).map(lambda raw: raw / 10)


def known(enum: type[c.DjirEnum]) -> st.SearchStrategy[Any]:
    return st.sampled_from(list(enum))


def any_code(enum: type[c.DjirEnum], bits: int = 8) -> st.SearchStrategy[Any]:
    """Known members and values without a name (replies and pushes keep those)."""
    return st.one_of(known(enum), st.integers(0, (1 << bits) - 1).map(enum))


u8 = st.integers(0, 255)
i16_angle = tenths(-32768, 32767)
booleans = st.booleans()
return_codes = any_code(c.ReturnCode)

tlv_params = st.lists(
    st.tuples(u8, st.binary(max_size=6)).map(lambda t: parse_param(t[0], t[1])),
    max_size=6,
)
tlv_params_1 = st.lists(
    st.one_of(
        st.tuples(u8, st.binary(max_size=6)),
        st.tuples(st.sampled_from([0x00, 0x22, 0x23]), st.binary(min_size=1, max_size=1)),
    ).map(lambda t: parse_param(t[0], t[1])),
    min_size=1,
    max_size=6,
)

COMMANDS: list[st.SearchStrategy[Any]] = [
    st.builds(
        c.PositionControl,
        tenths(-1800, 1800),
        tenths(-1800, 1800),
        tenths(-1800, 1800),
        booleans,
        booleans,
        booleans,
        booleans,
        tenths(0, 255),
    ),
    st.builds(c.SpeedControl, tenths(-3600, 3600), tenths(-3600, 3600), tenths(-3600, 3600), booleans, booleans),
    st.builds(c.GetAngles, known(c.AngleQuery)),
    st.builds(c.SetAngleLimits, booleans, *[st.integers(0, 179)] * 6),
    st.builds(c.GetAngleLimits, booleans),
    st.builds(c.SetMotorStiffness, booleans, *[st.integers(0, 100)] * 3),
    st.builds(c.GetMotorStiffness, booleans),
    st.builds(c.SetPush, known(c.PushAction)),
    st.builds(c.ModuleVersion, st.integers(0, 0xFFFFFFFF), st.none() | st.integers(0, 0xFFFFFFFF)),
    st.builds(
        c.JoystickControl,
        st.just(c.ControllerType.JOYSTICK),
        *[st.integers(-15000, 15000)] * 3,
    ),
    st.builds(c.DialControl, st.just(c.ControllerType.DIAL), st.integers(-2048, 2048)),
    st.builds(c.GetUserParams, st.lists(u8, min_size=1, max_size=40)),
    st.builds(c.SetUserParams, tlv_params_1),
    st.builds(c.SetOperatingMode, st.just(c.MODE_UNCHANGED), known(c.Orientation)),
    st.one_of(
        st.builds(
            c.RecenterSelfieFollow,
            st.just(c.FollowMode.UNCHANGED),
            st.sampled_from([c.ModeAction.RECENTER, c.ModeAction.SELFIE]),
        ),
        st.builds(
            c.RecenterSelfieFollow,
            st.sampled_from([c.FollowMode.LOCK, c.FollowMode.YAW_FOLLOW, c.FollowMode.SPORT]),
            st.just(c.ModeAction.NONE),
        ),
    ),
    st.builds(c.AutoTune, booleans, known(c.AutoTuneType)),
    st.builds(c.ActiveTrack, known(c.TrackAction)),
    st.builds(c.FocusSetPosition, st.just(c.FocusSubCommand.SET_POSITION), st.integers(0, 4095)),
    st.builds(c.FocusCalibrate, st.just(c.FocusSubCommand.CALIBRATE), known(c.FocusCalibration)),
    st.builds(c.FocusGetPosition),
    st.builds(c.CameraControl, known(c.CameraCommand)),
    st.builds(c.GetCameraStatus, known(c.CameraStatusQuery)),
]

PUSHES: list[st.SearchStrategy[Any]] = [
    st.builds(
        c.ParameterPush,
        booleans,
        booleans,
        booleans,
        *[i16_angle] * 6,
        *[u8] * 9,
    ),
    st.builds(
        c.AutoTuneStatus,
        any_code(c.AutoTuneState),
        st.integers(0, 100),
        st.integers(0, 0xFFFFFFFF),
    ),
]

#: (command the reply answers, reply strategy)
REPLIES: list[tuple[c.Command, st.SearchStrategy[Any]]] = [
    (c.PositionControl(), st.builds(c.StatusReply, return_codes)),
    (
        c.GetAngles(),
        st.builds(c.AnglesReply, return_codes, any_code(c.AngleType), i16_angle, i16_angle, i16_angle),
    ),
    (c.GetAngleLimits(), st.builds(c.AngleLimitsReply, return_codes, *[u8] * 6)),
    (c.GetMotorStiffness(), st.builds(c.MotorStiffnessReply, return_codes, *[u8] * 3)),
    (
        c.ModuleVersion(),
        st.builds(c.ModuleVersionReply, return_codes, st.integers(0, 0xFFFFFFFF), st.integers(0, 0xFFFFFFFF)),
    ),
    (c.GetUserParams(), st.builds(c.UserParamsReply, return_codes, tlv_params)),
    (
        c.FocusCalibrate(),
        st.builds(
            c.FocusCalibrateReply,
            return_codes,
            st.just(c.FocusSubCommand.CALIBRATE),
            u8,
            any_code(c.FocusResult),
        ),
    ),
    (
        c.FocusGetPosition(),
        st.builds(
            c.FocusPositionReply,
            return_codes,
            st.just(c.FocusSubCommand.GET_POSITION),
            u8,
            any_code(c.FocusCalibrationState),
            st.integers(0, 0xFFFFFFFF),
        ),
    ),
    (c.GetCameraStatus(), st.builds(c.CameraStatusReply, return_codes, any_code(c.RecordingState))),
]

seqs = st.integers(0, 0xFFFF)


# --- round trips --------------------------------------------------------------------------


def _json(fields: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = json.loads(json.dumps(fields))
    return out


@PROFILE
@given(st.one_of(*COMMANDS, *PUSHES), seqs)
def test_command_round_trip(cmd: c.Command, seq: int) -> None:
    raw = command_packet(cmd, seq).encode()
    d = decode(decode_packet(raw))
    assert d.error is None, d.detail
    assert d.message == cmd
    assert (d.cmd_set, d.cmd_id, d.packet.seq) == (cmd.CMD_SET, cmd.CMD_ID, seq)
    # The JSON fields of vectors/README.md build the same command again.
    assert command_from_fields(REGISTRY[(cmd.CMD_SET, cmd.CMD_ID)].name, _json(cmd.to_fields())) == cmd


@PROFILE
@given(st.data(), seqs, st.sampled_from(list(ReplyLayout)))
def test_reply_round_trip_in_both_layouts(data: st.DataObject, seq: int, layout: ReplyLayout) -> None:
    cmd, strategy = data.draw(st.sampled_from(REPLIES))
    reply = data.draw(strategy)
    if layout is ReplyLayout.LEGACY and reply.return_code in (0x0D, 0x0E):
        return  # not representable: it would read as a CmdSet (reply_packet refuses it)
    raw = reply_packet(cmd.CMD_SET, cmd.CMD_ID, reply, seq, layout).encode()
    request = (cmd.CMD_SET, cmd.CMD_ID) if layout is ReplyLayout.LEGACY else None
    d = decode(decode_packet(raw), request)
    assert d.error is None, d.detail
    assert d.layout is layout
    assert d.message == reply
    name = REGISTRY[(cmd.CMD_SET, cmd.CMD_ID)].name
    assert reply_from_fields(name, _json(reply.to_fields())) == reply


# --- the reassembler ----------------------------------------------------------------------


def _events(chunks: list[bytes], max_len: int = MAX_PACKET_LEN) -> list[Packet | StreamError]:
    r = Reassembler(max_len)
    out: list[Packet | StreamError] = []
    for chunk in chunks:
        out += r.feed(chunk)
        assert r.buffered <= max_len
    out += r.flush()
    assert r.buffered == 0
    return out


@st.composite
def streams(draw: st.DrawFn) -> tuple[bytes, list[bytes]]:
    """Real packets, with garbage, false SOFs, damaged and cut copies in between; also
    returns the intact packets, in order."""
    parts: list[bytes] = []
    intact: list[bytes] = []
    for _ in range(draw(st.integers(1, 8))):
        kind = draw(st.sampled_from(["packet", "packet", "garbage", "sof", "damaged", "cut"]))
        if kind == "garbage":
            parts.append(draw(st.binary(max_size=20)))
        elif kind == "sof":
            parts.append(b"\xaa" + draw(st.binary(max_size=14)))
        else:
            raw = command_packet(draw(st.one_of(*COMMANDS)), draw(seqs)).encode()
            if kind == "damaged":
                i = draw(st.integers(0, len(raw) - 1))
                raw = raw[:i] + bytes([raw[i] ^ draw(st.integers(1, 255))]) + raw[i + 1 :]
            elif kind == "cut":
                raw = raw[: draw(st.integers(1, len(raw) - 1))]
            else:
                intact.append(raw)
            parts.append(raw)
    return b"".join(parts), intact


@PROFILE
@given(streams(), st.lists(st.integers(1, 40), min_size=1, max_size=30))
def test_any_split_gives_the_same_packets_and_errors(case: tuple[bytes, list[bytes]], sizes: list[int]) -> None:
    stream, _ = case
    whole = _events([stream])
    chunks, i, k = [], 0, 0
    while i < len(stream):
        n = sizes[k % len(sizes)]
        chunks.append(stream[i : i + n])
        i, k = i + n, k + 1
    assert _events(chunks) == whole
    assert _events([bytes([b]) for b in stream]) == whole


@PROFILE
@given(streams())
def test_every_intact_packet_is_found_whatever_surrounds_it(case: tuple[bytes, list[bytes]]) -> None:
    # A false start (garbage SOF, damaged or cut packet) only ever drops its own SOF byte,
    # so the real packets after it are all found. (A false candidate passing both CRCs by
    # chance is a 2**-48 event.)
    stream, intact = case
    found = [ev.encode() for ev in _events([stream]) if isinstance(ev, Packet)]
    assert found == intact


@PROFILE
@given(st.binary(max_size=600), st.integers(MIN_PACKET_LEN, MAX_PACKET_LEN), st.integers(1, 64))
def test_arbitrary_bytes_never_raise_and_never_yield_a_bad_packet(data: bytes, max_len: int, chunk: int) -> None:
    r = Reassembler(max_len)
    events: list[Packet | StreamError] = []
    for i in range(0, len(data), chunk):
        events += r.feed(data[i : i + chunk])
        assert r.buffered <= max_len
    events += r.flush()
    for ev in events:
        if isinstance(ev, Packet):
            raw = ev.encode()
            assert decode_packet(raw, max_len) == ev  # CRC16, CRC32 and length all hold
    stats = r.stats
    assert stats.packets == sum(isinstance(ev, Packet) for ev in events)
    assert stats.skipped_bytes == sum(
        ev.nbytes for ev in events if isinstance(ev, StreamError) and ev.kind == "skipped"
    )
    # Every input byte is accounted for: in a packet, skipped, or a dropped SOF.
    dropped = stats.bad_length + stats.bad_crc16 + stats.bad_crc32 + stats.truncated
    in_packets = sum(len(ev.encode()) for ev in events if isinstance(ev, Packet))
    assert in_packets + stats.skipped_bytes + dropped == len(data)


@PROFILE
@given(
    st.lists(st.sampled_from([b"\xaa", b"\xaa\x1a\x00", b"\xaa\xff\x03", b"\x00", b"\xaa\x11\x00\x20"]), max_size=80)
)
def test_sof_heavy_input_is_handled(parts: list[bytes]) -> None:
    data = b"".join(parts)
    assert _events([data]) == _events([bytes([b]) for b in data])


# --- validation before encoding -----------------------------------------------------------

#: (command name, field, valid lo, valid hi, wire unit) for every numeric command field.
RANGES: list[tuple[str, dict[str, Any], str, float, float, float]] = [
    ("position_control", {}, "yaw", -180.0, 180.0, 0.1),
    ("position_control", {}, "roll", -180.0, 180.0, 0.1),
    ("position_control", {}, "pitch", -180.0, 180.0, 0.1),
    ("position_control", {}, "time_for_action", 0.0, 25.5, 0.1),
    ("speed_control", {}, "yaw_speed", -360.0, 360.0, 0.1),
    ("speed_control", {}, "roll_speed", -360.0, 360.0, 0.1),
    ("speed_control", {}, "pitch_speed", -360.0, 360.0, 0.1),
    *[
        ("set_angle_limits", {}, f, 0, 179, 1)
        for f in ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")
    ],
    *[("set_motor_stiffness", {}, f, 0, 100, 1) for f in ("pitch", "roll", "yaw")],
    ("module_version", {}, "device_id", 0, 0xFFFFFFFF, 1),
    *[
        ("external_control", {"device_type": "joystick"}, f, -15000, 15000, 1)
        for f in ("pitch_speed", "roll_speed", "yaw_speed")
    ],
    ("external_control", {"device_type": "dial"}, "dial_speed", -2048, 2048, 1),
    ("focus_motor", {"sub_command": "set_position"}, "position", 0, 4095, 1),
]


@PROFILE
@given(st.sampled_from(RANGES), st.floats(min_value=0, max_value=1e12, exclude_min=True), st.booleans())
def test_out_of_range_always_raises_naming_the_field(
    case: tuple[str, dict[str, Any], str, float, float, float], excess: float, above: bool
) -> None:
    name, base, field, lo, hi, unit = case
    step = max(excess, unit)  # at least one wire unit outside the range
    value: float = hi + step if above else lo - step
    if unit == 1:
        value = int(hi + max(1, int(excess))) if above else int(lo - max(1, int(excess)))
    try:
        command_from_fields(name, {**base, field: value})
    except FieldRangeError as exc:
        assert exc.field == field
        assert field in str(exc) and "allowed" in str(exc)
    else:
        raise AssertionError(f"{name}.{field}={value!r} was accepted")


@PROFILE
@given(
    st.sampled_from(RANGES),
    st.one_of(
        st.text(max_size=3),
        st.none(),
        st.lists(st.integers(), max_size=2),
        st.just(float("nan")),
        st.just(float("inf")),
    ),
)
def test_non_numbers_always_raise_naming_the_field(
    case: tuple[str, dict[str, Any], str, float, float, float], value: object
) -> None:
    name, base, field, *_ = case
    try:
        command_from_fields(name, {**base, field: value})
    except FieldRangeError as exc:
        assert exc.field == field
    else:
        raise AssertionError(f"{name}.{field}={value!r} was accepted")


# --- the decode driver --------------------------------------------------------------------


def _driver_objects(lines: list[str]) -> list[dict[str, Any]]:
    return [json.loads(line) for line in decode_lines(lines, stats=True)]


@PROFILE
@given(streams(), st.lists(st.integers(1, 8), min_size=1, max_size=20), st.lists(st.booleans(), max_size=20))
def test_driver_output_does_not_depend_on_line_or_frame_boundaries(
    case: tuple[bytes, list[bytes]], sizes: list[int], foreign: list[bool]
) -> None:
    stream, _ = case
    one_line = _driver_objects([stream.hex()])
    pieces, i, k = [], 0, 0
    while i < len(stream):
        pieces.append(stream[i : i + sizes[k % len(sizes)]])
        i, k = i + sizes[k % len(sizes)], k + 1
    assert _driver_objects([p.hex(" ") for p in pieces]) == one_line
    # The same bytes as 0x222 CAN frames, with foreign frames interleaved: identical
    # objects except can_id, plus one foreign_id object (and count) per foreign frame.
    lines: list[str] = []
    for n, p in enumerate(pieces):
        if n < len(foreign) and foreign[n]:
            lines.append(f"(1700000000.{n:06d}) can0 426#{p.hex()}")
        lines.append(f"(1700000000.{n:06d}) can0 222#{p.hex()}")
    framed = _driver_objects(lines)
    stats = framed[-1]["stats"]
    assert stats.pop("foreign_frames") == sum(foreign[: len(pieces)])
    # (objects from candump lines also carry the line's "ts"; the hex lines have none)
    ours = [{k: v for k, v in o.items() if k != "ts"} for o in framed[:-1] if o.get("error") != "foreign_id"]
    expected = [{**o, "can_id": 0x222} if "can_id" in o else o for o in one_line[:-1]]
    assert ours == expected
    base = dict(one_line[-1]["stats"])
    base.pop("foreign_frames")
    assert stats == base


line_parts = st.sampled_from(
    ["(1700000000.000000) can0 ", "222#", "223#", "426#", "00000222#", "AA", "aa1a", " ", "#", "x", "0e", "ff"]
)


@PROFILE
@given(st.lists(st.one_of(st.text(max_size=30), st.lists(line_parts, max_size=6).map("".join)), max_size=25))
def test_driver_never_raises_on_arbitrary_lines(lines: list[str]) -> None:
    out = list(decode_lines(lines, stats=True))
    objs = [json.loads(line) for line in out]
    assert all(line.isascii() for line in out)
    stats = objs[-1]["stats"]
    assert stats["bad_lines"] == sum(o.get("error") == "bad_line" for o in objs)
    assert stats["foreign_frames"] == sum(o.get("error") == "foreign_id" for o in objs)
    assert stats["packets"] == sum("seq" in o for o in objs)


@PROFILE
@given(
    st.binary(min_size=1, max_size=1007),
    seqs,
    u8,
    u8,
    st.integers(0, 0x3F),
    st.binary(min_size=3, max_size=3),
)
def test_every_header_field_round_trips(
    data: bytes, seq: int, cmd_type: int, enc: int, version: int, res: bytes
) -> None:
    packet = Packet(data=data, seq=seq, cmd_type=cmd_type, enc=enc, version=version, reserved=res)
    raw = packet.encode()
    assert len(raw) == 12 + len(data) + 4 == raw[1] | (raw[2] & 0x03) << 8
    assert raw[2] >> 2 == version
    assert decode_packet(raw) == packet
    (got,) = Reassembler().feed(raw)
    assert got == packet
