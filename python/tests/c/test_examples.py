"""The C examples, built by the default C build, run as a user would run them.

- ``djir-quickstart`` (c/examples/quickstart.c): a client and an in-process gimbal
  stand-in (docs/c.md walks through it);
- ``djir-slcan`` (c/examples/slcan_gimbal.c with c/examples/gimbal_session.h): against
  ``djir sim --pty`` (the emulator behind an slcan pseudo-terminal), in both reply
  layouts, and against a gimbal that never answers;
- ``djir-socketcan`` (c/examples/socketcan_gimbal.c): against the emulator on a vcan
  interface where the kernel has AF_CAN (skipped with the reason otherwise), and its own
  report of a missing AF_CAN.
"""

from __future__ import annotations

import re
import socket
import subprocess
from collections.abc import Callable
from typing import Any

import pytest

from .conftest import CBuild


def _af_can_missing() -> str | None:
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)  # type: ignore[attr-defined]
    except (AttributeError, OSError) as exc:
        return f"AF_CAN is not available in this kernel/container ({exc})"
    s.close()
    return None


def _check_session(out: str) -> None:
    assert re.search(r"^gimbal: device 1 version \d\d\.\d\d\.\d\d\.\d\d \((latest|legacy) layout\)$", out, re.M), out
    assert re.search(r"^before: yaw -?\d+\.\d roll -?\d+\.\d pitch -?\d+\.\d degrees$", out, re.M), out
    assert "move to yaw 30.0 roll 0.0 pitch -10.0 in 1.0 s: accepted" in out
    after = re.search(r"^after: yaw (-?\d+\.\d) roll (-?\d+\.\d) pitch (-?\d+\.\d) degrees$", out, re.M)
    assert after, out
    yaw, roll, pitch = (float(x) for x in after.groups())
    # the emulated gimbal got there (within a degree)
    assert abs(yaw - 30.0) <= 1.0 and abs(roll) <= 1.0 and abs(pitch + 10.0) <= 1.0, out
    assert re.search(r"^stats: 4 replies, 0 timeouts", out, re.M), out


def test_quickstart(c_build: CBuild) -> None:
    res = subprocess.run([str(c_build.quickstart)], capture_output=True, text=True, timeout=30)
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[:2] == [
        "sent get_angles, SEQ 4660, 3 CAN frames",
        "attitude: yaw 30.0, roll -1.5, pitch 12.0 degrees",
    ]
    assert "pending requests: 0" in res.stdout


@pytest.mark.parametrize("layout", ["latest", "legacy"])
def test_slcan_example_drives_the_emulator(c_build: CBuild, sim_factory: Callable[..., Any], layout: str) -> None:
    sim = sim_factory("--layout", layout)
    res = subprocess.run([str(c_build.slcan), sim.path], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    _check_session(res.stdout)
    assert f"({layout} layout)" in res.stdout


def test_slcan_example_reports_a_silent_gimbal(c_build: CBuild, sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory("--drop", "1.0")
    res = subprocess.run([str(c_build.slcan), sim.path], capture_output=True, text=True, timeout=60)
    assert res.returncode == 1
    assert "no reply before the deadline" in res.stderr


def test_slcan_example_refuses_bad_input(c_build: CBuild, sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory()
    res = subprocess.run(
        [str(c_build.slcan), sim.path, "200", "0", "0", "1"], capture_output=True, text=True, timeout=60
    )
    assert res.returncode == 2 and "within -180..180 degrees" in res.stderr
    res = subprocess.run([str(c_build.slcan), "/nonexistent/tty"], capture_output=True, text=True, timeout=30)
    assert res.returncode == 1 and "cannot open /nonexistent/tty" in res.stderr
    res = subprocess.run([str(c_build.slcan)], capture_output=True, text=True, timeout=30)
    assert res.returncode == 2 and "usage:" in res.stderr


def test_socketcan_example_reports_missing_af_can(c_build: CBuild) -> None:
    assert c_build.socketcan.exists(), "the SocketCAN example is always built on Linux"
    reason = _af_can_missing()
    if reason is None:
        pytest.skip("AF_CAN is available here; test_socketcan_example_drives_the_emulator covers it")
    res = subprocess.run([str(c_build.socketcan), "vcan0"], capture_output=True, text=True, timeout=30)
    assert res.returncode == 77
    assert res.stderr.startswith("skip: AF_CAN is not available")


def test_socketcan_example_drives_the_emulator(c_build: CBuild, sim_factory: Callable[..., Any]) -> None:
    reason = _af_can_missing()
    if reason is not None:
        pytest.skip(reason)
    if subprocess.run(["ip", "link", "show", "vcan0"], capture_output=True).returncode != 0:
        pytest.skip("AF_CAN works but there is no vcan0 (ip link add vcan0 type vcan && ip link set vcan0 up)")
    proc = subprocess.Popen(
        ["djir", "sim", "-i", "socketcan", "-c", "vcan0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None
        proc.stdout.readline()
        res = subprocess.run([str(c_build.socketcan), "vcan0"], capture_output=True, text=True, timeout=60)
        assert res.returncode == 0, res.stderr
        _check_session(res.stdout)
    finally:
        proc.terminate()
        proc.wait(timeout=10)
