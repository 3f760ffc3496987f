"""OSC server: show controllers (QLab, TouchOSC, Chataigne) drive the gimbal over UDP.

``djir serve --osc HOST:PORT [--osc-reply HOST:PORT] [--osc-rate HZ]``. The address space
and its argument checks are in :mod:`djir.bridges.osc_protocol` (and docs/osc.md). Packets
are parsed with python-osc (messages and bundles; bundle time tags are not scheduled: their
messages run on arrival). Each sender address is one :class:`~djir.core.Surface` of kind
``osc``; messages run in arrival order on one worker task.

Faults: a datagram python-osc cannot parse, an unknown address, wrong argument types or
count, and a command the core refuses (out of range, denied, gimbal gone) are each ignored,
counted in :attr:`OscBridge.stats` (``faults``, by kind and address) and logged once per
address. ``/djir/speed`` is under the core's deadman: a sender that stops repeating it stops
the gimbal within 0.25 s. Peers silent for ``peer_timeout_s`` are detached; closing the
bridge closes every surface (releasing control).

Telemetry to ``--osc-reply``: ``/djir/attitude yaw roll pitch`` (float32 degrees) at the
chosen rate, ``/djir/connected 1|0`` and ``/djir/owner name`` when they change.
"""

from __future__ import annotations

import asyncio
import logging
import time
from dataclasses import dataclass
from typing import Any

from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.osc_packet import OscPacket

from ..core import GimbalCore, Surface
from ..errors import DjirError, FieldRangeError
from ._base import OnceLog, UdpEndpoint, cancel_and_wait, spawn
from .osc_protocol import ADDRESSES, OscArgError, check_args

__all__ = ["OscConfig", "OscBridge", "build_message"]

log = logging.getLogger("djir.bridges.osc")
#: Telemetry rates (``--osc-rate``): the core's subscription limits.
MIN_RATE_HZ, MAX_RATE_HZ = 0.1, 50.0
#: distinct addresses remembered for counting/logging; beyond, unknown ones share one key
MAX_FAULT_KEYS = 256


@dataclass(frozen=True)
class OscConfig:
    host: str = "127.0.0.1"
    port: int = 9000
    reply: tuple[str, int] | None = None
    rate_hz: float = 10.0
    peer_timeout_s: float = 60.0
    max_peers: int = 16
    queue_size: int = 1024

    def __post_init__(self) -> None:
        if isinstance(self.port, bool) or not isinstance(self.port, int) or not 0 <= self.port <= 65535:
            raise FieldRangeError("port", self.port, "0..65535")
        r = self.rate_hz
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not MIN_RATE_HZ <= r <= MAX_RATE_HZ:
            raise FieldRangeError("rate_hz", r, f"{MIN_RATE_HZ:g}..{MAX_RATE_HZ:g} Hz")


def build_message(address: str, *args: float | int | str) -> bytes:
    b = OscMessageBuilder(address)
    for a in args:
        b.add_arg(a, "f" if isinstance(a, float) else None)
    return b.build().dgram


@dataclass
class _Peer:
    addr: Any
    surface: Surface
    last_seen: float


class OscBridge:
    """``async with OscBridge(core, OscConfig(port=...)) as b:`` serves until closed."""

    def __init__(self, core: GimbalCore, config: OscConfig | None = None) -> None:
        self.core = core
        self.config = config or OscConfig()
        self._ep = UdpEndpoint()
        self._out = UdpEndpoint()
        self._peers: dict[Any, _Peer] = {}
        self._queue: asyncio.Queue[tuple[bytes, Any]] = asyncio.Queue(self.config.queue_size)
        self._tasks: list[asyncio.Task[None]] = []
        self._once = OnceLog(log)
        self.datagrams = 0
        self.messages = 0
        self.handled = 0
        self.telemetry_sent = 0
        self.queue_overflow = 0
        self.peers_refused = 0
        self._closed = False

    async def start(self) -> OscBridge:
        await self._ep.open(self._on_datagram, local=(self.config.host, self.config.port))
        self._tasks.append(spawn(self._work(), "djir-osc-worker"))
        self._tasks.append(spawn(self._janitor(), "djir-osc-janitor"))
        if self.config.reply is not None:
            await self._out.open(lambda d, a: None, remote=self.config.reply)
            self._tasks.append(spawn(self._telemetry(), "djir-osc-telemetry"))
        log.info("OSC on %s:%d", *self.address)
        return self

    @property
    def address(self) -> tuple[str, int]:
        return self._ep.local

    async def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._ep.close()
        await cancel_and_wait(*self._tasks)
        self._out.close()
        peers = list(self._peers.values())
        self._peers.clear()
        for p in peers:
            try:
                await p.surface.close()
            except DjirError as exc:  # the core is gone or its release failed: logged there
                log.debug("OSC: closing %s: %s", p.surface, exc)

    async def __aenter__(self) -> OscBridge:
        return await self.start()

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    @property
    def stats(self) -> dict[str, Any]:
        return {
            "datagrams": self.datagrams,
            "messages": self.messages,
            "handled": self.handled,
            "faults": dict(self._once.counts),
            "telemetry_sent": self.telemetry_sent,
            "peers": len(self._peers),
            "peers_refused": self.peers_refused,
            "queue_overflow": self.queue_overflow,
            "send_errors": self._out.send_errors,
        }

    def _fault(self, kind: str, address: str, message: str, *args: object) -> None:
        key = f"{kind}:{address}"
        if key not in self._once.counts and len(self._once.counts) >= MAX_FAULT_KEYS:
            key = f"{kind}:*"
        self._once(key, message, *args)

    # --- receive --------------------------------------------------------------------------

    def _on_datagram(self, data: bytes, addr: Any) -> None:
        self.datagrams += 1
        try:
            self._queue.put_nowait((data, addr))
        except asyncio.QueueFull:
            self.queue_overflow += 1
            self._once("queue_overflow", "OSC: receive queue full, datagram from %s dropped", addr)

    async def _work(self) -> None:
        while True:
            data, addr = await self._queue.get()
            try:
                await self._handle(data, addr)
            except asyncio.CancelledError:
                raise
            except Exception:
                self._once("internal_error", "OSC: internal error handling a datagram from %s", addr)
                log.debug("OSC internal error", exc_info=True)

    def _peer(self, addr: Any) -> _Peer | None:
        p = self._peers.get(addr)
        if p is None:
            if len(self._peers) >= self.config.max_peers:
                self.peers_refused += 1
                self._once("too_many_peers", "OSC: more than %d peers; %s refused", self.config.max_peers, addr)
                return None
            s = self.core.attach(name=f"osc {addr[0]}:{addr[1]}", kind="osc")
            p = _Peer(addr, s, time.monotonic())
            self._peers[addr] = p
        p.last_seen = time.monotonic()
        return p

    async def _handle(self, data: bytes, addr: Any) -> None:
        try:
            packet = OscPacket(data)
        except Exception as exc:  # ParseError, and a few other kinds on garbage
            self._once("unparsable", "OSC: datagram from %s is not OSC: %s", addr, exc)
            return
        for timed in packet.messages:
            self.messages += 1
            msg = timed.message
            address = msg.address
            try:
                args = check_args(address, list(msg.params))
            except OscArgError as exc:
                kind = "unknown_address" if address not in ADDRESSES else "bad_arguments"
                self._fault(kind, address, "OSC: %s (from %s)", exc, addr)
                continue
            p = self._peer(addr)
            if p is None:
                return
            try:
                await self._dispatch(p.surface, address, args)
            except DjirError as exc:
                self._fault("refused", address, "OSC: %s refused: %s", address, exc)
                continue
            self.handled += 1

    async def _dispatch(self, s: Surface, address: str, a: tuple[Any, ...]) -> None:
        if address == "/djir/move":
            await s.move(yaw=a[0], pitch=a[1], roll=a[2], time=a[3])
        elif address == "/djir/move_by":
            await s.move_by(yaw=a[0], pitch=a[1], roll=a[2], time=a[3])
        elif address == "/djir/speed":
            await s.speed(yaw=a[0], pitch=a[1], roll=a[2])
        elif address == "/djir/stop":
            await s.stop()
        elif address == "/djir/recenter":
            await s.recenter()
        elif address == "/djir/preset/goto":
            await s.preset_goto(a[0], time=a[1] if len(a) > 1 else 2.0)
        elif address == "/djir/preset/save":
            await s.preset_save(a[0])
        elif address == "/djir/shutter":
            await s.camera("shutter")
        elif address == "/djir/record":
            await s.camera("record_start" if a[0] == "start" else "record_stop")
        elif address == "/djir/focus":
            await s.focus(a[0])

    async def _janitor(self) -> None:
        while True:
            await asyncio.sleep(1.0)
            now = time.monotonic()
            for p in list(self._peers.values()):
                if now - p.last_seen > self.config.peer_timeout_s:
                    self._peers.pop(p.addr, None)
                    await p.surface.close()

    # --- telemetry ------------------------------------------------------------------------

    async def _telemetry(self) -> None:
        connected: bool | None = None
        owner: str | None = None
        async with self.core.subscribe(self.config.rate_hz) as sub:
            async for t in sub:
                if t.connected != connected:
                    connected = t.connected
                    self._send(build_message("/djir/connected", int(connected)))
                name = "" if t.owner is None else t.owner.name
                if name != owner:
                    owner = name
                    self._send(build_message("/djir/owner", name))
                a = t.attitude
                if a is not None:
                    self._send(build_message("/djir/attitude", float(a.yaw), float(a.roll), float(a.pitch)))

    def _send(self, data: bytes) -> None:
        self._out.send(data)
        self.telemetry_sent += 1
