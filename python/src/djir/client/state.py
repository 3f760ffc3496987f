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
        if p.angles_valid:
            self.attitude = Sample(Angles(p.yaw, p.roll, p.pitch), now, "push")
            self.joint_angles = Sample(Angles(p.joint_yaw, p.joint_roll, p.joint_pitch), now, "push")
        if p.limits_valid:
            self.limits = Sample(
                AngleLimits(p.pitch_max, p.pitch_min, p.yaw_max, p.yaw_min, p.roll_max, p.roll_min), now, "push"
            )
        if p.stiffness_valid:
            self.stiffness = Sample(Stiffness(p.pitch_stiffness, p.roll_stiffness, p.yaw_stiffness), now, "push")
