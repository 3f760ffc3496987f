"""Releasing what a session still holds when the interpreter exits.

A script that ends with a speed or focus stream still running (no ``async with``, no
``close()``) used to leave the gimbal to its own 0.5 s fail-safe. Every :class:`Gimbal`
(and so every :class:`SyncGimbal`, which wraps one) has an :class:`ExitGuard`, run by a
``weakref.finalize`` at interpreter exit (or when the session is garbage-collected without
being closed):

* if the session's event loop is still running in another thread (a :class:`SyncGimbal`'s
  loop thread), the session is closed there as usual: zero speed and release, acknowledged
  and retried, within :data:`EXIT_CLOSE_S`;
* otherwise (``asyncio.run`` has returned and closed the loop, or the loop is stuck), the
  streams' timers are stopped and zero speed and release are sent from the exiting thread
  without waiting for an answer; the bus is shut down if the session opened it.

Limits: nothing runs when the process dies without running exit handlers (kill -9,
``os._exit``, a crash of the interpreter, power loss); a signal whose default action kills the
process (SIGTERM without a handler) is such a death too. The gimbal's fail-safe then stops
the motion at most 0.5 s after the last command.
"""

from __future__ import annotations

import asyncio
import logging
import threading
import weakref
from typing import TYPE_CHECKING, Any

from ..protocol.commands._base import Command

if TYPE_CHECKING:
    from ..transaction import Transactions
    from ..transport import CanTransport
    from .streams import _Stream

__all__ = ["ExitGuard", "EXIT_CLOSE_S"]

log = logging.getLogger("djir.client")

#: How long the exit guard waits for a session's own close (acknowledged release) on a
#: loop that is still running, before it sends the release itself.
EXIT_CLOSE_S = 2.0


class ExitGuard:
    """What one session must undo at exit. Holds no strong reference to the session, so the
    session can still be garbage-collected (the guard then runs as its finaliser)."""

    def __init__(self, transport: CanTransport, transactions: Transactions, streams: set[_Stream]) -> None:
        self._transport = transport
        self._transactions = transactions
        self._streams = streams
        self._gimbal: weakref.ref[Any] | None = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self.done = False
        #: Zero speed and release commands the guard sent itself (for tests and the log).
        self.sent = 0

    def watch(self, gimbal: Any) -> weakref.finalize[Any, Any]:
        """Run :meth:`run` when ``gimbal`` is collected or at interpreter exit."""
        self._gimbal = weakref.ref(gimbal)
        return weakref.finalize(gimbal, self.run)

    def run(self) -> None:
        """Release what is still held. Idempotent; never raises."""
        if self.done:
            return
        self.done = True
        try:
            self._run()
        except Exception:  # an exit path must not raise over the program's own error
            log.exception("djir: releasing the session at exit failed")

    def _run(self) -> None:
        streams = [s for s in tuple(self._streams) if s.running]
        if not streams and (self._transport.closed or not self._transport.owns_bus):
            return
        loop = self.loop
        elsewhere = loop is not None and loop.is_running() and not _runs_in(loop)
        if elsewhere and loop is not None:
            gimbal = self._gimbal() if self._gimbal is not None else None
            if gimbal is not None and not gimbal.closed:
                try:
                    asyncio.run_coroutine_threadsafe(gimbal.close(), loop).result(timeout=EXIT_CLOSE_S)
                    return
                except Exception as exc:
                    log.warning("djir: closing the session at exit failed (%s); releasing directly", exc)
            halted = threading.Event()

            def halt() -> None:
                for s in streams:
                    s._halt()
                halted.set()

            try:
                loop.call_soon_threadsafe(halt)
                halted.wait(1.0)
            except RuntimeError:  # the loop closed meanwhile
                halt()
        else:
            for s in streams:
                s._halt()
        if streams:
            names = ", ".join(type(s).__name__ for s in streams)
            log.warning("djir: %s still running at exit: stopped, zero speed and release sent", names)
        for s in streams:
            for cmd in s.exit_commands():
                self._send(cmd)
        self._transport.close()

    def _send(self, cmd: Command) -> None:
        try:
            self._transactions.send_unawaited(cmd)
            self.sent += 1
        except Exception as exc:
            log.warning("djir: could not send %s at exit: %s", cmd.NAME, exc)


def _runs_in(loop: asyncio.AbstractEventLoop) -> bool:
    try:
        return asyncio.get_running_loop() is loop
    except RuntimeError:
        return False
