"""VISCA over IP server: PTZ controllers drive the gimbal as if it were a Sony PTZ camera.

``djir serve --visca HOST:PORT`` (Sony's port is 52381). Each peer (source address) is one
:class:`~djir.core.Surface` of kind ``visca``; datagrams are handled in arrival order by
one worker task. The codecs are in :mod:`djir.bridges.visca_protocol`; docs/visca.md has
the command table and the unit mapping.

Replies: a command is executed first (handed to the core), then gets ``ACK`` (``90 41 FF``)
and ``completion`` (``90 51 FF``; for an absolute/relative move when its time has run), or
only ``90 61 41 FF`` (command not executable) when the core refused it (out of range,
another surface holds a lock, the gimbal does not answer); an inquiry gets ``90 50 .. FF``.
An unsupported or malformed VISCA message gets ``90 60 02 FF`` (syntax error); a wrong
header length ``90 60 01 FF`` (message length); an unknown payload type the control error
``0F 02``. A datagram shorter than the 8-byte header cannot be answered (no sequence
number): it is dropped and counted. Every fault is counted in :attr:`ViscaBridge.stats` and
logged once per kind.

Safety: a pan-tilt drive is held for ``drive_timeout_s`` (1 s) after its last packet; the
bridge refreshes the core's speed (under the core's own 0.25 s deadman) until then, and
stops by itself when the controller goes silent. A drive stops at once on a stop packet,
IF_Clear, cancel, or when another surface takes control. Peers silent for
``peer_timeout_s`` are detached (their surface closed). Closing the bridge closes every
surface, which releases control.
"""

from __future__ import annotations

import asyncio
import logging
import time
from dataclasses import dataclass, field
from typing import Any

from ..core import GimbalCore, Surface
from ..errors import DjirError, FieldRangeError
from . import visca_protocol as vp
from ._base import OnceLog, UdpEndpoint, cancel_and_wait, spawn

__all__ = ["ViscaConfig", "ViscaBridge", "DEFAULT_PORT"]

log = logging.getLogger("djir.bridges.visca")
DEFAULT_PORT = 52381

#: Bounds of :class:`ViscaConfig` fields that are ``djir serve`` options (the CLI takes its
#: ranges from here).
MIN_MAX_SPEED_DPS, MAX_MAX_SPEED_DPS = 1.0, 360.0
MIN_DRIVE_TIMEOUT_S, MAX_DRIVE_TIMEOUT_S = 0.1, 10.0

#: Focus/zoom motor units per second for lens drive speed 0..7 (full travel 4095 units in
#: 27 s at speed 0, 3.4 s at speed 7).
LENS_RATE = tuple(150 * (p + 1) for p in range(8))


@dataclass(frozen=True)
class ViscaConfig:
    """``max_speed_dps``: deg/s of speed byte 0x18 (byte 1 is 0.5 deg/s, geometric between).
    ``drive_timeout_s``: a drive not refreshed (or stopped) within this stops by itself.
    ``refresh_hz``: how often a held drive refreshes the core's speed. ``lens``: which VISCA
    lens drive moves the focus motor (``focus`` or ``zoom``; the other answers "not
    executable"). ``invert_pan`` / ``invert_tilt``: flip a direction if a controller's
    left/right or up/down come out reversed. ``recall_time_s``: duration of a memory recall.
    ``peer_timeout_s``: a silent peer is detached. ``max_peers``: more are refused."""

    host: str = "127.0.0.1"
    port: int = DEFAULT_PORT
    max_speed_dps: float = 120.0
    drive_timeout_s: float = 1.0
    refresh_hz: float = 20.0
    lens: str = "focus"
    invert_pan: bool = False
    invert_tilt: bool = False
    recall_time_s: float = 2.0
    peer_timeout_s: float = 60.0
    max_peers: int = 16
    queue_size: int = 256

    def __post_init__(self) -> None:
        def rng(name: str, lo: float, hi: float) -> None:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
                raise FieldRangeError(name, v, f"{lo:g}..{hi:g}")

        rng("port", 0, 65535)
        rng("max_speed_dps", MIN_MAX_SPEED_DPS, MAX_MAX_SPEED_DPS)
        rng("drive_timeout_s", MIN_DRIVE_TIMEOUT_S, MAX_DRIVE_TIMEOUT_S)
        rng("refresh_hz", 5.0, 100.0)
        rng("recall_time_s", 0.1, 25.5)
        rng("peer_timeout_s", 1.0, 3600.0)
        rng("max_peers", 1, 1024)
        rng("queue_size", 1, 65536)
        if self.lens not in ("focus", "zoom"):
            raise FieldRangeError("lens", self.lens, "focus or zoom")


@dataclass
class _Peer:
    addr: Any
    surface: Surface | None
    last_seen: float
    last_seq: int | None = None
    drive: tuple[float, float] | None = None  # yaw, pitch deg/s being held
    drive_deadline: float = 0.0
    lens_dir: int = 0
    lens_rate: float = 0.0
    lens_pos: float = 0.0
    lens_deadline: float = 0.0
    lens_sent: int | None = None
    pending_move: asyncio.TimerHandle | None = None
    pending_seq: int = 0


@dataclass
class _Stats:
    datagrams: int = 0
    commands: int = 0
    inquiries: int = 0
    replies: int = 0
    drive_expiries: int = 0
    peers_refused: int = 0
    peers_timed_out: int = 0
    sequence_gaps: int = 0
    queue_overflow: int = 0
    faults: dict[str, int] = field(default_factory=dict)


class ViscaBridge:
    """``async with ViscaBridge(core, ViscaConfig(port=...)) as b:`` serves until closed."""

    def __init__(self, core: GimbalCore, config: ViscaConfig | None = None) -> None:
        self.core = core
        self.config = config or ViscaConfig()
        self._ep = UdpEndpoint()
        self._peers: dict[Any, _Peer] = {}
        self._queue: asyncio.Queue[tuple[bytes, Any, float]] = asyncio.Queue(self.config.queue_size)
        self._worker: asyncio.Task[None] | None = None
        self._ticker: asyncio.Task[None] | None = None
        self._s = _Stats()
        self._once = OnceLog(log)
        self._closed = False
        #: perf_counter() when the latest drive packet arrived (bench: drive -> bus latency)
        self.last_drive_rx: float | None = None

    # --- lifecycle ------------------------------------------------------------------------

    async def start(self) -> ViscaBridge:
        await self._ep.open(self._on_datagram, local=(self.config.host, self.config.port))
        self._worker = spawn(self._work(), "djir-visca-worker")
        self._ticker = spawn(self._tick(), "djir-visca-ticker")
        log.info("VISCA over IP on %s:%d", *self.address)
        return self

    @property
    def address(self) -> tuple[str, int]:
        return self._ep.local

    async def close(self) -> None:
        """Stop serving; close every peer's surface (releases control if one owns it)."""
        if self._closed:
            return
        self._closed = True
        self._ep.close()
        await cancel_and_wait(self._worker, self._ticker)
        peers = list(self._peers.values())
        self._peers.clear()
        for p in peers:
            await self._drop_peer(p)

    async def __aenter__(self) -> ViscaBridge:
        return await self.start()

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    @property
    def stats(self) -> dict[str, Any]:
        s = self._s
        return {
            "datagrams": s.datagrams,
            "commands": s.commands,
            "inquiries": s.inquiries,
            "replies": s.replies,
            "faults": dict(self._once.counts),
            "drive_expiries": s.drive_expiries,
            "peers": len(self._peers),
            "peers_refused": s.peers_refused,
            "peers_timed_out": s.peers_timed_out,
            "sequence_gaps": s.sequence_gaps,
            "queue_overflow": s.queue_overflow,
            "send_errors": self._ep.send_errors,
        }

    # --- receive --------------------------------------------------------------------------

    def _on_datagram(self, data: bytes, addr: Any) -> None:
        self._s.datagrams += 1
        try:
            self._queue.put_nowait((data, addr, time.perf_counter()))
        except asyncio.QueueFull:
            self._s.queue_overflow += 1
            self._once("queue_overflow", "VISCA: receive queue full, datagram from %s dropped", addr)

    async def _work(self) -> None:
        while True:
            data, addr, rx = await self._queue.get()
            try:
                await self._handle(data, addr, rx)
            except asyncio.CancelledError:
                raise
            except Exception:  # a bug here must not end the server
                self._once("internal_error", "VISCA: internal error handling %s", data.hex(" "))
                log.debug("VISCA internal error", exc_info=True)

    def _reply(self, addr: Any, ptype: int, seq: int, payload: bytes) -> None:
        self._s.replies += 1
        self._ep.send(vp.encode_packet(ptype, seq, payload), addr)

    def _peer(self, addr: Any) -> _Peer | None:
        p = self._peers.get(addr)
        now = time.monotonic()
        if p is None:
            if len(self._peers) >= self.config.max_peers:
                self._s.peers_refused += 1
                self._once("too_many_peers", "VISCA: more than %d peers; %s refused", self.config.max_peers, addr)
                return None
            p = _Peer(addr, None, now)
            self._peers[addr] = p
        p.last_seen = now
        return p

    def _surface(self, p: _Peer) -> Surface:
        if p.surface is None or p.surface.closed:
            host, port = p.addr[0], p.addr[1]
            p.surface = self.core.attach(name=f"visca {host}:{port}", kind="visca")
        return p.surface

    async def _handle(self, data: bytes, addr: Any, rx: float) -> None:
        try:
            pkt = vp.parse_packet(data)
        except vp.ViscaFrameError as exc:
            self._once(exc.reason, "%s (from %s)", exc, addr)
            if exc.sequence is None:
                return  # short header: nothing to answer with
            if exc.reason == "unknown_payload_type":
                self._reply(addr, vp.PayloadType.CONTROL_REPLY, exc.sequence, vp.CONTROL_ERROR_MESSAGE)
            else:
                self._reply(addr, vp.PayloadType.REPLY, exc.sequence, vp.error(vp.ErrorCode.MESSAGE_LENGTH))
            return
        p = self._peer(addr)
        if p is None:
            self._reply(addr, vp.PayloadType.REPLY, pkt.sequence, vp.error(vp.ErrorCode.BUFFER_FULL))
            return
        seq = pkt.sequence
        if pkt.payload_type == vp.PayloadType.CONTROL:
            if pkt.payload == vp.CONTROL_RESET:
                p.last_seq = None
                self._reply(addr, vp.PayloadType.CONTROL_REPLY, seq, vp.CONTROL_RESET)
            else:
                self._once("bad_control", "VISCA: unknown control payload %s from %s", pkt.payload.hex(" "), addr)
                self._reply(addr, vp.PayloadType.CONTROL_REPLY, seq, vp.CONTROL_ERROR_MESSAGE)
            return
        if pkt.payload_type in (vp.PayloadType.REPLY, vp.PayloadType.CONTROL_REPLY):
            self._once("reply_received", "VISCA: a reply (0x%04X) sent to the camera by %s", pkt.payload_type, addr)
            return  # replies are never answered (no reply loops)
        if p.last_seq is not None and seq != (p.last_seq + 1) & 0xFFFFFFFF:
            self._s.sequence_gaps += 1
        p.last_seq = seq
        if pkt.payload_type == vp.PayloadType.DEVICE_SETTING:
            self._once("unsupported", "VISCA: device setting command %s unsupported", pkt.payload.hex(" "))
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.SYNTAX))
            return
        # The 8x 01 / 8x 09 byte decides command or inquiry: controllers in the wild (the
        # visca-over-ip package among them) send inquiries with the command payload type.
        try:
            address, cmd = vp.parse_message(pkt.payload)
        except vp.ViscaSyntaxError as exc:
            self._once(exc.reason, "VISCA: syntax error from %s: %s", addr, exc)
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.SYNTAX))
            return
        if isinstance(cmd, vp.Inquiry):
            self._s.inquiries += 1
            self._inquiry(addr, seq, address, cmd)
            return
        self._s.commands += 1
        await self._command(p, seq, address, cmd, rx)

    # --- inquiries ------------------------------------------------------------------------

    def _inquiry(self, addr: Any, seq: int, address: int, q: vp.Inquiry) -> None:
        t = self.core.snapshot()
        data: bytes | None
        if q.what == "pantilt_position":
            a = t.attitude
            if a is None or not t.connected:
                data = None
            else:
                pan = a.yaw * (-1 if self.config.invert_pan else 1)
                tilt = a.pitch * (-1 if self.config.invert_tilt else 1)
                data = vp.encode_nibbles(vp.degrees_to_units(pan)) + vp.encode_nibbles(vp.degrees_to_units(tilt))
        elif q.what in ("focus_position", "zoom_position"):
            mine = (q.what == "focus_position") == (self.config.lens == "focus")
            data = vp.encode_nibbles(t.focus if (mine and t.focus is not None) else 0, signed=False)
        else:  # power
            data = b"\x02"
        if data is None:
            self._once("not_executable", "VISCA: inquiry %s not executable (no attitude)", q.what)
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.NOT_EXECUTABLE, 0, address))
        else:
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.completion(0, data, address))

    # --- commands -------------------------------------------------------------------------

    def _speeds(self, d: vp.PanTiltDrive) -> tuple[float, float]:
        mx = self.config.max_speed_dps
        yaw = d.pan * vp.speed_byte_to_dps(d.pan_speed, mx) if d.pan else 0.0
        pitch = d.tilt * vp.speed_byte_to_dps(d.tilt_speed, mx) if d.tilt else 0.0
        if self.config.invert_pan:
            yaw = -yaw
        if self.config.invert_tilt:
            pitch = -pitch
        return yaw + 0.0, pitch + 0.0

    def _finish_pending(self, p: _Peer, address: int) -> None:
        if p.pending_move is not None:
            p.pending_move.cancel()
            p.pending_move = None
            self._reply(p.addr, vp.PayloadType.REPLY, p.pending_seq, vp.completion(1, b"", address))

    async def _command(self, p: _Peer, seq: int, address: int, cmd: vp.ViscaCommand, rx: float) -> None:
        addr = p.addr
        if isinstance(cmd, vp.IfClear):
            if p.pending_move is not None:
                p.pending_move.cancel()
                p.pending_move = None
            await self._stop_drive(p)
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.completion(0, b"", address))
            return
        if isinstance(cmd, vp.Cancel):
            if cmd.socket == 1 and p.pending_move is not None:
                p.pending_move.cancel()
                p.pending_move = None
                await self._run(p, lambda s: s.stop())
                self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.CANCELLED, 1, address))
            else:
                self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.NO_SOCKET, cmd.socket, address))
            return
        if isinstance(cmd, vp.LensDrive | vp.FocusDirect):
            lens = cmd.lens if isinstance(cmd, vp.LensDrive) else "focus"
            if lens != self.config.lens:
                self._once("lens_" + lens, "VISCA: %s commands are not executable (lens = %s)", lens, self.config.lens)
                self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.NOT_EXECUTABLE, 1, address))
                return
        self._finish_pending(p, address)
        ok = True
        if isinstance(cmd, vp.PanTiltDrive):
            yaw, pitch = self._speeds(cmd)
            self.last_drive_rx = rx
            if yaw == 0.0 and pitch == 0.0:
                p.drive = None
                ok = await self._run(p, lambda s: s.stop())
            else:
                p.drive = (yaw, pitch)
                p.drive_deadline = time.monotonic() + self.config.drive_timeout_s
                ok = await self._run(p, lambda s: s.speed(yaw=yaw, pitch=pitch, roll=0.0))
                if not ok:
                    p.drive = None
        elif isinstance(cmd, vp.PanTiltPosition):
            p.drive = None
            ok = await self._position(p, seq, address, cmd)
            if ok:
                self._reply(addr, vp.PayloadType.REPLY, seq, vp.ack(1, address))
                return  # completion when the move's time has run
        elif isinstance(cmd, vp.PanTiltHome):
            p.drive = None
            ok = await self._run(p, lambda s: s.recenter())
        elif isinstance(cmd, vp.Memory):
            name = str(cmd.number)
            if cmd.action == "set":
                ok = await self._run(p, lambda s: s.preset_save(name))
            elif cmd.action == "recall":
                p.drive = None
                ok = await self._run(p, lambda s: s.preset_goto(name, time=self.config.recall_time_s))
            else:
                ok = await self._run(p, lambda s: s.preset_delete(name))
        elif isinstance(cmd, vp.LensDrive):
            ok = await self._lens_drive(p, cmd)
        elif isinstance(cmd, vp.FocusDirect):
            p.lens_dir = 0
            ok = await self._run(p, lambda s: s.focus(cmd.position))
        self._done(addr, seq, address, ok)

    def _done(self, addr: Any, seq: int, address: int, ok: bool) -> None:
        """Executed: ACK then completion. Refused: the error alone, no ACK (as Sony's heads
        do for "command not executable"), so a client waiting for the first reply sees it."""
        if ok:
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.ack(1, address))
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.completion(1, b"", address))
        else:
            self._reply(addr, vp.PayloadType.REPLY, seq, vp.error(vp.ErrorCode.NOT_EXECUTABLE, 1, address))

    async def _run(self, p: _Peer, fn: Any) -> bool:
        """Run ``fn(surface)``; a DjirError (range, denied, timeout, disconnected) -> False."""
        try:
            await fn(self._surface(p))
        except DjirError as exc:
            key = type(exc).__name__
            self._once("not_executable:" + key, "VISCA: command from %s not executable: %s", p.addr, exc)
            return False
        return True

    async def _position(self, p: _Peer, seq: int, address: int, cmd: vp.PanTiltPosition) -> bool:
        sign_p = -1 if self.config.invert_pan else 1
        sign_t = -1 if self.config.invert_tilt else 1
        yaw = vp.units_to_degrees(cmd.pan) * sign_p
        pitch = vp.units_to_degrees(cmd.tilt) * sign_t
        att = self.core.snapshot().attitude
        if cmd.relative:
            dy, dp = abs(yaw), abs(pitch)
        elif att is not None:
            dy, dp = abs(yaw - att.yaw), abs(pitch - att.pitch)
        else:
            dy = dp = 0.0
        mx = self.config.max_speed_dps
        duration = max(dy / vp.speed_byte_to_dps(cmd.pan_speed, mx), dp / vp.speed_byte_to_dps(cmd.tilt_speed, mx))
        duration = round(min(25.5, max(0.1, duration)), 1)
        if cmd.relative:
            ok = await self._run(p, lambda s: s.move_by(yaw=yaw, pitch=pitch, time=duration))
        else:
            ok = await self._run(p, lambda s: s.move(yaw=yaw, pitch=pitch, time=duration))
        if ok:
            p.pending_seq = seq
            reply = vp.completion(1, b"", address)

            def done() -> None:
                p.pending_move = None
                self._reply(p.addr, vp.PayloadType.REPLY, seq, reply)

            p.pending_move = asyncio.get_running_loop().call_later(duration, done)
        return ok

    async def _lens_drive(self, p: _Peer, cmd: vp.LensDrive) -> bool:
        if cmd.direction == 0:
            p.lens_dir = 0
            return True
        if p.lens_dir == 0:
            f = self.core.snapshot().focus
            p.lens_pos = float(f if f is not None else (p.lens_sent if p.lens_sent is not None else 2048))
        p.lens_dir = cmd.direction
        p.lens_rate = float(LENS_RATE[cmd.speed])
        p.lens_deadline = time.monotonic() + self.config.drive_timeout_s
        return True

    async def _stop_drive(self, p: _Peer) -> None:
        p.lens_dir = 0
        if p.drive is not None:
            p.drive = None
            if p.surface is not None and p.surface.is_owner:
                await self._run(p, lambda s: s.stop())

    # --- the ticker: drive refresh and expiry, lens drives, idle peers --------------------

    async def _tick(self) -> None:
        period = 1.0 / self.config.refresh_hz
        last = time.monotonic()
        while True:
            await asyncio.sleep(period)
            now = time.monotonic()
            dt, last = now - last, now
            for p in list(self._peers.values()):
                try:
                    await self._tick_peer(p, now, dt)
                except asyncio.CancelledError:
                    raise
                except Exception:
                    self._once("internal_error", "VISCA: internal error in the ticker for %s", p.addr)
                    log.debug("VISCA ticker error", exc_info=True)

    async def _tick_peer(self, p: _Peer, now: float, dt: float) -> None:
        s = p.surface
        if p.drive is not None:
            if s is None or not s.is_owner:
                p.drive = None  # another surface took over: do not fight it
            elif now >= p.drive_deadline:
                p.drive = None
                self._s.drive_expiries += 1
                log.info("VISCA: drive from %s not refreshed for %.2f s: stopped", p.addr, self.config.drive_timeout_s)
                await self._run(p, lambda s: s.stop())
            else:
                yaw, pitch = p.drive
                await self._run(p, lambda s: s.speed(yaw=yaw, pitch=pitch, roll=0.0))
        if p.lens_dir:
            if now >= p.lens_deadline:
                p.lens_dir = 0
                self._s.drive_expiries += 1
            else:
                p.lens_pos = min(4095.0, max(0.0, p.lens_pos + p.lens_dir * p.lens_rate * dt))
                pos = round(p.lens_pos)
                if pos != p.lens_sent:
                    p.lens_sent = pos
                    await self._run(p, lambda s: s.focus(pos))
        if now - p.last_seen > self.config.peer_timeout_s and p.drive is None and p.pending_move is None:
            self._peers.pop(p.addr, None)
            self._s.peers_timed_out += 1
            await self._drop_peer(p)

    async def _drop_peer(self, p: _Peer) -> None:
        if p.pending_move is not None:
            p.pending_move.cancel()
            p.pending_move = None
        p.drive = None
        p.lens_dir = 0
        if p.surface is not None:
            s, p.surface = p.surface, None
            try:
                await s.close()
            except DjirError as exc:  # the core is gone or its release failed: logged there
                log.debug("VISCA: closing %s: %s", s, exc)
