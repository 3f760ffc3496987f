"""Across processes, through slcan pseudo-terminals: the client against ``djir sim --pty``
in another process, and client processes (the examples, a speed stream) killed or
interrupted while the emulator watches."""

from __future__ import annotations

import asyncio
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from emu import pty_emulator

from djir import Gimbal
from djir.client import AngleLimits
from djir.protocol import ParameterPush, ReplyLayout

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"
DJIR = Path(sys.executable).with_name("djir")


@pytest.fixture(params=["latest", "legacy"])
def sim(request: pytest.FixtureRequest) -> Iterator[tuple[str, str]]:
    """``djir sim --pty`` in a subprocess; yields (pty path, layout)."""
    proc = subprocess.Popen(
        [str(DJIR), "sim", "--pty", "-q", "--layout", request.param, "--push-rate", "50"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        path = proc.stdout.readline().strip()
        assert path.startswith("/dev/"), (path, proc.stderr.read() if proc.poll() is not None else "")  # type: ignore[union-attr]
        yield path, request.param
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        for f in (proc.stdout, proc.stderr):
            if f is not None:
                f.close()


async def test_session_against_sim_process(sim: tuple[str, str]) -> None:
    path, layout = sim
    async with Gimbal.connect("slcan", path, timeout=2.0) as g:
        assert g.reply_layout is ReplyLayout(layout)
        await g.move_to(yaw=-20.0, pitch=15.0, duration=0.2, wait=True)
        await asyncio.sleep(0.05)
        a = await g.get_attitude()
        assert (a.yaw, a.pitch) == pytest.approx((-20.0, 15.0), abs=0.11)
        limits = AngleLimits(100, 40, 150, 140, 25, 20)
        await g.set_limits(limits)
        assert await g.get_limits() == limits
        await g.set_push(True)
        async with g.subscribe(ParameterPush) as sub:
            p = await sub.get(timeout=2.0)
            assert p.limits_valid and p.yaw_max == 150
        async with g.speed_stream(rate_hz=50) as s:
            s.set(yaw=10.0)
            await asyncio.sleep(0.3)
        assert s.stats.acknowledged >= 10
        assert g.transaction_stats.timeouts == 0


def _run(args: list[str], timeout: float = 30.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, *args], capture_output=True, text=True, timeout=timeout, cwd=ROOT, check=False
    )


def test_basic_move_example_in_its_own_process() -> None:
    with pty_emulator() as emu:
        r = _run(
            [str(EXAMPLES / "basic_move.py"), "--interface", "slcan", "--channel", emu.pty_path, "--duration", "0.2"]
        )
        assert r.returncode == 0, r.stderr
        assert "reply layout latest" in r.stdout and "attitude: yaw 30.0" in r.stdout
        assert emu.state.motion in ("position", "idle")


SPEED_CLIENT = """
import asyncio, sys
from djir import Gimbal
async def main():
    async with Gimbal.connect("slcan", sys.argv[1]) as g:
        async with g.speed_stream(rate_hz=50) as s:
            s.set(yaw=25.0)
            print("streaming", flush=True)
            await asyncio.sleep(60)
asyncio.run(main())
"""


def _wait(pred: object, timeout: float) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():  # type: ignore[operator]
            return True
        time.sleep(0.005)
    return False


def test_killed_client_leaves_the_gimbal_to_its_fail_safe() -> None:
    """kill -9 sends nothing: the gimbal stops by itself at most 0.5 s after the last command."""
    with pty_emulator() as emu:
        proc = subprocess.Popen([sys.executable, "-c", SPEED_CLIENT, emu.pty_path], stdout=subprocess.PIPE, text=True)
        try:
            assert proc.stdout is not None and proc.stdout.readline().strip() == "streaming"
            assert _wait(lambda: emu.state.velocity.yaw == 25.0, 2.0)
            proc.kill()
            proc.wait()
            killed = time.monotonic()
            assert emu.state.speed_control  # nobody released it
            assert _wait(lambda: not emu.state.speed_control, 2.0)
            assert time.monotonic() - killed <= 0.8  # 0.5 s fail-safe, plus a loaded machine
            assert emu.state.velocity.yaw == 0.0
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            if proc.stdout is not None:
                proc.stdout.close()


def test_ctrl_c_releases_speed_control() -> None:
    with pty_emulator() as emu:
        proc = subprocess.Popen(
            [
                sys.executable,
                str(EXAMPLES / "speed_joystick.py"),
                "--interface",
                "slcan",
                "--channel",
                emu.pty_path,
                "--seconds",
                "30",
            ],
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            assert _wait(lambda: emu.state.speed_control, 5.0)
            proc.send_signal(signal.SIGINT)
            out, _ = proc.communicate(timeout=5)
            released = not emu.state.speed_control
            assert "interrupted: speed control was released" in out
            assert released and emu.state.velocity.as_tuple() == (0.0, 0.0, 0.0)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()


@pytest.mark.skipif(not hasattr(os, "openpty"), reason="needs pseudo-terminals")
async def test_auto_tune_progress_over_slcan() -> None:
    with pty_emulator(layout="legacy") as emu:
        async with Gimbal.connect("slcan", emu.pty_path, timeout=2.0) as g:
            seen = []
            final = await g.auto_tune(on_progress=seen.append, timeout=3.0)
            assert final.progress == 100 and len(seen) >= 3


SYNC_SPEED_CLIENT = """
import sys, time
from djir import SyncGimbal
with SyncGimbal.connect("slcan", sys.argv[1]) as g:
    with g.speed_stream(rate_hz=20) as s:
        s.set(yaw=20.0)
        print("streaming", flush=True)
        time.sleep(30)
"""


def test_ctrl_c_in_a_blocking_script_releases_speed_control() -> None:
    with pty_emulator() as emu:
        proc = subprocess.Popen(
            [sys.executable, "-c", SYNC_SPEED_CLIENT, emu.pty_path],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            assert proc.stdout is not None and proc.stdout.readline().strip() == "streaming"
            assert _wait(lambda: emu.state.velocity.yaw == 20.0, 2.0)
            proc.send_signal(signal.SIGINT)
            _, err = proc.communicate(timeout=5)
            assert "KeyboardInterrupt" in err
            assert not emu.state.speed_control and emu.state.velocity.yaw == 0.0
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
