"""Failure paths: each has its exit code and a message that says what to do."""

from __future__ import annotations

import socket
import uuid
from typing import Any


def test_missing_slcan_adapter_exits_3_naming_it(djir: Any) -> None:
    r = djir("--interface", "slcan", "--channel", "/dev/ttyDJIR-missing", "angles")
    assert r.code == 3 and r.out == ""
    assert "'slcan'" in r.err and "/dev/ttyDJIR-missing" in r.err
    assert "hint:" in r.err and "/dev/ttyACM0" in r.err


def test_socketcan_adapter_hint_gives_the_ip_link_command(djir: Any) -> None:
    name = "djirX" + uuid.uuid4().hex[:4]  # never exists, with or without AF_CAN
    r = djir("-i", "socketcan", "-c", name, "-b", "1000000", "version")
    assert r.code == 3, r.err
    assert f"sudo ip link set {name} up type can bitrate 1000000" in r.err
    if not hasattr(socket, "AF_CAN"):
        assert "Address family" in r.err


def test_a_gimbal_that_does_not_answer_times_out_with_causes(djir: Any) -> None:
    channel = "silent-" + uuid.uuid4().hex
    r = djir("--interface", "virtual", "--channel", channel, "--timeout", "0.1", "angles")
    assert r.code == 4 and r.out == ""
    assert channel in r.err and "usual causes" in r.err
    for cause in ("120 ohm", "1000000", "S-BUS", "--timeout"):
        assert cause in r.err


def test_no_adapter_configured_and_bad_interface_are_usage_errors(djir: Any) -> None:
    r = djir("angles")
    assert r.code == 2 and "--interface" in r.err and "--sim" in r.err and "DJIR_INTERFACE" in r.err
    r = djir("-i", "no-such-thing", "-c", "x", "angles")
    assert r.code == 2 and "invalid value for --interface" in r.err and "socketcan" in r.err
    r = djir("--bitrate", "2000000", "--sim", "angles")
    assert r.code == 2 and "--bitrate" in r.err and "1000000" in r.err
    r = djir("--sim", "--timeout", "0", "angles")
    assert r.code == 2 and "--timeout" in r.err
    r = djir("--sim", "speed", "--yaw", "5", "--for", "0")
    assert r.code == 2 and "--for" in r.err


def test_range_checks_happen_before_the_adapter_is_opened(djir: Any) -> None:
    """A bad value wins over a missing adapter: nothing was opened, so nothing was sent."""
    r = djir("-i", "slcan", "-c", "/dev/ttyDJIR-missing", "move", "--roll", "-200")
    assert r.code == 2 and "--roll" in r.err and "-180.0..180.0" in r.err
    assert "/dev/ttyDJIR-missing" not in r.err
