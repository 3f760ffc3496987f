"""The emulator: a :class:`~djir.emulator.model.GimbalModel` on a python-can bus.

One receive thread reads CAN frames, reassembles packets sent on 0x223, decodes them with
the protocol registry, lets the model act and answers on 0x222 immediately (through the
fault injector). Everything time-based runs as timers on the emulator's clock.

Locks, always taken in this order: ``_rx_lock`` (one frame is being handled), ``_lock``
(the model), ``_send_lock`` (the CAN frames of one packet never interleave with another's),
``_stats_lock`` (the counters; a leaf).
"""

from __future__ import annotations

import dataclasses
import logging
import random
import threading
import time
from collections.abc import Callable
from types import TracebackType
from typing import Any

import can

from ..angle_order import LegacyAngleOrder
from ..errors import DecodeError
from ..protocol.commands import gimbal as g
from ..protocol.commands._base import Command, Push, Reply, ReturnCode, StatusReply
from ..protocol.message import ReplyLayout, command_packet, reply_packet
from ..protocol.packet import CMD_TYPE_NO_REPLY, Packet
from ..protocol.registry import REGISTRY
from ..protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID, FrameReceiver, segment
from ..protocol.stream import StreamError
from .clock import Clock, RealClock, TimerHandle, VirtualClock
from .config import EmulatorConfig, Faults
from .model import GimbalModel, Rejected
from .state import EmulatorState, EmulatorStats

__all__ = ["Emulator", "HEARTBEAT_ID", "FOCUS_WHEEL_ID"]

_log = logging.getLogger("djir.emulator")

#: Background traffic IDs (docs/protocol.md, Transport).
HEARTBEAT_ID = 0x426
FOCUS_WHEEL_ID = 0x530

_BACKGROUND_TICK_S = 0.01


class Emulator:
    """A virtual DJI RS gimbal answering on ``bus``.

    ``bus`` is any python-can bus (``virtual``, ``socketcan``, an adapter, or a
    :class:`~djir.emulator.slcan.SlcanPtyBus`). The emulator never shuts down a bus it was
    given; with ``own_bus=True`` (used by :meth:`on_pty`) it does, in :meth:`stop`.
    ``clock`` is None for real time (the emulator then owns a :class:`RealClock`) or a
    :class:`VirtualClock` the caller advances.

    Use it as a context manager, or call :meth:`start` and :meth:`stop` (idempotent;
    ``stop`` joins every thread it started).
    """

    def __init__(
        self,
        bus: can.BusABC,
        config: EmulatorConfig | None = None,
        clock: Clock | None = None,
        *,
        own_bus: bool = False,
    ) -> None:
        self._bus = bus
        self._own_bus = own_bus
        self._config = config if config is not None else EmulatorConfig()
        self._own_clock = clock is None
        self._clock: Clock = clock if clock is not None else RealClock()
        self._lock = threading.RLock()
        self._rx_lock = threading.Lock()
        self._send_lock = threading.Lock()
        self._stats_lock = threading.Lock()  # a leaf: nothing is taken while holding it
        self._model = GimbalModel(self._config, self._clock.now())
        self._receiver = FrameReceiver(rx_id=HOST_TX_ID)
        self._stats = EmulatorStats()
        self._fault_rng = random.Random(self._config.faults.seed)
        self._bg_rng = random.Random(self._config.seed ^ 0x426)
        self._seq = 0
        self._thread: threading.Thread | None = None
        self._stopping = threading.Event()
        self._drain_waiting = 0
        self._running = False
        self._bus_closed = False
        self._model_timer: TimerHandle | None = None
        self._push_timer: TimerHandle | None = None
        self._autotune_timer: TimerHandle | None = None
        self._background_timer: TimerHandle | None = None
        self._reorder_timer: TimerHandle | None = None
        self._held: list[bytes] = []
        self._delayed: set[TimerHandle] = set()
        self._push_origin = 0.0
        self._push_k = 1
        self._listeners: list[tuple[Callable[[str], None], bool]] = []
        self.error: BaseException | None = None
        """The last exception the receive thread met (the bus went away, ...), if any."""

    # --- construction helpers ---------------------------------------------------------

    @classmethod
    def on_pty(cls, config: EmulatorConfig | None = None, clock: Clock | None = None) -> Emulator:
        """An emulator behind a new slcan pseudo-terminal (see :attr:`pty_path`); it owns
        the pseudo-terminal and closes it on :meth:`stop` (so it runs once)."""
        from .slcan import SlcanPtyBus

        return cls(SlcanPtyBus(), config, clock, own_bus=True)

    # --- lifetime ---------------------------------------------------------------------

    def start(self) -> Emulator:
        """Start the receive thread (and the real clock, if the emulator owns one)."""
        with self._lock:
            if self._running:
                return self
            if self._bus_closed:
                raise RuntimeError("this emulator shut its own bus down when it stopped; create a new one")
            self._running = True
            self._stopping.clear()
            self._model.update(self._clock.now())
        if self._own_clock:
            self._clock.start()
        if isinstance(self._clock, VirtualClock):
            self._clock.add_sync_hook(self.drain)
        self._restart_background()
        self._schedule_push(restart=True)
        self._thread = threading.Thread(target=self._rx_loop, name="djir-emulator-rx", daemon=True)
        self._thread.start()
        _log.info(
            "emulator started: layout %s, push %g Hz", ReplyLayout(self._config.layout).value, self._config.push_rate_hz
        )
        return self

    def stop(self) -> None:
        """Stop and join the receive thread, cancel every timer, release what it owns."""
        with self._lock:
            was_running = self._running
            self._running = False
        self._stopping.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5.0)
        self._thread = None
        if isinstance(self._clock, VirtualClock):
            self._clock.remove_sync_hook(self.drain)
        with self._lock:
            for timer in (
                self._model_timer,
                self._push_timer,
                self._autotune_timer,
                self._background_timer,
                self._reorder_timer,
                *self._delayed,
            ):
                if timer is not None:
                    timer.cancel()
            self._model_timer = self._push_timer = self._autotune_timer = None
            self._background_timer = self._reorder_timer = None
            self._delayed.clear()
            self._held.clear()
        if self._own_clock:
            self._clock.stop()
        if self._own_bus and not self._bus_closed:
            self._bus_closed = True
            try:
                self._bus.shutdown()
            except Exception:  # pragma: no cover - shutting down a broken bus
                _log.debug("bus shutdown failed", exc_info=True)
        if was_running:
            _log.info("emulator stopped")

    def __enter__(self) -> Emulator:
        return self.start()

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.stop()

    @property
    def running(self) -> bool:
        return self._running

    # --- what tests and tools look at -------------------------------------------------

    @property
    def bus(self) -> can.BusABC:
        return self._bus

    @property
    def clock(self) -> Clock:
        return self._clock

    @property
    def config(self) -> EmulatorConfig:
        return self._config

    @property
    def pty_path(self) -> str | None:
        """The slcan pseudo-terminal's path when the bus is one, else None."""
        path = getattr(self._bus, "pty_path", None)
        return path if isinstance(path, str) else None

    @property
    def state(self) -> EmulatorState:
        """A snapshot of the model, brought up to the clock's current time."""
        with self._lock:
            self._update_model()
            return self._model.snapshot()

    @property
    def stats(self) -> EmulatorStats:
        """A snapshot of the counters (see :class:`~djir.emulator.state.EmulatorStats`)."""
        with self._stats_lock:
            return dataclasses.replace(self._stats)

    def configure(self, **changes: Any) -> EmulatorConfig:
        """Change settings while running (``emu.configure(layout="legacy", faults=Faults(drop=0.5))``).

        Motion and state are kept; a new ``faults`` re-seeds the fault generator; new
        push or background rates apply from now.
        """
        with self._lock:
            new = dataclasses.replace(self._config, **changes)
            old = self._config
            self._config = new
            self._model.reconfigure(new)
            if new.faults != old.faults:
                self._fault_rng = random.Random(new.faults.seed)
            running = self._running
        if running:
            if (new.heartbeat_hz, new.focus_wheel_hz) != (old.heartbeat_hz, old.focus_wheel_hz):
                self._restart_background()
            if new.push_rate_hz != old.push_rate_hz:
                self._schedule_push(restart=True)
        return new

    def set_handle(self, yaw: float = 0.0, roll: float = 0.0, pitch: float = 0.0) -> None:
        """Turn the handle to this orientation (degrees). In lock mode the camera holds
        its attitude and the joints absorb the turn; in yaw-follow and sport modes the
        camera's yaw turns with the handle."""
        with self._lock:
            self._model.set_handle(self._clock.now(), yaw, roll, pitch)

    def add_listener(self, listener: Callable[[str], None], *, details: bool = False) -> None:
        """Call ``listener(line)`` with each human-readable log line (what ``djir sim``
        prints). With ``details`` it also gets a line per parameter push."""
        with self._lock:
            self._listeners.append((listener, details))

    # --- receiving --------------------------------------------------------------------

    def drain(self) -> int:
        """Handle, in this thread, every frame the bus has already delivered; return how many.

        :class:`VirtualClock` calls this at the start of every ``advance()``, so commands
        sent before the call take effect at the current virtual time.
        """
        n = 0
        with self._lock:
            self._drain_waiting += 1
        try:
            with self._rx_lock:
                while True:
                    try:
                        msg = self._recv(0.0)
                    except (can.CanError, OSError, ValueError):
                        break  # the bus is gone: recorded in .error; the clock goes on
                    if msg is None:
                        break
                    self._on_frame(msg)
                    n += 1
        finally:
            with self._lock:
                self._drain_waiting -= 1
        return n

    def feed(self, msg: can.Message) -> None:
        """Handle one CAN frame as if the bus had delivered it."""
        with self._rx_lock:
            self._on_frame(msg)

    def _recv(self, timeout: float) -> can.Message | None:
        try:
            msg = self._bus.recv(timeout=timeout)
        except (can.CanError, OSError, ValueError) as exc:
            # ValueError: a closed serial port; CanError: the bus went away.
            self.error = exc
            raise
        return msg if isinstance(msg, can.Message) else None

    def _rx_loop(self) -> None:
        poll = 0.005 if isinstance(self._clock, VirtualClock) else 0.05
        failures = 0
        while not self._stopping.is_set():
            try:
                with self._rx_lock:
                    msg = self._recv(poll)
                    if msg is not None:
                        self._on_frame(msg)
                failures = 0
            except (can.CanError, OSError, ValueError) as exc:
                failures += 1
                if failures == 1:
                    _log.error("emulator: receiving failed: %s", exc)
                self._stopping.wait(min(0.5, 0.01 * failures))
            except Exception as exc:  # a bug in handling one frame must not kill the gimbal
                self.error = exc
                _log.exception("emulator: handling a frame failed")
            if self._drain_waiting:
                time.sleep(0.0005)  # let a waiting drain() take the lock

    def _on_frame(self, msg: can.Message) -> None:
        if msg.is_error_frame:
            self._bump("foreign_frames")
            return
        with self._lock:
            if not self._receiver.accepts(
                msg.arbitration_id, is_extended=msg.is_extended_id, is_remote=msg.is_remote_frame
            ):
                self._bump("foreign_frames")
                return
            self._bump("frames_received")
            items = self._receiver.feed_frame(
                msg.arbitration_id, bytes(msg.data), is_extended=msg.is_extended_id, is_remote=msg.is_remote_frame
            )
            for item in items:
                if isinstance(item, StreamError):
                    self._count_stream_error(item)
                else:
                    self._on_packet(item)

    def _count_stream_error(self, err: StreamError) -> None:
        """Count what the reassembler dropped. Nothing goes on the bus (a gimbal stays
        silent), but the log says it, since a wrong CRC is the classic bring-up bug."""
        if err.kind in ("bad_crc16", "bad_crc32"):
            self._bump("bad_crc")
            which = "CRC16 (header)" if err.kind == "bad_crc16" else "CRC32 (packet)"
            self._say(
                f"dropped silently: bad {which} on 0x223; check the CRC parameters "
                "(a reflected implementation starts from 0x3AA3, not 0xC55C)"
            )
        elif err.kind == "bad_length":
            self._bump("bad_length")
        elif err.kind == "skipped":
            self._bump("skipped_bytes", err.nbytes)
            self._say(f"skipped {err.nbytes} byte(s) on 0x223 that do not start a packet (no SOF 0xAA)")

    def _on_packet(self, pkt: Packet) -> None:
        self._bump("packets_received")
        self._update_model()
        if pkt.is_encrypted:
            self._bump("encrypted_dropped")
            self._say(f"seq {pkt.seq:#06x}: encrypted packet dropped (no key exists)")
            return
        if pkt.is_reply:
            self._bump("replies_ignored")
            return
        want_reply = pkt.reply_type != CMD_TYPE_NO_REPLY
        data = pkt.data
        if len(data) < 2:
            self._bump("parse_errors")
            self._say(f"seq {pkt.seq:#06x}: command shorter than CmdSet/CmdID, dropped")
            return
        cmd_set, cmd_id, payload = data[0], data[1], bytes(data[2:])
        key = f"{cmd_set:02X}/{cmd_id:02X}"
        spec = REGISTRY.get((cmd_set, cmd_id))
        if spec is None or spec.is_push:
            self._bump("unknown_commands")
            what = "unknown command" if spec is None else f"{spec.name} is a gimbal push, not a command"
            self._say(f"seq {pkt.seq:#06x} {key}: {what}" + (", answered 0x01" if want_reply else ""))
            if want_reply:
                self._bump("parse_errors")
                self._reply(cmd_set, cmd_id, StatusReply(ReturnCode.PARSE_ERROR), pkt.seq)
            return
        if (cmd_set, cmd_id) == (0x0E, 0x01) and len(payload) == 7 and payload[6] & 0x77:
            # Speed control with reserved ctrl bits (peers send 0x40/0x04 for 0x80/0x08):
            # firmware ignores them, so such a host simply never takes control.
            self._say(
                f"seq {pkt.seq:#06x} {key} {spec.name}: ctrl 0x{payload[6]:02x} has reserved bits set, ignored "
                "(take-over is bit 7 = 0x80, ignore-focal-length bit 3 = 0x08)"
            )
            payload = payload[:6] + bytes([payload[6] & 0x88])
        try:
            cmd = spec.decode_command(payload)
        except DecodeError as exc:
            self._bump("parse_errors")
            answered = want_reply and spec.decode_reply_body is not None
            self._say(f"seq {pkt.seq:#06x} {key} {spec.name}: {exc}" + (" -> 0x01 parse error" if answered else ""))
            if answered:
                self._reply(cmd_set, cmd_id, StatusReply(ReturnCode.PARSE_ERROR), pkt.seq)
            return
        self._bump("commands_handled")
        now = self._clock.now()
        try:
            reply, note = self._model.handle_command(cmd, now)
        except Rejected as rej:
            self._bump("execution_failures")
            self._say(
                f"seq {pkt.seq:#06x} {key} {spec.name}: refused ({rej.reason})"
                + (f" -> 0x{rej.return_code:02x}" if want_reply else "")
            )
            if want_reply:
                self._reply(cmd_set, cmd_id, StatusReply(rej.return_code), pkt.seq)
            return
        except Exception as exc:  # a model bug: answer like firmware with an internal fault
            self.error = exc
            self._bump("execution_failures")
            _log.exception("emulator: %s failed", spec.name)
            self._say(
                f"seq {pkt.seq:#06x} {key} {spec.name}: internal error ({exc})" + (" -> 0xff" if want_reply else "")
            )
            if want_reply:
                self._reply(cmd_set, cmd_id, StatusReply(ReturnCode.UNDEFINED_ERROR), pkt.seq)
            return
        if reply is not None and self._config.silent_autotune_track and isinstance(cmd, (g.AutoTune, g.ActiveTrack)):
            reply = None  # the document shows no reply frame for 0E/0F and 0E/11
            note += "; silent_autotune_track"
        answered = want_reply and reply is not None
        self._say(f"seq {pkt.seq:#06x} {key} {spec.name}: {note}" + ("" if answered else " (no reply)"))
        if answered:
            assert reply is not None
            self._reply(cmd_set, cmd_id, reply, pkt.seq)
        else:
            self._bump("no_reply")
        self._after_command(cmd, now)

    def _after_command(self, cmd: Command, now: float) -> None:
        if isinstance(cmd, g.SetPush):
            self._schedule_push(restart=False)
        elif isinstance(cmd, g.AutoTune):
            if self._model.autotune_status in (g.AutoTuneState.RUNNING, g.AutoTuneState.DONE) and cmd.start:
                self._send_autotune_push()
                self._schedule_autotune()
            elif not cmd.start:
                self._send_autotune_push()
                if self._autotune_timer is not None:
                    self._autotune_timer.cancel()
                    self._autotune_timer = None
        self._schedule_model_timer()

    # --- time-based behaviour ---------------------------------------------------------

    def _update_model(self) -> None:
        for event in self._model.update(self._clock.now()):
            self._say(event)

    def _schedule_model_timer(self) -> None:
        """One timer at the model's next state change, so the log (and the state flags)
        change on time even when nobody asks."""
        if self._model_timer is not None:
            self._model_timer.cancel()
            self._model_timer = None
        when = self._model.next_event_time()
        if when is not None and when <= self._clock.now():
            self._update_model()  # due already (a zero duration): happen now, not in a timer loop
            when = self._model.next_event_time()
        if when is not None and when > self._clock.now() and self._running:
            self._model_timer = self._clock.call_at(when, self._on_model_timer)

    def _on_model_timer(self) -> None:
        with self._lock:
            self._model_timer = None
            if not self._running:
                return
            self._update_model()
            self._schedule_model_timer()

    def _schedule_push(self, *, restart: bool) -> None:
        """Pushes fire at ``origin + k / rate`` (k = 1, 2, ...): no drift, whatever the
        clock's step. Re-enabling while enabled keeps the schedule."""
        with self._lock:
            if not self._running:
                return
            enabled = self._model.push_enabled
            if not enabled or restart:
                if self._push_timer is not None:
                    self._push_timer.cancel()
                    self._push_timer = None
            if enabled and self._push_timer is None:
                self._push_origin = self._clock.now()
                self._push_k = 1
                self._push_timer = self._clock.call_at(self._push_time(), self._on_push)

    def _push_time(self) -> float:
        return self._push_origin + self._push_k / self._config.push_rate_hz

    def _on_push(self) -> None:
        with self._lock:
            self._push_timer = None
            if not self._running or not self._model.push_enabled:
                return
            self._update_model()
            push = self._model.parameter_push()
            self._send_push(push)
            self._bump("pushes_sent")
            if any(details for _, details in self._listeners):
                self._say(
                    f"push 0E/08: attitude yaw {push.yaw:.1f} roll {push.roll:.1f} pitch {push.pitch:.1f}, "
                    f"joint yaw {push.joint_yaw:.1f} roll {push.joint_roll:.1f} pitch {push.joint_pitch:.1f}",
                    detail=True,
                )
            self._push_k += 1
            # A real-time clock that fell behind skips pushes rather than bursting them.
            now = self._clock.now()
            while self._push_time() < now:
                self._push_k += 1
            self._push_timer = self._clock.call_at(self._push_time(), self._on_push)

    def _schedule_autotune(self) -> None:
        """While auto-tune runs: a 0E/10 push at ``start + k / autotune_push_hz``, and one
        exactly at the end (the "done" push)."""
        if self._autotune_timer is not None:
            self._autotune_timer.cancel()
            self._autotune_timer = None
        if self._model.autotune_status != g.AutoTuneState.RUNNING or not self._running:
            return
        start, end = self._model.autotune_window()
        period = 1.0 / self._config.autotune_push_hz
        k = int((self._clock.now() - start) / period + 1e-9) + 1
        self._autotune_timer = self._clock.call_at(min(start + k * period, end), self._on_autotune)

    def _on_autotune(self) -> None:
        with self._lock:
            self._autotune_timer = None
            if not self._running:
                return
            self._update_model()
            self._send_autotune_push()
            self._schedule_autotune()

    def _send_autotune_push(self) -> None:
        push = self._model.autotune_push(self._clock.now())
        self._send_push(push)
        self._bump("autotune_pushes")
        self._say(f"push 0E/10: auto-tune {push.status.name.lower()} {push.progress}%")

    def _restart_background(self) -> None:
        """Background frames: by ``t`` seconds after (re)start, ``floor(rate * t)`` frames of
        each ID have been sent, in ticks of 10 ms (exact counts, no drift)."""
        with self._lock:
            if self._background_timer is not None:
                self._background_timer.cancel()
                self._background_timer = None
            if not self._running:
                return
            self._bg_origin = self._clock.now()
            self._bg_k = 0
            self._bg_sent = {HEARTBEAT_ID: 0, FOCUS_WHEEL_ID: 0}
            if self._config.heartbeat_hz or self._config.focus_wheel_hz:
                self._schedule_background()

    def _schedule_background(self) -> None:
        self._bg_k += 1
        when = self._bg_origin + self._bg_k * _BACKGROUND_TICK_S
        self._background_timer = self._clock.call_at(when, self._on_background)

    def _on_background(self) -> None:
        with self._lock:
            self._background_timer = None
            if not self._running:
                return
            elapsed = self._clock.now() - self._bg_origin
            frames: list[can.Message] = []
            for can_id, rate in (
                (HEARTBEAT_ID, self._config.heartbeat_hz),
                (FOCUS_WHEEL_ID, self._config.focus_wheel_hz),
            ):
                due = int(rate * elapsed + 1e-9) - self._bg_sent[can_id]
                self._bg_sent[can_id] += max(0, due)
                # A real-time clock that fell far behind (a stalled machine) drops the
                # backlog instead of bursting it: at most 0.1 s worth per tick.
                due = min(due, int(rate * 0.1) + 1)
                for _ in range(due):
                    data = self._bg_rng.getrandbits(64).to_bytes(8, "little")
                    frames.append(can.Message(arbitration_id=can_id, is_extended_id=False, data=data))
            self._schedule_background()
        sent = 0
        with self._send_lock:
            for msg in frames:
                if self._send_frame(msg):
                    sent += 1
        if sent:
            self._bump("background_frames", sent)

    # --- sending ----------------------------------------------------------------------

    def _next_seq(self) -> int:
        self._seq = (self._seq + 1) & 0xFFFF
        return self._seq

    def _send_push(self, push: Push) -> None:
        raw = command_packet(push, self._next_seq(), cmd_type=CMD_TYPE_NO_REPLY).encode()
        self._transmit(raw)

    def _reply(self, cmd_set: int, cmd_id: int, reply: Reply, seq: int) -> None:
        config = self._config
        if (
            isinstance(reply, g.AnglesReply)
            and config.layout is ReplyLayout.LEGACY
            and config.legacy_angle_order is LegacyAngleOrder.YAW_PITCH_ROLL
        ):
            # The quirk: yaw, pitch, roll on the wire where the document has yaw, roll, pitch.
            reply = g.AnglesReply(reply.return_code, reply.data_type, yaw=reply.yaw, roll=reply.pitch, pitch=reply.roll)
        raw = reply_packet(cmd_set, cmd_id, reply, seq, layout=config.layout).encode()
        self._faulty_send(raw)

    def _faulty_send(self, raw: bytes) -> None:
        faults: Faults = self._config.faults
        if not faults.any:
            self._send_reply_bytes(raw)
            return
        rng = self._fault_rng
        if rng.random() < faults.drop:
            self._bump("replies_dropped")
            self._say("fault: reply dropped")
            return
        if rng.random() < faults.corrupt:
            i = rng.randrange(12, len(raw))  # DATA or CRC32: the header still frames it
            raw = raw[:i] + bytes([raw[i] ^ (1 << rng.randrange(8))]) + raw[i + 1 :]
            self._bump("replies_corrupted")
            self._say("fault: reply corrupted")
        copies = 1
        if rng.random() < faults.duplicate:
            copies = 2
            self._bump("replies_duplicated")
            self._say("fault: reply duplicated")
        if rng.random() < faults.delay:
            self._bump("replies_delayed")
            self._say(f"fault: reply delayed {faults.delay_s:g} s")
            handle: TimerHandle | None = None

            def later() -> None:
                with self._lock:
                    if handle is not None:
                        self._delayed.discard(handle)
                    if self._running:
                        for _ in range(copies):
                            self._send_reply_bytes(raw)

            handle = self._clock.call_later(faults.delay_s, later)
            self._delayed.add(handle)
            return
        if rng.random() < faults.reorder and not self._held:
            self._bump("replies_reordered")
            self._say("fault: reply held back (sent after the next one)")
            self._held = [raw] * copies
            self._reorder_timer = self._clock.call_later(faults.reorder_hold_s, self._release_held)
            return
        for _ in range(copies):
            self._send_reply_bytes(raw)

    def _release_held(self) -> None:
        with self._lock:
            self._reorder_timer = None
            held, self._held = self._held, []
            if self._running:
                for raw in held:
                    self._transmit(raw, reply=True)

    def _send_reply_bytes(self, raw: bytes) -> None:
        self._transmit(raw, reply=True)
        if self._held:
            held, self._held = self._held, []
            if self._reorder_timer is not None:
                self._reorder_timer.cancel()
                self._reorder_timer = None
            for h in held:
                self._transmit(h, reply=True)

    def _transmit(self, raw: bytes, *, reply: bool = False) -> None:
        with self._send_lock:
            for chunk in segment(raw):
                msg = can.Message(arbitration_id=GIMBAL_TX_ID, is_extended_id=False, data=chunk)
                if not self._send_frame(msg):
                    return  # the rest of this packet is useless without the lost frame
        if reply:
            self._bump("replies_sent")

    def _send_frame(self, msg: can.Message) -> bool:
        try:
            self._bus.send(msg, timeout=0.1)
        except (can.CanError, OSError, ValueError) as exc:
            self._bump("send_errors")
            _log.warning("emulator: sending on 0x%03X failed: %s", msg.arbitration_id, exc)
            return False
        if msg.arbitration_id == GIMBAL_TX_ID:
            self._bump("frames_sent")
        return True

    # --- bookkeeping ------------------------------------------------------------------

    def _bump(self, name: str, n: int = 1) -> None:
        with self._stats_lock:
            setattr(self._stats, name, getattr(self._stats, name) + n)

    def _say(self, line: str, *, detail: bool = False) -> None:
        _log.log(logging.DEBUG if detail else logging.INFO, "%s", line)
        for listener, details in list(self._listeners):
            if detail and not details:
                continue
            try:
                listener(line)
            except Exception:  # pragma: no cover - a listener's bug is not the gimbal's
                _log.debug("emulator listener failed", exc_info=True)
