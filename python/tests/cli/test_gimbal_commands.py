"""Every gimbal subcommand through the installed console script, against the emulator:
across processes through its slcan pseudo-terminal (state persists between commands, and
the emulator's counters prove what was or was not sent), and in-process with ``--sim``."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest

from .conftest import DJIR, clean_env


def test_session_over_the_pty(djir: Any, pty_args: list[str], emulator: Any) -> None:
    v = djir(*pty_args, "--json", "version")
    assert v.code == 0, v.err
    assert v.json()["reply_layout"] == "latest" and v.json()["version"].count(".") == 3

    r = djir(*pty_args, "move", "--yaw", "20", "--pitch", "-10", "--time", "0.3", "--wait", "--json")
    assert r.code == 0, r.err
    assert r.json()["attitude"]["yaw"] == pytest.approx(20.0, abs=0.15)
    assert emulator.state.attitude.yaw == pytest.approx(20.0, abs=0.15)
    assert emulator.state.attitude.pitch == pytest.approx(-10.0, abs=0.15)

    a = djir(*pty_args, "--json", "angles")
    assert a.json()["attitude"]["pitch"] == pytest.approx(-10.0, abs=0.15)
    assert set(a.json()) == {"attitude", "joint"}

    r = djir(*pty_args, "--json", "move", "--yaw", "-5", "--relative", "--time", "0.2", "--wait")
    assert r.json()["attitude"]["yaw"] == pytest.approx(15.0, abs=0.15)

    r = djir(*pty_args, "--json", "limits", "set", "--yaw-max", "90", "--roll-min", "20")
    assert r.code == 0, r.err
    assert r.json()["yaw_max"] == 90 and r.json()["roll_min"] == 20 and r.json()["pitch_max"] == 145
    assert emulator.state.limits.yaw_max == 90

    r = djir(*pty_args, "--json", "stiffness", "set", "--roll", "70")
    assert r.json() == {"pitch": emulator.state.stiffness.pitch, "roll": 70, "yaw": emulator.state.stiffness.yaw}
    assert djir(*pty_args, "--json", "stiffness", "get").json()["roll"] == 70

    r = djir(*pty_args, "--json", "param", "set", "roll_mode=roll_360", "0x14=0102")
    assert r.code == 0, r.err
    r = djir(*pty_args, "--json", "param", "get", "follow_function", "0x14")
    params = {p["id"]: p for p in r.json()["params"]}
    assert params[0x22]["roll_mode"] == "roll_360" and params[0x14]["raw"] == "0102"

    for args in (["follow", "sport"], ["orientation", "portrait_90"], ["camera", "record-start"]):
        assert djir(*pty_args, *args).code == 0
    st = emulator.state
    assert st.follow_mode.name == "SPORT" and st.orientation.name == "PORTRAIT_90"
    assert djir(*pty_args, "--json", "camera", "status").json()["recording"] is True
    assert djir(*pty_args, "camera", "record-stop").code == 0
    assert djir(*pty_args, "--json", "camera", "status").json()["recording"] is False


def test_legacy_firmware_layout(djir: Any, pty_args: list[str], emulator: Any) -> None:
    emulator.configure(layout="legacy")
    try:
        r = djir(*pty_args, "--json", "version")
        assert r.json()["reply_layout"] == "legacy"
        assert djir(*pty_args, "--json", "limits", "get").json()["pitch_min"] >= 0
    finally:
        emulator.configure(layout="latest")


def test_bad_values_exit_2_and_send_nothing(djir: Any, pty_args: list[str], emulator: Any) -> None:
    before = emulator.stats.frames_received
    cases = [
        (["move", "--yaw", "181"], "--yaw", "-180.0..180.0 degrees"),
        (["move", "--pitch", "5", "--time", "26"], "--time", "0.0..25.5 seconds"),
        (["speed", "--yaw", "361"], "--yaw", "-360.0..360.0 degrees/s"),
        (["limits", "set", "--roll-max", "180"], "--roll-max", "0..179"),
        (["stiffness", "set", "--pitch", "101"], "--pitch", "0..100"),
        (["focus", "set", "4096"], "POSITION", "0..4095"),
        (["param", "get", "0x100"], "0x100", "0..255"),
        (["param", "set", "parameter_table=3"], "parameter_table", "0..2"),
        (["follow", "drift"], "drift", "lock"),
        (["move"], "--yaw", "at least one"),
        (["joystick", "--yaw", "1.5"], "--yaw", "-1.0..1.0"),
        (["dial", "-2"], "VALUE", "-1.0..1.0"),
        (["announce", "1.2.3"], "VERSION", "AA.BB.CC.DD"),
        (["speed", "--yaw", "5", "--rate", "500"], "--rate", "8..200 Hz"),
    ]
    for args, option, allowed in cases:
        r = djir(*pty_args, *args)
        assert r.code == 2, (args, r.err)
        assert option in r.err and allowed in r.err, (args, r.err)
    time.sleep(0.1)
    assert emulator.stats.frames_received == before, "a refused value put frames on the bus"


def test_settings_from_environment_and_python_can_config(djir: Any, emulator: Any, tmp_path: Path) -> None:
    env = {"DJIR_INTERFACE": "slcan", "DJIR_CHANNEL": emulator.pty_path}
    assert djir("--json", "version", **env).code == 0
    (tmp_path / ".canrc").write_text(f"[default]\ninterface = slcan\nchannel = {emulator.pty_path}\n")
    r = djir("--json", "version")  # HOME is tmp_path: python-can reads ~/.canrc
    assert r.code == 0, r.err
    assert r.json()["channel"] == emulator.pty_path
    # The command line wins over both.
    r = djir("-i", "virtual", "-c", "nobody-here", "-t", "0.05", "version", **env)
    assert r.code == 4


def test_speed_released_at_the_end_and_on_ctrl_c(djir: Any, pty_args: list[str], emulator: Any) -> None:
    r = djir(*pty_args, "--json", "speed", "--yaw", "30", "--for", "0.4")
    assert r.code == 0, r.err
    assert r.json()["released"] is True and 0.35 < r.json()["duration"] < 1.5
    assert emulator.state.speed_control is False

    p = subprocess.Popen(
        [str(DJIR), *pty_args, "speed", "--pitch", "-20", "--for", "60"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=clean_env(Path(os.environ.get("TMPDIR", "/tmp"))),
    )
    try:
        deadline = time.monotonic() + 10
        while not emulator.state.speed_control and time.monotonic() < deadline:
            time.sleep(0.05)
        assert emulator.state.speed_control, "speed control never started"
        time.sleep(0.2)
        p.send_signal(signal.SIGINT)
        _out, err = p.communicate(timeout=10)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130, err
    assert "interrupted" in err
    # Released by the CLI itself, not by the 0.5 s fail-safe: check at once.
    st = emulator.state
    assert st.speed_control is False and st.velocity.pitch == 0.0


def test_sim_covers_every_subcommand(djir: Any) -> None:
    """--sim: an in-process emulator per run, no hardware and no pty. In this process (click's
    runner) for speed; the subprocess runs elsewhere in this module cover the console script."""
    from click.testing import CliRunner

    from djir.cli.main import cli

    ok = [
        ["version"],
        ["info"],
        ["angles", "--joint"],
        ["limits", "get"],
        ["stiffness", "get"],
        ["push", "on"],
        ["push", "off"],
        ["recenter"],
        ["selfie"],
        ["activetrack"],
        ["orientation", "landscape"],
        ["camera", "shutter"],
        ["camera", "center-focus"],
        ["focus", "get"],
        ["focus", "calibrate", "auto"],
        ["focus", "set", "2048", "--hold", "0.1"],
        ["dial", "0.1", "--for", "0.1"],
    ]
    runner = CliRunner()
    for args in ok:
        res = runner.invoke(cli, ["--sim", "--json", *args])
        assert res.exit_code == 0, (args, res.output)
        assert isinstance(json.loads(res.output), dict), args
    r = djir("--sim", "--json", "push", "listen", "--count", "2", "--duration", "5")
    assert r.code == 0, r.err
    pushes = r.json_lines()
    assert len(pushes) == 2 and all("joint_yaw" in p for p in pushes)


def test_autotune_progress_and_watch(djir: Any) -> None:
    r = djir("--sim", "--json", "autotune", timeout=30)
    assert r.code == 0, r.err
    lines = r.json_lines()
    progress = [line["progress"] for line in lines[:-1]]
    assert progress == sorted(progress) and lines[-1] == {"state": "done", "progress": 100, "error_code": 0}
    r = djir("--sim", "watch", "--json", "--duration", "0.6", "--rate", "10")
    assert r.code == 0, r.err
    snaps = r.json_lines()
    assert len(snaps) >= 3
    assert {"attitude", "joint", "limits", "stiffness", "polls"} <= set(snaps[-1])


def test_verbose_logs_frames_on_stderr(djir: Any) -> None:
    r = djir("--sim", "-v", "--json", "angles", "--attitude")
    assert r.code == 0, r.err
    assert set(r.json()) == {"attitude"}  # stdout stays pure JSON
    assert " tx 223#" in r.err and " rx 222#" in r.err
    assert "cmd get_angles" in r.err and "reply get_angles" in r.err


def test_against_djir_sim_pty_process(djir: Any, sim_process: Any) -> None:
    """The same CLI against `djir sim --pty` in its own process: the sim's log shows what
    arrived, and a refused value leaves no trace in it."""
    args = ["--interface", "slcan", "--channel", sim_process.path]
    r = djir(*args, "--json", "move", "--roll", "12", "--time", "0.2", "--wait")
    assert r.code == 0, r.err
    assert r.json()["attitude"]["roll"] == pytest.approx(12.0, abs=0.15)
    time.sleep(0.2)
    logged = [line for line in sim_process.lines if "0E/00" in line]
    assert logged, sim_process.lines
    before = len(sim_process.lines)
    r = djir(*args, "move", "--roll", "-181")
    assert r.code == 2 and "--roll" in r.err
    time.sleep(0.2)
    assert sim_process.lines[before:] == []


def test_refusals_exit_1_and_external_input_moves_the_gimbal(djir: Any, pty_args: list[str], emulator: Any) -> None:
    r = djir(*pty_args, "limits", "set", "--roll-max", "40")  # in the protocol's range, not the gimbal's
    assert r.code == 1 and "return code 0x02" in r.err
    r = djir(*pty_args, "move", "--roll", "45")
    assert r.code == 1 and "position_control" in r.err

    djir(*pty_args, "follow", "lock")
    yaw0 = emulator.state.attitude.yaw
    r = djir(*pty_args, "--json", "joystick", "--yaw", "1.0", "--for", "0.5")
    assert r.code == 0, r.err
    assert r.json()["sent"] >= 5
    time.sleep(0.1)
    assert emulator.state.attitude.yaw != pytest.approx(yaw0, abs=0.5), "joystick input did not move the model"
    yaw1 = emulator.state.attitude.yaw
    time.sleep(0.3)
    assert emulator.state.attitude.yaw == pytest.approx(yaw1, abs=0.2), "the stick was not centred at the end"
    before = emulator.stats.packets_received
    assert djir(*pty_args, "announce", "02.01.00.00").code == 0
    assert djir(*pty_args, "--json", "version", "--device", "remote_controller").json()["device_id"] == 2
    assert emulator.stats.packets_received >= before + 3  # version check, announcement, version check + query
