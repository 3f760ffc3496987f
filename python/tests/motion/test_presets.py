"""The preset store: a JSON file, atomic writes, typed errors."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from djir.errors import FieldRangeError
from djir.motion import Pose, PresetFileError, PresetNotFoundError, PresetStore, default_presets_path


def test_save_get_list_delete(tmp_path: Path) -> None:
    store = PresetStore(tmp_path / "p" / "presets.json")
    store.save("door", Pose(30, -5))
    store.save("wide", Pose(yaw=-90, pitch=0, roll=0))
    assert store.get("door") == Pose(30, -5)
    assert list(store.list()) == ["door", "wide"]
    assert PresetStore(store.path).get("wide").roll == 0.0  # another process sees it
    store.delete("door")
    with pytest.raises(PresetNotFoundError) as ei:
        store.get("door")
    assert isinstance(ei.value, KeyError) and "no preset named 'door'" in str(ei.value)
    with pytest.raises(PresetNotFoundError):
        store.delete("door")


def test_bad_names_and_poses(tmp_path: Path) -> None:
    store = PresetStore(tmp_path / "presets.json")
    for name in ("", "a b", "../x", "x" * 65):
        with pytest.raises(FieldRangeError, match="name"):
            store.save(name, Pose(1))
    with pytest.raises(FieldRangeError, match="at least one"):
        Pose()
    with pytest.raises(FieldRangeError, match="pitch"):
        Pose(pitch=float("nan"))
    assert not store.path.exists()  # nothing written


def test_a_crash_while_writing_leaves_the_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    store = PresetStore(tmp_path / "presets.json")
    store.save("a", Pose(1))
    before = store.path.read_text()

    def boom(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError, match="disk full"):
        store.save("b", Pose(2))
    monkeypatch.undo()
    assert store.path.read_text() == before
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []  # no debris
    assert list(store.list()) == ["a"]


def test_a_corrupt_file_is_reported_not_overwritten(tmp_path: Path) -> None:
    path = tmp_path / "presets.json"
    path.write_text('{"presets": {"a": {"yaw": 1}},')
    store = PresetStore(path)
    with pytest.raises(PresetFileError, match="not valid JSON"):
        store.list()
    with pytest.raises(PresetFileError):
        store.save("b", Pose(2))
    assert path.read_text() == '{"presets": {"a": {"yaw": 1}},'
    path.write_text('{"presets": {"a": {"yaw": "left"}}}')
    with pytest.raises(PresetFileError, match="preset 'a'"):
        store.get("a")


def test_default_path(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv("DJIR_PRESETS", raising=False)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    assert default_presets_path() == tmp_path / "djir" / "presets.json"
    monkeypatch.setenv("DJIR_PRESETS", str(tmp_path / "x.json"))
    assert PresetStore().path == tmp_path / "x.json"
