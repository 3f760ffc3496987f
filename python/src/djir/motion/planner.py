"""The planner: a checked sequence becomes per-axis paths, pure functions of time.

Each axis (yaw, pitch, roll, and the focus motor) is a *track*: the keyframes that give
it, as ``(t, value, ease)``. A segment runs from one key to the next and is a cubic in
``u = (t - t0) / (t1 - t0)``, chosen by the ease of the key it arrives at:

- ``linear``:  ``p(u) = a + d*u``                       (``d = b - a``)
- ``in-out``:  ``p(u) = a + 3d*u^2 - 2d*u^3``           (smoothstep: at rest at both ends)
- ``spline``:  cubic Hermite ``p(u) = a + m0*u + (3d - 2m0 - m1)*u^2 + (m0 + m1 - 2d)*u^3``
  with ``m0, m1`` the tangents at its keys times the segment's duration.

The tangent at key ``k`` (degrees/s): 0 at the first and the last key; between two spline
segments the slope of the parabola through keys ``k-1, k, k+1``
(``(s_in*dt_out + s_out*dt_in) / (dt_in + dt_out)``, ``s`` the segments' average slopes);
next to a linear segment that segment's slope; next to an in-out segment 0. So velocity is
continuous wherever a spline segment meets anything, and a spline through all keyframes is
C1. Before the first key the path holds the first value, after the last the last value.

Evaluation order is fixed (Horner: ``c0 + u*(c1 + u*(c2 + u*c3))``) and is the same in
libdjir (``djir_motion_sample``), so both give bit-identical doubles; ``vectors/motion.json``
checks it after rounding to integer millidegrees (half away from zero).

Limits: per-axis speed and acceleration (:class:`AxisLimits`), and an angle range. The
maxima of every segment are computed exactly (the velocity is a quadratic, the
acceleration linear in ``u``). A linear segment changes speed abruptly at its keys: that
speed step must not exceed what the axis reaches in :data:`STEP_S` at its acceleration
limit. :func:`plan` refuses a sequence that breaks a limit (:class:`PlanLimitError`
naming the keyframe and the axis), or with ``stretch=True`` lengthens the segments that do
until none does.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from ..errors import DjirError
from .pose import AXES, Pose, wrap180
from .sequence import Keyframe, Sequence

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = [
    "AxisLimits",
    "MotionLimits",
    "Track",
    "Plan",
    "PlanSample",
    "PlanLimitError",
    "plan",
    "EASE_CODES",
    "STEP_S",
    "segment_coefficients",
    "sample_track",
]

#: Ease codes, as libdjir numbers them (``DJIR_EASE_*``).
EASE_CODES = {"linear": 0, "in-out": 1, "spline": 2}
LINEAR, IN_OUT, SPLINE = 0, 1, 2
#: A speed step at a linear keyframe may be at most what the acceleration limit gives in this time.
STEP_S = 0.1


@dataclass(frozen=True, slots=True)
class AxisLimits:
    """One axis: ``speed`` (deg/s) and ``accel`` (deg/s²) maxima, and the angle range
    ``lo..hi`` in degrees (attitude; infinite when unknown or unlimited)."""

    speed: float
    accel: float
    lo: float = -math.inf
    hi: float = math.inf


#: Defaults (ours, conservative): what an RS 3/4 carries a mid-size camera at comfortably.
DEFAULT_LIMITS = {
    "yaw": AxisLimits(120.0, 240.0),
    "pitch": AxisLimits(120.0, 240.0),
    "roll": AxisLimits(60.0, 120.0),
}


@dataclass(frozen=True, slots=True)
class MotionLimits:
    """Limits for the three axes. :meth:`from_gimbal` adds the gimbal's angle limits."""

    yaw: AxisLimits = DEFAULT_LIMITS["yaw"]
    pitch: AxisLimits = DEFAULT_LIMITS["pitch"]
    roll: AxisLimits = DEFAULT_LIMITS["roll"]

    def axis(self, name: str) -> AxisLimits:
        lim: AxisLimits = getattr(self, name)
        return lim

    def override(self, overrides: dict[str, dict[str, float]]) -> MotionLimits:
        """With per-axis ``{"speed": .., "accel": ..}`` replaced (a sequence's ``limits``)."""
        out = self
        for axis, spec in overrides.items():
            out = replace(out, **{axis: replace(out.axis(axis), **spec)})
        return out

    @classmethod
    async def from_gimbal(cls, gimbal: Gimbal, base: MotionLimits | None = None) -> MotionLimits:
        """``base`` (default limits) with the angle ranges the gimbal reports (0E/04).

        The gimbal limits its *joints*; the planner works in attitude. The difference
        between attitude and joint angles now (how the handle is held) is assumed to stay
        as it is during the move. Yaw limits of 179/179 mean no pan limit.
        """
        base = base or cls()
        lim = await gimbal.get_limits()
        att = await gimbal.get_attitude()
        joint = await gimbal.get_joint_angles()
        off_p = att.pitch - joint.pitch
        off_r = att.roll - joint.roll
        off_y = wrap180(att.yaw - joint.yaw)
        yaw = base.yaw
        if not (lim.yaw_max >= 179 and lim.yaw_min >= 179):
            yaw = replace(yaw, lo=-lim.yaw_min + off_y, hi=lim.yaw_max + off_y)
        return cls(
            yaw=yaw,
            pitch=replace(base.pitch, lo=-lim.pitch_min + off_p, hi=lim.pitch_max + off_p),
            roll=replace(base.roll, lo=-lim.roll_min + off_r, hi=lim.roll_max + off_r),
        )


class PlanLimitError(DjirError, ValueError):
    """A sequence would break a limit: ``keyframe`` (index; the segment arriving at it),
    ``axis``, ``quantity`` (``speed``, ``accel``, ``step`` or ``angle``), ``value``,
    ``limit``, ``line`` (in the file, when known)."""

    def __init__(
        self, keyframe: int, axis: str, quantity: str, value: float, limit: float, line: int | None, detail: str
    ) -> None:
        self.keyframe = keyframe
        self.axis = axis
        self.quantity = quantity
        self.value = value
        self.limit = limit
        self.line = line
        where = f"keyframe {keyframe}" + (f" (line {line})" if line is not None else "")
        super().__init__(f"{where}, {axis}: {detail}")


# --- tracks and their maths (mirrored in c/src/djir_motion.c) ------------------------------


@dataclass(frozen=True)
class Track:
    """One axis: parallel tuples of key times, values and ease codes, and which keyframe
    of the sequence each key came from."""

    t: tuple[float, ...]
    v: tuple[float, ...]
    ease: tuple[int, ...]
    index: tuple[int, ...]

    def __len__(self) -> int:
        return len(self.t)


def _secant(tr: Track, i: int) -> float:
    return (tr.v[i] - tr.v[i - 1]) / (tr.t[i] - tr.t[i - 1])


def tangent(tr: Track, k: int) -> float:
    """The tangent (deg/s) at key ``k`` used by the spline segments next to it."""
    n = len(tr)
    if k <= 0 or k >= n - 1:
        return 0.0
    e_in, e_out = tr.ease[k], tr.ease[k + 1]
    if e_in == SPLINE and e_out == SPLINE:
        dt_in = tr.t[k] - tr.t[k - 1]
        dt_out = tr.t[k + 1] - tr.t[k]
        return (_secant(tr, k) * dt_out + _secant(tr, k + 1) * dt_in) / (dt_in + dt_out)
    if e_in == SPLINE:
        return _secant(tr, k + 1) if e_out == LINEAR else 0.0
    if e_out == SPLINE:
        return _secant(tr, k) if e_in == LINEAR else 0.0
    return 0.0


def segment_coefficients(tr: Track, i: int) -> tuple[float, float, float, float]:
    """``(c0, c1, c2, c3)`` of segment ``i`` (from key ``i-1`` to key ``i``), in ``u``."""
    a = tr.v[i - 1]
    d = tr.v[i] - a
    e = tr.ease[i]
    if e == IN_OUT:
        return (a, 0.0, 3.0 * d, -2.0 * d)
    if e == SPLINE:
        dt = tr.t[i] - tr.t[i - 1]
        m0 = tangent(tr, i - 1) * dt
        m1 = tangent(tr, i) * dt
        return (a, m0, 3.0 * d - 2.0 * m0 - m1, m0 + m1 - 2.0 * d)
    return (a, d, 0.0, 0.0)


def sample_track(tr: Track, t: float) -> tuple[float, float]:
    """Value and velocity (per second) of the track at ``t``."""
    n = len(tr)
    if n == 1 or t <= tr.t[0]:
        return (tr.v[0], 0.0)
    if t >= tr.t[n - 1]:
        return (tr.v[n - 1], 0.0)
    i = bisect.bisect_right(tr.t, t)  # tr.t[i-1] <= t < tr.t[i]
    c0, c1, c2, c3 = segment_coefficients(tr, i)
    dt = tr.t[i] - tr.t[i - 1]
    u = (t - tr.t[i - 1]) / dt
    p = c0 + u * (c1 + u * (c2 + u * c3))
    v = (c1 + u * (2.0 * c2 + u * (3.0 * c3))) / dt
    return (p, v)


def _segment_extremes(tr: Track, i: int) -> tuple[float, float, float, float]:
    """Max |velocity|, max |acceleration|, min and max value over segment ``i``."""
    c0, c1, c2, c3 = segment_coefficients(tr, i)
    dt = tr.t[i] - tr.t[i - 1]
    us = [0.0, 1.0]
    if c3 != 0.0:
        us.append(-c2 / (3.0 * c3))  # the velocity's vertex
        # where the velocity is zero: position extremes
        disc = (2 * c2) ** 2 - 4 * (3 * c3) * c1
        if disc >= 0:
            r = math.sqrt(disc)
            us += [(-2 * c2 + r) / (6 * c3), (-2 * c2 - r) / (6 * c3)]
    elif c2 != 0.0:
        us.append(-c1 / (2 * c2))
    us = [u for u in us if 0.0 <= u <= 1.0]
    vel = max(abs(c1 + u * (2 * c2 + u * 3 * c3)) for u in us) / dt
    acc = max(abs(2 * c2), abs(2 * c2 + 6 * c3)) / (dt * dt)
    pos = [c0 + u * (c1 + u * (c2 + u * c3)) for u in us]
    return vel, acc, min(pos), max(pos)


def _velocity_in(tr: Track, i: int) -> float:
    """Velocity at the end of segment ``i`` (arriving at key i)."""
    _, c1, c2, c3 = segment_coefficients(tr, i)
    return (c1 + 2 * c2 + 3 * c3) / (tr.t[i] - tr.t[i - 1])


def _velocity_out(tr: Track, k: int) -> float:
    """Velocity at the start of the segment leaving key k (0 after the last key)."""
    if k + 1 >= len(tr):
        return 0.0
    return segment_coefficients(tr, k + 1)[1] / (tr.t[k + 1] - tr.t[k])


# --- the plan ----------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class PlanSample:
    """The planned state at ``t``: ``pose`` (degrees; yaw continuous, may pass ±180°),
    ``velocity`` per axis (deg/s), ``focus`` (0..4095 or None)."""

    t: float
    pose: Pose | None
    velocity: dict[str, float]
    focus: float | None


@dataclass(frozen=True, slots=True)
class KeyEvent:
    """Camera actions due at keyframe ``index`` (time ``t``)."""

    t: float
    index: int
    shutter: bool
    record: str | None


@dataclass(frozen=True)
class Plan:
    """A sequence turned into tracks, checked against ``limits``. Pure: :meth:`sample`
    is a function of time only. ``stretched`` lists ``(keyframe, factor)`` for segments
    lengthened by ``stretch=True``."""

    sequence: Sequence
    tracks: dict[str, Track]
    focus: Track | None
    limits: MotionLimits
    events: tuple[KeyEvent, ...]
    stretched: tuple[tuple[int, float], ...] = ()
    peaks: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return self.sequence.duration

    @property
    def axes(self) -> tuple[str, ...]:
        return tuple(a for a in AXES if a in self.tracks)

    @property
    def keyframe_times(self) -> tuple[float, ...]:
        return tuple(k.t for k in self.sequence.keyframes)

    def sample(self, t: float) -> PlanSample:
        pose: dict[str, float] = {}
        vel: dict[str, float] = {}
        for axis, tr in self.tracks.items():
            pose[axis], vel[axis] = sample_track(tr, t)
        focus = None if self.focus is None else sample_track(self.focus, t)[0]
        return PlanSample(t, Pose(**pose) if pose else None, vel, focus)

    def start_pose(self) -> Pose | None:
        return self.sample(0.0).pose

    def end_pose(self) -> Pose | None:
        return self.sample(self.duration).pose

    def to_dict(self) -> dict[str, Any]:
        """A summary for ``djir run --dry-run --json``."""
        return {
            "duration": self.duration,
            "keyframes": len(self.sequence.keyframes),
            "axes": list(self.axes),
            "focus": self.focus is not None,
            "start": None if self.start_pose() is None else self.start_pose().to_dict(),  # type: ignore[union-attr]
            "end": None if self.end_pose() is None else self.end_pose().to_dict(),  # type: ignore[union-attr]
            "peaks": self.peaks,
            "events": [{"t": e.t, "keyframe": e.index, "shutter": e.shutter, "record": e.record} for e in self.events],
            "stretched": [{"keyframe": k, "factor": round(f, 4)} for k, f in self.stretched],
        }


def build_tracks(seq: Sequence) -> tuple[dict[str, Track], Track | None]:
    """Per-axis tracks of ``seq`` (yaw unwrapped the way ``seq.yaw_wrap`` says)."""
    tracks: dict[str, Track] = {}
    for axis in (*AXES, "focus"):
        ts: list[float] = []
        vs: list[float] = []
        es: list[int] = []
        idx: list[int] = []
        for i, k in enumerate(seq.keyframes):
            v = getattr(k, axis)
            if v is None:
                continue
            if axis == "yaw":
                if not vs:
                    v = wrap180(v) if seq.yaw_wrap == "shortest" else v
                elif seq.yaw_wrap == "shortest":
                    v = vs[-1] + wrap180(v - vs[-1])
            ts.append(k.t)
            vs.append(v)
            es.append(EASE_CODES[k.ease])
            idx.append(i)
        if ts:
            tracks[axis] = Track(tuple(ts), tuple(vs), tuple(es), tuple(idx))
    focus = tracks.pop("focus", None)
    return tracks, focus


def _violations(
    seq: Sequence, tracks: dict[str, Track], limits: MotionLimits
) -> tuple[list[tuple[int, float, PlanLimitError]], dict[str, dict[str, float]]]:
    """Every segment that breaks a limit, as (keyframe index, ratio, error); and the peaks."""
    out: list[tuple[int, float, PlanLimitError]] = []
    peaks: dict[str, dict[str, float]] = {}
    for axis, tr in tracks.items():
        lim = limits.axis(axis)
        pk = {"speed": 0.0, "accel": 0.0, "min": tr.v[0], "max": tr.v[0]}
        step_lim = lim.accel * STEP_S
        for i in range(1, len(tr)):
            vel, acc, lo, hi = _segment_extremes(tr, i)
            pk["speed"] = max(pk["speed"], vel)
            pk["accel"] = max(pk["accel"], acc)
            pk["min"] = min(pk["min"], lo)
            pk["max"] = max(pk["max"], hi)
            k = tr.index[i]
            line = seq.line_of(k)
            span = f"between t={tr.t[i - 1]:g} s and t={tr.t[i]:g} s"
            if vel > lim.speed * (1 + 1e-9):
                out.append(
                    (
                        k,
                        vel / lim.speed,
                        PlanLimitError(
                            k,
                            axis,
                            "speed",
                            vel,
                            lim.speed,
                            line,
                            f"speed {vel:.1f} °/s {span} exceeds the limit {lim.speed:g} °/s",
                        ),
                    )
                )
            if acc > lim.accel * (1 + 1e-9):
                out.append(
                    (
                        k,
                        math.sqrt(acc / lim.accel),
                        PlanLimitError(
                            k,
                            axis,
                            "accel",
                            acc,
                            lim.accel,
                            line,
                            f"acceleration {acc:.1f} °/s² {span} exceeds the limit {lim.accel:g} °/s²",
                        ),
                    )
                )
            ang = lo if lo < lim.lo else hi if hi > lim.hi else None
            if ang is not None:
                out.append(
                    (
                        k,
                        math.inf,
                        PlanLimitError(
                            k,
                            axis,
                            "angle",
                            ang,
                            lim.lo if ang < lim.lo else lim.hi,
                            line,
                            f"the path reaches {ang:.1f}° {span}, outside the gimbal's range {lim.lo:g}..{lim.hi:g}°",
                        ),
                    )
                )
            # speed steps at linear keys: entering segment i (at key i-1) and leaving it (at key i)
            if tr.ease[i] == LINEAR:
                for key in (i - 1, i):
                    v_before = 0.0 if key == 0 else _velocity_in(tr, key)
                    v_after = _velocity_out(tr, key)
                    step = abs(v_after - v_before)
                    if step > step_lim * (1 + 1e-9):
                        at = tr.index[key]
                        out.append(
                            (
                                k,
                                step / step_lim,
                                PlanLimitError(
                                    at,
                                    axis,
                                    "step",
                                    step,
                                    step_lim,
                                    seq.line_of(at),
                                    f"the speed jumps by {step:.1f} °/s at t={tr.t[key]:g} s (linear ease); "
                                    f"at most {step_lim:g} °/s (acceleration limit x {STEP_S:g} s): "
                                    "use in-out or spline, or slow the move",
                                ),
                            )
                        )
        peaks[axis] = {key: round(value, 3) for key, value in pk.items()}
    return out, peaks


def plan(seq: Sequence, limits: MotionLimits | None = None, *, stretch: bool = False) -> Plan:
    """Plan ``seq`` under ``limits`` (default :class:`MotionLimits`, overridden by the
    sequence's own ``limits``). Raises :class:`PlanLimitError` for the first keyframe (in
    time order) that breaks a limit, unless ``stretch``: then segments that break speed or
    acceleration limits are lengthened (later keyframes move later) until none does.
    Angle-range violations are never stretched away."""
    if not isinstance(seq, Sequence):
        raise TypeError("plan() takes a djir.motion.Sequence (Sequence.load / Sequence.from_dict)")
    lim = (limits or MotionLimits()).override(seq.limits)
    stretched: dict[int, float] = {}
    for _ in range(60):
        tracks, focus = build_tracks(seq)
        bad, peaks = _violations(seq, tracks, lim)
        if not bad:
            break
        bad.sort(key=lambda b: (b[2].keyframe, b[0]))
        fatal = [b for b in bad if b[2].quantity == "angle"]
        if fatal:
            raise fatal[0][2]
        if not stretch:
            prio = {"speed": 0, "accel": 1, "step": 2}
            raise min(bad, key=lambda b: (b[0], prio[b[2].quantity]))[2]
        factors: dict[int, float] = {}
        for k, ratio, _err in bad:
            factors[k] = max(factors.get(k, 1.0), ratio * 1.002)
        times = [kf.t for kf in seq.keyframes]
        new = [times[0]]
        for i in range(1, len(times)):
            f = factors.get(i, 1.0)
            new.append(new[-1] + (times[i] - times[i - 1]) * f)
            if f != 1.0:
                stretched[i] = stretched.get(i, 1.0) * f
        seq = seq.with_times(new)
    else:  # pragma: no cover - the factors converge in a few rounds
        raise bad[0][2]
    events = tuple(KeyEvent(k.t, i, k.shutter, k.record) for i, k in enumerate(seq.keyframes) if k.shutter or k.record)
    return Plan(seq, tracks, focus, lim, events, tuple(sorted(stretched.items())), peaks)


def keyframe_of(seq: Sequence, index: int) -> Keyframe:
    return seq.keyframes[index]
