"""What the client's methods return: small frozen dataclasses in real units."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Generic, Literal, TypeVar

from ..protocol.commands import (
    AutoTuneState,
    FocusCalibrationState,
    FocusResult,
    RecordingState,
    format_version,
)
from ..protocol.commands._base import check_int

__all__ = [
    "Angles",
    "AngleLimits",
    "Stiffness",
    "Version",
    "CameraStatus",
    "FocusPosition",
    "FocusCalibrationResult",
    "AutoTuneProgress",
    "Sample",
    "Source",
]

T = TypeVar("T")
V = TypeVar("V")

#: The largest angle limit the protocol carries (0E/03), degrees.
LIMIT_MAX_DEG = 179
#: The largest motor stiffness (0E/05).
STIFFNESS_MAX = 100


def from_gimbal(cls: type[V], **values: object) -> V:
    """Build a result from values the gimbal reported, without re-validating them: a read
    must show what the gimbal says, even outside what may be written back."""
    obj = object.__new__(cls)
    for name, value in values.items():
        object.__setattr__(obj, name, value)
    return obj


#: Where a state value came from: a 0E/08 push, or a reply to a request (``poll``).
Source = Literal["push", "poll"]


@dataclass(frozen=True, slots=True)
class Angles:
    """Yaw, roll, pitch in degrees (attitude, or joint angles: see where it came from)."""

    yaw: float
    roll: float
    pitch: float


@dataclass(frozen=True, slots=True)
class AngleLimits:
    """Angle limits: magnitudes in whole degrees, as the gimbal stores them.

    v2.5 firmware accepts pitch_max 0..145, pitch_min 0..55, yaw 0..179, roll 0..30; the
    protocol carries 0..179. ``AngleLimits(...)`` validates the protocol range on
    construction (:class:`~djir.errors.FieldRangeError` naming the field); the gimbal refuses
    what its model cannot do (:class:`~djir.errors.GimbalRejectedError`). Values read from
    the gimbal are kept as it reports them.
    """

    pitch_max: int
    pitch_min: int
    yaw_max: int
    yaw_min: int
    roll_max: int
    roll_min: int

    def __post_init__(self) -> None:
        for name in ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min"):
            object.__setattr__(self, name, check_int(name, getattr(self, name), 0, LIMIT_MAX_DEG, " degrees"))


@dataclass(frozen=True, slots=True)
class Stiffness:
    """Motor stiffness per axis, 0..100, validated on construction
    (:class:`~djir.errors.FieldRangeError`); values read from the gimbal are kept as it
    reports them."""

    pitch: int
    roll: int
    yaw: int

    def __post_init__(self) -> None:
        for name in ("pitch", "roll", "yaw"):
            object.__setattr__(self, name, check_int(name, getattr(self, name), 0, STIFFNESS_MAX))


@dataclass(frozen=True, slots=True)
class Version:
    """A module's version: ``device_id`` and the 0xAABBCCDD number (``str()`` gives AA.BB.CC.DD)."""

    device_id: int
    version: int

    def __str__(self) -> str:
        return format_version(self.version)


@dataclass(frozen=True, slots=True)
class CameraStatus:
    """The camera's recording state (0D/01)."""

    state: RecordingState

    @property
    def recording(self) -> bool:
        return self.state == RecordingState.RECORDING


@dataclass(frozen=True, slots=True)
class FocusPosition:
    """The focus motor's position 0..4095 and its calibration state (0E/12 sub 0x15)."""

    position: int
    calibration: FocusCalibrationState
    motor_type: int


@dataclass(frozen=True, slots=True)
class FocusCalibrationResult:
    """The answer to a focus calibration step (0E/12 sub 0x02)."""

    result: FocusResult
    motor_type: int

    @property
    def ok(self) -> bool:
        return self.result == FocusResult.OK


@dataclass(frozen=True, slots=True)
class AutoTuneProgress:
    """One auto-tune status push (0E/10): state, progress 0..100 % and the error code."""

    state: AutoTuneState
    progress: int
    error_code: int

    @property
    def finished(self) -> bool:
        return self.state in (AutoTuneState.DONE, AutoTuneState.ERROR)


@dataclass(frozen=True, slots=True)
class Sample(Generic[T]):
    """A state value with when (``time.monotonic()``) and how (push or poll) it was learnt."""

    value: T
    timestamp: float
    source: Source

    @property
    def age(self) -> float:
        """Seconds since the value arrived."""
        return time.monotonic() - self.timestamp
