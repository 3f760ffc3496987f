"""Request/reply over packets: SEQ allocation, the pending table, timeouts.

This layer sits between the transport (packets in, packets out) and the client (commands
in real units). It runs on one asyncio event loop and never blocks:

* every request gets a SEQ from 0x0003..0xFFFD (the range DJI's demo keeps to), wrapping
  around and skipping any SEQ still pending or recently timed out; each session starts at
  a random SEQ in that range, so a late reply to a session that just timed out and closed
  is not taken for the answer to the next session's request with the same SEQ (the chance
  that the next session reaches that SEQ within its first ``n`` requests is ``n``/65531);
* a reply is matched on SEQ and, when it carries CmdSet/CmdID (the latest layout), also on
  them; a legacy-layout reply (body only) is matched on SEQ alone and decoded with the
  pending command's CmdSet/CmdID;
* many requests may be in flight; replies may come in any order;
* a reply that arrives after its request timed out is counted (``late_replies``) and
  dropped, a second copy of a reply is counted (``duplicate_replies``) and dropped: neither
  is ever delivered to another caller.
"""

from __future__ import annotations

import asyncio
import random
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import TypeVar

from .errors import ClientClosedError, CommandTimeoutError, DjirError, ProtocolError, TransportError
from .protocol.commands._base import Command, Reply
from .protocol.message import ReplyLayout, command_packet, decode, reply_layout
from .protocol.packet import CMD_TYPE_NO_REPLY, Packet

__all__ = ["SEQ_FIRST", "SEQ_LAST", "SeqAllocator", "TransactionStats", "Transactions", "RetryPolicy"]

SEQ_FIRST = 0x0003
SEQ_LAST = 0xFFFD
#: How many finished or expired SEQs are remembered to classify stray replies.
_RECENT = 512
#: Session start SEQs: from the OS's entropy, so two processes started together differ too.
_SEQ_RNG = random.SystemRandom()


@dataclass(frozen=True)
class RetryPolicy:
    """How often a request is sent before :class:`~djir.errors.CommandTimeoutError`.

    ``attempts`` counts the first send; ``backoff`` is the pause (seconds) before each
    resend. Only timeouts are retried: a refusal from the gimbal is an answer.
    """

    attempts: int = 1
    backoff: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.attempts, bool) or not isinstance(self.attempts, int) or not 1 <= self.attempts <= 100:
            from .errors import FieldRangeError

            raise FieldRangeError("attempts", self.attempts, "integer 1..100")
        if not isinstance(self.backoff, (int, float)) or not 0 <= self.backoff <= 60:
            from .errors import FieldRangeError

            raise FieldRangeError("backoff", self.backoff, "0..60 seconds")

    @classmethod
    def none(cls) -> RetryPolicy:
        """Send once."""
        return cls(1)


@dataclass
class TransactionStats:
    """Counters; they only ever grow."""

    requests: int = 0
    sent_no_reply: int = 0
    replies: int = 0
    timeouts: int = 0
    retries: int = 0
    #: Requests whose caller was cancelled before the reply came.
    cancelled: int = 0
    #: Replies that came after their request had timed out.
    late_replies: int = 0
    #: A second reply for a SEQ already answered.
    duplicate_replies: int = 0
    #: Replies whose SEQ nobody asked for (another host on the bus, or noise).
    unmatched_replies: int = 0
    #: Latest-layout replies whose SEQ is pending but whose CmdSet/CmdID differ.
    mismatched_replies: int = 0
    #: Replies that matched but whose body did not decode.
    bad_replies: int = 0
    latest_layout_replies: int = 0
    legacy_layout_replies: int = 0

    def as_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


class SeqAllocator:
    """SEQ numbers in ``first..last``, wrapping around, skipping those in use, starting at
    ``start`` (default: the first)."""

    __slots__ = ("_next", "first", "last")

    def __init__(self, first: int = SEQ_FIRST, last: int = SEQ_LAST, start: int | None = None) -> None:
        if not 0 <= first < last <= 0xFFFF:
            raise ValueError("need 0 <= first < last <= 0xFFFF")
        self.first = first
        self.last = last
        self._next = first if start is None else start
        if not first <= self._next <= last:
            raise ValueError("start outside first..last")

    @classmethod
    def random_start(cls, first: int = SEQ_FIRST, last: int = SEQ_LAST) -> SeqAllocator:
        """An allocator starting at a random SEQ in ``first..last`` (one per session)."""
        return cls(first, last, _SEQ_RNG.randint(first, last))

    def allocate(self, in_use: Callable[[int], bool] = lambda seq: False) -> int:
        span = self.last - self.first + 1
        for _ in range(span):
            seq = self._next
            self._next = self.first if seq >= self.last else seq + 1
            if not in_use(seq):
                return seq
        raise RuntimeError("every SEQ is in use")  # pragma: no cover - needs 65k requests in flight


class _Pending:
    __slots__ = ("future", "key", "name", "seq", "timer")

    def __init__(self, future: asyncio.Future[Reply], key: tuple[int, int], name: str, seq: int) -> None:
        self.future = future
        self.key = key
        self.name = name
        self.seq = seq
        self.timer: asyncio.TimerHandle | None = None


class Transactions:
    """The pending table of one session. ``send`` puts framed packet bytes on the bus (it
    may raise :class:`~djir.errors.TransportError`). ``seq`` defaults to an allocator
    starting at a random SEQ (:meth:`SeqAllocator.random_start`)."""

    def __init__(self, send: Callable[[bytes], None], *, seq: SeqAllocator | None = None) -> None:
        self._send = send
        self._seq = seq or SeqAllocator.random_start()
        self._pending: dict[int, _Pending] = {}
        self._expired: OrderedDict[int, None] = OrderedDict()
        self._answered: OrderedDict[int, None] = OrderedDict()
        self._closed: BaseException | None = None
        self.stats = TransactionStats()
        #: The layout of the most recent matched reply (None before the first one).
        self.layout: ReplyLayout | None = None

    @property
    def in_flight(self) -> int:
        return len(self._pending)

    def _in_use(self, seq: int) -> bool:
        return seq in self._pending or seq in self._expired

    # -- sending ------------------------------------------------------------------------------

    def send_no_reply(self, cmd: Command, seq: int | None = None) -> int:
        """Send ``cmd`` with CmdType 0x00 (no reply wanted); return its SEQ."""
        self._check_open()
        if seq is None:
            seq = self._seq.allocate(self._in_use)
        self._send(command_packet(cmd, seq, CMD_TYPE_NO_REPLY).encode())
        self.stats.sent_no_reply += 1
        return seq

    def send_unawaited(self, cmd: Command) -> int:
        """Send ``cmd`` asking for a reply that nobody will wait for (the exit path, where
        no event loop runs any more): its SEQ is remembered as expired, so the reply is
        counted as late, never matched. Works from any thread; return the SEQ."""
        seq = self._seq.allocate(self._in_use)
        _remember(self._expired, seq)
        self._send(command_packet(cmd, seq).encode())
        self.stats.requests += 1
        return seq

    def start(self, cmd: Command, timeout: float) -> asyncio.Future[Reply]:
        """Send ``cmd`` and return a future for its reply; it fails with
        :class:`CommandTimeoutError` after ``timeout`` seconds. The packet is framed (and
        validated) before anything is registered, so nothing is half-sent."""
        self._check_open()
        loop = asyncio.get_running_loop()
        seq = self._seq.allocate(self._in_use)
        raw = command_packet(cmd, seq).encode()
        fut: asyncio.Future[Reply] = loop.create_future()
        pending = _Pending(fut, (cmd.CMD_SET, cmd.CMD_ID), cmd.NAME, seq)
        self._pending[seq] = pending
        try:
            self._send(raw)
        except BaseException:
            del self._pending[seq]
            raise
        self.stats.requests += 1
        pending.timer = loop.call_later(timeout, self._expire, seq, pending, timeout)
        return fut

    def forget(self, fut: asyncio.Future[Reply]) -> None:
        """The caller gave up (cancelled): forget the request; a reply still on its way
        is then counted as late, never handed to anyone."""
        if not fut.done():
            fut.cancel()
        pending = next((p for p in self._pending.values() if p.future is fut), None)
        if pending is not None:
            seq = pending.seq
            del self._pending[seq]
            if pending.timer is not None:
                pending.timer.cancel()
            _remember(self._expired, seq)
            self.stats.cancelled += 1

    async def request(self, cmd: Command, timeout: float, retry: RetryPolicy | None = None) -> Reply:
        """Send ``cmd`` and wait for its reply, resending on timeout per ``retry``."""
        policy = retry or RetryPolicy.none()
        for attempt in range(1, policy.attempts + 1):
            fut = self.start(cmd, timeout)
            try:
                return await fut
            except CommandTimeoutError:
                if attempt == policy.attempts:
                    raise CommandTimeoutError(cmd.NAME, timeout, policy.attempts) from None
                self.stats.retries += 1
                if policy.backoff:
                    await asyncio.sleep(policy.backoff)
            except asyncio.CancelledError:  # the caller was cancelled while waiting
                self.forget(fut)
                raise
        raise AssertionError("unreachable")  # pragma: no cover

    # -- receiving ----------------------------------------------------------------------------

    def feed_reply(self, packet: Packet) -> None:
        """Route one reply packet (CmdType bit 5 set) to its request, or count and drop it."""
        seq = packet.seq
        pending = self._pending.get(seq)
        if pending is None:
            if seq in self._expired:
                self.stats.late_replies += 1
            elif seq in self._answered:
                self.stats.duplicate_replies += 1
            else:
                self.stats.unmatched_replies += 1
            return
        data = packet.data
        layout = reply_layout(data)
        if layout is ReplyLayout.LATEST and (data[0], data[1]) != pending.key:
            self.stats.mismatched_replies += 1
            return
        del self._pending[seq]
        if pending.timer is not None:
            pending.timer.cancel()
        _remember(self._answered, seq)
        self.stats.replies += 1
        if layout is ReplyLayout.LATEST:
            self.stats.latest_layout_replies += 1
        else:
            self.stats.legacy_layout_replies += 1
        self.layout = layout
        if pending.future.done():  # the caller gave up (cancelled) a moment ago
            return
        decoded = decode(packet, request=pending.key)
        if decoded.error is not None or not isinstance(decoded.message, Reply):
            self.stats.bad_replies += 1
            pending.future.set_exception(
                ProtocolError(f"{pending.name}: reply does not decode ({decoded.error}: {decoded.detail})")
            )
        else:
            pending.future.set_result(decoded.message)

    def _expire(self, seq: int, pending: _Pending, timeout: float) -> None:
        if self._pending.get(seq) is not pending:
            return
        del self._pending[seq]
        _remember(self._expired, seq)
        self.stats.timeouts += 1
        if not pending.future.done():
            pending.future.set_exception(CommandTimeoutError(pending.name, timeout))

    # -- closing ------------------------------------------------------------------------------

    def fail_all(self, exc: DjirError) -> None:
        """Fail every pending request with ``exc`` and refuse new ones from now on."""
        if self._closed is None:
            self._closed = exc
        pending, self._pending = self._pending, {}
        for p in pending.values():
            if p.timer is not None:
                p.timer.cancel()
            if not p.future.done():
                p.future.set_exception(exc)
                # Nobody may be waiting any more; do not let asyncio log "never retrieved".
                p.future.exception()

    def _check_open(self) -> None:
        if self._closed is not None:
            raise fresh(self._closed)


E = TypeVar("E", bound=BaseException)


def fresh(exc: E) -> E:
    """A new instance of a stored error, to raise again and again: re-raising one instance
    would chain every traceback onto it. (A session that failed keeps its first error.)"""
    if isinstance(exc, TransportError):
        return TransportError(exc.interface, exc.channel, exc.detail)  # type: ignore[return-value]
    if isinstance(exc, ClientClosedError):
        return ClientClosedError(str(exc))  # type: ignore[return-value]
    return exc


def _remember(recent: OrderedDict[int, None], seq: int) -> None:
    recent[seq] = None
    recent.move_to_end(seq)
    if len(recent) > _RECENT:
        recent.popitem(last=False)
