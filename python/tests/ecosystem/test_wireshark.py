"""The Wireshark dissector (tools/wireshark/djir.lua) under Debian's tshark: a SocketCAN pcap
made from the shared vectors (every packet of vectors/packets.json cut into its CAN frames,
each legacy reply after its command) dissects, packet by packet, to exactly the fields the
vector lists; corrupt packets are marked as expert info; the generated field table is the
generator's current output."""

from __future__ import annotations

import json
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest

from djir.protocol import segment

REPO = Path(__file__).resolve().parents[3]
LUA = REPO / "tools" / "wireshark" / "djir.lua"
VECTORS = json.loads((REPO / "vectors" / "packets.json").read_text())
LINKTYPE_CAN_SOCKETCAN = 227


def write_pcap(path: Path, frames: list[tuple[int, bytes]]) -> None:
    """Classic pcap, SocketCAN link type: per frame a 16-byte header (CAN ID big-endian, DLC)
    and the data padded to 8 bytes."""
    with path.open("wb") as f:
        f.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, LINKTYPE_CAN_SOCKETCAN))
        for i, (can_id, data) in enumerate(frames):
            rec = struct.pack(">IBBBB", can_id, len(data), 0, 0, 0) + data.ljust(8, b"\0")
            f.write(struct.pack("<IIII", 1_700_000_000 + i // 1000, (i % 1000) * 1000, len(rec), len(rec)) + rec)


def tshark_packets(pcap: Path) -> list[list[dict[str, list[ET.Element]]]]:
    """Per frame, the DJI R packets it completed, each as field name -> elements."""
    if shutil.which("tshark") is None:
        pytest.fail("tshark is missing (tools/install-system-deps.sh installs it)")
    r = subprocess.run(
        ["tshark", "-n", "-X", f"lua_script:{LUA}", "-r", str(pcap), "-T", "pdml"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert "Lua: Error" not in r.stderr, r.stderr
    frames = []
    for pkt in ET.fromstring(r.stdout).iter("packet"):
        found = []
        for proto in pkt.iter("proto"):
            if proto.get("name") == "djir" and proto.get("showname", "").startswith("DJI R SDK"):
                if proto.get("showname", "").startswith("DJI R SDK frame"):
                    continue
                fields: dict[str, list[ET.Element]] = {}
                for el in proto.iter("field"):
                    fields.setdefault(el.get("name", ""), []).append(el)
                fields["_showname"] = [proto]
                found.append(fields)
        frames.append(found)
    return frames


def _one(fields: dict[str, list[ET.Element]], name: str) -> ET.Element:
    els = fields.get(name)
    assert els, f"no {name} in {sorted(fields)}"
    return els[0]


def _check_value(fields: dict[str, list[ET.Element]], abbr: str, want: Any, where: str) -> None:
    el = _one(fields, abbr)
    show, showname = el.get("show", ""), el.get("showname", "")
    if isinstance(want, bool):
        assert show in ("True", "1") if want else show in ("False", "0"), (where, abbr, show)
    elif isinstance(want, float):
        assert abs(float(show) - want) < 1e-6, (where, abbr, show, want)
    elif isinstance(want, int):
        assert int(show, 0) == want, (where, abbr, show, want)
    elif isinstance(want, str) and want.startswith("unknown_0x"):  # a value without a name
        assert int(show, 0) == int(want[10:], 16) and "Unknown" in showname, (where, abbr, show, showname)
    elif isinstance(want, str):
        assert show == want or f": {want} (" in showname, (where, abbr, show, showname, want)
    else:
        raise AssertionError((where, abbr, want))


@pytest.fixture(scope="module")
def vector_dissection(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[dict[str, Any], list[Any]]]:
    frames: list[tuple[int, bytes]] = []
    ends: list[int] = []
    for vec in VECTORS:
        if "request" in vec:
            frames += [(0x223, fr) for fr in segment(bytes.fromhex(vec["request"]))]
        can_id = (
            0x222
            if vec["decoded"]["is_reply"] or vec["decoded"]["name"] in ("parameter_push", "auto_tune_status")
            else 0x223
        )
        frames += [(can_id, fr) for fr in segment(bytes.fromhex(vec["hex"]))]
        ends.append(len(frames) - 1)
    pcap = tmp_path_factory.mktemp("ws") / "vectors.pcap"
    write_pcap(pcap, frames)
    per_frame = tshark_packets(pcap)
    assert len(per_frame) == len(frames)
    completed = {i for i, found in enumerate(per_frame) if found}
    assert completed >= set(ends)
    return [(vec, per_frame[end]) for vec, end in zip(VECTORS, ends, strict=True)]


def test_every_vector_packet_dissects_to_its_fields(vector_dissection: list[tuple[dict[str, Any], list[Any]]]) -> None:
    checked = 0
    for vec, found in vector_dissection:
        where = vec["name"]
        assert len(found) == 1, where
        f = found[0]
        d = vec["decoded"]
        assert int(_one(f, "djir.seq").get("show", "")) == d["seq"], where
        assert int(_one(f, "djir.cmd_type").get("show", ""), 0) == d["cmd_type"], where
        assert int(_one(f, "djir.enc").get("show", ""), 0) == d["enc"], where
        assert int(_one(f, "djir.cmd_set").get("show", ""), 0) == d["cmd_set"], where
        assert int(_one(f, "djir.cmd_id").get("show", ""), 0) == d["cmd_id"], where
        assert _one(f, "djir.cmd").get("show") == d["name"], where
        assert _one(f, "djir.crc16_ok").get("show") in ("True", "1"), where
        assert _one(f, "djir.crc32_ok").get("show") in ("True", "1"), where
        assert _one(f, "djir.payload").get("value") == d["payload"], where
        assert _one(f, "djir.is_reply").get("show") in (("True", "1") if d["is_reply"] else ("False", "0")), where
        if d["is_reply"]:
            assert _one(f, "djir.layout").get("show") == d["layout"], where
        assert "djir.bad_payload" not in f, (where, [e.get("show") for e in f.get("_ws.expert.message", [])])
        for key, want in d["fields"].items():
            if key == "return_code":
                _check_value(f, "djir.return_code", want, where)
            elif key == "ids":
                got = [int(el.get("show", ""), 0) for el in f[f"djir.{d['name']}.ids"]]
                assert got == want, where
            elif key == "params":
                ids = [int(el.get("show", ""), 0) for el in f.get("djir.param.id", [])]
                raws = [el.get("value") for el in f.get("djir.param.raw", [])]
                assert ids == [p["id"] for p in want], where
                assert raws == [p["raw"] for p in want if p["raw"]], where
                for p in want:
                    for k, v in p.items():
                        if k not in ("id", "name", "raw"):
                            _check_value(f, f"djir.param.{p['name']}.{k}", v, where)
            elif want is None:
                assert f"djir.{d['name']}.{key}" not in f, where
            else:
                _check_value(f, f"djir.{d['name']}.{key}", want, where)
            checked += 1
    assert checked > 500


def test_attitude_and_joint_angles_have_shared_filter_fields(
    vector_dissection: list[tuple[dict[str, Any], list[Any]]],
) -> None:
    seen = 0
    for vec, found in vector_dissection:
        d = vec["decoded"]
        fields = d["fields"]
        if d["name"] == "parameter_push":
            _check_value(found[0], "djir.attitude.yaw", fields["yaw"], vec["name"])
            _check_value(found[0], "djir.joint.pitch", fields["joint_pitch"], vec["name"])
            seen += 1
        elif d["name"] == "get_angles" and d["is_reply"] and fields.get("data_type") == "attitude":
            _check_value(found[0], "djir.attitude.yaw", fields["yaw"], vec["name"])
            seen += 1
    assert seen >= 2


def test_corrupt_packets_are_expert_info(tmp_path: Path) -> None:
    good = bytes.fromhex(VECTORS[0]["hex"])
    bad32 = bytearray(good)
    bad32[14] ^= 0x01  # a payload byte: CRC32 fails
    bad16 = bytearray(good)
    bad16[8] ^= 0x01  # SEQ: the header's CRC16 fails
    frames = [(0x223, fr) for p in (bytes(bad32), bytes(bad16), b"\x01\x02\x03" + good) for fr in segment(p)]
    pcap = tmp_path / "bad.pcap"
    write_pcap(pcap, frames)
    r = subprocess.run(
        ["tshark", "-n", "-X", f"lua_script:{LUA}", "-r", str(pcap), "-z", "expert,note", "-q"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert "Packet CRC32 mismatch" in r.stdout, r.stdout
    assert "Header CRC16 mismatch" in r.stdout, r.stdout
    assert "skipped while looking for SOF" in r.stdout, r.stdout
    per_frame = tshark_packets(pcap)
    shows = [el.get("show") for found in per_frame for p in found for el in p.get("djir.crc32_ok", [])]
    assert shows.count("False") + shows.count("0") == 1
    crc16 = [el.get("show") for found in per_frame for p in found for el in p.get("djir.crc16_ok", [])]
    assert "False" in crc16 or "0" in crc16
    names = [p["djir.cmd"][0].get("show") for found in per_frame for p in found if "djir.cmd" in p]
    assert names == [VECTORS[0]["decoded"]["name"]], "the good packet after the garbage still decodes"


def test_candump_log_opens_in_tshark_and_dissects(tmp_path: Path) -> None:
    """Wireshark reads candump -l logs itself; the dissector sees the same frames."""
    vec = VECTORS[0]
    log = tmp_path / "session.log"
    log.write_text(
        "".join(
            f"(1700000000.{i:06d}) can0 223#{fr.hex().upper()}\n"
            for i, fr in enumerate(segment(bytes.fromhex(vec["hex"])))
        )
    )
    frames = tshark_packets(log)
    names = [p["djir.cmd"][0].get("show") for found in frames for p in found]
    assert names == [vec["decoded"]["name"]]


def test_generated_field_table_is_current() -> None:
    r = subprocess.run(
        [sys.executable, str(REPO / "tools" / "wireshark" / "gen_fields.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
