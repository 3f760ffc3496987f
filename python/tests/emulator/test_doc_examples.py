"""The code blocks of docs/emulator.md come from these files; run them as a user would.

python/tests/emulator/doc_examples/virtual_clock.py
python/tests/emulator/doc_examples/pty.py
python/tests/emulator/doc_examples/sim.sh
python/tests/emulator/test_doc_examples.py (the fixtures example below)
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import can

from djir.emulator import Emulator, VirtualClock

HERE = Path(__file__).parent / "doc_examples"


def test_virtual_clock_example() -> None:
    out = subprocess.run(
        [sys.executable, str(HERE / "virtual_clock.py")], capture_output=True, text=True, timeout=30, check=True
    )
    assert out.stdout.strip() == "2 replies"


def test_pty_example() -> None:
    out = subprocess.run([sys.executable, str(HERE / "pty.py")], capture_output=True, text=True, timeout=30, check=True)
    assert "/dev/pts/" in out.stdout and "version=17041408" in out.stdout


def test_sim_shell_example(tmp_path: Path) -> None:
    bindir = str(Path(sys.executable).parent)
    env = {**os.environ, "PATH": bindir + os.pathsep + os.environ.get("PATH", "")}
    subprocess.run(["sh", str(HERE / "sim.sh")], cwd=tmp_path, env=env, timeout=30, check=True)
    assert "slcan: channel opened" in (tmp_path / "sim.log").read_text()


def test_move_then_fail_safe(emulator: Emulator, host_bus: can.BusABC, virtual_clock: VirtualClock) -> None:
    from djir.client import SyncGimbal

    with SyncGimbal(host_bus) as gimbal:  # the public client, on the emulator's virtual channel
        gimbal.move_to(yaw=30.0, pitch=-10.0, duration=2.0)
        virtual_clock.advance(2.0)  # time passes only here, exactly
        assert emulator.state.attitude.yaw == 30.0
        gimbal.send_speed(yaw=10.0)
        virtual_clock.advance(0.6)  # nobody refreshes the speed command
        assert not emulator.state.speed_control  # the 0.5 s fail-safe let go
        assert emulator.state.attitude.yaw == 35.0
