"""The gimbal core against the real emulator on a virtual bus, in real time.

Each safety path of ``djir.core``: deadman expiry, surface close while owning, an exception
and a cancellation inside ``async with core``, core exit with a speed held, owner change
mid-stream, the owner lock; plus validation (nothing sent), telemetry, presets.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import AsyncIterator

import can
import pytest

from djir import CommandTimeoutError, FieldRangeError, Gimbal
from djir.core import ControlDeniedError, CoreConfig, GimbalCore, Pose
from djir.emulator import Emulator


class Log:
    """The emulator's log lines, to see which commands reached it."""

    def __init__(self, emu: Emulator) -> None:
        self.lines: list[str] = []
        emu.add_listener(self.lines.append)

    def count(self, word: str) -> int:
        return sum(word in line for line in self.lines)


@pytest.fixture
async def gimbal(realtime_emulator: Emulator, host_bus: can.BusABC) -> AsyncIterator[Gimbal]:
    async with Gimbal(host_bus) as g:
        yield g


@pytest.fixture
async def core(gimbal: Gimbal) -> AsyncIterator[GimbalCore]:
    async with GimbalCore(gimbal, CoreConfig(poll_hz=20)) as c:
        yield c


async def wait_for(pred: object, timeout: float = 2.0) -> float:
    """Poll ``pred()`` until true; return the seconds it took (fails the test on timeout)."""
    assert callable(pred)
    t0 = time.monotonic()
    while not pred():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"condition not met within {timeout} s")
        await asyncio.sleep(0.005)
    return time.monotonic() - t0


async def test_speed_is_held_while_refreshed_and_expires_by_itself(
    core: GimbalCore, realtime_emulator: Emulator
) -> None:
    emu = realtime_emulator
    s = core.attach("joystick", "test")
    t_end = time.monotonic() + 0.6  # longer than both the deadman and the gimbal's fail-safe
    while time.monotonic() < t_end:
        await s.speed(yaw=30.0)
        await asyncio.sleep(0.05)
        assert emu.state.speed_control and emu.state.velocity.yaw == pytest.approx(30.0)
    assert core.snapshot().control == "speed"
    assert core.owner is s
    # no refresh: the deadman (0.25 s) zeroes and releases, long before the gimbal's 0.5 s
    took = await wait_for(lambda: not emu.state.speed_control, 1.0)
    assert took < 0.25 + 0.15
    assert emu.state.velocity.yaw == 0.0
    assert core.stats["deadman_expiries"] == 1
    assert core.snapshot().control == "idle"


async def test_owner_closing_releases_at_once(core: GimbalCore, realtime_emulator: Emulator) -> None:
    s = core.attach("ws 1", "ws")
    await s.speed(pitch=20.0)
    await wait_for(lambda: realtime_emulator.state.speed_control)
    t0 = time.monotonic()
    await s.close()
    assert not realtime_emulator.state.speed_control  # release acknowledged before close() returned
    assert time.monotonic() - t0 < 0.2
    assert core.owner is None
    assert core.stats["deadman_expiries"] == 0
    with pytest.raises(Exception, match="closed"):
        await s.speed(pitch=1.0)


async def test_closing_a_surface_that_does_not_own_leaves_the_owner_alone(
    core: GimbalCore, realtime_emulator: Emulator
) -> None:
    a = core.attach("a", "test")
    b = core.attach("b", "test")
    await a.speed(yaw=10.0)
    await wait_for(lambda: realtime_emulator.state.speed_control)
    await b.close()
    await asyncio.sleep(0.05)
    assert core.owner is a and realtime_emulator.state.speed_control
    await a.stop()
    assert not realtime_emulator.state.speed_control


@pytest.mark.parametrize("how", ["exception", "cancel", "return"])
async def test_core_exit_with_a_speed_held_releases(gimbal: Gimbal, realtime_emulator: Emulator, how: str) -> None:
    emu = realtime_emulator
    started = asyncio.Event()

    async def body() -> None:
        async with GimbalCore(gimbal, CoreConfig(deadman_s=0.45)) as core:
            s = core.attach("script", "test")
            await s.speed(yaw=-25.0)
            await wait_for(lambda: emu.state.speed_control)
            started.set()
            if how == "exception":
                raise RuntimeError("boom")
            if how == "cancel":
                await asyncio.sleep(10)

    task = asyncio.create_task(body())
    await asyncio.wait_for(started.wait(), 2)
    if how == "cancel":
        task.cancel()
    if how == "exception":
        with pytest.raises(RuntimeError):
            await task
    elif how == "cancel":
        with pytest.raises(asyncio.CancelledError):
            await task
    else:
        await task
    # released by the core's exit, not by the deadman or the gimbal's fail-safe
    assert not emu.state.speed_control
    assert emu.state.velocity.yaw == 0.0


async def test_new_owner_supersedes_the_previous_owners_speed(core: GimbalCore, realtime_emulator: Emulator) -> None:
    emu = realtime_emulator
    a = core.attach("browser", "ws")
    b = core.attach("show controller", "osc")
    await a.speed(yaw=40.0)
    await wait_for(lambda: emu.state.velocity.yaw == 40.0)
    await b.speed(pitch=-10.0)
    await wait_for(lambda: emu.state.velocity.pitch == -10.0)
    assert emu.state.velocity.yaw == 0.0  # a's input is gone, not added to b's
    assert core.owner is b and core.snapshot().owner is not None
    assert core.snapshot().owner.name == "show controller"  # type: ignore[union-attr]
    # a move by a third surface ends b's speed (zero + release) before moving
    c = core.attach("dashboard", "http")
    await c.move(yaw=20.0, time=0.2)
    assert not emu.state.speed_control
    assert core.owner is c
    await wait_for(lambda: abs(emu.state.attitude.yaw - 20.0) < 0.5)
    assert core.stats["owner_changes"] == 2


async def test_owner_lock_refuses_other_surfaces_naming_the_owner(gimbal: Gimbal, realtime_emulator: Emulator) -> None:
    log = Log(realtime_emulator)
    async with GimbalCore(gimbal, CoreConfig(lock_owner_s=5.0)) as core:
        a = core.attach("operator", "http")
        b = core.attach("intruder", "ws")
        await a.move(yaw=10.0, time=0.1)
        moves = log.count("position_control")
        with pytest.raises(ControlDeniedError, match="operator") as e:
            await b.move(yaw=-90.0, time=0.1)
        assert e.value.owner.name == "operator" and 0 < e.value.retry_after <= 5.0
        with pytest.raises(ControlDeniedError):
            await b.speed(yaw=90.0)
        await asyncio.sleep(0.1)
        assert log.count("position_control") == moves and log.count("speed_control") == 0
        assert core.stats["denials"] == 2 and core.owner is a
        # camera and focus are not arbitrated
        await b.camera("shutter")
        assert core.owner is a


@pytest.mark.parametrize(
    ("call", "field", "allowed"),
    [
        (lambda s: s.move(yaw=181.0), "yaw", "-180..180"),
        (lambda s: s.move(pitch=150.0), "pitch", "-55..145"),
        (lambda s: s.move(roll=-31), "roll", "-30..30"),
        (lambda s: s.move(yaw=10.0, time=26), "time", "0..25.5"),
        (lambda s: s.move(yaw=float("nan")), "yaw", "degrees"),
        (lambda s: s.move(yaw=True), "yaw", "degrees"),
        (lambda s: s.move(), "axes", "at least one"),
        (lambda s: s.speed(yaw=361), "yaw", "-360..360"),
        (lambda s: s.speed(pitch="fast"), "pitch", "degrees/s"),
        (lambda s: s.focus(4096), "position", "0..4095"),
        (lambda s: s.focus(1.5), "position", "0..4095"),
        (lambda s: s.camera("explode"), "action", "shutter"),
        (lambda s: s.preset_goto("nope"), "name", "saved preset"),
        (lambda s: s.preset_save("../etc"), "name", "letters"),
    ],
)
async def test_bad_input_names_field_and_range_and_sends_nothing(
    core: GimbalCore, realtime_emulator: Emulator, call: object, field: str, allowed: str
) -> None:
    await wait_for(lambda: core.snapshot().limits is not None)  # limits narrow the ranges
    log = Log(realtime_emulator)
    s = core.attach("fuzzer", "test")
    assert callable(call)
    with pytest.raises(FieldRangeError) as e:
        await call(s)
    assert e.value.field == field
    assert allowed in e.value.allowed
    await asyncio.sleep(0.05)
    sent = [
        line
        for line in log.lines
        if any(w in line for w in ("position_control", "speed_control", "camera_control", "focus_set", "recenter"))
    ]
    assert sent == []
    assert core.owner is None and core.stats["rejected_input"] == 1


async def test_limits_narrow_the_allowed_range(core: GimbalCore, realtime_emulator: Emulator, gimbal: Gimbal) -> None:
    from djir import AngleLimits

    await gimbal.set_limits(AngleLimits(pitch_max=45, pitch_min=20, yaw_max=90, yaw_min=90, roll_max=10, roll_min=10))
    await gimbal.get_limits()
    s = core.attach("t", "test")
    with pytest.raises(FieldRangeError, match=r"-90\.\.90"):
        await s.move(yaw=100.0)
    with pytest.raises(FieldRangeError, match=r"-20\.\.45"):
        await s.move(pitch=50.0)
    await s.move(yaw=90.0, pitch=45.0, time=0.1)


async def test_moves_recenter_camera_focus_reach_the_gimbal(core: GimbalCore, realtime_emulator: Emulator) -> None:
    emu = realtime_emulator
    s = core.attach("t", "test")
    await s.move(yaw=30.0, pitch=-10.0, time=0.2)
    await wait_for(lambda: abs(emu.state.attitude.yaw - 30.0) < 0.2 and abs(emu.state.attitude.pitch + 10) < 0.2)
    await s.move_by(yaw=-10.0, time=0.1)
    await wait_for(lambda: abs(emu.state.attitude.yaw - 20.0) < 0.2)
    with pytest.raises(FieldRangeError, match="pitch"):
        await s.move_by(pitch=-50.0)  # -10 - 50 = -60 is beyond -55
    await s.recenter()
    await wait_for(lambda: abs(emu.state.attitude.yaw) < 0.2, 3.0)
    await s.camera("record_start")
    assert emu.state.recording
    assert core.snapshot().recording is True
    await s.camera("record_stop")
    await s.camera("shutter")
    assert not emu.state.recording and emu.state.photos == 1
    await s.focus(1234)
    await wait_for(lambda: emu.state.focus.position == 1234)
    await wait_for(lambda: core.snapshot().attitude is not None and abs(core.snapshot().attitude.yaw) < 0.2)  # type: ignore[union-attr]


async def test_presets_save_and_goto(core: GimbalCore, realtime_emulator: Emulator) -> None:
    s = core.attach("t", "test")
    await s.move(yaw=-45.0, pitch=15.0, time=0.1)
    await wait_for(lambda: abs(realtime_emulator.state.attitude.yaw + 45) < 0.1)
    await wait_for(lambda: core.snapshot().attitude is not None and abs(core.snapshot().attitude.yaw + 45) < 0.1)  # type: ignore[union-attr]
    pose = await s.preset_save("wide")
    assert pose == Pose(yaw=-45.0, pitch=15.0, roll=0.0)
    assert s.presets() == {"wide": pose}
    await s.recenter()
    await wait_for(lambda: abs(realtime_emulator.state.attitude.yaw) < 0.1, 3.0)
    await s.preset_goto("wide", time=0.2)
    await wait_for(lambda: abs(realtime_emulator.state.attitude.yaw + 45) < 0.1)
    assert await s.preset_delete("wide") and s.presets() == {}


async def test_telemetry_rate_shape_and_drops(core: GimbalCore, realtime_emulator: Emulator) -> None:
    realtime_emulator.set_handle(yaw=12.5)
    sub = core.subscribe(10)
    got = []
    t0 = time.monotonic()
    async for t in sub:
        got.append(t)
        if len(got) == 6:
            break
    elapsed = time.monotonic() - t0
    sub.close()
    assert 0.35 < elapsed < 1.5  # first at once, then ~10 Hz (the poller runs at 20 Hz here)
    last = got[-1]
    assert last.connected and last.attitude is not None and last.attitude.yaw == pytest.approx(12.5)
    d = last.as_dict()
    assert set(d["attitude"]) == {"yaw", "roll", "pitch"}
    assert d["joint"]["yaw"] == pytest.approx(realtime_emulator.state.joint.yaw)
    assert d["timestamps"]["attitude"] == pytest.approx(time.time(), abs=1.0)
    assert [t.seq for t in got] == sorted(t.seq for t in got)
    # a reader that never reads keeps only queue_size snapshots and counts the rest
    slow = core.subscribe(20)
    await asyncio.sleep(0.6)
    assert slow.dropped > 0 and core.stats["telemetry_dropped"] >= slow.dropped
    assert len(slow._buf) == core.config.queue_size
    with pytest.raises(FieldRangeError, match="rate_hz"):
        core.subscribe(51)
    slow.close()


async def test_gimbal_gone_shows_disconnected_and_commands_raise(core: GimbalCore, realtime_emulator: Emulator) -> None:
    s = core.attach("t", "test")
    await wait_for(lambda: core.snapshot().connected and core.snapshot().attitude is not None)
    realtime_emulator.stop()
    await wait_for(lambda: not core.snapshot().connected, 3.0)
    snap = core.snapshot()
    assert snap.error is not None and "no reply" in snap.error
    with pytest.raises(CommandTimeoutError):
        await s.move(yaw=10.0)
    with pytest.raises(CommandTimeoutError):
        await s.speed(yaw=10.0)


async def test_open_sim_owns_and_closes_everything() -> None:
    async with GimbalCore.open(sim=True, config=CoreConfig(poll_hz=20)) as core:
        emu = core.emulator
        s = core.attach("t", "test")
        await s.speed(roll=5.0)
        await wait_for(lambda: emu.state.speed_control)
    assert not emu.state.speed_control and not emu.running
    assert core.gimbal.closed


async def test_sequence_runs_reports_and_is_stopped_by_another_surfaces_move(
    core: GimbalCore, realtime_emulator: Emulator
) -> None:
    from djir.motion import MotionFileError

    emu = realtime_emulator
    a = core.attach("show", "osc")
    b = core.attach("operator", "http")
    with pytest.raises(MotionFileError):
        await a.run_sequence({"keyframes": "no"})
    assert core.owner is None
    seq = {"keyframes": [{"t": 0, "yaw": 0}, {"t": 3, "yaw": 60}]}
    started = await a.run_sequence(seq)
    assert started["duration"] >= 3.0 and core.owner is a
    await wait_for(lambda: emu.state.attitude.yaw > 5, 3.0)
    status = core.sequence_status()
    assert status is not None and status["state"] == "running" and status["by"] == "show"
    assert core.snapshot().control == "sequence"
    await b.move(yaw=-20.0, time=0.2)  # another surface's motion stops the sequence first
    status = core.sequence_status()
    assert status is not None and status["state"] == "stopped"
    await wait_for(lambda: abs(emu.state.attitude.yaw + 20.0) < 0.2)
    assert not emu.state.speed_control and core.owner is b
    # a sequence from a surface that goes away (not HTTP) stops with it
    await a.run_sequence(seq)
    await wait_for(lambda: emu.state.speed_control, 3.0)
    await a.close()
    await wait_for(lambda: not emu.state.speed_control, 0.5)
    assert core.sequence_status()["state"] == "stopped"  # type: ignore[index]


async def test_a_move_overtaken_while_waiting_its_turn_is_refused_not_dropped(
    core: GimbalCore, realtime_emulator: Emulator
) -> None:
    a = core.attach("slow", "http")
    b = core.attach("fast", "http")
    async with core._lock:  # a command in flight: both moves must wait their turn
        ta = asyncio.create_task(a.move(yaw=-30.0, time=0.1))
        await asyncio.sleep(0.01)
        tb = asyncio.create_task(b.move(yaw=30.0, time=0.1))
        await asyncio.sleep(0.01)
    with pytest.raises(ControlDeniedError, match="not sent") as e:
        await ta
    assert e.value.superseded and e.value.owner.name == "fast"
    await tb
    await wait_for(lambda: abs(realtime_emulator.state.attitude.yaw - 30.0) < 0.2)
    assert core.stats["superseded"] == 1
