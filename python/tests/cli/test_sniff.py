"""``djir sniff`` on a live bus: a pseudo-terminal plays a CANable-style slcan adapter
(python-can's ``slcan`` interface reads it unchanged) and carries traffic this test writes."""

from __future__ import annotations

import os
import pty
import subprocess
import time
import tty
from pathlib import Path
from typing import Any

from djir.protocol import PositionControl, command_packet, segment

from .conftest import DJIR, Result, clean_env


def _slcan(can_id: int, data: bytes) -> bytes:
    return f"t{can_id:03X}{len(data)}{data.hex().upper()}\r".encode()


def _sniff(tmp_path: Path, *args: str, payload: bytes) -> Result:
    master, slave = pty.openpty()
    tty.setraw(slave)
    try:
        p = subprocess.Popen(
            [str(DJIR), "-i", "slcan", "-c", os.ttyname(slave), "sniff", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=clean_env(tmp_path),
        )
        time.sleep(1.0)  # let python-can open the port and send its setup commands
        os.write(master, payload)
        out, err = p.communicate(timeout=15)
        return Result(p.returncode, out, err)
    finally:
        os.close(master)
        os.close(slave)


def test_sniff_json_matches_djir_decode(tmp_path: Path, djir: Any) -> None:
    pkt = command_packet(PositionControl(yaw=3.2, roll=4.8, pitch=6.4, time_for_action=2.0), seq=0x1122).encode()
    frames = segment(pkt)
    payload = b"".join(_slcan(0x223, f) for f in frames[:2])
    payload += _slcan(0x426, b"\x01\x02")  # an RS 5 broadcast in between
    payload += b"".join(_slcan(0x223, f) for f in frames[2:])
    r = _sniff(tmp_path, "--json", "--duration", "2", "--stats", payload=payload)
    assert r.code == 0, r.err
    lines = r.out.splitlines()
    expected = djir("decode", "-", input="".join(f"223#{f.hex()}\n" for f in frames)).out.splitlines()
    assert lines[0] == expected[0]
    assert '"stats"' in lines[-1] and '"packets":1' in lines[-1]


def test_sniff_pretty_and_count(tmp_path: Path) -> None:
    pkt = command_packet(PositionControl(yaw=-45.0, time_for_action=1.0), seq=9).encode()
    payload = b"".join(_slcan(0x223, f) for f in segment(pkt)) * 2
    r = _sniff(tmp_path, "--count", "1", "--duration", "5", payload=payload)
    assert r.code == 0, r.err
    out = r.out.strip().splitlines()
    assert len(out) == 1
    assert "position_control" in out[0] and "host→gimbal" in out[0] and "yaw=-45.0" in out[0]


def _sniff_when_listening(tmp_path: Path, *args: str, payload: bytes) -> Result:
    """Like _sniff, but writes the traffic only once djir says it is listening (no fixed
    sleep, so a loaded machine cannot make it miss the frames)."""
    import select

    master, slave = pty.openpty()
    tty.setraw(slave)
    try:
        p = subprocess.Popen(
            [str(DJIR), "-i", "slcan", "-c", os.ttyname(slave), "sniff", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=clean_env(tmp_path),
        )
        assert p.stderr is not None
        err = b""
        deadline = time.monotonic() + 30
        while b"listening" not in err and time.monotonic() < deadline and p.poll() is None:
            if select.select([p.stderr], [], [], 0.5)[0]:
                err += os.read(p.stderr.fileno(), 4096)
        os.write(master, payload)
        out, rest = p.communicate(timeout=30)
        return Result(p.returncode, out.decode(), (err + rest).decode())
    finally:
        os.close(master)
        os.close(slave)


def test_sniff_candump_writes_a_log_that_can_utils_and_djir_decode_read(tmp_path: Path, djir: Any) -> None:
    import re
    import shutil

    pkt = command_packet(PositionControl(yaw=12.5, time_for_action=1.0), seq=77).encode()
    frames = segment(pkt)
    payload = _slcan(0x426, b"\x01") + b"".join(_slcan(0x223, f) for f in frames)
    r = _sniff_when_listening(tmp_path, "--candump", "--count", "1", "--duration", "20", payload=payload)
    assert r.code == 0, r.err
    lines = r.out.splitlines()
    assert len(lines) == len(frames), r.out  # 0x426 is filtered out without --all
    for line, frame in zip(lines, frames, strict=True):
        m = re.fullmatch(r"\((\d{10})\.(\d{6})\) (\S+) 223#([0-9A-F]*)", line)
        assert m, line
        assert m.group(4) == frame.hex().upper()
        assert abs(int(m.group(1)) - time.time()) < 60
    decoded = djir("decode", "-", input=r.out).json_lines()
    assert len(decoded) == 1 and decoded[0]["name"] == "position_control"
    assert decoded[0]["fields"]["yaw"] == 12.5 and decoded[0]["seq"] == 77
    assert decoded[0]["ts"] == lines[-1][1:18]
    if shutil.which("log2long") is None:
        raise AssertionError("can-utils is missing (tools/install-system-deps.sh installs it)")
    # can-utils parses it as its own log format (log2long stops at the first line it cannot read)
    conv = subprocess.run(["log2long"], input=r.out, capture_output=True, text=True, timeout=10)
    assert conv.returncode == 0, conv.stderr
    assert len(conv.stdout.splitlines()) == len(frames)
    assert "223   [8]  AA" in conv.stdout.splitlines()[0]
    # --all keeps the other IDs in the log
    r = _sniff_when_listening(tmp_path, "--candump", "--all", "--count", "1", "--duration", "20", payload=payload)
    assert r.code == 0, r.err
    assert r.out.splitlines()[0].endswith(" 426#01"), r.out
    assert len(r.out.splitlines()) == len(frames) + 1
