"""Named positions in a small JSON file: save, get, list, delete.

The default file is ``presets.json`` in the platform's configuration directory:
``$XDG_CONFIG_HOME/djir/`` (``~/.config/djir/``) on Linux and other Unix systems,
``~/Library/Application Support/djir/`` on macOS, ``%APPDATA%\\djir\\`` on Windows. The
environment variable ``DJIR_PRESETS`` names another file. Every change is written to a
temporary file and renamed over the old one (a crash leaves the old or the new file,
never half of one), under an advisory lock so two processes do not lose each other's
changes.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import sys
from collections.abc import Iterator
from pathlib import Path

from ..errors import DjirError, FieldRangeError
from .pose import Pose
from .sequence import atomic_write

__all__ = ["PresetStore", "PresetNotFoundError", "PresetFileError", "default_presets_path"]

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")


def default_presets_path() -> Path:
    """Where presets live unless told otherwise (see the module docstring)."""
    env = os.environ.get("DJIR_PRESETS")
    if env:
        return Path(env)
    if sys.platform == "win32":
        base = Path(os.environ.get("APPDATA") or Path.home() / "AppData" / "Roaming")
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Application Support"
    else:
        base = Path(os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config")
    return base / "djir" / "presets.json"


class PresetNotFoundError(DjirError, KeyError):
    """No preset of that ``name`` (a :class:`KeyError` too)."""

    def __init__(self, name: str, path: Path) -> None:
        self.name = name
        self.path = path
        super().__init__(name)

    def __str__(self) -> str:
        return f"no preset named {self.name!r} in {self.path}"


class PresetFileError(DjirError, ValueError):
    """The presets file exists but cannot be read as presets (left untouched)."""


def check_name(name: object) -> str:
    if not isinstance(name, str) or not _NAME.match(name):
        raise FieldRangeError("name", name, "1..64 letters, digits, '_', '.', '-' (starting with a letter or digit)")
    return name


class PresetStore:
    """Presets in ``path`` (default: :func:`default_presets_path`). Reads the file on
    every call, so several processes (the CLI, ``djir serve``) share it."""

    def __init__(self, path: str | os.PathLike[str] | None = None) -> None:
        self.path = Path(path) if path is not None else default_presets_path()

    def __repr__(self) -> str:
        return f"<PresetStore {self.path}>"

    def _read(self) -> dict[str, Pose]:
        try:
            text = self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return {}
        except (OSError, UnicodeDecodeError) as exc:
            raise PresetFileError(f"{self.path}: cannot read presets: {exc}") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise PresetFileError(
                f"{self.path}:{exc.lineno}: not valid JSON ({exc.msg}); fix or remove the file"
            ) from None
        if not isinstance(data, dict) or not isinstance(data.get("presets"), dict):
            raise PresetFileError(
                f'{self.path}: not a presets file (expected {{"djir_presets": 1, "presets": {{...}}}})'
            )
        out: dict[str, Pose] = {}
        for name, pose in data["presets"].items():
            try:
                out[check_name(name)] = Pose.from_dict(pose, f"presets.{name}")
            except FieldRangeError as exc:
                raise PresetFileError(f"{self.path}: preset {name!r}: {exc}") from None
        return out

    def _write(self, presets: dict[str, Pose]) -> None:
        body = {"djir_presets": 1, "presets": {n: p.to_dict() for n, p in sorted(presets.items())}}
        atomic_write(self.path, json.dumps(body, indent=2) + "\n")

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        lock = self.path.with_name(self.path.name + ".lock")
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows: rename is still atomic
            yield
            return
        with open(lock, "a") as f:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(f.fileno(), fcntl.LOCK_UN)

    def save(self, name: str, pose: Pose) -> None:
        """Save (or overwrite) preset ``name``."""
        check_name(name)
        if not isinstance(pose, Pose):
            raise FieldRangeError("pose", pose, "a djir.motion.Pose")
        with self._locked():
            presets = self._read()
            presets[name] = pose
            self._write(presets)

    def get(self, name: str) -> Pose:
        """The preset ``name``; :class:`PresetNotFoundError` if there is none."""
        check_name(name)
        pose = self._read().get(name)
        if pose is None:
            raise PresetNotFoundError(name, self.path)
        return pose

    def list(self) -> dict[str, Pose]:
        """Every preset, by name (sorted)."""
        return dict(sorted(self._read().items()))

    def delete(self, name: str) -> None:
        """Remove preset ``name``; :class:`PresetNotFoundError` if there is none."""
        check_name(name)
        with self._locked():
            presets = self._read()
            if name not in presets:
                raise PresetNotFoundError(name, self.path)
            del presets[name]
            self._write(presets)
