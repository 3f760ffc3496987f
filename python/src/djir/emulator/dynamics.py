"""Speed-control dynamics (ours): finite acceleration and a response lag.

A real gimbal does not reach a commanded speed at once: its controller takes a few tens
of milliseconds to react, and the motors accelerate at a finite rate. With
``EmulatorConfig.accel_limit_dps2`` and ``response_lag_s`` set, speed control (0E/01) and
joystick input (0E/0A) drive the joints through this model instead of instantly:

- every speed command becomes the *target* speed ``response_lag_s`` after it arrives
  (a pure dead time), until its fail-safe deadline (plus the same lag), then 0;
- each axis's actual speed moves towards the target at ``accel_limit_dps2`` (a
  trapezoidal ramp; 0 means infinite acceleration).

Integration is exact (piecewise quadratic between target changes), so the result does not
depend on when :meth:`Dynamics.advance` is called. Position moves (0E/00, recenter) are not
affected: they stop any coasting and keep their linear profile.
"""

from __future__ import annotations

import math

__all__ = ["Dynamics"]

_AXES = ("yaw", "roll", "pitch")


class Dynamics:
    """Per-axis actual speed plus a history of commanded targets ``(start, deadline, speeds)``."""

    def __init__(self, accel: float, lag: float) -> None:
        self.accel = accel if accel > 0 else math.inf
        self.lag = lag
        self.speed = {a: 0.0 for a in _AXES}
        self._targets: list[tuple[float, float, dict[str, float]]] = []

    @property
    def enabled(self) -> bool:
        return math.isfinite(self.accel) or self.lag > 0

    def command(self, now: float, speeds: dict[str, float], deadline: float) -> None:
        """A speed command received at ``now``, valid until ``deadline``."""
        self._targets.append((now, deadline, dict(speeds)))

    def reset(self) -> None:
        """Stop at once (a position move took over, motors off)."""
        self.speed = {a: 0.0 for a in _AXES}
        self._targets.clear()

    def moving(self) -> bool:
        return any(self.speed.values()) or bool(self._targets)

    def _target(self, t: float) -> dict[str, float]:
        """The target in force at ``t`` (already lagged)."""
        cur: dict[str, float] = {a: 0.0 for a in _AXES}
        for start, deadline, speeds in self._targets:
            if start + self.lag <= t:
                cur = speeds if t < deadline + self.lag else {a: 0.0 for a in _AXES}
            else:
                break
        return cur

    def advance(self, joint: dict[str, float], t0: float, t1: float) -> None:
        """Integrate ``joint`` (in place) from ``t0`` to ``t1``."""
        if t1 <= t0:
            return
        cuts = {t1}
        for start, deadline, _ in self._targets:
            for c in (start + self.lag, deadline + self.lag):
                if t0 < c < t1:
                    cuts.add(c)
        t = t0
        for c in sorted(cuts):
            target = self._target(t)
            dt = c - t
            for a in _AXES:
                joint[a] += self._ramp(a, target[a], dt)
            t = c
        # forget targets that can no longer matter (keep the last one in force)
        keep = [x for x in self._targets if x[1] + self.lag > t1]
        if not keep and self._targets:
            keep = self._targets[-1:]
        self._targets = keep

    def _ramp(self, axis: str, target: float, dt: float) -> float:
        v0 = self.speed[axis]
        if v0 == target:
            return v0 * dt
        if not math.isfinite(self.accel):
            self.speed[axis] = target
            return target * dt
        tau = abs(target - v0) / self.accel
        sign = 1.0 if target > v0 else -1.0
        if dt <= tau:
            self.speed[axis] = v0 + sign * self.accel * dt
            return v0 * dt + 0.5 * sign * self.accel * dt * dt
        self.speed[axis] = target
        return v0 * tau + 0.5 * sign * self.accel * tau * tau + target * (dt - tau)

    def stop_axis(self, axis: str) -> None:
        """A joint hit its limit: its speed is gone."""
        self.speed[axis] = 0.0
