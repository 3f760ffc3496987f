"""Managed command streams: speed control and focus-motor position.

Why a stream: the gimbal drops speed control 0.5 s after the last 0E/01 command (its
fail-safe). A one-off speed command therefore moves the gimbal for half a second; holding a
speed means re-sending it. A stream re-sends the latest target at a fixed rate (default
20 Hz, 50 ms, ten times inside the fail-safe) from an event-loop timer the client owns, and on leaving
the ``async with`` block -- normally, by exception or by cancellation -- sends zero speed
and then releases control (ctrl bit 7 clear), waiting for the gimbal to acknowledge both.

If the process dies (kill -9, power loss, cable pulled) nothing is sent: the gimbal's own
fail-safe stops the motion at most 0.5 s after the last command it received.
"""

from __future__ import annotations

import asyncio
import math
import time
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

from ..errors import DjirError, FieldRangeError, GimbalRejectedError
from ..protocol.commands import FocusSetPosition, SpeedControl
from ..protocol.commands._base import Reply
from ..transaction import fresh

if TYPE_CHECKING:
    from types import TracebackType

    from .gimbal import Gimbal

__all__ = ["SpeedStream", "FocusStream", "StreamStats", "FAILSAFE_S", "MIN_RATE_HZ", "MAX_RATE_HZ"]

#: The gimbal stops obeying speed commands this long after the last one.
FAILSAFE_S = 0.5
#: The slowest refresh allowed: a period of at most half the fail-safe, so one lost frame
#: never lets control lapse.
MIN_RATE_HZ = 8.0  # period 125 ms: two lost frames in a row still leave 125 ms of margin
MAX_RATE_HZ = 200.0


@dataclass
class StreamStats:
    """What a stream did; counters only grow."""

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

    def __init__(self, gimbal: Gimbal, rate_hz: float) -> None:
        self._gimbal = gimbal
        self.rate_hz = _check_rate(rate_hz)
        self.period = 1.0 / self.rate_hz
        self.stats = StreamStats()
        self._handle: asyncio.TimerHandle | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._deadline = 0.0
        self._started = False
        self._error: BaseException | None = None
        self._closed = False

    @property
    def running(self) -> bool:
        return self._handle is not None

    @property
    def error(self) -> BaseException | None:
        """Why the stream stopped on its own (transport failure), if it did."""
        return self._error

    def _check(self) -> None:
        if self._error is not None:
            raise fresh(self._error)
        if self._closed:
            from ..errors import ClientClosedError

            raise ClientClosedError("the stream is closed")

    async def start(self) -> None:
        if self._started:
            raise RuntimeError("stream already started")
        self._check()  # a stopped stream stays stopped: it must not take control again
        self._gimbal._check_usable()
        rival = next((st for st in self._gimbal._streams if type(st) is type(self) and st.running), None)
        if rival is not None:
            # Two streams would fight over the same axes (or the same lens), each undoing
            # the other's command every period.
            raise RuntimeError(f"a {type(self).__name__} is already running on this client; stop it first")
        self._started = True
        self._tick()  # the first command goes out now, not one period later
        self._check()
        loop = asyncio.get_running_loop()
        self._loop = loop
        self._deadline = loop.time() + self.period
        self._handle = loop.call_at(self._deadline, self._on_timer)
        self._gimbal._streams.add(self)  # type: ignore[arg-type]

    def _on_timer(self) -> None:
        loop = self._loop
        assert loop is not None
        try:
            self._tick()
        except Exception as exc:  # a bug: stop (the gimbal's fail-safe takes over), keep the error
            self._error = exc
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
            self._error = exc
        if self._error is not None:
            return
        self._deadline = loop.time() + self.period
        self._handle = loop.call_at(self._deadline, self._on_timer)

    def _stop_timer(self) -> None:
        handle, self._handle = self._handle, None
        if handle is not None:
            handle.cancel()
        self._gimbal._streams.discard(self)  # type: ignore[arg-type]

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

    def __init__(self, gimbal: Gimbal, rate_hz: float = 20.0, *, ignore_focal_length: bool = True) -> None:
        super().__init__(gimbal, rate_hz)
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
            fut = self._gimbal._transactions.start(self._cmd, self._gimbal.timeout)
        except DjirError as exc:
            self._error = exc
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
        self._gimbal._background.add(task)
        task.add_done_callback(self._release_done)
        await asyncio.shield(task)

    def _release_done(self, task: asyncio.Future[None]) -> None:
        self._gimbal._background.discard(task)
        if not task.cancelled():
            task.exception()  # retrieved: a caller that was cancelled meanwhile cannot

    async def _stop_and_release(self) -> None:
        self._stop_timer()
        if self._error is not None:
            raise fresh(self._error)
        g = self._gimbal
        zero = SpeedControl(0.0, 0.0, 0.0, take_control=True, ignore_focal_length=self.ignore_focal_length)
        release = SpeedControl(0.0, 0.0, 0.0, take_control=False, ignore_focal_length=self.ignore_focal_length)
        for cmd in (zero, release):
            reply = await g._transactions.request(cmd, g.timeout, g.release_retry)
            if not reply.ok:
                raise GimbalRejectedError(cmd.NAME, int(reply.return_code), reply.return_code.meaning)

    async def __aenter__(self) -> SpeedStream:
        await self.start()
        return self


class FocusStream(_Stream):
    """Hold a focus-motor position 0..4095 by re-sending 0E/12 sub 0x01 (no reply) at
    ``rate_hz``. Useful to follow a focus wheel or a lens map smoothly; on exit the stream
    simply stops and the motor stays where it is."""

    def __init__(self, gimbal: Gimbal, rate_hz: float = 50.0, position: int | None = None) -> None:
        super().__init__(gimbal, rate_hz)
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
            self._gimbal._transactions.send_no_reply(cmd)
        except DjirError as exc:
            self._error = exc
            return
        self.stats.sent += 1

    async def stop(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._stop_timer()
        if self._error is not None:
            raise fresh(self._error)

    async def __aenter__(self) -> FocusStream:
        await self.start()
        return self
