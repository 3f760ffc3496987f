"""Timelapse (motionlapse) and panoramas: move, settle, verify stillness, shutter.

Both are a list of shot poses run by :func:`shoot`: for each shot, a position move
(0E/00) to its pose, a settle time, then attitude polls (0E/02) until two readings in a
row are within ``tolerance`` of the pose and of each other (the gimbal is *still*), then
the shutter (0D/00), then a wait until the shot's interval has passed. ``start_at``
resumes from shot ``k`` after an interruption (shots before it are not taken again).
"""

from __future__ import annotations

import math
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..errors import FieldRangeError
from .executor import LoopTime, MotionAbortedError, Timebase, _axis_error, _pose_of
from .pose import AXES, Pose, wrap180

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["timelapse_poses", "panorama_poses", "shoot", "Shot", "ShotResult", "NotStillError"]


#: Bounds of the shot functions' arguments (the CLI takes its option ranges from here).
MIN_SHOTS, MAX_SHOTS = 2, 100_000
MIN_ROWS, MAX_ROWS = 1, 100
MIN_COLS, MAX_COLS = 1, 360
MIN_OVERLAP, MAX_OVERLAP = 0.0, 0.9
MIN_INTERVAL_S, MAX_INTERVAL_S = 0.0, 86400.0
MIN_SETTLE_S, MAX_SETTLE_S = 0.0, 60.0
MIN_TOLERANCE, MAX_TOLERANCE = 0.01, 10.0
MIN_MOVE_SPEED, MAX_MOVE_SPEED = 0.5, 180.0


class NotStillError(MotionAbortedError):
    """The gimbal did not come to rest at a shot's pose within the settle timeout."""


@dataclass(frozen=True, slots=True)
class Shot:
    """A shot taken: ``index``, its planned ``pose``, the ``attitude`` read just before
    the shutter, and ``t`` (seconds since the start)."""

    index: int
    pose: Pose
    attitude: dict[str, float]
    t: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "shot": self.index,
            "t": round(self.t, 3),
            "pose": self.pose.to_dict(),
            "attitude": {k: round(v, 2) for k, v in self.attitude.items()},
        }


@dataclass
class ShotResult:
    shots: list[Shot] = field(default_factory=list)
    #: The shot to resume from if interrupted now (= the count when complete).
    next_shot: int = 0
    total: int = 0


def _check_count(name: str, value: object, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise FieldRangeError(name, value, f"an integer {lo}..{hi}")
    return value


def timelapse_poses(positions: list[Pose], shots: int) -> list[Pose]:
    """``shots`` poses from the first position to the last, through the others, with the
    same number of steps on every leg (the first and last shots exactly at the ends).
    Each position must give the same axes."""
    _check_count("shots", shots, MIN_SHOTS, MAX_SHOTS)
    if len(positions) < 2:
        raise FieldRangeError("positions", len(positions), "at least 2 positions (start and end)")
    axes = set(positions[0].axes())
    for i, p in enumerate(positions):
        if set(p.axes()) != axes:
            raise FieldRangeError(f"positions[{i}]", str(p), f"the same axes as the first ({', '.join(sorted(axes))})")
    legs = len(positions) - 1
    # continuous yaw: each leg the shortest way round
    unwrapped: list[dict[str, float]] = []
    for p in positions:
        d = p.axes()
        if unwrapped and "yaw" in d:
            d["yaw"] = unwrapped[-1]["yaw"] + wrap180(d["yaw"] - unwrapped[-1]["yaw"])
        unwrapped.append(d)
    out = []
    for k in range(shots):
        f = k * legs / (shots - 1)
        leg = min(int(f), legs - 1)
        u = f - leg
        a, b = unwrapped[leg], unwrapped[leg + 1]
        out.append(Pose(**{ax: a[ax] + (b[ax] - a[ax]) * u for ax in a}))
    return out


def panorama_poses(
    rows: int,
    cols: int,
    fov_h: float,
    fov_v: float,
    overlap: float = 0.3,
    center: Pose | None = None,
) -> list[Pose]:
    """A ``rows`` x ``cols`` grid around ``center`` (default yaw 0, pitch 0), stepping
    ``fov * (1 - overlap)`` degrees, top row first, serpentine (left to right, then right
    to left, ...), so consecutive shots are always neighbours."""
    _check_count("rows", rows, MIN_ROWS, MAX_ROWS)
    _check_count("cols", cols, MIN_COLS, MAX_COLS)
    for name, v, hi in (("fov_h", fov_h, 180.0), ("fov_v", fov_v, 180.0)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= hi:
            raise FieldRangeError(name, v, f"0 < degrees <= {hi:g}")
    if isinstance(overlap, bool) or not isinstance(overlap, (int, float)) or not MIN_OVERLAP <= overlap <= MAX_OVERLAP:
        raise FieldRangeError("overlap", overlap, f"a fraction {MIN_OVERLAP:g}..{MAX_OVERLAP:g}")
    cy = center.yaw if center is not None and center.yaw is not None else 0.0
    cp = center.pitch if center is not None and center.pitch is not None else 0.0
    sy = fov_h * (1 - overlap)
    sp = fov_v * (1 - overlap)
    out = []
    for r in range(rows):
        pitch = cp + ((rows - 1) / 2 - r) * sp
        cols_order = range(cols) if r % 2 == 0 else range(cols - 1, -1, -1)
        for c in cols_order:
            yaw = cy + (c - (cols - 1) / 2) * sy
            out.append(Pose(yaw=yaw, pitch=pitch))
    return out


def panorama_size(span: float, fov: float, overlap: float) -> int:
    """How many shots cover ``span`` degrees with ``fov`` and ``overlap``."""
    if span <= fov:
        return 1
    return math.ceil((span - fov) / (fov * (1 - overlap))) + 1


ShotCallback = Callable[[Shot], "Awaitable[None] | None"]


async def shoot(
    gimbal: Gimbal,
    poses: list[Pose],
    *,
    interval: float = 0.0,
    settle: float = 0.5,
    tolerance: float = 0.1,
    settle_timeout: float = 5.0,
    speed: float = 30.0,
    start_at: int = 0,
    timebase: Timebase | None = None,
    on_shot: ShotCallback | None = None,
    camera: bool = True,
    result: ShotResult | None = None,
) -> ShotResult:
    """Take one shot at each of ``poses`` (from index ``start_at``); see the module
    docstring. ``interval`` is the time from one shot's start to the next; ``speed``
    (deg/s) sets each move's duration. Raises :class:`NotStillError` if the gimbal is not
    still at a pose within ``settle_timeout`` after the settle time (no shutter sent).
    ``result`` (optional) is filled as shots are taken, so a caller that is interrupted
    knows ``next_shot``."""
    if not poses:
        raise FieldRangeError("poses", 0, "at least one pose")
    _check_count("start_at", start_at, 0, len(poses) - 1)
    for name, v, lo, hi in (
        ("interval", interval, MIN_INTERVAL_S, MAX_INTERVAL_S),
        ("settle", settle, MIN_SETTLE_S, MAX_SETTLE_S),
        ("tolerance", tolerance, MIN_TOLERANCE, MAX_TOLERANCE),
        ("settle_timeout", settle_timeout, 0.05, 600.0),
        ("speed", speed, MIN_MOVE_SPEED, MAX_MOVE_SPEED),
    ):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
            raise FieldRangeError(name, v, f"{lo:g}..{hi:g}")
    tb = timebase or LoopTime()
    res = result if result is not None else ShotResult()
    res.total = len(poses)
    res.next_shot = start_at
    t_start = tb.now()
    poll = 0.05
    for k in range(start_at, len(poses)):
        pose = poses[k]
        shot_start = tb.now()
        att = _pose_of(await gimbal.get_attitude())
        dist = max(abs(_axis_error(a, v, att[a])) for a, v in pose.axes().items())
        if dist > tolerance / 2:
            move = min(25.5, max(0.1, math.ceil(dist / speed * 10) / 10))
            yaw = None if pose.yaw is None else wrap180(pose.yaw)
            await gimbal.move_to(yaw, pose.roll, pose.pitch, duration=move)
            await tb.sleep_until(tb.now() + move)
        await tb.sleep_until(tb.now() + settle)
        deadline = tb.now() + settle_timeout
        prev: dict[str, float] | None = None
        while True:
            att = _pose_of(await gimbal.get_attitude())
            off = max(abs(_axis_error(a, v, att[a])) for a, v in pose.axes().items())
            still = prev is not None and max(abs(_axis_error(a, att[a], prev[a])) for a in AXES) <= tolerance / 2
            if off <= tolerance and still:
                break
            if tb.now() >= deadline:
                raise NotStillError(
                    f"shot {k}: the gimbal is not still within {tolerance:g}° of {pose} "
                    f"{settle_timeout:g} s after settling (off by {off:.2f}°); no shutter sent. "
                    f"Resume with start_at={k}"
                )
            prev = att
            await tb.sleep_until(tb.now() + poll)
        if camera:
            await gimbal.shutter()
        shot = Shot(k, pose, att, tb.now() - t_start)
        res.shots.append(shot)
        res.next_shot = k + 1
        if on_shot is not None:
            r = on_shot(shot)
            if r is not None:
                await r
        if k + 1 < len(poses):
            await tb.sleep_until(max(tb.now(), shot_start + interval))
    return res
