"""Poses and the angle helpers the motion layer shares."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import FieldRangeError

__all__ = ["Pose", "AXES", "wrap180", "check_angle"]

#: The axes a pose carries, in the order the motion layer reports them.
AXES = ("yaw", "pitch", "roll")


def wrap180(angle: float) -> float:
    """``angle`` in degrees wrapped into -180..180 (+180 stays +180)."""
    a = math.fmod(angle + 180.0, 360.0)
    if a < 0:
        a += 360.0
    a -= 180.0
    if a == -180.0 and angle > 0:
        return 180.0
    return a


def check_angle(name: str, value: object, *, lo: float = -3600.0, hi: float = 3600.0) -> float:
    """A finite number of degrees in ``lo..hi`` as a float, else :class:`FieldRangeError`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FieldRangeError(name, value, f"a finite number of degrees {lo:g}..{hi:g}")
    if not lo <= value <= hi:
        raise FieldRangeError(name, value, f"{lo:g}..{hi:g} degrees")
    return float(value)


@dataclass(frozen=True, slots=True)
class Pose:
    """A camera orientation in degrees; any axis may be None (not part of the pose).

    Yaw as written (a planned path may carry continuous yaw beyond ±180°: see
    :meth:`wrapped`); pitch and roll as the gimbal reports its attitude.
    """

    yaw: float | None = None
    pitch: float | None = None
    roll: float | None = None

    def __post_init__(self) -> None:
        for axis in AXES:
            v = getattr(self, axis)
            if v is not None:
                object.__setattr__(self, axis, check_angle(axis, v))
        if self.yaw is None and self.pitch is None and self.roll is None:
            raise FieldRangeError("pose", None, "at least one of yaw, pitch, roll")

    def axes(self) -> dict[str, float]:
        """The axes that are set, ``{"yaw": ..., ...}``."""
        return {a: v for a in AXES if (v := getattr(self, a)) is not None}

    def wrapped(self) -> Pose:
        """The same pose with yaw wrapped into -180..180."""
        return Pose(None if self.yaw is None else wrap180(self.yaw), self.pitch, self.roll)

    def to_dict(self) -> dict[str, float]:
        return self.axes()

    @classmethod
    def from_dict(cls, d: object, where: str = "pose") -> Pose:
        """From ``{"yaw": .., "pitch": .., "roll": ..}`` (any subset); unknown keys are an error."""
        if not isinstance(d, dict):
            raise FieldRangeError(where, d, "an object with yaw, pitch, roll in degrees")
        unknown = sorted(set(d) - set(AXES))
        if unknown:
            raise FieldRangeError(f"{where}.{unknown[0]}", d[unknown[0]], "only yaw, pitch, roll")
        return cls(**{a: check_angle(f"{where}.{a}", d[a]) for a in AXES if a in d and d[a] is not None})

    @classmethod
    def parse(cls, text: str, where: str = "pose") -> Pose:
        """From ``"yaw=30,pitch=-10"`` (the CLI form)."""
        values: dict[str, float] = {}
        for part in (p.strip() for p in text.split(",")):
            if not part:
                continue
            key, sep, val = part.partition("=")
            key = key.strip().lower()
            if not sep or key not in AXES:
                raise FieldRangeError(where, text, "axis=degrees pairs, e.g. yaw=30,pitch=-10")
            try:
                values[key] = float(val)
            except ValueError:
                raise FieldRangeError(f"{where}.{key}", val.strip(), "a number of degrees") from None
        if not values:
            raise FieldRangeError(where, text, "axis=degrees pairs, e.g. yaw=30,pitch=-10")
        return cls(**{a: check_angle(f"{where}.{a}", v) for a, v in values.items()})

    def __str__(self) -> str:
        return ", ".join(f"{a} {v:.1f}°" for a, v in self.axes().items())
