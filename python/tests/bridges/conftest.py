"""Bridges end to end, in process: the real emulator on a virtual bus in real time, a
:class:`~djir.core.GimbalCore` on it, and each bridge on real UDP sockets on 127.0.0.1.

(The ``djir serve --sim`` subprocess tests are in ``test_serve_cli.py``.)"""

from __future__ import annotations

import asyncio
import time
from collections.abc import AsyncIterator, Callable

import can
import pytest

from djir import Gimbal
from djir.core import CoreConfig, GimbalCore
from djir.emulator import Emulator


@pytest.fixture
async def gimbal(realtime_emulator: Emulator, host_bus: can.BusABC) -> AsyncIterator[Gimbal]:
    async with Gimbal(host_bus) as g:
        yield g


@pytest.fixture
async def core(gimbal: Gimbal) -> AsyncIterator[GimbalCore]:
    async with GimbalCore(gimbal, CoreConfig(poll_hz=50)) as c:
        yield c


async def wait_for(pred: Callable[[], object], timeout: float = 3.0, what: str = "condition") -> float:
    """Poll ``pred()`` until true; return the seconds it took (fails the test on timeout)."""
    t0 = time.monotonic()
    while not pred():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"{what} not met within {timeout} s")
        await asyncio.sleep(0.005)
    return time.monotonic() - t0


class UdpSink(asyncio.DatagramProtocol):
    """A UDP socket on 127.0.0.1 that keeps what it receives, with arrival times."""

    def __init__(self) -> None:
        self.packets: list[tuple[float, bytes, object]] = []
        self.transport: asyncio.DatagramTransport | None = None
        self.event = asyncio.Event()

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        self.transport = transport  # type: ignore[assignment]

    def datagram_received(self, data: bytes, addr: object) -> None:
        self.packets.append((time.perf_counter(), data, addr))
        self.event.set()

    @property
    def port(self) -> int:
        assert self.transport is not None
        return int(self.transport.get_extra_info("sockname")[1])

    async def next(self, timeout: float = 1.0) -> bytes:
        """The next datagram not yet taken (fails on timeout)."""
        t0 = time.monotonic()
        while not self.packets:
            self.event.clear()
            left = timeout - (time.monotonic() - t0)
            if left <= 0:
                raise AssertionError("no datagram within timeout")
            try:
                await asyncio.wait_for(self.event.wait(), left)
            except asyncio.TimeoutError:
                raise AssertionError("no datagram within timeout") from None
        return self.packets.pop(0)[1]

    def send(self, data: bytes, addr: tuple[str, int]) -> None:
        assert self.transport is not None
        self.transport.sendto(data, addr)


@pytest.fixture
async def udp_sink() -> AsyncIterator[UdpSink]:
    loop = asyncio.get_running_loop()
    transport, proto = await loop.create_datagram_endpoint(UdpSink, local_addr=("127.0.0.1", 0))
    try:
        yield proto
    finally:
        transport.close()
