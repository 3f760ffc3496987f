"""The latest known state of a gimbal, each value with its timestamp and source."""

from __future__ import annotations

from dataclasses import dataclass

from ..protocol.commands import ParameterPush
from .results import AngleLimits, Angles, AutoTuneProgress, Sample, Stiffness

__all__ = ["GimbalState"]


@dataclass
class GimbalState:
    """Latest values, None until first learnt. Pushes (0E/08) update every field their
    valid flags cover; polls (``get_attitude`` ...) update the field they read."""

    attitude: Sample[Angles] | None = None
    joint_angles: Sample[Angles] | None = None
    limits: Sample[AngleLimits] | None = None
    stiffness: Sample[Stiffness] | None = None
    auto_tune: Sample[AutoTuneProgress] | None = None

    def _update_from_push(self, p: ParameterPush, now: float) -> None:
        # The push codec already validated every value: build without re-checking (this
        # runs for every push, up to hundreds per second).
        if p.angles_valid:
            self.attitude = Sample(Angles(p.yaw, p.roll, p.pitch), now, "push")
            self.joint_angles = Sample(Angles(p.joint_yaw, p.joint_roll, p.joint_pitch), now, "push")
        if p.limits_valid:
            limits = _new(AngleLimits)
            for name in _LIMIT_FIELDS:
                _set(limits, name, getattr(p, name))
            self.limits = Sample(limits, now, "push")
        if p.stiffness_valid:
            stiffness = _new(Stiffness)
            _set(stiffness, "pitch", p.pitch_stiffness)
            _set(stiffness, "roll", p.roll_stiffness)
            _set(stiffness, "yaw", p.yaw_stiffness)
            self.stiffness = Sample(stiffness, now, "push")


_new = object.__new__
_set = object.__setattr__
_LIMIT_FIELDS = ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")
