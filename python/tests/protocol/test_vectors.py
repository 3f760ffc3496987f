"""Every shared vector file, checked against the Python implementation.

The C library passes the same files; these tests make sure the Python side does, and that
the committed files are exactly what ``python/tools/gen_vectors.py`` produces today.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from djir.decode import DecodeDriver, decode_lines, dumps
from djir.errors import FieldRangeError
from djir.protocol import (
    BY_NAME,
    FrameReceiver,
    Packet,
    ReplyLayout,
    command_from_fields,
    command_packet,
    crc16,
    crc32,
    decode_packet,
    reply_packet,
    segment,
)
from djir.protocol.registry import reply_from_fields

ROOT = Path(__file__).resolve().parents[3]
VECTORS = ROOT / "vectors"
GENERATOR = ROOT / "python" / "tools" / "gen_vectors.py"
FILES = ("crc.json", "packets.json", "invalid.json", "can.json", "streams.json")
SOURCES = {"document", "notes", "derived"}


def load(name: str) -> list[dict[str, Any]]:
    data = json.loads((VECTORS / name).read_text(encoding="ascii"))
    assert isinstance(data, list) and data, f"{name} is empty"
    return data


def ids(vectors: list[dict[str, Any]]) -> list[str]:
    return [v["name"] for v in vectors]


def _generator() -> ModuleType:
    spec = importlib.util.spec_from_file_location("gen_vectors", GENERATOR)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["gen_vectors"] = module
    spec.loader.exec_module(module)
    return module


def test_committed_vectors_equal_a_fresh_generation() -> None:
    fresh = _generator().generate()
    assert sorted(fresh) == sorted(FILES)
    for name in FILES:
        committed = (VECTORS / name).read_text(encoding="ascii")
        assert committed == fresh[name], f"vectors/{name} is stale: run `make vectors` and review the diff"


@pytest.mark.parametrize("name", FILES)
def test_every_vector_has_a_unique_name_and_a_source(name: str) -> None:
    vectors = load(name)
    assert len(set(ids(vectors))) == len(vectors)
    for v in vectors:
        assert v["source"] in SOURCES, v["name"]


# --- crc.json -----------------------------------------------------------------------------

CRC = load("crc.json")


@pytest.mark.parametrize("vec", CRC, ids=ids(CRC))
def test_crc(vec: dict[str, Any]) -> None:
    data = bytes.fromhex(vec["data"])
    assert crc16(data) == vec["crc16"]
    assert crc32(data) == vec["crc32"]


def test_crc_vectors_hold_the_document_sample() -> None:
    by_name = {v["name"]: v for v in CRC}
    header = next(v for n, v in by_name.items() if n.startswith("document 3.3 sample: header"))
    whole = next(v for n, v in by_name.items() if n.startswith("document 3.3 sample: all bytes"))
    assert header["crc16"] == 0x42A2
    assert whole["crc32"] == 0xBE97407B


# --- packets.json -------------------------------------------------------------------------

PACKETS = load("packets.json")


def _decode_alone(vec: dict[str, Any]) -> dict[str, Any]:
    driver = DecodeDriver()
    if "request" in vec:
        driver.feed_line(vec["request"])
    out = driver.feed_line(vec["hex"])
    assert driver.finish() == []
    assert len(out) == 1
    return out[0]


@pytest.mark.parametrize("vec", PACKETS, ids=ids(PACKETS))
def test_packet_decodes_to_expected(vec: dict[str, Any]) -> None:
    obj = _decode_alone(vec)
    assert dumps(obj) == dumps(vec["decoded"])


@pytest.mark.parametrize("vec", PACKETS, ids=ids(PACKETS))
def test_packet_encodes_from_fields(vec: dict[str, Any]) -> None:
    d = vec["decoded"]
    raw = bytes.fromhex(vec["hex"])
    # Framing alone: the packet parses and its header matches the decoded object.
    packet = decode_packet(raw)
    assert (packet.seq, packet.cmd_type, packet.enc, packet.is_reply) == (
        d["seq"],
        d["cmd_type"],
        d["enc"],
        d["is_reply"],
    )
    if d["is_reply"]:
        reply = reply_from_fields(d["name"], d["fields"])
        spec = BY_NAME[d["name"]]
        built = reply_packet(spec.cmd_set, spec.cmd_id, reply, d["seq"], ReplyLayout(d["layout"]), d["cmd_type"])
        assert reply.encode().hex() == d["payload"]
    else:
        cmd = command_from_fields(d["name"], d["fields"])
        built = command_packet(cmd, d["seq"], d["cmd_type"])
        assert cmd.encode().hex() == d["payload"]
    assert built.encode().hex() == vec["hex"]


def test_packets_cover_every_registry_entry_and_both_layouts() -> None:
    commands = {v["decoded"]["name"] for v in PACKETS if not v["decoded"]["is_reply"]}
    assert commands == set(BY_NAME)
    answered = {name for name, spec in BY_NAME.items() if spec.replies}
    for layout in ("latest", "legacy"):
        replied = {v["decoded"]["name"] for v in PACKETS if v["decoded"]["layout"] == layout}
        assert replied == answered, layout
    legacy = [v for v in PACKETS if v["decoded"]["layout"] == "legacy"]
    assert legacy and all("request" in v for v in legacy)
    assert any(v["hex"] == "aa1a0003000000002211a2420e0020003000400001147b4097be" for v in PACKETS)


# --- invalid.json -------------------------------------------------------------------------

INVALID = load("invalid.json")


@pytest.mark.parametrize("vec", INVALID, ids=ids(INVALID))
def test_invalid_fields_raise_naming_the_field(vec: dict[str, Any]) -> None:
    with pytest.raises(FieldRangeError) as info:
        command_from_fields(vec["command"], vec["fields"])
    exc = info.value
    assert exc.field == vec["field"]
    assert isinstance(exc, ValueError)
    # The message names the field, the value given and the allowed range.
    assert str(exc).startswith(f"{vec['field']}=") and f"(allowed: {exc.allowed})" in str(exc)
    assert exc.allowed
    given = vec["fields"].get(vec["field"])
    if isinstance(given, (int, float, str)) and not isinstance(given, bool):
        assert repr(given) in str(exc) or str(given) in str(exc)


# --- can.json -----------------------------------------------------------------------------

CAN = load("can.json")


@pytest.mark.parametrize("vec", CAN, ids=ids(CAN))
def test_can_segmentation(vec: dict[str, Any]) -> None:
    raw = bytes.fromhex(vec["packet"])
    frames = [bytes.fromhex(f) for f in vec["frames"]]
    assert segment(raw) == frames
    assert all(len(f) == 8 for f in frames[:-1]) and 1 <= len(frames[-1]) <= 8
    # Receive side: the frames on their ID give back the packet, other IDs are ignored.
    rx = FrameReceiver(rx_id=vec["can_id"])
    events: list[Packet | object] = []
    for f in frames:
        events += rx.feed_frame(0x426, f)
        events += rx.feed_frame(vec["can_id"], f)
    assert len(events) == 1 and isinstance(events[0], Packet)
    assert events[0].encode() == raw
    assert rx.foreign_frames == len(frames)


def test_can_vectors_cover_every_length_17_to_64_and_the_maximum() -> None:
    lengths = {len(v["packet"]) // 2 for v in CAN}
    assert set(range(17, 65)) <= lengths
    assert 1023 in lengths


# --- streams.json -------------------------------------------------------------------------

STREAMS = load("streams.json")


@pytest.mark.parametrize("vec", STREAMS, ids=ids(STREAMS))
def test_stream_output_and_stats(vec: dict[str, Any]) -> None:
    lines = list(decode_lines(vec["input"], stats=True))
    expected = [dumps(o) for o in vec["output"]] + [dumps({"stats": vec["stats"]})]
    assert lines == expected


def test_streams_cover_every_error_kind() -> None:
    kinds = {o.get("error") for v in STREAMS for o in v["output"]}
    assert kinds >= {
        "skipped",
        "bad_length",
        "bad_crc16",
        "bad_crc32",
        "truncated",
        "foreign_id",
        "bad_line",
        "encrypted",
        "unknown_command",
        "unpaired_reply",
        "bad_payload",
    }
    foreign = {o["can_id"] for v in STREAMS for o in v["output"] if o.get("error") == "foreign_id"}
    assert {0x426, 0x530} <= foreign
