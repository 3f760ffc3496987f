"""The executor end to end against the emulator (dynamics on, virtual clock): it follows
the path, hits the keyframes, crosses ±180° of yaw, sends the camera actions, and releases
control on every exit path."""

from __future__ import annotations

import asyncio
import math
from typing import Any

import pytest

from djir import Gimbal
from djir.emulator import Emulator, VirtualClock
from djir.errors import GimbalRejectedError
from djir.motion import (
    MotionLimits,
    PlanLimitError,
    Progress,
    Sequence,
    VirtualTime,
    execute,
    plan,
    wrap180,
)

from .conftest import LAG


class Tracker:
    """Samples the emulator's true attitude at every substep against the plan."""

    def __init__(self, emu: Emulator, clock: VirtualClock) -> None:
        self.emu = emu
        self.clock = clock
        self.t0: float | None = None
        self.samples: list[tuple[float, Any]] = []

    def on_step(self, now: float) -> None:
        if self.t0 is not None:
            self.samples.append((now - self.t0, self.emu.state.attitude))

    def on_progress(self, ev: Progress) -> None:
        if ev.kind == "keyframe" and ev.keyframe == 0:
            self.t0 = self.clock.now()

    def errors(self, p: Any) -> list[float]:
        out = []
        for t, att in self.samples:
            if t > p.duration:
                continue
            pose = p.sample(t).pose.axes()
            out.append(max(abs(wrap180(pose[a] - getattr(att, a))) for a in pose))
        return out


SPLINE = {
    "keyframes": [
        {"t": 0, "yaw": 0, "pitch": 0},
        {"t": 1, "yaw": 20, "pitch": -10, "ease": "spline"},
        {"t": 2, "yaw": 45, "pitch": 5, "ease": "spline"},
        {"t": 3, "yaw": 10, "pitch": 0, "ease": "spline", "shutter": True},
    ]
}


async def test_follows_a_spline_and_releases(gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock) -> None:
    p = plan(Sequence.from_dict(SPLINE))
    tr = Tracker(emulator, virtual_clock)
    events: list[Progress] = []

    def on_progress(ev: Progress) -> None:
        events.append(ev)
        tr.on_progress(ev)

    tb = VirtualTime(virtual_clock, substep=0.005, on_step=tr.on_step)
    result = await execute(gimbal, p, timebase=tb, latency=LAG, on_progress=on_progress)
    errs = tr.errors(p)
    rms = math.sqrt(sum(e * e for e in errs) / len(errs))
    assert rms < 0.3 and max(errs) < 1.0, (rms, max(errs))
    assert result.end_error <= 0.1
    st = emulator.state
    assert st.motion == "idle" and not st.speed_control  # released
    assert st.attitude.yaw == pytest.approx(10.0, abs=0.1)
    assert st.photos == 1 and result.actions == [(pytest.approx(3.0, abs=0.03), "shutter")]
    kinds = [e.kind for e in events]
    assert kinds[0] == "start" and kinds[-1] == "done" and "settle" in kinds
    assert [e.keyframe for e in events if e.kind == "keyframe"] == [0, 1, 2, 3]
    for e in events:
        if e.kind == "keyframe":
            assert e.t == pytest.approx(p.keyframe_times[e.keyframe or 0], abs=0.021)


async def test_without_feed_forward_of_the_lag_it_is_worse(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock
) -> None:
    """The latency look-ahead matters against a lagging gimbal (a test that can fail)."""
    p = plan(Sequence.from_dict(SPLINE))
    out = []
    for latency in (LAG, 0.0):
        tr = Tracker(emulator, virtual_clock)
        tb = VirtualTime(virtual_clock, substep=0.005, on_step=tr.on_step)
        await execute(gimbal, p, timebase=tb, latency=latency, gain=1.0, on_progress=tr.on_progress)
        errs = tr.errors(p)
        out.append(math.sqrt(sum(e * e for e in errs) / len(errs)))
    assert out[0] < out[1] / 2, out


async def test_yaw_crosses_180(gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock) -> None:
    seq = Sequence.from_dict({"keyframes": [{"t": 0, "yaw": 165}, {"t": 2, "yaw": -165, "ease": "in-out"}]})
    p = plan(seq)
    tr = Tracker(emulator, virtual_clock)
    tb = VirtualTime(virtual_clock, substep=0.01, on_step=tr.on_step)
    await execute(gimbal, p, timebase=tb, latency=LAG, on_progress=tr.on_progress)
    assert max(tr.errors(p)) < 1.0
    yaws = [att.yaw for _, att in tr.samples]
    assert min(abs(y) for y in yaws) > 160  # it never swung back through 0
    assert emulator.state.attitude.yaw == pytest.approx(-165.0, abs=0.1)
    assert emulator.state.joint.yaw == pytest.approx(195.0, abs=0.1)  # the short way, continuous joint


async def _run_until(gimbal: Gimbal, clock: VirtualClock, p: Any, kind: str, keyframe: int) -> asyncio.Task[Any]:
    reached = asyncio.Event()

    def on_progress(ev: Progress) -> None:
        if ev.kind == kind and ev.keyframe == keyframe:
            reached.set()

    task = asyncio.ensure_future(execute(gimbal, p, timebase=VirtualTime(clock), on_progress=on_progress))
    while not reached.is_set():
        await asyncio.sleep(0)
        assert not task.done()
    return task


async def test_task_cancel_stops_and_releases(gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock) -> None:
    p = plan(Sequence.from_dict(SPLINE))
    task = await _run_until(gimbal, virtual_clock, p, "keyframe", 1)
    assert emulator.state.speed_control
    task.cancel()
    with pytest.raises(asyncio.CancelledError):
        await task
    st = emulator.state
    assert not st.speed_control and st.motion == "idle"
    assert st.attitude.yaw == pytest.approx(20.0, abs=1.5)  # stopped where it was, not at the end
    virtual_clock.advance(1.0)
    assert emulator.state.velocity.yaw == 0.0 and emulator.state.attitude.yaw < 25.0


async def test_exception_in_user_code_stops_and_releases(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock
) -> None:
    p = plan(Sequence.from_dict(SPLINE))

    def on_progress(ev: Progress) -> None:
        if ev.kind == "keyframe" and ev.keyframe == 1:
            raise ValueError("user code failed")

    with pytest.raises(ValueError, match="user code failed"):
        await execute(gimbal, p, timebase=VirtualTime(virtual_clock), on_progress=on_progress)
    assert not emulator.state.speed_control and emulator.state.motion == "idle"
    assert emulator.state.attitude.yaw < 25.0


async def test_iterating_and_breaking_out_releases(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock
) -> None:
    p = plan(Sequence.from_dict(SPLINE))
    seen = []
    async with execute(gimbal, p, timebase=VirtualTime(virtual_clock)) as run:
        async for ev in run:
            seen.append(ev.kind)
            if ev.kind == "keyframe" and ev.keyframe == 1:
                assert emulator.state.speed_control
                break
    assert not emulator.state.speed_control and "done" not in seen
    # to the end
    async with execute(gimbal, p, timebase=VirtualTime(virtual_clock)) as run:
        kinds = [ev.kind async for ev in run]
    assert kinds[-1] == "done" and run.result is not None and run.result.end_error <= 0.1
    with pytest.raises(RuntimeError, match="async with"):
        [ev async for ev in execute(gimbal, p)]  # type: ignore[attr-defined]


async def test_gimbal_angle_limits_refuse_before_anything_moves(gimbal: Gimbal, emulator: Emulator) -> None:
    from djir import AngleLimits

    await gimbal.set_limits(AngleLimits(pitch_max=30, pitch_min=55, yaw_max=179, yaw_min=179, roll_max=30, roll_min=30))
    seq = Sequence.from_dict({"keyframes": [{"t": 0, "pitch": 0}, {"t": 3, "pitch": 40, "ease": "in-out"}]})
    plan(seq)  # fine without the gimbal's limits
    before = emulator.stats.commands_handled
    limits = await MotionLimits.from_gimbal(gimbal)
    assert limits.pitch.hi == 30.0 and limits.pitch.lo == -55.0
    with pytest.raises(PlanLimitError) as ei:
        plan(seq, limits)
    assert (ei.value.keyframe, ei.value.axis, ei.value.quantity) == (1, "pitch", "angle")
    # only the three reads of from_gimbal reached the gimbal; nothing moved
    assert emulator.stats.commands_handled == before + 3
    assert emulator.state.motion == "idle" and emulator.state.attitude.pitch == 0.0


async def test_a_refusing_gimbal_ends_the_run_with_its_error(gimbal: Gimbal, virtual_clock: VirtualClock) -> None:
    await gimbal.set_motors_off(True)
    p = plan(Sequence.from_dict(SPLINE))
    with pytest.raises(GimbalRejectedError):
        await execute(gimbal, p, timebase=VirtualTime(virtual_clock), lead_in_speed=None)


async def test_bad_options_are_refused_before_anything_is_sent(gimbal: Gimbal, emulator: Emulator) -> None:
    from djir.errors import FieldRangeError

    p = plan(Sequence.from_dict(SPLINE))
    before = emulator.stats.commands_handled
    for kwargs in ({"rate_hz": 1000}, {"latency": -1}, {"gain": float("nan")}, {"lead_in_speed": 0}):
        with pytest.raises(FieldRangeError):
            execute(gimbal, p, **kwargs)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="Plan"):
        execute(gimbal, Sequence.from_dict(SPLINE))  # type: ignore[arg-type]
    assert emulator.stats.commands_handled == before


async def test_an_exception_inside_the_iterating_block_stops_and_releases(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock
) -> None:
    p = plan(Sequence.from_dict(SPLINE))
    with pytest.raises(KeyError, match="boom"):
        async with execute(gimbal, p, timebase=VirtualTime(virtual_clock)) as run:
            async for ev in run:
                if ev.kind == "keyframe" and ev.keyframe == 2:
                    assert emulator.state.speed_control
                    raise KeyError("boom")
    st = emulator.state
    assert not st.speed_control and st.motion == "idle" and st.photos == 0  # the end's shutter never came
