"""The declaration (djir.protocol.spec), the code generated from it, and the fast paths.

* every generated file is fresh (``python/tools/codegen.py --check``);
* each hand-written codec has exactly the fields the declaration gives it;
* generated decoders, which skip re-validation, still only ever produce objects the
  validating constructor accepts, and re-encode to the same bytes;
* ``FrameReceiver.feed_frames`` gives what feeding frame by frame gives;
* ``import djir.protocol`` loads neither python-can, nor asyncio, nor the client.
"""

from __future__ import annotations

import dataclasses
import pickle
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from djir.errors import DecodeError, FieldRangeError
from djir.protocol import (
    GIMBAL_TX_ID,
    REGISTRY,
    AnglesReply,
    FrameReceiver,
    Packet,
    ParameterPush,
    PositionControl,
    StatusReply,
    command_packet,
    segment,
    spec,
)
from djir.protocol import commands as codecs

ROOT = Path(__file__).resolve().parents[3]
PLAIN = [m for m in spec.MESSAGES if m.special is None]


def test_generated_files_are_fresh() -> None:
    r = subprocess.run(
        [sys.executable, str(ROOT / "python" / "tools" / "codegen.py"), "--check"], capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr + r.stdout


def test_codegen_check_notices_a_stale_file(tmp_path: Path) -> None:
    # The freshness test above can fail: a changed generated file is reported by name.
    rel = "python/src/djir/protocol/commands/_generated.py"
    (tmp_path / rel).parent.mkdir(parents=True)
    (tmp_path / rel).write_text((ROOT / rel).read_text() + "# edited by hand\n")
    r = subprocess.run(
        [sys.executable, str(ROOT / "python" / "tools" / "codegen.py"), "--check", "--root", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1
    assert rel in r.stderr


@pytest.mark.parametrize("m", spec.MESSAGES, ids=lambda m: m.cls)
def test_every_codec_has_the_declared_fields(m: spec.MessageSpec) -> None:
    cls = getattr(codecs, m.cls)
    names = [f.name for f in dataclasses.fields(cls)]
    declared = [f.name for f in m.fields]
    if m.cls in ("GetUserParams", "SetUserParams"):
        assert declared == []  # lists, not fixed fields: hand-written
    elif m.cls == "UserParamsReply":
        assert names[: len(declared)] == declared
    else:
        assert names == declared
    if m.kind != "reply":
        assert (cls.CMD_SET, cls.CMD_ID) == (m.cmd_set, m.cmd_id)
    assert cls.NAME == m.name


def test_registry_follows_the_declaration() -> None:
    assert [(e.cmd_set, e.cmd_id) for e in spec.COMMANDS] == list(REGISTRY)
    for e in spec.COMMANDS:
        s = REGISTRY[e.key]
        assert [c.__name__ for c in s.commands] == list(e.commands)
        assert [r.__name__ for r in s.replies] == list(e.replies)
        assert (s.name, s.summary, s.is_push, s.read) == (e.name, e.summary, e.push, e.read)


def test_field_info_gives_real_units_and_firmware_limits() -> None:
    info = {i.name: i for i in spec.field_info("PositionControl")}
    assert (info["yaw"].lo, info["yaw"].hi, info["yaw"].unit) == (-180.0, 180.0, "degrees")
    assert info["pitch"].firmware == (("v2.5", -56.0, 146.0),)
    assert info["absolute"].kind == "bool" and info["absolute"].default is True
    limits = {i.name: i for i in spec.field_info("SetAngleLimits")}
    assert limits["roll_max"].firmware == (("v2.5", 0, 30),) and limits["roll_max"].hi == 179
    (query,) = spec.field_info("GetAngles")
    assert query.choices == ("none", "attitude", "joint") and query.default == "attitude"
    device = spec.field_info("JoystickControl")[0]
    assert device.choices == ("joystick",)


@settings(max_examples=60, deadline=None)
@pytest.mark.parametrize("m", PLAIN, ids=lambda m: m.cls)
@given(data=st.data())
def test_fast_decode_only_builds_valid_messages(m: spec.MessageSpec, data: st.DataObject) -> None:
    cls = getattr(codecs, m.cls)
    assert m.wire_len is not None
    raw = data.draw(st.binary(min_size=m.wire_len, max_size=m.wire_len))
    try:
        msg = cls.decode(raw)
    except DecodeError:
        return
    # What the fast path built is what the validating constructor builds from its fields.
    again = cls(**{f.name: getattr(msg, f.name) for f in dataclasses.fields(cls)})
    assert again == msg and hash(again) == hash(msg)
    assert repr(again) == repr(msg)
    if m.cls != "ParameterPush":  # its flag bits 7..3 are ignored, so they do not re-encode
        assert msg.encode() == raw


@pytest.mark.parametrize("m", PLAIN, ids=lambda m: m.cls)
def test_generated_codecs_are_frozen_dataclasses(m: spec.MessageSpec) -> None:
    cls = getattr(codecs, m.cls)
    msg = cls()
    first = dataclasses.fields(cls)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(msg, first, getattr(msg, first))
    assert pickle.loads(pickle.dumps(msg)) == msg
    assert cls.decode(msg.encode()) == msg
    assert dataclasses.replace(msg) == msg
    assert msg != object() and msg == cls()


def test_wrong_values_on_the_wire_read_as_before() -> None:
    with pytest.raises(DecodeError, match=r"position_control: ctrl 0x10 has reserved bits 7\.\.4 set"):
        PositionControl.decode(bytes([0, 0, 0, 0, 0, 0, 0x10, 0]))
    with pytest.raises(DecodeError, match=r"position_control: yaw"):  # 180.1 degrees
        PositionControl.decode((1801).to_bytes(2, "little", signed=True) + bytes(6))
    with pytest.raises(DecodeError, match="focus_motor: set_position must start 010002, got 010003"):
        codecs.FocusSetPosition.decode(bytes([1, 0, 3, 0, 0]))
    with pytest.raises(DecodeError, match="get_angles: payload is 7 bytes, expected 8"):
        AnglesReply.decode(bytes(7))
    # A reply keeps an enumeration value this library does not know.
    assert AnglesReply.decode(bytes([0, 9, 0, 0, 0, 0, 0, 0])).data_type.name == "unknown_0x09"
    with pytest.raises(FieldRangeError):
        codecs.GetAngles(query=9)


def test_status_replies_are_shared_frozen_values() -> None:
    a, b = StatusReply.decode(b"\x00"), StatusReply.decode(b"\x00")
    assert a is b and a.ok
    assert StatusReply.decode(b"\x42").return_code.name == "unknown_0x42"


frames_strategy = st.lists(
    st.one_of(
        st.tuples(st.just(GIMBAL_TX_ID), st.binary(min_size=0, max_size=8)),
        st.tuples(st.sampled_from([0x426, 0x530, 0x223, 0x80000222, 0x40000222]), st.binary(max_size=8)),
    ),
    max_size=40,
)


def _good_frames() -> list[tuple[int, bytes]]:
    out: list[tuple[int, bytes]] = []
    for seq, msg in enumerate([ParameterPush(yaw=1.5), PositionControl(yaw=-3.0)]):
        out += [(GIMBAL_TX_ID, f) for f in segment(command_packet(msg, seq + 3, 0).encode())]
        out.append((0x426, b"\xaa" * 8))
    return out


@settings(max_examples=150, deadline=None)
@given(noise=frames_strategy, cut=st.integers(0, 60))
def test_feed_frames_equals_feeding_one_by_one(noise: list[tuple[int, bytes]], cut: int) -> None:
    frames = _good_frames()
    frames[cut % (len(frames) + 1) : cut % (len(frames) + 1)] = noise
    one, many = FrameReceiver(), FrameReceiver()
    expected = [ev for can_id, data in frames for ev in one.feed_frame(can_id, data)]
    got = many.feed_frames(iter(frames[:cut])) + many.feed_frames(frames[cut:])
    assert got == expected
    assert many.foreign_frames == one.foreign_frames
    assert many.reassembler.stats == one.reassembler.stats
    assert many.reassembler.flush() == one.reassembler.flush()


def test_feed_frames_decodes_packets_and_counts_foreign_frames() -> None:
    rx = FrameReceiver()
    events = rx.feed_frames(_good_frames())
    assert [type(e) for e in events] == [Packet, Packet]
    assert rx.foreign_frames == 2
    assert rx.feed_frames([]) == [] and rx.feed_frames([(0x426, b"")]) == [] and rx.foreign_frames == 3


def test_import_djir_protocol_loads_no_can_asyncio_or_client() -> None:
    code = (
        "import sys, djir.protocol\n"
        "bad = sorted(m for m in ('can', 'asyncio', 'djir.client', 'djir.protocol.spec') if m in sys.modules)\n"
        "print(','.join(bad))\n"
        "from djir import Gimbal, SyncGimbal\n"
        "assert 'djir.client' in sys.modules and Gimbal.__name__ == 'Gimbal'\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == ""


def test_djir_getattr_names_unknown_attributes() -> None:
    import djir

    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        djir.Nope  # noqa: B018
    assert "Gimbal" in dir(djir)


def test_firmware_ranges_are_the_v25_limits_the_core_and_emulator_use() -> None:
    """One source for the v2.5 ranges: the core's validation and the emulator's refusals
    read them from the declaration (docs/protocol.md, 0E/00 and 0E/03)."""
    from djir.core.core import POSITION_RANGE
    from djir.emulator.model import V25_LIMIT_RANGE, V25_POSITION_RANGE
    from djir.protocol.spec import firmware_ranges

    pos = firmware_ranges("PositionControl")
    assert {a: pos[a] for a in ("yaw", "roll", "pitch")} == {
        "yaw": (-180.0, 180.0),
        "roll": (-30.0, 30.0),
        "pitch": (-56.0, 146.0),
    }
    assert POSITION_RANGE == V25_POSITION_RANGE == {a: pos[a] for a in ("yaw", "roll", "pitch")}
    assert V25_LIMIT_RANGE == {
        "pitch_max": 145,
        "pitch_min": 55,
        "yaw_max": 179,
        "yaw_min": 179,
        "roll_max": 30,
        "roll_min": 30,
    }
    assert firmware_ranges("PositionControl", firmware="none")["pitch"] == (-180.0, 180.0)


def test_hand_written_scale_constants_are_the_declared_ranges() -> None:
    """FOCUS_MAX and the 0E/0A full scales, used by the client, the emulator and the core,
    are the declaration's ranges (the C header's macros are tied by c/tests/test_regressions.c)."""
    from djir.protocol.commands import DIAL_FULL_SCALE, FOCUS_MAX, JOYSTICK_FULL_SCALE
    from djir.protocol.spec import firmware_ranges

    assert firmware_ranges("JoystickControl")["yaw_speed"] == (-JOYSTICK_FULL_SCALE, JOYSTICK_FULL_SCALE)
    assert firmware_ranges("DialControl")["dial_speed"] == (-DIAL_FULL_SCALE, DIAL_FULL_SCALE)
    assert firmware_ranges("FocusSetPosition")["position"] == (0, FOCUS_MAX)
