"""``djir sim`` as a user runs it: usage errors, options that reach the model, clean stops."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable
from typing import Any

import can
import pytest

from djir.emulator import HostLink
from djir.protocol.commands import ReturnCode
from djir.protocol.commands import camera as cam
from djir.protocol.commands import gimbal as g


def run_sim(*args: str, timeout: float = 20.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "djir.cli.main", "sim", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((), "nothing to join"),
        (("--pty", "-i", "virtual"), "choose one"),
        (("--pty", "--handle", "1,2"), "YAW,ROLL,PITCH"),
        (("--pty", "--drop", "2"), "--drop"),
        (("--pty", "--layout", "newest"), "--layout"),
    ],
)
def test_usage_errors_exit_2_and_say_why(args: tuple[str, ...], message: str) -> None:
    result = run_sim(*args)
    assert result.returncode == 2
    assert message in result.stderr
    assert "/dev/" not in result.stdout  # nothing was opened


def test_missing_adapter_exits_3_naming_it() -> None:
    result = run_sim("-i", "slcan", "-c", "/dev/does-not-exist", "--duration", "1")
    assert result.returncode == 3
    assert "/dev/does-not-exist" in result.stderr


def test_duration_on_a_python_can_bus() -> None:
    result = run_sim("-i", "virtual", "-c", "djir-sim-cli-test", "--duration", "0.3")
    assert result.returncode == 0, result.stderr
    assert "virtual DJI RS gimbal on virtual channel djir-sim-cli-test" in result.stdout
    assert "stopped:" in result.stdout


def test_options_reach_the_model(sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory("--handle", "30,0,0", "--no-camera", "--drop", "0", "--seed", "3")
    bus = can.Bus(interface="slcan", channel=sim.path, sleep_after_open=0)
    try:
        host = HostLink(bus)
        att = host.request(g.GetAngles(query=g.AngleQuery.ATTITUDE))
        joint = host.request(g.GetAngles(query=g.AngleQuery.JOINT))
        assert isinstance(att, g.AnglesReply) and isinstance(joint, g.AnglesReply)
        assert (att.yaw, joint.yaw) == (30.0, 0.0)
        assert host.request(cam.CameraControl()).return_code == ReturnCode.EXECUTION_FAILED
    finally:
        bus.shutdown()
    assert sim.stop() == 0
    assert any("refused (no camera connected)" in line for line in sim.lines)


def test_faults_from_the_command_line(sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory("--drop", "1", "--quiet")
    bus = can.Bus(interface="slcan", channel=sim.path, sleep_after_open=0)
    try:
        host = HostLink(bus)
        seq = host.send(g.GetAngles())
        host.poll(0.3)
        assert all(d.packet.seq != seq for d in host.raw_replies)
    finally:
        bus.shutdown()
    assert sim.stop() == 0


def test_verbose_logs_pushes(sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory("--verbose", "--push-rate", "20")
    bus = can.Bus(interface="slcan", channel=sim.path, sleep_after_open=0)
    try:
        host = HostLink(bus)
        assert host.request(g.SetPush()).ok
        host.poll(0.3)
        assert host.request(g.AutoTune()).ok
    finally:
        bus.shutdown()
    assert sim.stop() == 0
    assert sum("push 0E/08: attitude yaw 0.0" in line for line in sim.lines) >= 3
    assert any("push 0E/10: auto-tune running 0%" in line for line in sim.lines)


def test_the_log_explains_silently_dropped_packets(sim_factory: Callable[..., Any]) -> None:
    from djir.protocol.message import command_packet

    sim = sim_factory()
    bus = can.Bus(interface="slcan", channel=sim.path, sleep_after_open=0)
    try:
        host = HostLink(bus)
        raw = bytearray(command_packet(g.GetAngles(), seq=7).encode())
        raw[10] ^= 0xFF  # what a CRC16 computed from the wrong init looks like to the gimbal
        host.send_raw(bytes(raw))
        assert host.request(g.GetAngles()).ok  # and the next good packet is answered
    finally:
        bus.shutdown()
    assert sim.stop() == 0
    assert any("dropped silently: bad CRC16 (header)" in line and "0x3AA3" in line for line in sim.lines)


def test_link_gives_the_pty_a_fixed_path(sim_factory: Callable[..., Any], tmp_path: Any) -> None:
    link = tmp_path / "gimbal"
    sim = sim_factory("--link", str(link), "--quiet")
    assert link.is_symlink() and str(link.resolve()) == sim.path
    bus = can.Bus(interface="slcan", channel=str(link), sleep_after_open=0)
    try:
        assert HostLink(bus).request(g.GetAngles()).ok
    finally:
        bus.shutdown()
    assert sim.stop() == 0
    assert not link.exists() and not link.is_symlink()  # removed on exit


def test_link_usage_errors(tmp_path: Any) -> None:
    plain = tmp_path / "file"
    plain.write_text("keep me")
    result = run_sim("--pty", "--link", str(plain))
    assert result.returncode == 2 and "not a symlink" in result.stderr
    assert plain.read_text() == "keep me"
    result = run_sim("-i", "virtual", "-c", "x", "--link", str(tmp_path / "l"))
    assert result.returncode == 2 and "--link needs --pty" in result.stderr
