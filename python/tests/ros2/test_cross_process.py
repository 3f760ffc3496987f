"""Across processes, as on a rig: ``djir ros2 --sim`` nodes in subprocesses, the console
here (and the documented console example as a subprocess); a console killed with SIGKILL
while it streams a rate, and the node's deadman stopping the gimbal."""

from __future__ import annotations

import asyncio
import os
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from djir.core import GimbalCore
from djir.ros2 import Remote, Ros2Node, discover

ROOT = Path(__file__).resolve().parents[3]
DJIR = [sys.executable, "-m", "djir.cli.main"]


def _start_node(ns: str, env: dict[str, str]) -> subprocess.Popen[str]:
    p = subprocess.Popen(
        [*DJIR, "ros2", "--sim", "--namespace", ns, "--move-time", "0.5"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert p.stdout is not None
    line = p.stdout.readline()
    assert line.startswith(f"djir ros2: {ns} on DDS domain {env['ROS_DOMAIN_ID']}"), (
        line,
        p.stderr and p.stderr.read(),
    )
    return p


@pytest.fixture
def nodes(dds_env: dict[str, str]) -> Iterator[list[subprocess.Popen[str]]]:
    procs = [_start_node("/rig/a", dds_env), _start_node("/rig/b", dds_env)]
    try:
        yield procs
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
            p.wait(10)
            for f in (p.stdout, p.stderr):
                if f:
                    f.close()


def _wait(cond: Callable[[], Any], timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"{what} not reached within {timeout} s")
        time.sleep(0.02)


def test_console_discovers_reads_and_moves_two_nodes(
    nodes: list[subprocess.Popen[str]], domain: int, dds_config: str, dds_env: dict[str, str]
) -> None:
    found: list[str] = []
    deadline = time.monotonic() + 10
    while found != ["/rig/a", "/rig/b"] and time.monotonic() < deadline:
        found = discover(domain, timeout=0.5, dds_config=dds_config)
    assert found == ["/rig/a", "/rig/b"]
    remotes = [Remote(ns, domain=domain, dds_config=dds_config) for ns in found]
    try:
        for r in remotes:
            assert r.wait_ready(5.0), r.namespace
            j = r.state.joint
            assert j is not None and (j.yaw, j.roll, j.pitch) == pytest.approx((0, 0, 0), abs=0.1)
        # Each gimbal to its own target: the emulator behind each moves, as its attitude shows.
        remotes[0].move_to(yaw=30, pitch=-10)
        remotes[1].move_to(yaw=-45)
        for r, (yaw, pitch) in zip(remotes, [(30, -10), (-45, 0)], strict=True):
            _wait(
                lambda r=r, yaw=yaw, pitch=pitch: (
                    r.state.attitude is not None
                    and abs(r.state.attitude.yaw - yaw) < 0.15
                    and abs(r.state.attitude.pitch - pitch) < 0.15
                ),
                5.0,
                f"{r.namespace} at yaw {yaw} pitch {pitch}",
            )
        # Joint states arrive at the node's rate (50 Hz by default).
        r = remotes[0]
        n0, t0 = 0, time.monotonic()
        last = r.state.received
        while time.monotonic() - t0 < 1.0:
            if r.wait_update(0.2) and r.state.received != last:
                last = r.state.received
                n0 += 1
        assert n0 >= 30  # joint states + attitudes + status at 50 Hz: well over 30 updates a second
        _wait(lambda: (remotes[0].state.status or {}).get("owner") is not None, 3.0, "owner in status")
        assert remotes[0].state.status["owner"]["kind"] == "ros2"  # type: ignore[index]
    finally:
        for r in remotes:
            r.close()
    # The documented console example drives both nodes.
    out = subprocess.run(
        [sys.executable, str(ROOT / "examples/ros2/console.py")],
        env=dds_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr
    assert "found /rig/a, /rig/b" in out.stdout
    assert "/rig/a: yaw" in out.stdout and "/rig/b: yaw" in out.stdout
    # SIGTERM: each node exits 0, quietly.
    for p in nodes:
        p.send_signal(signal.SIGTERM)
    for p in nodes:
        assert p.wait(10) == 0
        assert p.stderr is not None
        assert "Traceback" not in p.stderr.read()


def test_djir_ros2_list_and_json(nodes: list[subprocess.Popen[str]], dds_env: dict[str, str]) -> None:
    out = subprocess.run(
        [*DJIR, "ros2", "list", "--json", "--timeout", "3"], env=dds_env, capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 0, out.stderr
    import json

    rows = [json.loads(line) for line in out.stdout.splitlines()]
    assert [r["namespace"] for r in rows] == ["/rig/a", "/rig/b"]
    assert all(r["status"]["connected"] for r in rows)


def test_bad_options_exit_2_before_anything_starts(dds_env: dict[str, str]) -> None:
    for args, word in (
        (["--namespace", "/9"], "--namespace"),
        (["--rate", "0"], "--rate"),
        (["--domain", "999"], "--domain"),
    ):
        out = subprocess.run([*DJIR, "ros2", "--sim", *args], env=dds_env, capture_output=True, text=True, timeout=30)
        assert out.returncode == 2, (args, out.stderr)
        assert word in out.stderr and "Traceback" not in out.stderr


CONSOLE = textwrap.dedent(
    """
    import sys, time
    from djir.ros2 import Remote
    r = Remote(sys.argv[1], domain=int(sys.argv[2]))
    assert r.wait_ready(10)
    with r.speed_stream(rate_hz=20) as s:
        s.set(yaw=40)
        print("streaming", flush=True)
        time.sleep(60)
    """
)


async def test_console_killed_mid_stream_the_deadman_stops_the_gimbal(
    domain: int, dds_config: str, dds_env: dict[str, str]
) -> None:
    async with GimbalCore.open(sim=True) as core, Ros2Node(core, "/rig/k", domain=domain, dds_config=dds_config):
        emu = core.emulator
        console = subprocess.Popen(
            [sys.executable, "-c", CONSOLE, "/rig/k", str(domain)], env=dds_env, stdout=subprocess.PIPE, text=True
        )
        try:
            assert console.stdout is not None
            line = await asyncio.to_thread(console.stdout.readline)
            assert line.strip() == "streaming"
            t0 = time.monotonic()
            while not emu.state.speed_control and time.monotonic() - t0 < 5:
                await asyncio.sleep(0.01)
            assert emu.state.speed_control
            await asyncio.sleep(0.3)
            assert emu.state.speed_control  # held by the refresh, beyond one deadman period
            os.kill(console.pid, signal.SIGKILL)
            killed = time.monotonic()
            while emu.state.speed_control and time.monotonic() - killed < 3:
                await asyncio.sleep(0.005)
            stopped = time.monotonic() - killed
            assert not emu.state.speed_control
            assert emu.state.velocity.yaw == 0
            assert stopped < 1.0  # deadman 250 ms (+ one refresh period); bench/ros2_bench.py measures it
        finally:
            console.kill()
            console.wait(10)
            if console.stdout:
                console.stdout.close()
