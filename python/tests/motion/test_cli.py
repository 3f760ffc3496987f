"""The motion commands as a user runs them: the console script in a subprocess, against
``--sim`` or against ``djir sim --pty`` in another process (slcan), Ctrl-C and SIGTERM
included."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

DJIR = Path(sys.executable).with_name("djir")
ROOT = Path(__file__).resolve().parents[3]
SHORT = {
    "keyframes": [
        {"t": 0, "yaw": 0, "pitch": 0},
        {"t": 0.6, "yaw": 10, "pitch": -5, "ease": "in-out"},
        {"t": 1.2, "yaw": 0, "pitch": 0, "ease": "spline", "shutter": True},
    ]
}
LONG = {"keyframes": [{"t": 0, "yaw": 0}, {"t": 20, "yaw": 90, "ease": "in-out"}]}


def env(tmp: Path) -> dict[str, str]:
    e = {k: v for k, v in os.environ.items() if not k.startswith(("DJIR_", "CAN_"))}
    e.update(HOME=str(tmp), COLUMNS="200", DJIR_PRESETS=str(tmp / "presets.json"))
    return e


def djir(tmp: Path, *args: str, timeout: float = 30.0) -> subprocess.CompletedProcess[str]:
    if not DJIR.exists():
        pytest.skip(f"console script {DJIR} is not installed (run make setup)")
    return subprocess.run([str(DJIR), *args], capture_output=True, text=True, timeout=timeout, env=env(tmp))


def write(tmp: Path, name: str, obj: Any) -> str:
    path = tmp / name
    path.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return str(path)


def test_dry_run_validates_without_a_gimbal(tmp_path: Path) -> None:
    good = write(tmp_path, "good.json", SHORT)
    r = djir(tmp_path, "--json", "run", good, "--dry-run", "--plot", str(tmp_path / "plan.svg"))
    assert r.returncode == 0, r.stderr
    obj = json.loads(r.stdout)
    assert obj["valid"] and obj["duration"] == 1.2 and obj["axes"] == ["yaw", "pitch"]
    svg = (tmp_path / "plan.svg").read_text()
    assert svg.startswith("<svg") and svg.count("<polyline") == 2
    # human output
    r = djir(tmp_path, "run", good, "--dry-run")
    assert r.returncode == 0 and "valid plan" in r.stdout and "yaw peak" in r.stdout


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (
            '{"keyframes": [\n{"t": 0, "yaw": 0},\n{"t": 0.2, "yaw": 90, "ease": "in-out"}\n]}',
            "keyframe 1 (line 3), yaw: speed",
        ),
        ('{"keyframes": [\n{"t": 0, "yaw": 0},\n{"t": 1, "yaw": true}\n]}', ":3 keyframe 1 'yaw'"),
        ("{not json", "not valid JSON"),
    ],
)
def test_invalid_plans_exit_2(tmp_path: Path, text: str, words: str) -> None:
    path = write(tmp_path, "bad.json", text)
    for args in (("run", path, "--dry-run"), ("--sim", "run", path)):
        r = djir(tmp_path, *args)
        assert r.returncode == 2 and words in r.stderr and "invalid plan" in r.stderr, r.stderr


def test_stretch_on_request(tmp_path: Path) -> None:
    path = write(tmp_path, "fast.json", {"keyframes": [{"t": 0, "yaw": 0}, {"t": 0.5, "yaw": 90, "ease": "in-out"}]})
    r = djir(tmp_path, "--json", "run", path, "--dry-run", "--stretch")
    assert r.returncode == 0, r.stderr
    obj = json.loads(r.stdout)
    assert obj["duration"] > 1.0 and obj["stretched"][0]["keyframe"] == 1


def test_run_with_sim_json_progress_and_plot(tmp_path: Path) -> None:
    path = write(tmp_path, "short.json", SHORT)
    r = djir(tmp_path, "--sim", "--json", "run", path, "--plot", str(tmp_path / "run.svg"))
    assert r.returncode == 0, r.stderr
    lines = [json.loads(ln) for ln in r.stdout.splitlines()]
    kinds = [ln["event"] for ln in lines]
    assert kinds[0] == "start" and "tick" in kinds and kinds[-2:] == ["done", "result"]
    assert [ln["keyframe"] for ln in lines if ln["event"] == "keyframe"] == [0, 1, 2]
    assert [ln["action"] for ln in lines if ln["event"] == "action"] == ["shutter"]
    result = lines[-1]
    assert result["released"] and result["end_error"] <= 0.1 and result["rms_error"] < 0.5
    assert (tmp_path / "run.svg").read_text().count("<circle") > 20  # the measured path


def test_presets_cli(tmp_path: Path) -> None:
    r = djir(tmp_path, "--sim", "preset", "save", "start")  # the current attitude
    assert r.returncode == 0, r.stderr
    assert djir(tmp_path, "preset", "save", "door", "--pose", "yaw=30,pitch=-5").returncode == 0
    listed = json.loads(djir(tmp_path, "--json", "preset", "list").stdout)
    assert listed["presets"] == {"door": {"yaw": 30.0, "pitch": -5.0}, "start": {"yaw": 0.0, "pitch": 0.0, "roll": 0.0}}
    r = djir(tmp_path, "--sim", "--json", "preset", "goto", "door", "--time", "0.5", "--wait")
    assert r.returncode == 0, r.stderr
    att = json.loads(r.stdout)["attitude"]
    assert att["yaw"] == pytest.approx(30, abs=0.2) and att["pitch"] == pytest.approx(-5, abs=0.2)
    assert djir(tmp_path, "preset", "delete", "door").returncode == 0
    for args in (("--sim", "preset", "goto", "door"), ("preset", "delete", "door")):
        r = djir(tmp_path, *args)
        assert r.returncode == 2 and "no preset named 'door'" in r.stderr
    r = djir(tmp_path, "preset", "save", "a/b", "--pose", "yaw=1")
    assert r.returncode == 2 and "name" in r.stderr
    r = djir(tmp_path, "preset", "save", "x", "--pose", "tilt=1")
    assert r.returncode == 2 and "--pose" in r.stderr


def test_timelapse_and_pano_cli(tmp_path: Path) -> None:
    r = djir(
        tmp_path, "--sim", "--json", "timelapse", "--start", "yaw=-5,pitch=0", "--end", "yaw=5,pitch=-2",
        "--shots", "3", "--interval", "0.3", "--settle", "0.1",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    lines = [json.loads(ln) for ln in r.stdout.splitlines()]
    shots = [ln for ln in lines if ln["event"] == "shot"]
    assert [s["pose"]["yaw"] for s in shots] == [-5.0, 0.0, 5.0]
    assert all(abs(s["attitude"]["yaw"] - s["pose"]["yaw"]) <= 0.1 for s in shots)
    assert lines[-1] == {"event": "result", "shots": 3, "total": 3, "next_shot": 3}
    r = djir(tmp_path, "--json", "pano", "--rows", "2", "--cols", "2", "--fov", "60x40", "--dry-run")
    assert json.loads(r.stdout)["shots"] == [
        {"yaw": -21.0, "pitch": 14.0}, {"yaw": 21.0, "pitch": 14.0},
        {"yaw": 21.0, "pitch": -14.0}, {"yaw": -21.0, "pitch": -14.0},
    ]  # fmt: skip
    r = djir(
        tmp_path,
        "--sim",
        "--json",
        "pano",
        "--rows",
        "1",
        "--cols",
        "2",
        "--fov",
        "60x40",
        "--settle",
        "0",
        "--from",
        "1",
    )
    assert r.returncode == 0, r.stderr
    assert [json.loads(ln)["shot"] for ln in r.stdout.splitlines()[:-1]] == [1]  # resumed at shot 1
    for args, words in (
        (("timelapse", "--start", "yaw=0", "--end", "yaw=1,pitch=1", "--shots", "3", "--interval", "1"), "same axes"),
        (("timelapse", "--start", "yaw=0", "--end", "yaw=1", "--shots", "1", "--interval", "1"), "shots"),
        (("pano", "--rows", "1", "--cols", "2", "--fov", "wide"), "--fov"),
        (("pano", "--rows", "1", "--cols", "2", "--fov", "60x40", "--from", "5"), "--from"),
    ):
        r = djir(tmp_path, "--sim", *args)
        assert r.returncode == 2 and words in r.stderr, (args, r.stderr)


def test_record_then_replay_cli(tmp_path: Path) -> None:
    take = tmp_path / "take.json"
    r = djir(tmp_path, "--sim", "record", str(take), "--for", "0.5", "--rate", "10")
    assert r.returncode == 0, r.stderr
    data = json.loads(take.read_text())
    assert len(data["keyframes"]) == 6 and data["recorded"]["rate_hz"] == 10.0
    r = djir(tmp_path, "--sim", "--json", "replay", str(take))
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout.splitlines()[-1])["released"]
    r = djir(tmp_path, "--sim", "record", str(tmp_path / "no" / "dir.json"), "--for", "1")
    assert r.returncode == 2 and "does not exist" in r.stderr


def _start_run(tmp: Path, channel: str, path: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [str(DJIR), "--json", "-i", "slcan", "-c", channel, "run", path, "--no-lead-in"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env(tmp),
    )


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_signal_stops_and_releases_across_processes(tmp_path: Path, sim_process: Any, sig: int) -> None:
    """``djir run`` against ``djir sim --pty`` in another process (slcan): a signal mid-move
    stops it, the gimbal's log shows the release; exit 130 (Ctrl-C) or 143 (SIGTERM)."""
    if not DJIR.exists():
        pytest.skip("console script not installed")
    path = write(tmp_path, "long.json", LONG)
    proc = _start_run(tmp_path, sim_process.path, path)
    assert proc.stdout is not None
    for line in proc.stdout:
        if json.loads(line)["event"] == "tick" and json.loads(line)["t"] > 0.3:
            break
    sent = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), err
    assert time.monotonic() - sent < 8.0  # the release itself is measured in bench/motion_bench.py
    deadline = time.monotonic() + 3
    while not any("speed control released" in ln for ln in sim_process.lines) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert any("speed control released" in ln for ln in sim_process.lines), sim_process.lines[-10:]
    assert "released" in err


def test_run_across_processes(tmp_path: Path, sim_process: Any) -> None:
    path = write(tmp_path, "short.json", SHORT)
    r = djir(tmp_path, "--json", "-i", "slcan", "-c", sim_process.path, "run", path)
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout.splitlines()[-1])
    assert result["released"] and result["end_error"] <= 0.1
    assert any("speed control released" in ln for ln in sim_process.lines)
    assert any("shutter" in ln.lower() for ln in sim_process.lines)
