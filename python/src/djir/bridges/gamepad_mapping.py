"""Gamepad mapping: evdev events -> gimbal speeds and actions. Pure: no device, no gimbal.

:class:`GamepadMapper` takes events (anything with evdev's ``type``, ``code``, ``value``:
``evdev.InputEvent`` or ``evdev.events`` objects) and keeps the stick state; it returns the
actions they cause. Sticks -> yaw/pitch/roll speed with a deadzone and an expo curve::

    x  = (raw - centre) / half-range, clipped to -1..1       (range from the device's absinfo)
    x' = 0                              if |x| < deadzone
         sign(x) * (|x| - dz) / (1 - dz)  otherwise           (no jump at the deadzone edge)
    y  = (1 - expo) * x' + expo * x'^3                        (expo 0 = linear, 1 = cubic)
    speed = y * max_speed[axis]  deg/s, rounded to 0.1 deg/s

Buttons fire on press (value 1); analog triggers fire once when they cross half travel.
Actions: ``recenter``, ``stop``, ``shutter``, ``record_start``, ``record_stop``,
``preset:NAME`` (go to preset NAME), ``save:NAME`` (save the current attitude as NAME).

The mapping is JSON (``djir gamepad --mapping FILE``); every key is optional and defaults to
:data:`DEFAULT_MAPPING` (common Xbox/PlayStation pads under Linux's xpad/hid drivers)::

    {"axes": {"yaw": {"code": "ABS_X"}, "pitch": {"code": "ABS_Y", "invert": true},
              "roll": null},
     "max_speed": {"yaw": 90, "pitch": 60, "roll": 30},
     "deadzone": 0.1, "expo": 0.5,
     "buttons": {"BTN_SOUTH": "recenter", "BTN_EAST": "stop",
                 "BTN_TL": "preset:1", "BTN_TR": "preset:2", "BTN_TR2": "shutter"},
     "triggers": {"ABS_RZ": "shutter"}}
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

__all__ = [
    "EV_SYN",
    "EV_KEY",
    "EV_ABS",
    "ACTIONS",
    "DEFAULT_MAPPING",
    "AxisMap",
    "GamepadMapping",
    "MappingError",
    "AxisRange",
    "GamepadMapper",
    "Speed",
    "Action",
    "EventLike",
    "shape",
    "load_mapping",
]

# Linux input event types and codes (linux/input-event-codes.h), so the mapping works without
# evdev installed; evdev.ecodes has the same numbers.
EV_SYN, EV_KEY, EV_ABS = 0x00, 0x01, 0x03
CODES: dict[str, int] = {
    "ABS_X": 0x00,
    "ABS_Y": 0x01,
    "ABS_Z": 0x02,
    "ABS_RX": 0x03,
    "ABS_RY": 0x04,
    "ABS_RZ": 0x05,
    "ABS_HAT0X": 0x10,
    "ABS_HAT0Y": 0x11,
    "ABS_GAS": 0x09,
    "ABS_BRAKE": 0x0A,
    "BTN_SOUTH": 0x130,
    "BTN_EAST": 0x131,
    "BTN_C": 0x132,
    "BTN_NORTH": 0x133,
    "BTN_WEST": 0x134,
    "BTN_Z": 0x135,
    "BTN_TL": 0x136,
    "BTN_TR": 0x137,
    "BTN_TL2": 0x138,
    "BTN_TR2": 0x139,
    "BTN_SELECT": 0x13A,
    "BTN_START": 0x13B,
    "BTN_MODE": 0x13C,
    "BTN_THUMBL": 0x13D,
    "BTN_THUMBR": 0x13E,
    "BTN_TRIGGER": 0x120,
    "BTN_THUMB": 0x121,
    "BTN_THUMB2": 0x122,
    "BTN_TOP": 0x123,
}
NAMES = {v: k for k, v in CODES.items()}
ACTIONS = ("recenter", "stop", "shutter", "record_start", "record_stop")

DEFAULT_MAPPING: dict[str, Any] = {
    "axes": {"yaw": {"code": "ABS_X"}, "pitch": {"code": "ABS_Y", "invert": True}, "roll": None},
    "max_speed": {"yaw": 90.0, "pitch": 60.0, "roll": 30.0},
    "deadzone": 0.1,
    "expo": 0.5,
    "buttons": {
        "BTN_SOUTH": "recenter",
        "BTN_EAST": "stop",
        "BTN_TL": "preset:1",
        "BTN_TR": "preset:2",
        "BTN_TR2": "shutter",
    },
    "triggers": {"ABS_RZ": "shutter"},
}


class MappingError(ValueError):
    """The mapping file or dict is wrong; the message names the key."""


class EventLike(Protocol):
    @property
    def type(self) -> int: ...
    @property
    def code(self) -> int: ...
    @property
    def value(self) -> int: ...


@dataclass(frozen=True)
class AxisMap:
    code: int
    invert: bool = False


@dataclass(frozen=True)
class AxisRange:
    """An axis's raw range (evdev ``AbsInfo.min``/``max``)."""

    min: int
    max: int

    @property
    def centre(self) -> float:
        return (self.min + self.max) / 2

    @property
    def half(self) -> float:
        return max((self.max - self.min) / 2, 1e-9)


#: Used when the device does not report an axis's absinfo (and by tests): xpad's ranges.
DEFAULT_RANGES: dict[int, AxisRange] = {
    CODES["ABS_X"]: AxisRange(-32768, 32767),
    CODES["ABS_Y"]: AxisRange(-32768, 32767),
    CODES["ABS_RX"]: AxisRange(-32768, 32767),
    CODES["ABS_RY"]: AxisRange(-32768, 32767),
    CODES["ABS_Z"]: AxisRange(0, 1023),
    CODES["ABS_RZ"]: AxisRange(0, 1023),
    CODES["ABS_HAT0X"]: AxisRange(-1, 1),
    CODES["ABS_HAT0Y"]: AxisRange(-1, 1),
}


@dataclass(frozen=True)
class GamepadMapping:
    axes: dict[str, AxisMap | None]
    max_speed: dict[str, float]
    deadzone: float
    expo: float
    buttons: dict[int, str]
    triggers: dict[int, str]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> GamepadMapping:
        if not isinstance(data, Mapping):
            raise MappingError("a mapping must be a JSON object")
        unknown = set(data) - set(DEFAULT_MAPPING)
        if unknown:
            raise MappingError(f"unknown key(s) {sorted(unknown)}; known: {sorted(DEFAULT_MAPPING)}")
        merged = {**DEFAULT_MAPPING, **data}
        axes: dict[str, AxisMap | None] = {}
        raw_axes = {**DEFAULT_MAPPING["axes"], **_obj(merged["axes"], "axes")}
        for axis, spec in raw_axes.items():
            if axis not in ("yaw", "pitch", "roll"):
                raise MappingError(f"axes.{axis}: axis must be yaw, pitch or roll")
            if spec is None:
                axes[axis] = None
                continue
            spec = _obj(spec, f"axes.{axis}")
            if set(spec) - {"code", "invert"}:
                raise MappingError(f"axes.{axis}: keys are code and invert")
            invert = spec.get("invert", False)
            if not isinstance(invert, bool):
                raise MappingError(f"axes.{axis}.invert must be true or false")
            axes[axis] = AxisMap(_code(spec.get("code"), f"axes.{axis}.code", "ABS_"), invert)
        max_speed = {**DEFAULT_MAPPING["max_speed"], **_obj(merged["max_speed"], "max_speed")}
        for axis, v in max_speed.items():
            if axis not in ("yaw", "pitch", "roll"):
                raise MappingError(f"max_speed.{axis}: axis must be yaw, pitch or roll")
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= 360:
                raise MappingError(f"max_speed.{axis}={v!r}: must be a number in (0, 360] deg/s")
        deadzone = _fraction(merged["deadzone"], "deadzone", 0.0, 0.9)
        expo = _fraction(merged["expo"], "expo", 0.0, 1.0)
        raw_buttons = _obj(merged["buttons"], "buttons")
        buttons = {_code(k, f"buttons.{k}", "BTN_"): _action(v, f"buttons.{k}") for k, v in raw_buttons.items()}
        raw_triggers = _obj(merged["triggers"], "triggers")
        triggers = {_code(k, f"triggers.{k}", "ABS_"): _action(v, f"triggers.{k}") for k, v in raw_triggers.items()}
        return cls(axes, {k: float(v) for k, v in max_speed.items()}, deadzone, expo, buttons, triggers)


def _obj(v: object, key: str) -> dict[str, Any]:
    if not isinstance(v, dict):
        raise MappingError(f"{key} must be a JSON object")
    return v


def _code(v: object, key: str, prefix: str) -> int:
    if isinstance(v, str) and v in CODES and v.startswith(prefix):
        return CODES[v]
    if isinstance(v, str):
        try:  # any other evdev name when evdev is installed
            from evdev import ecodes

            code = ecodes.ecodes.get(v)
            if isinstance(code, int) and v.startswith(prefix):
                return code
        except ImportError:
            pass
    raise MappingError(f"{key}: {v!r} is not a known {prefix}* event code")


def _action(v: object, key: str) -> str:
    if isinstance(v, str) and (v in ACTIONS or (v.partition(":")[0] in ("preset", "save") and v.partition(":")[2])):
        return v
    raise MappingError(f"{key}: {v!r} is not an action ({', '.join(ACTIONS)}, preset:NAME, save:NAME)")


def _fraction(v: object, key: str, lo: float, hi: float) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
        raise MappingError(f"{key}={v!r}: must be a number in {lo}..{hi}")
    return float(v)


def load_mapping(path: str | Path | None) -> GamepadMapping:
    """The mapping in JSON file ``path`` over the defaults (None: the defaults)."""
    if path is None:
        return GamepadMapping.from_dict({})
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise MappingError(f"cannot read mapping file {path}: {exc.strerror or exc}") from None
    except json.JSONDecodeError as exc:
        raise MappingError(f"mapping file {path} is not JSON: {exc}") from None
    return GamepadMapping.from_dict(data)


def shape(x: float, deadzone: float, expo: float) -> float:
    """Normalised stick -1..1 -> shaped -1..1 (deadzone, then expo)."""
    x = max(-1.0, min(1.0, x))
    mag = abs(x)
    if mag < deadzone or mag == 0.0:
        return 0.0
    m = (mag - deadzone) / (1.0 - deadzone)
    y = (1.0 - expo) * m + expo * m**3
    return math.copysign(y, x)


@dataclass(frozen=True)
class Speed:
    """The sticks' speed now (deg/s); all zero = sticks released."""

    yaw: float
    pitch: float
    roll: float

    @property
    def zero(self) -> bool:
        return self.yaw == 0.0 and self.pitch == 0.0 and self.roll == 0.0


@dataclass(frozen=True)
class Action:
    name: str  # one of ACTIONS, or "preset" / "save" with ``arg``
    arg: str | None = None


@dataclass
class GamepadMapper:
    """Feed events with :meth:`feed`; read :attr:`speed`. Counts events it did not map."""

    mapping: GamepadMapping
    ranges: dict[int, AxisRange] = field(default_factory=dict)
    ignored: int = 0
    _raw: dict[int, int] = field(default_factory=dict)
    _trigger_on: dict[int, bool] = field(default_factory=dict)
    _speed: Speed = field(default_factory=lambda: Speed(0.0, 0.0, 0.0))

    def _range(self, code: int) -> AxisRange:
        return self.ranges.get(code) or DEFAULT_RANGES.get(code) or AxisRange(-32768, 32767)

    @property
    def speed(self) -> Speed:
        return self._speed

    def _compute(self) -> Speed:
        out: dict[str, float] = {}
        for axis in ("yaw", "pitch", "roll"):
            am = self.mapping.axes.get(axis)
            if am is None or am.code not in self._raw:
                out[axis] = 0.0
                continue
            r = self._range(am.code)
            x = (self._raw[am.code] - r.centre) / r.half
            y = shape(-x if am.invert else x, self.mapping.deadzone, self.mapping.expo)
            out[axis] = round(y * self.mapping.max_speed[axis], 1) + 0.0
        return Speed(out["yaw"], out["pitch"], out["roll"])

    def feed(self, event: EventLike) -> list[Action | Speed]:
        """One event -> what it causes: a new :class:`Speed` when the sticks' speed changed,
        :class:`Action` for a pressed button or a trigger crossing half travel."""
        if event.type == EV_SYN:
            return []
        if event.type == EV_KEY:
            name = self.mapping.buttons.get(event.code)
            if name is None:
                self.ignored += 1
                return []
            return [_to_action(name)] if event.value == 1 else []
        if event.type == EV_ABS:
            out: list[Action | Speed] = []
            trig = self.mapping.triggers.get(event.code)
            if trig is not None:
                r = self._range(event.code)
                on = (event.value - r.min) / max(r.max - r.min, 1) >= 0.5
                if on and not self._trigger_on.get(event.code, False):
                    out.append(_to_action(trig))
                self._trigger_on[event.code] = on
            if any(am is not None and am.code == event.code for am in self.mapping.axes.values()):
                self._raw[event.code] = event.value
                new = self._compute()
                if new != self._speed:
                    self._speed = new
                    out.append(new)
            elif trig is None:
                self.ignored += 1
            return out
        self.ignored += 1
        return []

    def reset(self) -> None:
        """Forget the stick state (the pad went away)."""
        self._raw.clear()
        self._trigger_on.clear()
        self._speed = Speed(0.0, 0.0, 0.0)


def _to_action(name: str) -> Action:
    kind, _, arg = name.partition(":")
    return Action(kind, arg) if arg else Action(name)
