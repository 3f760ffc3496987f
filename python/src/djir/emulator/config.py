"""Emulator settings: how the virtual gimbal answers, how fast it pushes, what it breaks.

Both classes are frozen dataclasses validated on construction (a bad value raises
:class:`~djir.errors.FieldRangeError`, a ``ValueError``), so a running emulator never
holds an impossible setting. Change settings with :func:`dataclasses.replace`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..angle_order import LegacyAngleOrder
from ..errors import FieldRangeError
from ..protocol.commands.gimbal import parse_version
from ..protocol.message import ReplyLayout

__all__ = ["EmulatorConfig", "Faults"]


def _fraction(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
        raise FieldRangeError(name, value, "a fraction 0.0..1.0")
    return float(value)


def _seconds(name: str, value: object, lo: float = 0.0, hi: float = 3600.0) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or not lo <= value <= hi
    ):
        raise FieldRangeError(name, value, f"{lo}..{hi} seconds")
    return float(value)


def _rate(name: str, value: object, hi: float) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or not 0.0 <= value <= hi
    ):
        raise FieldRangeError(name, value, f"0..{hi:g} Hz (0 = off)")
    return float(value)


def _int(name: str, value: object, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise FieldRangeError(name, value, f"integer {lo}..{hi}")
    return value


@dataclass(frozen=True)
class Faults:
    """Fault injection on the emulator's *replies* (pushes and background traffic are
    never faulted).

    Each field is the fraction (0..1) of replies it hits, drawn independently per reply
    from a ``random.Random(seed)``, so a run is reproducible: the same commands in the
    same order meet the same faults. A dropped reply is not sent at all; a corrupted one
    has one byte of its DATA or CRC32 flipped after framing (the receiver sees a CRC
    failure); a duplicated one is sent twice; a delayed one is sent ``delay_s`` later (on
    the emulator's clock, so a virtual clock must be advanced); a reordered one is held
    back and sent right after the next reply (or ``reorder_hold_s`` later if none comes).
    """

    drop: float = 0.0
    corrupt: float = 0.0
    duplicate: float = 0.0
    delay: float = 0.0
    reorder: float = 0.0
    delay_s: float = 0.05
    reorder_hold_s: float = 0.2
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("drop", "corrupt", "duplicate", "delay", "reorder"):
            object.__setattr__(self, name, _fraction(name, getattr(self, name)))
        object.__setattr__(self, "delay_s", _seconds("delay_s", self.delay_s, 0.0, 60.0))
        object.__setattr__(self, "reorder_hold_s", _seconds("reorder_hold_s", self.reorder_hold_s, 0.0, 60.0))
        object.__setattr__(self, "seed", _int("seed", self.seed, 0, 2**63 - 1))

    @property
    def any(self) -> bool:
        """Whether any fault is switched on."""
        return any((self.drop, self.corrupt, self.duplicate, self.delay, self.reorder))


@dataclass(frozen=True)
class EmulatorConfig:
    """How the virtual gimbal behaves. Every default is documented in ``docs/emulator.md``.

    ``layout``: reply layout, ``"latest"`` (CmdSet/CmdID before the body, firmware since
    protocol 2.2.0.5) or ``"legacy"`` (body only).
    ``push_rate_hz``: 0E/08 parameter pushes per second once enabled (RS 5 seen at ~1 Hz).
    ``speed_timeout_s``: the speed-control fail-safe (0.5 s in the document).
    ``joystick_full_scale_dps``: speed of a 0E/0A joystick axis at ±15000.
    ``dial_full_scale``: focus-motor steps per second of the dial at ±2048.
    ``recenter_time_s``: duration of recenter and selfie moves.
    ``autotune_duration_s`` / ``autotune_push_hz``: how long auto-tune runs and how often
    it pushes 0E/10 progress.
    ``focus_calibration_s``: duration of an automatic focus-motor calibration.
    ``focus_motor_type``: the motor-type byte of 0E/12 replies.
    ``sdk_version`` / ``remote_version``: 0E/09 answers for device IDs 1 and 2
    (``"AA.BB.CC.DD"`` or an int 0xAABBCCDD).
    ``noise_deg``: standard deviation of Gaussian noise added to *reported* angles.
    ``heartbeat_hz`` / ``focus_wheel_hz``: background traffic on 0x426 and 0x530 (0 = off;
    an RS 5 sends over 7000 frames/s on 0x426, a Focus Wheel about 400 Hz on 0x530).
    ``camera_connected``: with False, camera commands fail with return code 0x02.
    ``joint_yaw_reversed``: report joint yaw with the opposite sign (0E/02 joint and the
    push), as some models do: positive yaw speed then *decreases* the reported joint yaw.
    ``silent_autotune_track``: never answer 0E/0F (auto-tune start/stop) and 0E/11
    (ActiveTrack), as the document shows no reply frame for them (the commands still act;
    auto-tune still pushes its 0E/10 progress). Default False: answer them, as other
    commands.
    ``legacy_angle_order``: the order of the angles in *legacy-layout* 0E/02 replies,
    ``"yaw_roll_pitch"`` (the document) or ``"yaw_pitch_roll"`` (the quirk ArduPilot's driver
    reads from old firmware); the latest layout always uses the document's order.
    ``accel_limit_dps2`` / ``response_lag_s``: speed-control dynamics (ours, see
    :mod:`djir.emulator.dynamics`): the joints accelerate at most this fast (0 = at once)
    and obey a speed command this long after it arrives (0 = at once). Both 0 by default.
    ``faults``: see :class:`Faults`. ``seed`` drives the noise and background payloads.
    """

    layout: ReplyLayout | str = ReplyLayout.LATEST
    push_rate_hz: float = 1.0
    speed_timeout_s: float = 0.5
    joystick_full_scale_dps: float = 90.0
    dial_full_scale: float = 2048.0
    recenter_time_s: float = 1.0
    autotune_duration_s: float = 3.0
    autotune_push_hz: float = 5.0
    focus_calibration_s: float = 1.0
    focus_motor_type: int = 0
    sdk_version: int | str = "01.04.08.00"
    remote_version: int | str = "01.00.02.00"
    noise_deg: float = 0.0
    heartbeat_hz: float = 0.0
    focus_wheel_hz: float = 0.0
    camera_connected: bool = True
    joint_yaw_reversed: bool = False
    silent_autotune_track: bool = False
    legacy_angle_order: LegacyAngleOrder | str = LegacyAngleOrder.YAW_ROLL_PITCH
    accel_limit_dps2: float = 0.0
    response_lag_s: float = 0.0
    faults: Faults = field(default_factory=Faults)
    seed: int = 0

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "layout", ReplyLayout(self.layout))
        except ValueError:
            raise FieldRangeError("layout", self.layout, "latest or legacy") from None
        if isinstance(self.push_rate_hz, bool) or not isinstance(self.push_rate_hz, (int, float)):
            raise FieldRangeError("push_rate_hz", self.push_rate_hz, "0 < rate <= 1000 Hz")
        if not 0.0 < self.push_rate_hz <= 1000.0:
            raise FieldRangeError("push_rate_hz", self.push_rate_hz, "0 < rate <= 1000 Hz")
        object.__setattr__(self, "push_rate_hz", float(self.push_rate_hz))
        object.__setattr__(self, "speed_timeout_s", _seconds("speed_timeout_s", self.speed_timeout_s, 0.01, 60.0))
        for name, hi in (("joystick_full_scale_dps", 360.0), ("dial_full_scale", 100000.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 < value <= hi:
                raise FieldRangeError(name, value, f"0 < value <= {hi:g}")
            object.__setattr__(self, name, float(value))
        for name in ("recenter_time_s", "autotune_duration_s", "focus_calibration_s"):
            object.__setattr__(self, name, _seconds(name, getattr(self, name), 0.0, 600.0))
        object.__setattr__(self, "autotune_push_hz", _rate("autotune_push_hz", self.autotune_push_hz, 1000.0))
        if self.autotune_push_hz == 0.0:
            raise FieldRangeError("autotune_push_hz", 0.0, "0 < rate <= 1000 Hz")
        object.__setattr__(self, "focus_motor_type", _int("focus_motor_type", self.focus_motor_type, 0, 255))
        object.__setattr__(self, "sdk_version", parse_version("sdk_version", self.sdk_version))
        object.__setattr__(self, "remote_version", parse_version("remote_version", self.remote_version))
        if (
            isinstance(self.noise_deg, bool)
            or not isinstance(self.noise_deg, (int, float))
            or not 0.0 <= self.noise_deg <= 10.0
        ):
            raise FieldRangeError("noise_deg", self.noise_deg, "0..10 degrees")
        object.__setattr__(self, "noise_deg", float(self.noise_deg))
        object.__setattr__(self, "heartbeat_hz", _rate("heartbeat_hz", self.heartbeat_hz, 20000.0))
        object.__setattr__(self, "focus_wheel_hz", _rate("focus_wheel_hz", self.focus_wheel_hz, 20000.0))
        object.__setattr__(
            self, "legacy_angle_order", LegacyAngleOrder.coerce("legacy_angle_order", self.legacy_angle_order)
        )
        for name in ("camera_connected", "joint_yaw_reversed", "silent_autotune_track"):
            if not isinstance(getattr(self, name), bool):
                raise FieldRangeError(name, getattr(self, name), "true or false")
        acc = self.accel_limit_dps2
        if isinstance(acc, bool) or not isinstance(acc, (int, float)) or not math.isfinite(acc) or not 0 <= acc <= 1e6:
            raise FieldRangeError("accel_limit_dps2", acc, "0..1000000 deg/s² (0 = infinite)")
        object.__setattr__(self, "accel_limit_dps2", float(acc))
        object.__setattr__(self, "response_lag_s", _seconds("response_lag_s", self.response_lag_s, 0.0, 1.0))
        if not isinstance(self.faults, Faults):
            raise FieldRangeError("faults", self.faults, "a Faults instance")
        object.__setattr__(self, "seed", _int("seed", self.seed, 0, 2**63 - 1))
