"""Push subscriptions: an async iterator per subscriber, and callbacks.

Pushes arrive on the event loop from the transport. Each subscription has its own bounded
buffer: a slow consumer loses its *oldest* pushes (counted in ``dropped``), never blocks the
receive path and never delays replies to other callers.
"""

from __future__ import annotations

import asyncio
import collections
import inspect
import logging
from collections.abc import Awaitable, Callable
from typing import Any, Generic, TypeVar

from ..errors import ClientClosedError, DjirError
from ..protocol.commands._base import Push

__all__ = ["PushSubscription", "PushCallback", "Dispatcher"]

P = TypeVar("P", bound=Push)
log = logging.getLogger("djir.client")

#: A push callback: a plain function, or a coroutine function (run as a task per push).
PushCallback = Callable[[P], None] | Callable[[P], Awaitable[None]]


class PushSubscription(Generic[P]):
    """``async for push in sub``: the pushes of one kind, in arrival order.

    Ends (``StopAsyncIteration``) when closed or when the client closes; raises the
    transport's error if the adapter fails. Use as ``async with`` to close it on exit.
    """

    def __init__(self, dispatcher: Dispatcher, kind: type[P], maxsize: int) -> None:
        if isinstance(maxsize, bool) or not isinstance(maxsize, int) or maxsize < 1:
            from ..errors import FieldRangeError

            raise FieldRangeError("maxsize", maxsize, "integer >= 1")
        self.kind = kind
        self.maxsize = maxsize
        #: Pushes thrown away because the consumer did not keep up.
        self.dropped = 0
        self._buf: collections.deque[P] = collections.deque()
        self._waiter: asyncio.Future[None] | None = None
        self._end: BaseException | None = None
        self._dispatcher = dispatcher
        dispatcher._subs.append(self)

    def _put(self, push: P) -> None:
        if len(self._buf) >= self.maxsize:
            self._buf.popleft()
            self.dropped += 1
        self._buf.append(push)
        self._wake()

    def _finish(self, exc: BaseException | None) -> None:
        if self._end is None:
            self._end = exc if exc is not None else StopAsyncIteration()
        self._wake()

    def _wake(self) -> None:
        w = self._waiter
        if w is not None and not w.done():
            w.set_result(None)

    def __aiter__(self) -> PushSubscription[P]:
        return self

    async def __anext__(self) -> P:
        return await self.next(None)

    async def next(self, timeout: float | None) -> P:
        """The next push, waiting at most ``timeout`` seconds (None: no limit); the built-in
        :class:`TimeoutError` then. ``StopAsyncIteration`` once the subscription has ended.

        The wait is a plain loop timer, not ``asyncio.wait_for``, which before Python 3.12
        could swallow a cancellation that arrived together with a push.
        """
        loop = asyncio.get_running_loop()
        deadline = None if timeout is None else loop.time() + timeout
        while not self._buf:
            if self._end is not None:
                if isinstance(self._end, StopAsyncIteration):
                    raise StopAsyncIteration
                raise self._end
            if deadline is not None and loop.time() >= deadline:
                raise TimeoutError(f"no push within {timeout} s")
            waiter: asyncio.Future[None] = loop.create_future()
            self._waiter = waiter
            timer = None if deadline is None else loop.call_at(deadline, _wake, waiter)
            try:
                await waiter
            finally:
                self._waiter = None
                if timer is not None:
                    timer.cancel()
        return self._buf.popleft()

    async def get(self, timeout: float | None = None) -> P:
        """The next push; the built-in :class:`TimeoutError` after ``timeout`` seconds;
        ``StopAsyncIteration`` once the subscription has ended."""
        return await self.next(timeout)

    def close(self) -> None:
        """Stop receiving; a pending ``async for`` ends. Idempotent."""
        if self in self._dispatcher._subs:
            self._dispatcher._subs.remove(self)
        self._finish(None)

    async def __aenter__(self) -> PushSubscription[P]:
        return self

    async def __aexit__(self, *exc: object) -> None:
        self.close()


def _wake(waiter: asyncio.Future[None]) -> None:
    if not waiter.done():
        waiter.set_result(None)


class Dispatcher:
    """Fans pushes out to subscriptions and callbacks; owns the callback tasks."""

    def __init__(self) -> None:
        self._subs: list[PushSubscription[Any]] = []
        self._callbacks: list[tuple[type[Push], Callable[[Any], Any]]] = []
        #: Callback tasks still running, with the callback's coroutine.
        self._tasks: dict[asyncio.Future[None], Awaitable[Any]] = {}
        self.callback_errors = 0

    def add_callback(self, kind: type[P], callback: PushCallback[P]) -> Callable[[], None]:
        entry = (kind, callback)
        self._callbacks.append(entry)

        def remove() -> None:
            if entry in self._callbacks:
                self._callbacks.remove(entry)

        return remove

    def dispatch(self, push: Push) -> None:
        for sub in tuple(self._subs):
            if isinstance(push, sub.kind):
                sub._put(push)
        for kind, cb in tuple(self._callbacks):
            if not isinstance(push, kind):
                continue
            try:
                result = cb(push)
            except Exception:
                self.callback_errors += 1
                log.exception("push callback %r raised", cb)
                continue
            if inspect.isawaitable(result):
                task = asyncio.ensure_future(self._run(result))
                self._tasks[task] = result
                task.add_done_callback(self._forget)

    def _forget(self, task: asyncio.Future[None]) -> None:
        self._tasks.pop(task, None)

    async def _run(self, aw: Awaitable[Any]) -> None:
        try:
            await aw
        except asyncio.CancelledError:
            raise
        except Exception:
            self.callback_errors += 1
            log.exception("async push callback raised")

    async def close(self, exc: DjirError | None = None) -> None:
        """End every subscription (with ``exc`` if given) and cancel callback tasks."""
        for sub in tuple(self._subs):
            sub._finish(exc if exc is not None and not isinstance(exc, ClientClosedError) else None)
        self._subs.clear()
        self._callbacks.clear()
        pending = dict(self._tasks)
        for t in pending:
            t.cancel()
        if pending:
            await asyncio.gather(*pending, return_exceptions=True)
        for aw in pending.values():
            if inspect.iscoroutine(aw):
                aw.close()  # cancelled before it ever ran: close it, no "never awaited"

    def fail(self, exc: DjirError) -> None:
        for sub in tuple(self._subs):
            sub._finish(exc)
