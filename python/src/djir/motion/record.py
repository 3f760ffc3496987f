"""Record the attitude (and optionally the focus motor) over time, as a sequence.

A recording is an ordinary sequence file (every sample a keyframe with ``"ease":
"spline"``, ``t`` from 0) with a ``"recorded"`` object, so ``djir run`` and
:func:`~djir.motion.execute` replay it with the same timing.
"""

from __future__ import annotations

import datetime
import math
from collections.abc import Awaitable, Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from ..errors import FieldRangeError
from .executor import LoopTime, Timebase
from .planner import DEFAULT_LIMITS, STEP_S, AxisLimits, MotionLimits, plan
from .pose import wrap180
from .sequence import Keyframe, Sequence

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["Recorder", "record", "RECORDING_MAX"]

#: Sampling rate bounds (Hz) and the longest recording (s).
MIN_RATE_HZ, MAX_RATE_HZ = 1.0, 100.0
MIN_DURATION_S, MAX_DURATION_S = 0.0, 86400.0  # more than the minimum, at most the maximum
#: The most a recording's own limits may allow (deg/s, deg/s²).
RECORDING_MAX = {"speed": 360.0, "accel": 3000.0}


class Recorder:
    """Collects samples; :meth:`sequence` turns them into a :class:`Sequence`."""

    def __init__(self, rate_hz: float = 20.0, *, focus: bool = False) -> None:
        if (
            isinstance(rate_hz, bool)
            or not isinstance(rate_hz, (int, float))
            or not MIN_RATE_HZ <= rate_hz <= MAX_RATE_HZ
        ):
            raise FieldRangeError("rate_hz", rate_hz, f"{MIN_RATE_HZ:g}..{MAX_RATE_HZ:g} Hz")
        self.rate_hz = float(rate_hz)
        self.focus = focus
        self.keyframes: list[Keyframe] = []
        self.started = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")

    async def sample(self, gimbal: Gimbal, t: float) -> Keyframe:
        """Read the attitude (and focus) now, as the keyframe at ``t`` seconds."""
        a = await gimbal.get_attitude()
        focus = float((await gimbal.get_focus_position()).position) if self.focus else None
        yaw = a.yaw
        if self.keyframes and self.keyframes[-1].yaw is not None:
            prev = self.keyframes[-1].yaw
            yaw = prev + wrap180(yaw - prev)  # continuous through ±180
        t = round(t, 4)
        if self.keyframes and t <= self.keyframes[-1].t:
            t = self.keyframes[-1].t + 1e-3
        kf = Keyframe(
            t, round(yaw, 3), round(a.pitch, 3), round(a.roll, 3), focus, "spline" if self.keyframes else "linear"
        )
        self.keyframes.append(kf)
        return kf

    def sequence(self, name: str | None = None) -> Sequence:
        """The recording as a sequence. Its ``limits`` admit the motion it captured (the
        gimbal made it; hand moves and reading steps of 0.1° can out-accelerate the
        defaults), at least the defaults and at most :data:`RECORDING_MAX`."""
        if not self.keyframes:
            raise FieldRangeError("recording", 0, "at least one sample")
        seq = Sequence(
            tuple(self.keyframes),
            name=name,
            yaw_wrap="continuous",
            recorded={"rate_hz": self.rate_hz, "started": self.started, "samples": len(self.keyframes)},
        )
        free = MotionLimits(*(AxisLimits(1e9, 1e9),) * 3)
        peaks = plan(seq, free).peaks
        limits: dict[str, dict[str, float]] = {}
        for axis, pk in peaks.items():
            base = DEFAULT_LIMITS[axis]
            speed = min(RECORDING_MAX["speed"], max(base.speed, math.ceil(pk["speed"] * 1.1)))
            accel = min(RECORDING_MAX["accel"], max(base.accel, math.ceil(pk["accel"] * 1.1 / STEP_S) * STEP_S))
            if speed != base.speed or accel != base.accel:
                limits[axis] = {"speed": float(speed), "accel": round(float(accel), 3)}
        return replace(seq, limits=limits)


async def record(
    gimbal: Gimbal,
    duration: float,
    *,
    rate_hz: float = 20.0,
    focus: bool = False,
    timebase: Timebase | None = None,
    on_sample: Callable[[Keyframe], Awaitable[None] | None] | None = None,
    before_sample: Callable[[float], Awaitable[None] | None] | None = None,
    recorder: Recorder | None = None,
) -> Sequence:
    """Record for ``duration`` seconds at ``rate_hz``. ``before_sample(t)`` runs before each
    sample (a test or benchmark moves the gimbal there); ``recorder`` lets an interrupted
    caller keep what was recorded so far."""
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or not 0 < duration <= MAX_DURATION_S:
        raise FieldRangeError("duration", duration, f"0 < seconds <= {MAX_DURATION_S:g}")
    rec = recorder or Recorder(rate_hz, focus=focus)
    tb = timebase or LoopTime()
    period = 1.0 / rec.rate_hz
    n = math.floor(duration * rec.rate_hz + 1e-9)
    t0 = tb.now()
    for k in range(n + 1):
        await tb.sleep_until(t0 + k * period)
        if before_sample is not None:
            r = before_sample(k * period)
            if r is not None:
                await r
        kf = await rec.sample(gimbal, k * period)
        if on_sample is not None:
            r2 = on_sample(kf)
            if r2 is not None:
                await r2
    return rec.sequence()


def recording_info(seq: Sequence) -> dict[str, Any]:
    return dict(seq.recorded or {})
