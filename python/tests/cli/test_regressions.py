"""Regression tests for the CLI bugs of issue 9 (hardening), one per bug, named after it.

End-to-end where the bug is: the installed ``djir`` console script in a subprocess, against
``djir sim --pty`` in its own process (to kill it as a pulled adapter) or against the
in-process emulator behind a pseudo-terminal (whose state shows what the gimbal received).
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from .conftest import DJIR, clean_env

HOME = Path(os.environ.get("TMPDIR", "/tmp"))


def _popen(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [str(DJIR), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=clean_env(HOME),
    )


def _until(cond: Callable[[], bool], timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return True
        time.sleep(0.02)
    return cond()


def _kill_adapter_under(sim_factory: Any, args: list[str]) -> tuple[int, str, float]:
    """Run ``djir ARGS`` against a fresh ``djir sim --pty``, kill the sim once the command
    is running; return (exit code, stderr, seconds from the kill to the command's end).
    ``SIM:--opt,value`` as the first argument passes options to the sim."""
    sim_args = ["--push-rate", "20"]
    if args and args[0].startswith("SIM:"):
        sim_args += args[0][4:].split(",")
        args = args[1:]
    sim = sim_factory(*sim_args)
    p = _popen("--interface", "slcan", "--channel", sim.path, *args)
    try:
        # Running: the command opened the port (the sim logs it), then had time to start.
        assert _until(lambda: any("channel opened" in line for line in sim.lines) or p.poll() is not None, 15)
        time.sleep(0.8)
        assert p.poll() is None, p.communicate()
        sim.proc.kill()
        killed = time.monotonic()
        _out, err = p.communicate(timeout=30)
        return p.returncode, err, time.monotonic() - killed
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


def _check_vanished(sim_factory: Any, commands: list[list[str]], within: float) -> None:
    with ThreadPoolExecutor(max_workers=3) as pool:
        results = list(pool.map(lambda a: _kill_adapter_under(sim_factory, a), commands))
    problems = []
    for args, (code, err, after) in zip(commands, results, strict=True):
        lines = [line for line in err.splitlines() if line.startswith("djir:")]
        if code != 3 or "Traceback" in err or len(lines) != 1 or "'slcan'" not in lines[0] or "/dev/" not in lines[0]:
            problems.append(f"{args}: exit {code}, stderr:\n{err}")
        elif after > within:
            problems.append(f"{args}: ended {after:.1f} s after the adapter vanished (limit {within} s)")
    assert not problems, "\n\n".join(problems)


def test_adapter_vanishing_under_a_running_command_exits_3_with_one_message(sim_factory: Any) -> None:
    """Was: a 95-176 line traceback and exit 1 (closing the dead slcan port raised again and
    replaced the first error)."""
    _check_vanished(
        sim_factory,
        [
            ["watch", "--duration", "30"],
            ["--json", "watch", "--duration", "30"],
            ["push", "listen", "--duration", "30"],
            ["move", "--yaw", "90", "--time", "20", "--wait"],
            ["sniff", "--duration", "30"],
            ["autotune", "--max-time", "30"],
            ["joystick", "--yaw", "0.2", "--for", "30"],
            # A plain read waiting for its reply (every reply delayed by 5 s).
            ["SIM:--delay,1,--delay-s,5", "--timeout", "20", "angles"],
        ],
        within=5.0,
    )


def test_speed_for_and_focus_hold_end_when_their_stream_fails(sim_factory: Any) -> None:
    """Was: `speed --for N` / `focus set --hold N` noticed a dead adapter only after N s."""
    _check_vanished(
        sim_factory,
        [["speed", "--yaw", "5", "--for", "30"], ["focus", "set", "100", "--hold", "30"]],
        within=3.0,
    )


def test_verbose_frame_log_is_shut_down_exactly_once(djir: Any, sim_factory: Any) -> None:
    """Was: every -v run warned "FrameLogBus was not properly shut down", and over slcan a
    second traceback came from the log's late shutdown writing to the dead port."""
    r = djir("--sim", "-v", "angles")
    assert r.code == 0, r.err
    assert "not properly shut down" not in r.err and " tx 223#" in r.err
    code, err, _ = _kill_adapter_under(sim_factory, ["-v", "speed", "--yaw", "5", "--for", "30"])
    assert code == 3, err
    assert "Traceback" not in err and "not properly shut down" not in err


def test_a_failing_close_never_replaces_the_first_error(emulator_config: Any) -> None:
    """The exit path closes each layer once; a close that fails (slcan writing to a port
    that is gone) is ignored and the error that ended the command is the one raised."""
    from djir.cli._bus import bus_session
    from djir.cli._settings import Settings
    from djir.emulator import Emulator

    emu = Emulator.on_pty(emulator_config)
    emu.start()
    settings = Settings(interface="slcan", channel=emu.pty_path, verbose=1)
    with pytest.raises(RuntimeError, match="the first error"), bus_session(settings) as bus:
        emu.stop()  # the port goes away under the open bus: its shutdown will fail
        raise RuntimeError("the first error")
    assert bus._is_shutdown


# --- SIGTERM is Ctrl-C ----------------------------------------------------------------------------


def _sigterm_when(args: list[str], running: Callable[[], bool], emulator: Any) -> tuple[int, str]:
    p = _popen("--interface", "slcan", "--channel", emulator.pty_path, *args)
    try:
        assert _until(lambda: running() or p.poll() is not None), "the command never took effect"
        assert p.poll() is None, p.communicate()
        time.sleep(0.2)
        p.send_signal(signal.SIGTERM)
        _out, err = p.communicate(timeout=15)
        return p.returncode, err
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


def test_sigterm_releases_what_each_command_holds(emulator: Any) -> None:
    """Was: SIGTERM (systemd stop, docker stop, timeout) killed djir at once, leaving speed
    control, joystick input, the push and auto-tune to the gimbal's fail-safe (or running)."""
    st = lambda: emulator.state  # noqa: E731

    code, err = _sigterm_when(["speed", "--yaw", "20", "--for", "60"], lambda: st().speed_control, emulator)
    assert code == 143 and "terminated" in err and "Traceback" not in err, err
    assert not st().speed_control and st().velocity.yaw == 0.0  # at once: not the 0.5 s fail-safe

    emulator.configure(autotune_duration_s=60.0)
    try:
        code, err = _sigterm_when(["autotune"], lambda: st().autotune.status.name == "RUNNING", emulator)
    finally:
        emulator.configure(autotune_duration_s=3.0)
    assert code == 143, err
    assert st().autotune.status.name != "RUNNING"

    code, err = _sigterm_when(["push", "listen", "--duration", "60"], lambda: st().push_enabled, emulator)
    assert code == 143, err
    assert not st().push_enabled

    code, err = _sigterm_when(["watch", "--json", "--duration", "60"], lambda: st().push_enabled, emulator)
    assert code == 0, err  # SIGTERM, like Ctrl-C, is how a watch ends
    assert not st().push_enabled

    assert _until(lambda: st().velocity.yaw == 0.0, 2)
    code, err = _sigterm_when(["joystick", "--yaw", "0.5", "--for", "60"], lambda: st().velocity.yaw != 0.0, emulator)
    assert code == 143, err
    assert st().velocity.yaw == 0.0  # centred by the CLI, at once


# --- limits: one source of truth ------------------------------------------------------------------

MISSING = ["--interface", "slcan", "--channel", "/dev/ttyDJIR-missing"]


def _refused_before_opening(djir: Any, *args: str) -> str:
    r = djir(*MISSING, *args)
    assert r.code == 2, (args, r.err)
    assert "/dev/ttyDJIR-missing" not in r.err, f"{args}: the adapter was opened first"
    return r.err


def test_speed_rate_is_the_speed_streams_range_and_named_as_typed(djir: Any, pty_args: list[str]) -> None:
    """Was: --rate said 2..100 Hz while the stream takes 8..200; --rate 5 opened the adapter,
    sent a version request, then named a nonexistent --rate-hz; 150 was refused."""
    err = _refused_before_opening(djir, "speed", "--yaw", "5", "--rate", "5")
    assert "--rate" in err and "--rate-hz" not in err and "8..200 Hz" in err
    r = djir(*pty_args, "--json", "speed", "--yaw", "5", "--for", "0.2", "--rate", "150")
    assert r.code == 0, r.err
    assert r.json()["rate"] == 150


def test_joystick_and_dial_rate_stay_inside_the_fail_safe(djir: Any) -> None:
    """Was: --rate 2 accepted (a 0.5 s period, the gimbal's own hold: stuttering motion)."""
    for args in (["joystick", "--yaw", "0.5", "--rate", "2"], ["dial", "0.5", "--rate", "2"]):
        err = _refused_before_opening(djir, *args)
        assert "--rate" in err and "8..200 Hz" in err


def test_param_set_errors_name_the_parameter_and_raw_writes_are_typed(djir: Any, emulator: Any) -> None:
    """Was: parameter_table=5 named a nonexistent --table; 0x00=05 skipped the typed check,
    reached the bus and was refused by the gimbal."""
    err = _refused_before_opening(djir, "param", "set", "parameter_table=5")
    assert "parameter_table" in err and "--table" not in err and "0..2" in err
    err = _refused_before_opening(djir, "param", "set", "0x00=05")
    assert "0x00" in err and "parameter_table" in err and "0..2" in err
    err = _refused_before_opening(djir, "param", "set", "0x23=0102")
    assert "0x23" in err and "one byte" in err


def test_timeout_nan_and_slcan_without_channel_are_usage_errors(djir: Any) -> None:
    """Was: --timeout nan opened the adapter before being refused; slcan without --channel
    exited 3 with a TypeError."""
    err = _refused_before_opening(djir, "--timeout", "nan", "angles")
    assert "--timeout" in err and "finite" in err
    r = djir("--interface", "slcan", "angles")
    assert r.code == 2 and "--channel" in r.err and "TypeError" not in r.err and "/dev/ttyACM0" in r.err


def test_autotune_max_time_is_an_auto_tune_timeout_not_a_dead_bus(djir: Any) -> None:
    """Was: reported as a dead bus with the cabling checklist, though the gimbal answered."""
    r = djir("--sim", "autotune", "--max-time", "1")  # the emulator's auto-tune takes 3 s
    assert r.code == 4, r.err
    assert "--max-time" in r.err and "auto-tune" in r.err
    assert "usual causes" not in r.err and "120 ohm" not in r.err


# --- item 5: what is sent, awaited completion, missing IDs, slcan wait ----------------------------


def test_move_time_echoes_what_is_sent(djir: Any) -> None:
    """Was: `move --time 0.04` printed "over 0.04 s" but sent 0 (an instant jump)."""
    r = djir("--sim", "move", "--yaw", "10", "--time", "0.04")
    assert r.code == 0, r.err
    assert "over 0.0 s" in r.out and "0.04" in r.out and "instant" in r.out
    r = djir("--sim", "--json", "move", "--yaw", "10", "--time", "0.04")
    assert r.json()["time"] == 0.0 and r.json()["time_requested"] == 0.04


def test_focus_calibrate_auto_wait_returns_when_calibration_is_over(
    djir: Any, pty_args: list[str], emulator: Any
) -> None:
    """Was: `focus calibrate auto` returned at once, so an immediate `focus set` was ignored."""
    t0 = time.monotonic()
    r = djir(*pty_args, "--json", "focus", "calibrate", "auto", "--wait")
    assert r.code == 0, r.err
    assert r.json()["calibration"] == "done" and time.monotonic() - t0 >= 0.9  # the emulator's takes 1 s
    assert emulator.state.focus.calibrating is None
    assert djir(*pty_args, "focus", "set", "3000", "--hold", "0.3").code == 0
    assert _until(lambda: abs(emulator.state.focus.position - 3000) < 100, 5), emulator.state.focus


def test_param_get_of_an_id_not_returned_says_so(djir: Any) -> None:
    """Was: an empty table and exit 0."""
    r = djir("--sim", "param", "get", "0x14")
    assert r.code == 1 and "0x14" in r.err and "did not return" in r.err
    r = djir("--sim", "--json", "param", "get", "parameter_table", "0x14")
    assert r.code == 1 and r.json()["missing"] == ["0x14"] and r.json()["params"][0]["name"] == "parameter_table"


def test_slcan_through_a_symlink_does_not_wait_two_seconds(djir: Any, emulator: Any, tmp_path: Path) -> None:
    """Was: python-can's 2 s sleep_after_open unless the path itself began with /dev/pts/
    (`djir sim --link` symlinks paid it on every command)."""
    from djir.cli._settings import BusConfig

    link = tmp_path / "ttyDJIR"
    link.symlink_to(emulator.pty_path)
    assert BusConfig("slcan", str(link), 1_000_000).kwargs()["sleep_after_open"] == 0.0
    assert "sleep_after_open" not in BusConfig("slcan", "/dev/ttyACM0", 1_000_000).kwargs()
    assert BusConfig("slcan", "/dev/ttyACM0", 1_000_000, slcan_wait=0.5).kwargs()["sleep_after_open"] == 0.5
    t0 = time.monotonic()
    r = djir("-i", "slcan", "-c", str(link), "version")
    assert r.code == 0, r.err
    assert time.monotonic() - t0 < 1.9
    r = djir("-i", "slcan", "-c", str(link), "--slcan-wait", "nan", "version")
    assert r.code == 2 and "--slcan-wait" in r.err
