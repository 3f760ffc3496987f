"""Managed command streams: speed control and focus-motor position.

Why a stream: the gimbal drops speed control 0.5 s after the last 0E/01 command (its
fail-safe). A one-off speed command therefore moves the gimbal for half a second; holding a
speed means re-sending it. A stream re-sends the latest target at a fixed rate (default
20 Hz, 50 ms, ten times inside the fail-safe) from an event-loop timer the client owns, and on leaving
the ``async with`` block -- normally, by exception or by cancellation -- sends zero speed
and then releases control (ctrl bit 7 clear), waiting for the gimbal to acknowledge both.

A stream left running when the interpreter exits (no ``async with``, no ``stop()``) is
stopped by the session's exit guard (see :mod:`djir.client._exit`): zero speed and release
are sent without waiting for the answer. If the process dies without running exit handlers
(kill -9, ``os._exit``, power loss, cable pulled) nothing is sent: the gimbal's own fail-safe
stops the motion at most 0.5 s after the last command it received.

The stream talks to its session only through :class:`StreamHost` (what a stream may ask of
the client); the session tells a stream that the transport failed with :meth:`_Stream.fail`.
"""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import Awaitable
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Protocol

from ..errors import ClientClosedError, DjirError, FieldRangeError, GimbalRejectedError
from ..protocol.commands import FocusSetPosition, SpeedControl
from ..protocol.commands._base import Command, Reply
from ..transaction import fresh

if TYPE_CHECKING:
    from types import TracebackType

__all__ = [
    "SpeedStream",
    "FocusStream",
    "CommandStreamStats",
    "StreamHost",
    "FAILSAFE_S",
    "MIN_RATE_HZ",
    "MAX_RATE_HZ",
]

#: The gimbal stops obeying speed commands this long after the last one.
FAILSAFE_S = 0.5
#: The slowest refresh allowed: a period of at most half the fail-safe, so one lost frame
#: never lets control lapse.
MIN_RATE_HZ = 8.0  # period 125 ms: two lost frames in a row still leave 125 ms of margin
MAX_RATE_HZ = 200.0


class StreamHost(Protocol):
    """What a stream may ask of its session (the :class:`~djir.client.Gimbal` provides it).

    The whole interface between the two: a stream never reaches into the client, and the
    client tells a stream only that its transport failed (:meth:`_Stream.fail`).
    """

    def check_usable(self) -> None:
        """Raise if the session cannot send (closed, failed, wrong event loop)."""

    def attach(self, stream: _Stream) -> None:
        """Register a running stream; RuntimeError if one of the same kind already runs."""

    def detach(self, stream: _Stream) -> None:
        """Forget a stream (idempotent)."""

    def start_request(self, cmd: Command) -> asyncio.Future[Reply]:
        """Send ``cmd`` and return the future of its reply (the session's timeout)."""

    def release_request(self, cmd: Command) -> Awaitable[Reply]:
        """Send ``cmd`` with the session's release retry policy and wait for its reply."""

    def send_no_reply(self, cmd: Command) -> None:
        """Send ``cmd`` without asking for a reply."""

    def keep(self, task: asyncio.Future[None]) -> None:
        """Own ``task`` until it ends: closing the session waits for it."""


@dataclass
class CommandStreamStats:
    """What a speed or focus stream did; counters only grow. (Not the session's
    :class:`~djir.transaction.TransactionStats`, nor the byte-stream reassembler's
    :class:`djir.protocol.StreamStats`.)"""

    sent: int = 0
    acknowledged: int = 0
    rejected: int = 0
    timeouts: int = 0
    #: Ticks skipped because the loop was too busy to keep the period.
    overruns: int = 0

    def as_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _check_rate(rate_hz: object) -> float:
    if isinstance(rate_hz, bool) or not isinstance(rate_hz, (int, float)) or not math.isfinite(rate_hz):
        raise FieldRangeError("rate_hz", rate_hz, f"{MIN_RATE_HZ:g}..{MAX_RATE_HZ:g} Hz")
    if not MIN_RATE_HZ <= rate_hz <= MAX_RATE_HZ:
        raise FieldRangeError("rate_hz", rate_hz, f"{MIN_RATE_HZ:g}..{MAX_RATE_HZ:g} Hz")
    return float(rate_hz)


class _Stream:
    """The shared mechanics: a loop timer sending the current command every period.

    A timer callback rather than a task with ``asyncio.sleep``: no future, no task switch
    per refresh, and deadlines are absolute so the period does not drift.
    """

    def __init__(self, host: StreamHost, rate_hz: float) -> None:
        self._host = host
        self.rate_hz = _check_rate(rate_hz)
        self.period = 1.0 / self.rate_hz
        self.stats = CommandStreamStats()
        self._handle: asyncio.TimerHandle | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._deadline = 0.0
        self._started = False
        self._error: BaseException | None = None
        self._closed = False
        #: Resolved when the stream ends: a result when closed, the error when it failed.
        self._ended: asyncio.Future[None] | None = None

    @property
    def running(self) -> bool:
        return self._handle is not None

    @property
    def error(self) -> BaseException | None:
        """Why the stream stopped on its own (transport failure), if it did."""
        return self._error

    def fail(self, exc: BaseException) -> None:
        """Stop the stream because of ``exc`` (the session calls this when its transport
        fails). The first error is kept; :meth:`wait_failed` raises it at once."""
        if self._error is None:
            self._error = exc
        handle, self._handle = self._handle, None
        if handle is not None:
            handle.cancel()
        ended = self._ended
        if ended is not None and not ended.done():
            ended.set_exception(fresh(self._error))
            ended.exception()  # retrieved: nobody may be waiting

    def _mark_closed(self) -> None:
        ended = self._ended
        if ended is not None and not ended.done() and self._error is None:
            ended.set_result(None)

    async def wait_failed(self, timeout: float | None = None) -> bool:
        """Wait until the stream ends; raise the error that ended it as soon as it
        happens (a vanished adapter is noticed by the reader thread at once, a failed send
        at the next tick, so within one period).

        Returns True when the stream was closed normally (``stop()``, the end of its
        ``async with``, the session's close), False if ``timeout`` seconds passed with the
        stream still running. A long-running program can ``await`` it next to its work to
        end within one period of a dead adapter instead of at the end of its sleep.
        """
        if self._error is not None:
            raise fresh(self._error)
        if self._closed and not self.running:
            return True
        if self._ended is None:
            self._ended = asyncio.get_running_loop().create_future()
        try:
            await asyncio.wait_for(asyncio.shield(self._ended), timeout)
        except (TimeoutError, asyncio.TimeoutError):
            if self._ended.done():  # ended in the same instant
                return await self.wait_failed(0)
            return False
        return True

    async def wait(self, timeout: float | None = None) -> None:
        """Hold the stream for ``timeout`` seconds (until it ends when None), returning
        early when it is stopped, and raising its error as soon as it fails (adapter gone,
        send refused) instead of sleeping on: ``await stream.wait(10)`` in place of
        ``await asyncio.sleep(10)``. (:meth:`wait_failed` with no result.)"""
        await self.wait_failed(timeout)

    def _check(self) -> None:
        if self._error is not None:
            raise fresh(self._error)
        if self._closed:
            raise ClientClosedError("the stream is closed")

    async def start(self) -> None:
        if self._started:
            raise RuntimeError("stream already started")
        self._check()  # a stopped stream stays stopped: it must not take control again
        self._host.check_usable()
        # attach() refuses a second running stream of the same kind: two would fight over
        # the same axes (or the same lens), each undoing the other's command every period.
        self._host.attach(self)
        self._started = True
        try:
            self._tick()  # the first command goes out now, not one period later
            self._check()
        except BaseException:
            self._host.detach(self)
            raise
        loop = asyncio.get_running_loop()
        self._loop = loop
        if self._ended is None:
            self._ended = loop.create_future()
        self._deadline = loop.time() + self.period
        self._handle = loop.call_at(self._deadline, self._on_timer)

    def _on_timer(self) -> None:
        loop = self._loop
        assert loop is not None
        try:
            self._tick()
        except Exception as exc:  # a bug: stop (the gimbal's fail-safe takes over), keep the error
            self.fail(exc)
        if self._error is not None:
            self._handle = None
            return
        period = self.period
        self._deadline += period
        now = loop.time()
        if self._deadline < now - period:  # fell behind by more than a period: do not burst
            missed = int((now - self._deadline) / period)
            self.stats.overruns += missed
            self._deadline += missed * period
        self._handle = loop.call_at(self._deadline, self._on_timer)

    def _tick(self) -> None:
        raise NotImplementedError

    def _send_now(self) -> None:
        """Send the current command at once and start the next period from now (no burst,
        no extra frame at the old deadline). Loop thread only; a no-op when not running."""
        loop = self._loop
        if self._handle is None or loop is None:
            return
        self._handle.cancel()
        self._handle = None
        try:
            self._tick()
        except Exception as exc:  # as in _on_timer: stop and keep the error
            self.fail(exc)
        if self._error is not None:
            return
        self._deadline = loop.time() + self.period
        self._handle = loop.call_at(self._deadline, self._on_timer)

    def exit_commands(self) -> tuple[Command, ...]:
        """What to send when the stream is abandoned at interpreter exit."""
        return ()

    def _halt(self) -> None:
        """Stop re-sending at once, without a release (the exit guard sends
        :meth:`exit_commands` itself)."""
        self._closed = True
        self._stop_timer()
        self._mark_closed()

    def _stop_timer(self) -> None:
        handle, self._handle = self._handle, None
        if handle is not None:
            handle.cancel()
        self._host.detach(self)

    async def stop(self) -> None:
        raise NotImplementedError

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        try:
            await self.stop()
        except DjirError:
            if exc is None:
                raise
            # The block's own exception matters more; the release failure is secondary.


class SpeedStream(_Stream):
    """Hold target speeds (degrees/s) by re-sending 0E/01 at ``rate_hz``.

    ``async with g.speed_stream(rate_hz=50) as s: s.set(yaw=20)``. ``set`` validates at once
    (±360 °/s) and takes effect at the next tick; it is safe to call from any thread.
    ``set(..., now=True)``, from the event loop's thread only, sends the new target at once
    and restarts the period from there: what a control surface wants, so that an operator's
    new input reaches the gimbal without waiting up to a period.
    On exit: zero speed, then release of control, both acknowledged.
    """

    def __init__(self, host: StreamHost, rate_hz: float = 20.0, *, ignore_focal_length: bool = True) -> None:
        super().__init__(host, rate_hz)
        self.ignore_focal_length = ignore_focal_length
        self._cmd = SpeedControl(0.0, 0.0, 0.0, take_control=True, ignore_focal_length=ignore_focal_length)
        self._last_ack: float | None = None

    def set(self, yaw: float = 0.0, roll: float = 0.0, pitch: float = 0.0, *, now: bool = False) -> None:
        """New target speeds in degrees/s (axes not given are 0); with ``now`` (loop thread
        only) a changed target is sent at once instead of at the next tick."""
        self._check()
        cmd = SpeedControl(yaw, roll, pitch, take_control=True, ignore_focal_length=self.ignore_focal_length)
        changed = cmd != self._cmd
        self._cmd = cmd
        if now and changed:
            self._send_now()

    @property
    def target(self) -> tuple[float, float, float]:
        """(yaw, roll, pitch) speeds being streamed, degrees/s."""
        c = self._cmd
        return (c.yaw_speed, c.roll_speed, c.pitch_speed)

    def _tick(self) -> None:
        try:
            fut = self._host.start_request(self._cmd)
        except DjirError as exc:
            self.fail(exc)
            return
        self.stats.sent += 1
        fut.add_done_callback(self._on_ack)

    @property
    def since_last_ack(self) -> float | None:
        """Seconds since the gimbal last acknowledged a refresh (None before the first):
        a control loop can watch it to notice a gimbal that stopped answering."""
        return None if self._last_ack is None else time.monotonic() - self._last_ack

    def _on_ack(self, fut: asyncio.Future[Reply]) -> None:
        if fut.cancelled():
            return
        exc = fut.exception()
        if exc is None:
            if fut.result().ok:
                self.stats.acknowledged += 1
                self._last_ack = time.monotonic()
            else:
                self.stats.rejected += 1
        elif isinstance(exc, TimeoutError):
            self.stats.timeouts += 1

    async def stop(self) -> None:
        """Stop re-sending, send zero speed and release control. Idempotent."""
        if self._closed:
            return
        self._closed = True
        # Shielded, and owned by the client: a further cancellation of the caller must not
        # leave the gimbal without its zero speed and release (close() waits for them).
        task = asyncio.ensure_future(self._stop_and_release())
        self._host.keep(task)
        task.add_done_callback(self._release_done)
        await asyncio.shield(task)

    def _release_done(self, task: asyncio.Future[None]) -> None:
        if not task.cancelled():
            task.exception()  # retrieved: a caller that was cancelled meanwhile cannot
        self._mark_closed()

    def exit_commands(self) -> tuple[Command, ...]:
        return self.release_commands()

    def release_commands(self) -> tuple[SpeedControl, SpeedControl]:
        """Zero speed (still in control), then the release: what ending the stream sends."""
        f = self.ignore_focal_length
        return (
            SpeedControl(0.0, 0.0, 0.0, take_control=True, ignore_focal_length=f),
            SpeedControl(0.0, 0.0, 0.0, take_control=False, ignore_focal_length=f),
        )

    async def _stop_and_release(self) -> None:
        self._stop_timer()
        if self._error is not None:
            raise fresh(self._error)
        for cmd in self.release_commands():
            reply = await self._host.release_request(cmd)
            if not reply.ok:
                raise GimbalRejectedError(cmd.NAME, int(reply.return_code), reply.return_code.meaning)

    async def __aenter__(self) -> SpeedStream:
        await self.start()
        return self


class FocusStream(_Stream):
    """Hold a focus-motor position 0..4095 by re-sending 0E/12 sub 0x01 (no reply) at
    ``rate_hz``. Useful to follow a focus wheel or a lens map smoothly; on exit the stream
    simply stops and the motor stays where it is."""

    def __init__(self, host: StreamHost, rate_hz: float = 50.0, position: int | None = None) -> None:
        super().__init__(host, rate_hz)
        self._cmd: FocusSetPosition | None = None if position is None else FocusSetPosition(position=position)

    def set(self, position: int) -> None:
        """New target position 0..4095 (raises FieldRangeError outside)."""
        self._check()
        self._cmd = FocusSetPosition(position=position)

    @property
    def target(self) -> int | None:
        return None if self._cmd is None else self._cmd.position

    def _tick(self) -> None:
        cmd = self._cmd
        if cmd is None:
            return
        try:
            self._host.send_no_reply(cmd)
        except DjirError as exc:
            self.fail(exc)
            return
        self.stats.sent += 1

    async def stop(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._stop_timer()
        if self._error is not None:
            raise fresh(self._error)
        self._mark_closed()

    async def __aenter__(self) -> FocusStream:
        await self.start()
        return self
