"""The emulator on SocketCAN (vcan0), where the kernel has it; skipped with the reason otherwise."""

from __future__ import annotations

import socket

import can
import pytest

from djir.emulator import Emulator, HostLink
from djir.protocol.commands import gimbal as g


@pytest.mark.socketcan
def test_emulator_on_vcan0() -> None:
    if not hasattr(socket, "AF_CAN"):
        pytest.skip("this Python has no AF_CAN (not Linux?)")
    try:
        emu_bus = can.Bus(interface="socketcan", channel="vcan0")
    except (OSError, can.CanError) as exc:
        pytest.skip(f"no SocketCAN vcan0 here ({exc}); `ip link add vcan0 type vcan && ip link set vcan0 up`")
    host_bus = can.Bus(interface="socketcan", channel="vcan0")
    try:
        with Emulator(emu_bus):
            reply = HostLink(host_bus).request(g.ModuleVersion())
            assert isinstance(reply, g.ModuleVersionReply) and reply.ok
    finally:
        host_bus.shutdown()
        emu_bus.shutdown()
