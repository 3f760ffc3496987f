"""Push subscriptions: an async iterator per subscriber, and callbacks.

Pushes arrive on the event loop from the transport. Each subscription has its own bounded
buffer: a slow consumer loses its *oldest* pushes (counted in ``dropped``), never blocks the
receive path and never delays replies to other callers. Async callbacks are bounded the same
way: one task per callback runs them one push at a time, with at most ``backlog`` pushes
waiting (the oldest dropped beyond, counted in ``Dispatcher.callback_dropped``).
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

__all__ = ["PushSubscription", "PushCallback", "Dispatcher", "DEFAULT_CALLBACK_BACKLOG"]

#: Pushes that may wait for a busy async callback before the oldest is dropped.
DEFAULT_CALLBACK_BACKLOG = 16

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


class _Callback:
    """One registered callback. A plain function is called in the receive path; a
    coroutine function gets one worker task at a time, fed from a bounded backlog."""

    __slots__ = ("backlog", "fn", "is_async", "kind", "pending", "task")

    def __init__(self, kind: type[Push], fn: Callable[[Any], Any], backlog: int) -> None:
        self.kind = kind
        self.fn = fn
        self.backlog = backlog
        self.is_async = inspect.iscoroutinefunction(fn) or inspect.iscoroutinefunction(
            getattr(fn, "__call__", None)  # noqa: B004 - an object with an async __call__
        )
        self.pending: collections.deque[Push] = collections.deque()
        self.task: asyncio.Future[None] | None = None


class Dispatcher:
    """Fans pushes out to subscriptions and callbacks; owns the callback tasks."""

    def __init__(self) -> None:
        self._subs: list[PushSubscription[Any]] = []
        self._callbacks: list[_Callback] = []
        #: Callback tasks still running, with the coroutine each is awaiting (if any).
        self._tasks: dict[asyncio.Future[None], list[Awaitable[Any]]] = {}
        self.callback_errors = 0
        #: Pushes dropped (oldest first) because an async callback's backlog was full.
        self.callback_dropped = 0

    def add_callback(
        self, kind: type[P], callback: PushCallback[P], backlog: int = DEFAULT_CALLBACK_BACKLOG
    ) -> Callable[[], None]:
        if isinstance(backlog, bool) or not isinstance(backlog, int) or backlog < 1:
            from ..errors import FieldRangeError

            raise FieldRangeError("backlog", backlog, "integer >= 1")
        entry = _Callback(kind, callback, backlog)
        self._callbacks.append(entry)

        def remove() -> None:
            if entry in self._callbacks:
                self._callbacks.remove(entry)
            entry.pending.clear()

        return remove

    def dispatch(self, push: Push) -> None:
        for sub in tuple(self._subs):
            if isinstance(push, sub.kind):
                sub._put(push)
        for cb in tuple(self._callbacks):
            if not isinstance(push, cb.kind):
                continue
            if cb.is_async or cb.task is not None:
                self._queue(cb, push)
                continue
            try:
                result = cb.fn(push)
            except Exception:
                self.callback_errors += 1
                log.exception("push callback %r raised", cb.fn)
                continue
            if inspect.isawaitable(result):  # a plain function that returned an awaitable
                cb.is_async = True
                self._start_worker(cb, result)

    def _queue(self, cb: _Callback, push: Push) -> None:
        if len(cb.pending) >= cb.backlog:
            cb.pending.popleft()
            self.callback_dropped += 1
        cb.pending.append(push)
        if cb.task is None:
            self._start_worker(cb, None)

    def _start_worker(self, cb: _Callback, first: Awaitable[Any] | None) -> None:
        current: list[Awaitable[Any]] = [] if first is None else [first]
        task = asyncio.ensure_future(self._work(cb, current))
        cb.task = task
        self._tasks[task] = current
        task.add_done_callback(self._forget)

    def _forget(self, task: asyncio.Future[None]) -> None:
        self._tasks.pop(task, None)

    async def _work(self, cb: _Callback, current: list[Awaitable[Any]]) -> None:
        try:
            while True:
                if current:
                    await self._run(current[0])
                    current.clear()
                if not cb.pending:
                    return
                try:
                    aw = cb.fn(cb.pending.popleft())
                except Exception:
                    self.callback_errors += 1
                    log.exception("push callback %r raised", cb.fn)
                    continue
                if inspect.isawaitable(aw):
                    current.append(aw)
        finally:
            cb.task = None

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
        for cb in self._callbacks:
            cb.pending.clear()
        self._callbacks.clear()
        pending = dict(self._tasks)
        for t in pending:
            t.cancel()
        if pending:
            await asyncio.gather(*pending, return_exceptions=True)
        for current in pending.values():
            for aw in current:
                if inspect.iscoroutine(aw):
                    aw.close()  # cancelled before it ever ran: close it, no "never awaited"

    def fail(self, exc: DjirError) -> None:
        for sub in tuple(self._subs):
            sub._finish(exc)
