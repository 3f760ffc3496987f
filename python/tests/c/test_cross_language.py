"""The C and Python decode drivers agree byte for byte.

Every stream vector, then a large seeded random corpus: valid packets of every command,
reply and push (from packets.json, with re-randomised payload bytes, and random
CmdSet/CmdID/payloads), corrupted bytes, truncations, garbage, foreign IDs, bad lines,
comments, and random splits of packets into hex lines, bare frames and candump lines on
0x222/0x223, fed to ``c/build/djir-decode --stats`` and to ``djir.decode.decode_lines``.
"""

from __future__ import annotations

import json
import random
import subprocess
from pathlib import Path

import pytest

from djir.decode import decode_lines
from djir.protocol.packet import Packet

from .conftest import REPO, CBuild

VECTORS = REPO / "vectors"


def run_c(c_build: CBuild, text: str, *args: str) -> list[str]:
    res = subprocess.run([str(c_build.decode), *args], input=text.encode("utf-8"), capture_output=True, timeout=120)
    assert res.returncode == 0, res.stderr.decode()
    return res.stdout.decode("ascii").splitlines()


def run_py(text: str, *, stats: bool = True, max_len: int = 1023) -> list[str]:
    return list(decode_lines(text.split("\n") if text else [], stats=stats, max_len=max_len))


def first_difference(a: list[str], b: list[str]) -> str:
    for i, (x, y) in enumerate(zip(a, b, strict=False)):
        if x != y:
            return f"line {i + 1}:\n  C : {x}\n  Py: {y}"
    return f"lengths differ: C {len(a)} lines, Python {len(b)} lines"


STREAMS = json.loads((VECTORS / "streams.json").read_text())


@pytest.mark.parametrize("vector", STREAMS, ids=[v["name"] for v in STREAMS])
def test_stream_vector(c_build: CBuild, vector: dict[str, object]) -> None:
    lines = vector["input"]
    assert isinstance(lines, list)
    text = "".join(f"{line}\n" for line in lines)
    want = [json.dumps(o, separators=(",", ":")) for o in vector["output"]]  # type: ignore[attr-defined]
    want.append(json.dumps({"stats": vector["stats"]}, separators=(",", ":")))
    assert run_c(c_build, text, "--stats") == want
    assert run_py(text) == want


# --- the random corpus ------------------------------------------------------------------


def _vector_packets() -> list[bytes]:
    out = []
    for v in json.loads((VECTORS / "packets.json").read_text()):
        if "request" in v:
            out.append(bytes.fromhex(v["request"]))
        out.append(bytes.fromhex(v["hex"]))
    return out


def _random_packet(rng: random.Random, templates: list[bytes]) -> bytes:
    r = rng.random()
    if r < 0.35:
        return rng.choice(templates)
    if r < 0.75:
        # a template's header and CmdSet/CmdID with its payload bytes re-randomised: every
        # codec sees in-range and out-of-range values, reserved bits, unknown enums
        raw = rng.choice(templates)
        data = bytearray(raw[12:-4])
        for i in range(2 if len(data) > 2 and raw[3] & 0x20 == 0 else 0, len(data)):
            if rng.random() < 0.5:
                data[i] = rng.choice((0, 1, 2, 3, 0xFF, 0xFE, 0x80, 0x7F, rng.randrange(256)))
        if rng.random() < 0.1 and len(data) > 1:
            del data[rng.randrange(len(data)) :]
        if not data:
            data = bytearray(b"\x00")
        return Packet(data=bytes(data), seq=int.from_bytes(raw[8:10], "little"), cmd_type=raw[3], enc=raw[4]).encode()
    cmd_set = rng.choice((0x0E, 0x0E, 0x0D, 0x01, 0x00))
    cmd_id = rng.randrange(0x16)
    payload = bytes(rng.randrange(256) for _ in range(rng.choice((0, 1, 2, 3, 4, 7, 8, 9, 22, rng.randrange(60)))))
    cmd_type = rng.choice((0x00, 0x03, 0x20, 0x20, 0x21, 0x7F))
    data = payload if (cmd_type & 0x20 and rng.random() < 0.3) else bytes([cmd_set, cmd_id]) + payload
    enc = 0 if rng.random() < 0.95 else rng.choice((1, 0x20, 0xFF))
    seq = rng.choice((rng.randrange(65536), rng.randrange(8)))
    return Packet(data=data or b"\x00", seq=seq, cmd_type=cmd_type, enc=enc).encode()


def _hex(rng: random.Random, data: bytes) -> str:
    h = data.hex()
    if rng.random() < 0.3:
        h = h.upper()
    if rng.random() < 0.3:
        h = " ".join(h[i : i + 2] for i in range(0, len(h), 2))
    return h


def _corpus(seed: int, n_packets: int) -> str:
    rng = random.Random(seed)
    templates = _vector_packets()
    lines: list[str] = []
    for _ in range(n_packets):
        raw = bytearray(_random_packet(rng, templates))
        r = rng.random()
        if r < 0.08:
            raw[rng.randrange(len(raw))] ^= 1 << rng.randrange(8)  # corrupted
        elif r < 0.12:
            del raw[rng.randrange(1, len(raw)) :]  # truncated
        elif r < 0.16:
            raw = bytearray(rng.randrange(256) for _ in range(rng.randrange(1, 30))) + raw  # garbage first
        form = rng.random()
        if form < 0.4:  # hex lines, random splits
            i = 0
            while i < len(raw):
                k = rng.randrange(1, 40)
                lines.append(_hex(rng, bytes(raw[i : i + k])))
                i += k
        else:  # CAN frames, bare or candump, on one of our IDs
            can_id = rng.choice(("222", "223"))
            for i in range(0, len(raw), 8):
                frame = f"{can_id}#{_hex(rng, bytes(raw[i : i + 8])).replace(' ', '')}"
                if form < 0.7:
                    lines.append(frame)
                else:
                    lines.append(f"({1700000000 + rng.random() * 1000:.6f}) can0 {frame}")
                if rng.random() < 0.05:  # other bus traffic in between
                    lines.append(rng.choice(("426#0102030405060708", "530#00", "1FFFFFFF#AA", "00000222#AA1A")))
        extra = rng.random()
        if extra < 0.03:
            odd = ("", "   ", "# comment", "xyz", "222#A", "222#" + "00" * 9, "(1.5) can0 zz", "0x12")
            lines.append(rng.choice(odd))
        elif extra < 0.05:
            lines.append(rng.choice(("\t aa 1a 00 ", "222#", "(12) vcan0 223#AA", "aa\r", "\x0b", "AA1A00")))
    # end with a packet cut short on every stream, so flushing reports `truncated`
    cut = rng.choice(templates)[:15]
    lines.append(_hex(rng, cut))
    lines.append(f"222#{cut[:8].hex()}")
    lines.append(f"223#{cut[:5].hex()}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_random_corpus(c_build: CBuild, seed: int, tmp_path: Path) -> None:
    text = _corpus(seed, 5000)
    c_out = run_c(c_build, text, "--stats")
    py_out = run_py(text.rstrip("\n"))
    assert c_out == py_out, first_difference(c_out, py_out)
    stats = json.loads(c_out[-1])["stats"]
    # the corpus really exercised every path
    assert stats["packets"] > 3000
    for key in ("bad_crc16", "bad_crc32", "bad_length", "skipped_bytes", "truncated", "foreign_frames", "bad_lines"):
        assert stats[key] > 0, key
    decoded = [json.loads(line) for line in c_out if line.startswith('{"can_id"')]
    errors = {d.get("error") for d in decoded}
    assert {None, "bad_payload", "unknown_command", "unpaired_reply", "encrypted"} <= errors
    # and the same file through both command-line programs
    path = tmp_path / "corpus.log"
    path.write_text(text)
    cli = subprocess.run(
        [str(REPO / ".venv" / "bin" / "djir"), "decode", "--stats", str(path)], capture_output=True, timeout=120
    )
    assert cli.returncode == 0
    assert run_c(c_build, "", "--stats", str(path)) == cli.stdout.decode().splitlines()


@pytest.mark.parametrize("max_len", [17, 64, 255])
def test_max_len(c_build: CBuild, max_len: int) -> None:
    text = _corpus(10 + max_len, 400)
    c_out = run_c(c_build, text, "--stats", "--max-len", str(max_len))
    assert c_out == run_py(text.rstrip("\n"), max_len=max_len)


def test_bad_arguments_are_refused(c_build: CBuild) -> None:
    for args in (["--max-len", "16"], ["--max-len", "x"], ["--bogus"]):
        res = subprocess.run([str(c_build.decode), *args], input=b"", capture_output=True, timeout=30)
        assert res.returncode == 2
        assert b"djir-decode:" in res.stderr and res.stdout == b""
    res = subprocess.run([str(c_build.decode), "/nonexistent/log"], capture_output=True, timeout=30)
    assert res.returncode == 2 and b"cannot open /nonexistent/log" in res.stderr
