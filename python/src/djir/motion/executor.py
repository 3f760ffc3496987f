"""The executor: follow a :class:`~djir.motion.planner.Plan` with a :class:`~djir.Gimbal`.

Control law (per control period ``1/rate_hz``, default 50 Hz): read the attitude (0E/02),
compare it with the plan *now*, and send one speed command (0E/01)::

    speed = (p(t + L + T) - p(t + L)) / T  +  gain * (p(t) - measured)

The first term is velocity feed-forward: the average planned speed over the period in
which the command will act, ``L`` (``latency``) after it is sent; the second corrects the
position error measured now (yaw error wrapped to ±180°, so paths across ±180° and
continuous yaw beyond it work). After the last keyframe the loop keeps correcting until
every axis is within ``settle_tolerance`` (or ``settle_timeout`` passes), then stops.

Safety: on every exit path (the end, an exception in the caller's ``on_progress`` or in
the loop, task cancellation, Ctrl-C and SIGTERM as the CLI turns them into cancellation)
zero speed and a release of control are sent, in a shielded task the client waits for
on close. A dead client raises its transport error; the gimbal's own 0.5 s fail-safe then
stops it.

Time comes from a :class:`Timebase`: :class:`LoopTime` (the event loop, real time) or
:class:`VirtualTime` (an emulator's :class:`~djir.emulator.VirtualClock`: each wait
advances the emulator, so a 20 s move runs in well under a second and every figure is
deterministic).
"""

from __future__ import annotations

import asyncio
import math
from collections.abc import AsyncIterator, Awaitable, Callable
from dataclasses import dataclass, field
from types import TracebackType
from typing import TYPE_CHECKING, Any, Protocol

from ..errors import DjirError, FieldRangeError
from .planner import Plan
from .pose import AXES, Pose, wrap180

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = [
    "Timebase",
    "LoopTime",
    "VirtualTime",
    "Progress",
    "ExecutionResult",
    "Execution",
    "execute",
    "release",
    "move_to_pose",
    "MotionAbortedError",
]

#: The gimbal takes speeds in 0.1 °/s steps up to ±360 °/s.
MAX_SPEED = 360.0


class MotionAbortedError(DjirError):
    """The gimbal could not follow (it stopped answering, or stayed too far off the path)."""


class Timebase(Protocol):
    """Where the executor gets time from."""

    def now(self) -> float: ...

    async def sleep_until(self, when: float) -> None: ...


class LoopTime:
    """Real time: the running event loop's clock."""

    def now(self) -> float:
        return asyncio.get_running_loop().time()

    async def sleep_until(self, when: float) -> None:
        delay = when - self.now()
        await asyncio.sleep(max(0.0, delay))


class VirtualTime:
    """An emulator's virtual clock: waiting advances it (and so the emulator).

    ``on_step(t)`` (optional) is called after each advance; ``substep`` splits long waits
    (a benchmark samples the emulator's true state there).
    """

    def __init__(self, clock: Any, *, substep: float | None = None, on_step: Callable[[float], None] | None = None):
        self.clock = clock
        self.substep = substep
        self.on_step = on_step

    def now(self) -> float:
        t: float = self.clock.now()
        return t

    async def sleep_until(self, when: float) -> None:
        now = self.now()
        if self.substep:
            while now + self.substep < when - 1e-12:
                now += self.substep
                self.clock.advance_to(now)
                if self.on_step is not None:
                    self.on_step(now)
        if when > self.now():
            self.clock.advance_to(when)
            if self.on_step is not None:
                self.on_step(when)
        await asyncio.sleep(0)  # let replies that arrived meanwhile be handled


@dataclass(frozen=True, slots=True)
class Progress:
    """One progress event.

    ``kind``: ``"start"``, ``"lead-in"`` (moving to the first pose), ``"tick"`` (every fifth
    control period, and every one after the end), ``"keyframe"`` (a keyframe's time passed; ``keyframe`` is its
    index), ``"action"`` (a camera action sent: ``action``), ``"settle"`` (after the last
    keyframe) or ``"done"``. ``t`` is seconds since the start of the plan, ``target`` and
    ``attitude`` the planned and measured poses, ``error`` the largest axis error (deg).
    """

    kind: str
    t: float
    duration: float
    target: Pose | None = None
    attitude: Pose | None = None
    error: float = 0.0
    keyframe: int | None = None
    action: str | None = None

    @property
    def fraction(self) -> float:
        return 1.0 if self.duration <= 0 else max(0.0, min(1.0, self.t / self.duration))

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"event": self.kind, "t": round(self.t, 3), "fraction": round(self.fraction, 4)}
        if self.target is not None:
            d["target"] = {k: round(v, 2) for k, v in self.target.axes().items()}
        if self.attitude is not None:
            d["attitude"] = {k: round(v, 2) for k, v in self.attitude.axes().items()}
            d["error"] = round(self.error, 3)
        if self.keyframe is not None:
            d["keyframe"] = self.keyframe
        if self.action is not None:
            d["action"] = self.action
        return d


@dataclass
class ExecutionResult:
    """What a run did: ``samples`` are ``(t, measured attitude)`` (yaw wrapped) at every
    control period; errors in degrees, times in seconds."""

    duration: float
    rms_error: float
    max_error: float
    end_error: float
    samples: list[tuple[float, dict[str, float]]] = field(default_factory=list)
    actions: list[tuple[float, str]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {
            "duration": round(self.duration, 3),
            "rms_error": round(self.rms_error, 3),
            "max_error": round(self.max_error, 3),
            "end_error": round(self.end_error, 3),
            "actions": [{"t": round(t, 3), "action": a} for t, a in self.actions],
        }


ProgressCallback = Callable[[Progress], "Awaitable[None] | None"]


async def release(gimbal: Gimbal) -> None:
    """Zero speed, then release speed control, in a task that survives the caller's
    cancellation (the client waits for it on close)."""
    task = asyncio.ensure_future(gimbal.release_speed_control())
    gimbal._background.add(task)
    task.add_done_callback(gimbal._background.discard)
    task.add_done_callback(lambda t: t.cancelled() or t.exception())
    await asyncio.shield(task)


def _axis_error(axis: str, target: float, measured: float) -> float:
    e = target - measured
    return wrap180(e) if axis == "yaw" else e


def _pose_of(a: Any) -> dict[str, float]:
    return {"yaw": a.yaw, "pitch": a.pitch, "roll": a.roll}


async def move_to_pose(
    gimbal: Gimbal,
    pose: Pose,
    *,
    speed: float = 30.0,
    timebase: Timebase | None = None,
    tolerance: float = 0.5,
    max_time: float = 25.5,
) -> float:
    """Position-control move (0E/00) to ``pose`` at about ``speed`` deg/s; waits until
    the attitude is within ``tolerance`` (or 1 s after the move's time). Returns the move time."""
    tb = timebase or LoopTime()
    att = _pose_of(await gimbal.get_attitude())
    dist = max((abs(_axis_error(a, v, att[a])) for a, v in pose.axes().items()), default=0.0)
    if dist <= tolerance:
        return 0.0
    duration = min(max_time, max(0.3, math.ceil(dist / speed * 10) / 10))
    yaw = None if pose.yaw is None else wrap180(pose.yaw)
    await gimbal.move_to(yaw, pose.roll, pose.pitch, duration=duration)
    start = tb.now()
    await tb.sleep_until(start + duration)
    deadline = tb.now() + 1.0
    while True:
        att = _pose_of(await gimbal.get_attitude())
        err = max(abs(_axis_error(a, v, att[a])) for a, v in pose.axes().items())
        if err <= tolerance or tb.now() >= deadline:
            return duration
        await tb.sleep_until(tb.now() + 0.05)


class Execution:
    """What :func:`execute` returns. ``await`` it (progress goes to ``on_progress``), or
    iterate its events inside ``async with``::

        result = await execute(g, p, on_progress=print)

        async with execute(g, p) as run:
            async for event in run:
                ...
        run.result

    Leaving the ``async with`` block on any path stops the motion and releases control.
    """

    def __init__(self, gimbal: Gimbal, plan: Plan, options: dict[str, Any], on_progress: ProgressCallback | None):
        self._gimbal = gimbal
        self._plan = plan
        self._opts = options
        self._on_progress = on_progress
        self._task: asyncio.Task[ExecutionResult] | None = None
        self._queue: asyncio.Queue[Progress | None] | None = None
        self.result: ExecutionResult | None = None

    def __await__(self) -> Any:
        return self._run_direct().__await__()

    async def _run_direct(self) -> ExecutionResult:
        self.result = await _run(self._gimbal, self._plan, self._on_progress, **self._opts)
        return self.result

    async def __aenter__(self) -> Execution:
        self._queue = asyncio.Queue()
        queue = self._queue
        user = self._on_progress

        async def emit(ev: Progress) -> None:
            if user is not None:
                res = user(ev)
                if res is not None:
                    await res
            queue.put_nowait(ev)

        async def body() -> ExecutionResult:
            try:
                return await _run(self._gimbal, self._plan, emit, **self._opts)
            finally:
                queue.put_nowait(None)

        self._task = asyncio.ensure_future(body())
        return self

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        task = self._task
        if task is None:
            return
        if not task.done():
            task.cancel()
        try:
            self.result = await asyncio.shield(task) if task.done() else await task
        except asyncio.CancelledError:
            if exc is None and not task.cancelled():
                raise
        except DjirError:
            if exc is None:
                raise

    def __aiter__(self) -> AsyncIterator[Progress]:
        if self._queue is None:
            raise RuntimeError("iterate an execution inside 'async with execute(...) as run'")
        return self._events()

    async def _events(self) -> AsyncIterator[Progress]:
        assert self._queue is not None and self._task is not None
        while True:
            ev = await self._queue.get()
            if ev is None:
                break
            yield ev
        if self._task.done() and not self._task.cancelled():
            self.result = self._task.result()  # raises the run's error


def execute(
    gimbal: Gimbal,
    plan: Plan,
    *,
    on_progress: ProgressCallback | None = None,
    timebase: Timebase | None = None,
    rate_hz: float = 50.0,
    latency: float = 0.0,
    gain: float = 4.0,
    lead_in_speed: float | None = 30.0,
    settle_tolerance: float = 0.1,
    settle_timeout: float = 1.0,
    max_error: float = 20.0,
    camera: bool = True,
) -> Execution:
    """Run ``plan`` on ``gimbal``; see :class:`Execution` for the two ways to use it.

    ``rate_hz`` control periods per second (10..100); ``latency`` how long the gimbal
    takes to act on a speed command (s, 0..0.5: the feed-forward looks that far ahead);
    ``gain`` position correction (1/s, 0..20); ``lead_in_speed`` (deg/s) the speed of the
    position move to the first pose, or None to start from where the gimbal is;
    ``settle_tolerance`` (deg) how close the end must be; ``max_error`` (deg) aborts with
    :class:`MotionAbortedError` if the gimbal falls that far behind; ``camera`` sends the
    keyframes' shutter and record actions (0D/00).
    """
    check_options(
        rate_hz=rate_hz,
        latency=latency,
        gain=gain,
        settle_tolerance=settle_tolerance,
        settle_timeout=settle_timeout,
        max_error=max_error,
        lead_in_speed=lead_in_speed,
    )
    if not isinstance(plan, Plan):
        raise TypeError("execute() takes a Plan: plan(Sequence.load(path))")
    opts = {
        "timebase": timebase,
        "rate_hz": float(rate_hz),
        "latency": float(latency),
        "gain": float(gain),
        "lead_in_speed": lead_in_speed,
        "settle_tolerance": float(settle_tolerance),
        "settle_timeout": float(settle_timeout),
        "max_error": float(max_error),
        "camera": camera,
    }
    return Execution(gimbal, plan, opts, on_progress)


#: Control rate bounds (Hz) and the latency look-ahead bounds (s) of :func:`execute`.
MIN_RATE_HZ, MAX_RATE_HZ = 10.0, 100.0
MIN_LATENCY_S, MAX_LATENCY_S = 0.0, 0.5

_RANGES = {
    "rate_hz": (MIN_RATE_HZ, MAX_RATE_HZ),
    "latency": (MIN_LATENCY_S, MAX_LATENCY_S),
    "gain": (0.0, 20.0),
    "settle_tolerance": (0.01, 10.0),
    "settle_timeout": (0.0, 60.0),
    "max_error": (0.5, 360.0),
    "lead_in_speed": (1.0, 180.0),
}


def check_options(**options: float | None) -> None:
    """Check :func:`execute` options by name; :class:`FieldRangeError` naming the first bad one."""
    for name, value in options.items():
        lo, hi = _RANGES[name]
        if name == "lead_in_speed" and value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
            raise FieldRangeError(name, value, f"{lo:g}..{hi:g}")


async def _camera(gimbal: Gimbal, action: str) -> None:
    if action == "shutter":
        await gimbal.shutter()
    elif action == "record start":
        await gimbal.start_recording()
    else:
        await gimbal.stop_recording()


async def _run(
    gimbal: Gimbal,
    plan: Plan,
    on_progress: ProgressCallback | None,
    *,
    timebase: Timebase | None,
    rate_hz: float,
    latency: float,
    gain: float,
    lead_in_speed: float | None,
    settle_tolerance: float,
    settle_timeout: float,
    max_error: float,
    camera: bool,
) -> ExecutionResult:
    tb = timebase or LoopTime()
    duration = plan.duration
    period = 1.0 / rate_hz
    axes = plan.axes

    async def emit(ev: Progress) -> None:
        if on_progress is not None:
            res = on_progress(ev)
            if res is not None:
                await res

    samples: list[tuple[float, dict[str, float]]] = []
    actions: list[tuple[float, str]] = []
    sq_sum = 0.0
    n_err = 0
    worst = 0.0
    end_error = 0.0
    t = 0.0
    ok = False
    try:
        await emit(Progress("start", 0.0, duration, plan.start_pose()))
        start_pose = plan.start_pose()
        if lead_in_speed is not None and start_pose is not None:
            await emit(Progress("lead-in", 0.0, duration, start_pose))
            await move_to_pose(gimbal, start_pose, speed=lead_in_speed, timebase=tb, tolerance=settle_tolerance)
        if plan.focus is not None:
            gimbal.set_focus_position(round(plan.sample(0.0).focus or 0.0))
        events = list(plan.events)
        keyframe_times = list(enumerate(plan.keyframe_times))
        t0 = tb.now()
        tick = 0
        settle_since: float | None = None
        while True:
            t = tb.now() - t0
            att = _pose_of(await gimbal.get_attitude())
            target = plan.sample(min(t, duration))
            tpose = target.pose.axes() if target.pose is not None else {}
            errs = {a: _axis_error(a, tpose[a], att[a]) for a in axes}
            err = max((abs(e) for e in errs.values()), default=0.0)
            samples.append((t, att))
            if t <= duration + 1e-9:
                sq_sum += sum(e * e for e in errs.values()) / max(1, len(errs))
                n_err += 1
                worst = max(worst, err)
            if err > max_error:
                raise MotionAbortedError(
                    f"the gimbal is {err:.1f}° off the planned path at t={t:.2f} s (max_error {max_error:g}°): "
                    "blocked, overloaded, or the limits are too high for it"
                )
            while keyframe_times and keyframe_times[0][1] <= t + 1e-9:
                idx, _kt = keyframe_times.pop(0)
                await emit(Progress("keyframe", t, duration, target.pose, Pose(**att), err, keyframe=idx))
            while events and events[0].t <= t + 1e-9:
                ev = events.pop(0)
                todo = (["shutter"] if ev.shutter else []) + ([f"record {ev.record}"] if ev.record else [])
                for action in todo:
                    if camera:
                        await _camera(gimbal, action)
                    actions.append((t, action))
                    await emit(Progress("action", t, duration, target.pose, Pose(**att), err, ev.index, action))
            if t >= duration:
                end_error = err
                if settle_since is None:
                    settle_since = t
                    await emit(Progress("settle", t, duration, target.pose, Pose(**att), err))
                if err <= settle_tolerance or t - settle_since >= settle_timeout:
                    break
                speeds = {a: gain * 2.0 * errs[a] for a in axes}
            else:
                ta = t + latency
                p0 = plan.sample(min(ta, duration)).pose
                p1 = plan.sample(min(ta + period, duration)).pose
                assert p0 is not None and p1 is not None
                a0, a1 = p0.axes(), p1.axes()
                speeds = {a: (a1[a] - a0[a]) / period + gain * errs[a] for a in axes}
            if not axes:
                speeds = {}
            cmd = {a: max(-MAX_SPEED, min(MAX_SPEED, speeds.get(a, 0.0))) for a in AXES}
            if axes:
                await gimbal.send_speed(yaw=cmd["yaw"], roll=cmd["roll"], pitch=cmd["pitch"])
            if plan.focus is not None and t < duration:
                f = plan.sample(min(t + latency, duration)).focus
                gimbal.set_focus_position(round(f or 0.0))
            if tick % 5 == 0 or t >= duration:
                await emit(Progress("tick", t, duration, target.pose, Pose(**att), err))
            tick += 1
            await tb.sleep_until(t0 + tick * period)
        ok = True
    finally:
        try:
            await release(gimbal)
        except DjirError:
            if ok:
                raise  # else the run's own error matters more
    rms = math.sqrt(sq_sum / n_err) if n_err else 0.0
    result = ExecutionResult(t, rms, worst, end_error, samples, actions)
    await emit(Progress("done", t, duration, plan.end_pose(), None, end_error))
    return result
