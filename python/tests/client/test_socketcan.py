"""SocketCAN: the receive filter lands in the kernel (the "adapter"). Needs AF_CAN and a
vcan0 interface (``ip link add vcan0 type vcan && ip link set up vcan0``); skipped otherwise."""

from __future__ import annotations

import os
import socket

import can
import pytest

from djir import Gimbal
from djir.emulator import Emulator

VCAN = os.environ.get("DJIR_VCAN", "vcan0")


def _have_vcan() -> str | None:
    if not hasattr(socket, "AF_CAN"):
        return "this platform has no AF_CAN"
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    except OSError as exc:
        return f"the kernel has no SocketCAN ({exc})"
    try:
        s.bind((VCAN,))
    except OSError as exc:
        return f"no {VCAN} interface ({exc})"
    finally:
        s.close()
    return None


pytestmark = [pytest.mark.socketcan, pytest.mark.skipif(_have_vcan() is not None, reason=str(_have_vcan()))]


async def test_session_over_vcan_with_kernel_filter() -> None:
    bus = can.Bus(interface="socketcan", channel=VCAN)
    try:
        with Emulator(bus):
            async with Gimbal.connect("socketcan", VCAN) as g:
                assert g.hardware_filter  # python-can put the 0x222 filter into the kernel
                assert (await g.get_attitude()) is not None
    finally:
        bus.shutdown()
