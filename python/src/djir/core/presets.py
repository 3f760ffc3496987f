"""Named poses for the core: the store interface and an in-memory store.

The core keeps presets through anything with the :class:`PresetStoreLike` methods. By
default that is :mod:`djir.motion`'s ``PresetStore`` when the motion layer is installed
and a file is given, else a :class:`MemoryPresetStore` (lost on exit).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from ..errors import FieldRangeError

__all__ = ["Pose", "PresetStoreLike", "MemoryPresetStore", "check_preset_name", "PRESET_NAME_RE"]

#: Preset names: 1..64 characters, letters, digits, ``_ - . space``; no path characters.
PRESET_NAME_RE = re.compile(r"^[A-Za-z0-9_.\- ]{1,64}$")
MAX_PRESETS = 256


def check_preset_name(name: object) -> str:
    if not isinstance(name, str) or not PRESET_NAME_RE.match(name) or name.strip() != name:
        raise FieldRangeError("name", name, "1..64 characters: letters, digits, '_', '-', '.', inner spaces")
    return name


@dataclass(frozen=True)
class Pose:
    """An attitude in degrees (what a preset recalls)."""

    yaw: float
    roll: float
    pitch: float

    def __post_init__(self) -> None:
        for axis in ("yaw", "roll", "pitch"):
            v = getattr(self, axis)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise FieldRangeError(axis, v, "a finite number of degrees")
            object.__setattr__(self, axis, float(v))


@runtime_checkable
class PresetStoreLike(Protocol):
    """What the core needs of a preset store."""

    def get(self, name: str) -> object | None: ...
    def set(self, name: str, pose: object) -> None: ...
    def delete(self, name: str) -> bool: ...
    def names(self) -> list[str]: ...


class MemoryPresetStore:
    """Presets in a dict (not persisted), at most :data:`MAX_PRESETS`."""

    def __init__(self) -> None:
        self._poses: dict[str, Pose] = {}

    def get(self, name: str) -> Pose | None:
        return self._poses.get(name)

    def set(self, name: str, pose: object) -> None:
        check_preset_name(name)
        if not isinstance(pose, Pose):
            raise FieldRangeError("pose", pose, "a Pose")
        if name not in self._poses and len(self._poses) >= MAX_PRESETS:
            raise FieldRangeError("name", name, f"at most {MAX_PRESETS} presets (delete one first)")
        self._poses[name] = pose

    def delete(self, name: str) -> bool:
        return self._poses.pop(name, None) is not None

    def names(self) -> list[str]:
        return sorted(self._poses)
