"""Clocks for the emulator: real time, and a virtual clock that only moves when told.

Everything time-based in the emulator (motion, the 0.5 s speed fail-safe, pushes,
auto-tune progress, background traffic, delayed replies) is expressed as timers on a
:class:`Clock`. With :class:`RealClock` a thread fires them as wall time passes; with
:class:`VirtualClock` they fire only inside :meth:`VirtualClock.advance`, in time order, in
the thread that called it, so tests of timing are exact and need no sleeping.
"""

from __future__ import annotations

import heapq
import itertools
import logging
import threading
import time
from collections.abc import Callable

from ..errors import FieldRangeError

__all__ = ["Clock", "RealClock", "TimerHandle", "VirtualClock"]

_log = logging.getLogger("djir.emulator")


class TimerHandle:
    """A scheduled callback; :meth:`cancel` makes sure it never runs."""

    __slots__ = ("callback", "cancelled", "when")

    def __init__(self, when: float, callback: Callable[[], None]) -> None:
        self.when = when
        self.callback = callback
        self.cancelled = False

    def cancel(self) -> None:
        self.cancelled = True


class Clock:
    """What the emulator needs from time: ``now()`` and one-shot timers.

    Subclasses decide when timers fire. Timers with the same ``when`` fire in the order
    they were scheduled.
    """

    def __init__(self) -> None:
        self._heap: list[tuple[float, int, TimerHandle]] = []
        self._counter = itertools.count()
        self._cond = threading.Condition(threading.Lock())

    def now(self) -> float:
        """Seconds on this clock (monotonic; the origin is arbitrary)."""
        raise NotImplementedError

    def call_at(self, when: float, callback: Callable[[], None]) -> TimerHandle:
        """Run ``callback`` once when the clock reaches ``when``."""
        handle = TimerHandle(when, callback)
        with self._cond:
            heapq.heappush(self._heap, (when, next(self._counter), handle))
            self._cond.notify_all()
        return handle

    def call_later(self, delay: float, callback: Callable[[], None]) -> TimerHandle:
        """Run ``callback`` once, ``delay`` seconds from now."""
        return self.call_at(self.now() + max(0.0, delay), callback)

    def start(self) -> None:
        """Start firing timers (a no-op for clocks that need no thread)."""

    def stop(self) -> None:
        """Stop firing timers (a no-op for clocks that need no thread)."""

    def pending(self) -> int:
        """Timers scheduled and not cancelled."""
        with self._cond:
            return sum(1 for _, _, h in self._heap if not h.cancelled)

    def _pop_due(self, until: float) -> TimerHandle | None:
        """The earliest live timer due at or before ``until`` (removed), else None."""
        with self._cond:
            while self._heap:
                when, _, handle = self._heap[0]
                if handle.cancelled:
                    heapq.heappop(self._heap)
                    continue
                if when > until:
                    return None
                heapq.heappop(self._heap)
                return handle
            return None

    @staticmethod
    def _fire(handle: TimerHandle) -> None:
        if handle.cancelled:
            return
        try:
            handle.callback()
        except Exception:  # a broken timer must not stop the clock
            _log.exception("emulator timer callback failed")


class RealClock(Clock):
    """Wall time (``time.monotonic``); a daemon thread fires timers between
    :meth:`start` and :meth:`stop`. The emulator starts and stops the clock it creates."""

    def __init__(self) -> None:
        super().__init__()
        self._thread: threading.Thread | None = None
        self._stopping = False

    def now(self) -> float:
        return time.monotonic()

    def start(self) -> None:
        with self._cond:
            if self._thread is not None:
                return
            self._stopping = False
            self._thread = threading.Thread(target=self._run, name="djir-emulator-clock", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        with self._cond:
            thread = self._thread
            self._stopping = True
            self._cond.notify_all()
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5.0)
        with self._cond:
            self._thread = None

    def _run(self) -> None:
        while True:
            with self._cond:
                if self._stopping:
                    return
                live = [entry for entry in self._heap if not entry[2].cancelled]
                if len(live) != len(self._heap):
                    heapq.heapify(live)
                    self._heap = live
                if not self._heap:
                    self._cond.wait(timeout=1.0)
                    continue
                wait = self._heap[0][0] - time.monotonic()
                if wait > 0:
                    self._cond.wait(timeout=min(wait, 1.0))
                    continue
            handle = self._pop_due(time.monotonic())
            if handle is not None:
                self._fire(handle)


class VirtualClock(Clock):
    """A clock that stands still until :meth:`advance` moves it.

    ``advance(dt)`` first lets every attached emulator handle the frames it has already
    received (so commands sent before the call act at the current virtual time), then
    fires due timers one by one in time order, setting :meth:`now` to each timer's time
    while it runs. Timers run in the caller's thread. Several emulators may share one
    clock.
    """

    def __init__(self, start: float = 0.0) -> None:
        super().__init__()
        self._now = float(start)
        self._sync_hooks: list[Callable[[], object]] = []
        self._advancing = threading.local()

    def now(self) -> float:
        return self._now

    def add_sync_hook(self, hook: Callable[[], object]) -> None:
        """Call ``hook`` at the start of every :meth:`advance` (emulators drain their
        receive queues here)."""
        with self._cond:
            self._sync_hooks.append(hook)

    def remove_sync_hook(self, hook: Callable[[], object]) -> None:
        with self._cond:
            if hook in self._sync_hooks:
                self._sync_hooks.remove(hook)

    def advance(self, dt: float) -> None:
        """Move time forward by ``dt`` seconds, firing every timer due on the way."""
        if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not dt >= 0 or dt == float("inf"):
            raise FieldRangeError("dt", dt, "a finite number of seconds >= 0")
        self.advance_to(self._now + dt)

    def advance_to(self, when: float) -> None:
        """Move time forward to ``when`` (never backwards)."""
        if getattr(self._advancing, "active", False):
            raise RuntimeError("VirtualClock.advance() called from inside a timer callback")
        if when < self._now:
            raise FieldRangeError("when", when, f">= now ({self._now})")
        self._advancing.active = True
        try:
            with self._cond:
                hooks = list(self._sync_hooks)
            for hook in hooks:
                hook()
            while True:
                handle = self._pop_due(when)
                if handle is None:
                    break
                self._now = max(self._now, handle.when)
                self._fire(handle)
            self._now = when
        finally:
            self._advancing.active = False
