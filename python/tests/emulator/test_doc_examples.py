"""The code blocks of docs/emulator.md come from these files; run them as a user would.

python/tests/emulator/doc_examples/virtual_clock.py
python/tests/emulator/doc_examples/pty.py
python/tests/emulator/doc_examples/sim.sh
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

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
