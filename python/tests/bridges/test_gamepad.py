"""Gamepad end to end without a pad (this machine has no /dev/uinput): evdev's own
``InputEvent`` objects fed to the bridge's handler, and a device stand-in whose reader fails
the way evdev's does when the pad is unplugged (OSError ENODEV)."""

from __future__ import annotations

import asyncio
import errno
import glob
import subprocess
import sys
import time
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

import pytest
from evdev import InputEvent, ecodes
from evdev.device import AbsInfo

from djir.bridges.gamepad import GamepadBridge, GamepadError
from djir.bridges.gamepad_mapping import GamepadMapping
from djir.core import GimbalCore
from djir.emulator import Emulator

from .conftest import wait_for


def ev(type_: int, code: int, value: int) -> InputEvent:
    t = time.time()
    return InputEvent(int(t), int((t % 1) * 1e6), type_, code, value)


def stick(code: int, value: int) -> list[InputEvent]:
    return [ev(ecodes.EV_ABS, code, value), ev(ecodes.EV_SYN, ecodes.SYN_REPORT, 0)]


class FakePad:
    """Stands in for evdev.InputDevice: yields queued events; ``unplug()`` makes the reader
    raise OSError(ENODEV) as evdev's does when the device node goes away."""

    path = "/dev/input/event-test"
    name = "Test Pad"

    def __init__(self) -> None:
        self.queue: asyncio.Queue[InputEvent | OSError] = asyncio.Queue()
        self.closed = False
        self.unplugged_at: float | None = None

    def capabilities(self, absinfo: bool = False) -> dict[int, list[Any]]:
        info = AbsInfo(value=0, min=0, max=255, fuzz=0, flat=0, resolution=0)
        return {ecodes.EV_ABS: [(ecodes.ABS_X, info), (ecodes.ABS_Y, info)]}

    def async_read_loop(self) -> AsyncIterator[InputEvent]:
        async def gen() -> AsyncIterator[InputEvent]:
            while True:
                item = await self.queue.get()
                if isinstance(item, OSError):
                    raise item
                yield item

        return gen()

    def unplug(self) -> None:
        self.unplugged_at = time.monotonic()
        self.queue.put_nowait(OSError(errno.ENODEV, "No such device"))

    def close(self) -> None:
        self.closed = True


@pytest.fixture
async def pad(core: GimbalCore) -> AsyncIterator[GamepadBridge]:
    b = GamepadBridge(core, GamepadMapping.from_dict({"expo": 0.0, "deadzone": 0.1}))
    try:
        yield b
    finally:
        await b.close()


async def feed(b: GamepadBridge, events: list[InputEvent]) -> None:
    for e in events:
        await b.handle(e)


async def test_sticks_drive_held_still_and_release_stops(
    pad: GamepadBridge, core: GimbalCore, realtime_emulator: Emulator
) -> None:
    emu = realtime_emulator
    await feed(pad, stick(ecodes.ABS_X, 32767) + stick(ecodes.ABS_Y, -32768))  # right, up
    await wait_for(lambda: emu.state.speed_control and emu.state.velocity.pitch == 60.0)
    assert emu.state.velocity.yaw == pytest.approx(90.0)
    assert core.owner is not None and core.owner.kind == "gamepad"
    # held still for longer than the core's deadman: no events, the bridge refreshes
    await asyncio.sleep(0.6)
    assert emu.state.speed_control and emu.state.velocity.yaw == pytest.approx(90.0)
    # half deflection, inside the deadzone on Y
    await feed(pad, stick(ecodes.ABS_X, -16384) + stick(ecodes.ABS_Y, 1000))
    await wait_for(lambda: emu.state.velocity.yaw < 0)
    assert emu.state.velocity.yaw == pytest.approx(-90.0 * (0.5 - 0.1) / 0.9, abs=0.2)
    assert emu.state.velocity.pitch == 0.0
    # released: zero speed and release at once
    t0 = time.monotonic()
    await feed(pad, stick(ecodes.ABS_X, 0) + stick(ecodes.ABS_Y, 0))
    await wait_for(lambda: not emu.state.speed_control, 0.5)
    assert time.monotonic() - t0 < 0.1
    assert emu.state.velocity.yaw == 0.0


async def test_buttons_and_trigger(pad: GamepadBridge, core: GimbalCore, realtime_emulator: Emulator) -> None:
    emu = realtime_emulator
    s = core.attach("setup", "test")
    await s.move(yaw=40.0, pitch=10.0, time=0.3)
    await wait_for(lambda: emu.state.motion == "idle" and abs(emu.state.attitude.yaw - 40) < 0.05)
    await wait_for(lambda: (a := core.snapshot().attitude) is not None and abs(a.yaw - 40) < 0.05)
    await s.preset_save("1")
    await s.close()
    await feed(pad, [ev(ecodes.EV_KEY, ecodes.BTN_SOUTH, 1), ev(ecodes.EV_KEY, ecodes.BTN_SOUTH, 0)])
    await wait_for(lambda: emu.state.motion == "idle" and abs(emu.state.attitude.yaw) < 0.05, what="recentered")
    await feed(pad, [ev(ecodes.EV_KEY, ecodes.BTN_TL, 1)])  # preset 1
    await wait_for(lambda: abs(emu.state.attitude.yaw - 40) < 0.05, what="preset 1")
    photos = emu.state.photos
    await feed(pad, stick(ecodes.ABS_RZ, 1023) + stick(ecodes.ABS_RZ, 1000))  # one pull: one photo
    await feed(pad, [ev(ecodes.EV_KEY, ecodes.BTN_TR2, 1)])  # the digital trigger too
    await wait_for(lambda: emu.state.photos == photos + 2, what="shutter")
    await asyncio.sleep(0.1)
    assert emu.state.photos == photos + 2
    await feed(pad, [ev(ecodes.EV_KEY, ecodes.BTN_TR, 1)])  # preset 2 does not exist: refused, counted
    assert pad.stats["refused"] == 1


async def test_unplug_stops_and_releases_within_250_ms(core: GimbalCore, realtime_emulator: Emulator) -> None:
    emu = realtime_emulator
    dev = FakePad()
    b = GamepadBridge(core, device=dev, reconnect=False)
    task = asyncio.ensure_future(b.run())
    for e in stick(ecodes.ABS_X, 255):  # this pad's range is 0..255 (from its absinfo)
        dev.queue.put_nowait(e)
    await wait_for(lambda: emu.state.speed_control and emu.state.velocity.yaw > 80)
    await asyncio.sleep(0.3)  # held
    assert emu.state.speed_control
    dev.unplug()
    with pytest.raises(GamepadError, match="gone"):
        await task
    await wait_for(lambda: not emu.state.speed_control, 0.25, "released after unplug")
    assert dev.unplugged_at is not None and time.monotonic() - dev.unplugged_at < 0.25
    assert emu.state.velocity.yaw == 0.0
    assert b.stats["unplugged"] == 1 and dev.closed
    await b.close()


async def test_another_surface_takes_over_the_pad_does_not_fight(
    pad: GamepadBridge, core: GimbalCore, realtime_emulator: Emulator
) -> None:
    emu = realtime_emulator
    await feed(pad, stick(ecodes.ABS_X, 32767))
    await wait_for(lambda: emu.state.speed_control)
    other = core.attach("web", "http")
    for _ in range(6):
        await other.speed(yaw=-5.0)
        await asyncio.sleep(0.05)
        assert emu.state.velocity.yaw == pytest.approx(-5.0)
    await other.close()
    await wait_for(lambda: not emu.state.speed_control, 0.5)
    # moving the stick again takes control back
    await feed(pad, stick(ecodes.ABS_X, 20000))
    await wait_for(lambda: emu.state.speed_control and emu.state.velocity.yaw > 0)


def _djir(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "djir.cli.main", *args], capture_output=True, text=True, timeout=60)


def test_gamepad_command_fails_fast_and_clearly(tmp_path: Path) -> None:
    p = _djir("gamepad", "--sim", "/dev/input/event-none")
    assert p.returncode == 1 and "cannot open /dev/input/event-none" in p.stderr
    bad = tmp_path / "pad.json"
    bad.write_text('{"buttons": {"BTN_SOUTH": "launch"}}')
    p = _djir("gamepad", "--sim", "--mapping", str(bad))
    assert p.returncode == 2 and "not an action" in p.stderr
    p = _djir("serve", "--sim", "--http", "127.0.0.1:0", "--gamepad", "/dev/input/event-none")
    assert p.returncode == 1 and "--gamepad: cannot open" in p.stderr
    if not glob.glob("/dev/input/event*"):
        p = _djir("gamepad", "--sim")
        assert p.returncode == 1 and "no gamepad found" in p.stderr
