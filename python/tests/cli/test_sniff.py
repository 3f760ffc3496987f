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
