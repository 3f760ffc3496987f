"""Named poses for the core: the store interface (that of :class:`djir.motion.PresetStore`)
and an in-memory store with the same methods.

``djir serve`` uses :class:`djir.motion.PresetStore` (a JSON file shared with the
``djir preset`` commands); :class:`MemoryPresetStore` is the default of a bare
:class:`~djir.core.GimbalCore` (nothing written to disk).
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

from ..errors import FieldRangeError
from ..motion import Pose, PresetNotFoundError
from ..motion.presets import check_name

__all__ = ["Pose", "PresetStoreLike", "MemoryPresetStore", "check_preset_name", "MAX_PRESETS"]

MAX_PRESETS = 256
check_preset_name = check_name


@runtime_checkable
class PresetStoreLike(Protocol):
    """What the core needs of a preset store (:class:`djir.motion.PresetStore` has it)."""

    def save(self, name: str, pose: Pose) -> None: ...
    def get(self, name: str) -> Pose: ...  # PresetNotFoundError (a KeyError) if missing
    def list(self) -> dict[str, Pose]: ...
    def delete(self, name: str) -> None: ...  # PresetNotFoundError if missing


class MemoryPresetStore:
    """Presets in a dict (not persisted), at most :data:`MAX_PRESETS`."""

    path = Path("<memory>")

    def __init__(self) -> None:
        self._poses: dict[str, Pose] = {}

    def save(self, name: str, pose: Pose) -> None:
        check_name(name)
        if not isinstance(pose, Pose):
            raise FieldRangeError("pose", pose, "a djir.motion.Pose")
        if name not in self._poses and len(self._poses) >= MAX_PRESETS:
            raise FieldRangeError("name", name, f"at most {MAX_PRESETS} presets (delete one first)")
        self._poses[name] = pose

    def get(self, name: str) -> Pose:
        check_name(name)
        try:
            return self._poses[name]
        except KeyError:
            raise PresetNotFoundError(name, self.path) from None

    def list(self) -> dict[str, Pose]:
        return dict(sorted(self._poses.items()))

    def delete(self, name: str) -> None:
        check_name(name)
        if self._poses.pop(name, None) is None:
            raise PresetNotFoundError(name, self.path)
