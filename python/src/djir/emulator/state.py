"""Snapshots of the virtual gimbal: what :attr:`Emulator.state` and :attr:`Emulator.stats` return.

Both are frozen copies taken under the emulator's lock, so a test can read them while the
emulator keeps running without seeing half an update. Angles are degrees, speeds degrees
per second, times seconds on the emulator's clock.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from types import MappingProxyType

from ..protocol.commands.gimbal import AutoTuneState, AutoTuneType, FocusCalibrationState, FollowMode, Orientation

__all__ = [
    "EmuAngles",
    "Limits",
    "EmuStiffness",
    "AutoTuneInfo",
    "FocusInfo",
    "EmulatorState",
    "EmulatorStats",
]


@dataclass(frozen=True)
class EmuAngles:
    """Three axis values (degrees, or degrees per second for speeds)."""

    yaw: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.yaw, self.roll, self.pitch)


@dataclass(frozen=True)
class Limits:
    """Angle limits as the protocol carries them: magnitudes in whole degrees.

    Joint pitch stays within ``-pitch_min..+pitch_max``, roll within ``-roll_min..+roll_max``,
    yaw within ``-yaw_min..+yaw_max`` unless both yaw limits are 179 (the maximum), which the
    emulator reads as "no pan limit" (continuous 360° pan, as on a real RS with the pan
    limit off; our assumption).
    """

    pitch_max: int = 145
    pitch_min: int = 55
    yaw_max: int = 179
    yaw_min: int = 179
    roll_max: int = 30
    roll_min: int = 30

    @property
    def yaw_unlimited(self) -> bool:
        return self.yaw_max >= 179 and self.yaw_min >= 179


@dataclass(frozen=True)
class EmuStiffness:
    """Motor stiffness 0..100 per axis."""

    pitch: int = 50
    roll: int = 50
    yaw: int = 50


@dataclass(frozen=True)
class AutoTuneInfo:
    status: AutoTuneState = AutoTuneState.NONE
    progress: int = 0
    tune_type: AutoTuneType = AutoTuneType.DEFAULT


@dataclass(frozen=True)
class FocusInfo:
    """Focus motor: ``position`` 0..4095, calibration state, and the manual end stops."""

    position: int = 0
    calibration: FocusCalibrationState = FocusCalibrationState.DONE
    calibrating: str | None = None  # "auto" or "manual" while calibration is running
    minimum: int | None = None
    maximum: int | None = None


@dataclass(frozen=True)
class EmulatorState:
    """The whole model at one instant (``time``, on the emulator's clock).

    ``attitude`` is the camera's orientation, ``joint`` the motor angles, ``handle`` the
    orientation of the handle the user holds; the model keeps ``attitude = joint + handle``
    per axis (yaw wrapped to ±180°; joint yaw is continuous and may pass ±180°).
    ``motion`` is ``"idle"``, ``"position"`` (a 0E/00, recenter or selfie move in
    progress, towards ``target``), ``"speed"`` (0E/01 speed control taken over) or
    ``"joystick"`` (0E/0A input); ``velocity`` is the current joint speed.
    """

    time: float
    attitude: EmuAngles
    joint: EmuAngles
    handle: EmuAngles
    motion: str
    target: EmuAngles | None
    velocity: EmuAngles
    speed_control: bool
    limits: Limits
    stiffness: EmuStiffness
    push_enabled: bool
    motors_on: bool
    orientation: Orientation
    follow_mode: FollowMode
    selfie: bool
    user_params: Mapping[int, bytes]
    autotune: AutoTuneInfo
    active_track: bool
    recording: bool
    photos: int
    center_focus: bool
    focus: FocusInfo
    dial: int
    camera_connected: bool
    host_device_id: int | None
    host_version: int | None

    @staticmethod
    def freeze_params(params: Mapping[int, bytes]) -> Mapping[int, bytes]:
        return MappingProxyType(dict(params))


@dataclass
class EmulatorStats:
    """Counters since the emulator was created; they only ever grow.

    Receiving: ``frames_received`` (CAN frames on 0x223), ``foreign_frames`` (other IDs,
    extended, remote), ``packets_received`` (valid packets), ``bad_crc`` (CRC16 or CRC32
    failures, dropped silently), ``bad_length``, ``skipped_bytes`` (noise between packets),
    ``encrypted_dropped``, ``replies_ignored`` (reply frames sent to the gimbal),
    ``unknown_commands``, ``parse_errors`` (answered 0x01), ``execution_failures``
    (answered 0x02), ``commands_handled`` (every decoded command, answered or not),
    ``no_reply`` (commands not answered: CmdType 0 or a command without a reply).
    Sending: ``replies_sent`` (reply packets put on the bus, duplicates included),
    ``pushes_sent`` (0E/08), ``autotune_pushes`` (0E/10), ``frames_sent`` (all CAN frames
    on 0x222), ``background_frames`` (0x426, 0x530), ``send_errors`` (the bus refused a
    frame). Faults: ``replies_dropped``, ``replies_corrupted``, ``replies_duplicated``,
    ``replies_delayed``, ``replies_reordered``.
    """

    frames_received: int = 0
    foreign_frames: int = 0
    packets_received: int = 0
    bad_crc: int = 0
    bad_length: int = 0
    skipped_bytes: int = 0
    encrypted_dropped: int = 0
    replies_ignored: int = 0
    unknown_commands: int = 0
    parse_errors: int = 0
    execution_failures: int = 0
    commands_handled: int = 0
    no_reply: int = 0
    replies_sent: int = 0
    pushes_sent: int = 0
    autotune_pushes: int = 0
    frames_sent: int = 0
    background_frames: int = 0
    send_errors: int = 0
    replies_dropped: int = 0
    replies_corrupted: int = 0
    replies_duplicated: int = 0
    replies_delayed: int = 0
    replies_reordered: int = 0

    def as_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}
