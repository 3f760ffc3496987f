"""``djir demo`` (what ``make demo`` runs) end to end, as a user runs it."""

from __future__ import annotations

import subprocess
import sys

import pytest


@pytest.mark.parametrize("layout", ["latest"])  # what `make demo` runs; legacy replies are covered elsewhere
def test_demo_runs_the_scripted_session(layout: str) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "djir.cli.main", "demo", "--layout", layout],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    out = result.stdout
    assert f"answers with the {layout} reply layout" in out
    assert "SDK module 01.04.08.00, remote controller 01.00.02.00" in out
    assert "on the way: yaw" in out and "pitch  -20.0°" in out  # the move arrives
    assert "fail-safe stopped it by itself: speed control active = False" in out
    assert out.count("│ 1 ") + out.count("│ 2 ") + out.count("│ 3 ") >= 3  # three pushes shown
    assert "recording = True" in out and "recording = False" in out
    assert "demo failed" not in out
