"""A minimal synchronous host for the emulator's own tests and for tools without the client.

It is *not* the client (``djir.client`` is: SEQ management, retries, streams, asyncio).
It frames a command with the codecs, sends it on 0x223, and reads 0x222 in the calling
thread until the reply with the same SEQ arrives, keeping everything else it sees (pushes,
unmatched replies, stream errors) for inspection.
"""

from __future__ import annotations

import time
from collections import deque

import can

from ..errors import DecodeError, DjirError
from ..protocol.commands._base import Command, Push, Reply
from ..protocol.message import Decoded, command_packet, decode
from ..protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID, FrameReceiver, segment
from ..protocol.stream import StreamError

__all__ = ["HostLink", "HostTimeout"]


class HostTimeout(DjirError, TimeoutError):
    """No reply with the expected SEQ arrived in time."""


class HostLink:
    """Talk to a gimbal (or the emulator) on ``bus`` from one thread.

    ``inbox`` holds every decoded packet that was not the reply being waited for (pushes
    first of all); ``errors`` the reassembler's stream errors; ``raw_replies`` every reply
    packet's ``Decoded`` in arrival order (duplicates included).
    """

    def __init__(self, bus: can.BusABC, seq_start: int = 0x0100) -> None:
        self.bus = bus
        self._seq = seq_start & 0xFFFF
        self._receiver = FrameReceiver(rx_id=GIMBAL_TX_ID)
        self._sent: dict[int, tuple[int, int]] = {}
        self.inbox: deque[Decoded] = deque()
        self.errors: list[StreamError] = []
        self.raw_replies: list[Decoded] = []

    def next_seq(self) -> int:
        self._seq = (self._seq + 1) & 0xFFFF
        return self._seq

    def send_raw(self, raw: bytes) -> None:
        """Send packet bytes on 0x223, cut into CAN frames."""
        for chunk in segment(raw):
            self.bus.send(can.Message(arbitration_id=HOST_TX_ID, is_extended_id=False, data=chunk))

    def send(self, cmd: Command, *, cmd_type: int | None = None, seq: int | None = None) -> int:
        """Send ``cmd``; return its SEQ. ``cmd_type`` defaults as in ``command_packet``."""
        seq = self.next_seq() if seq is None else seq
        pkt = command_packet(cmd, seq, cmd_type)
        self._sent[seq] = (cmd.CMD_SET, cmd.CMD_ID)
        self.send_raw(pkt.encode())
        return seq

    def request(self, cmd: Command, timeout: float = 1.0, *, cmd_type: int | None = None) -> Reply:
        """Send ``cmd`` and return its decoded reply; :class:`HostTimeout` if none comes,
        :class:`~djir.errors.DecodeError` if it does not decode."""
        seq = self.send(cmd, cmd_type=cmd_type)
        decoded = self.wait_reply(seq, timeout)
        if decoded.message is None or not isinstance(decoded.message, Reply):
            raise DecodeError(f"reply to {cmd.NAME} (seq {seq:#06x}) could not be decoded: {decoded.detail}")
        return decoded.message

    def wait_reply(self, seq: int, timeout: float = 1.0) -> Decoded:
        """The next reply packet carrying ``seq`` (others go to :attr:`inbox`)."""
        deadline = time.monotonic() + timeout
        while True:
            for i, d in enumerate(self.inbox):
                if d.is_reply and d.packet.seq == seq:
                    del self.inbox[i]
                    return d
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise HostTimeout(f"no reply with seq {seq:#06x} within {timeout:g} s")
            self.poll(remaining, until_packet=True)

    def poll(self, timeout: float = 0.0, *, until_packet: bool = False) -> int:
        """Read frames for ``timeout`` seconds, then everything already received (for at
        most one more second, in case traffic never stops); return packets seen.

        With ``until_packet`` it returns as soon as a frame completes a packet."""
        deadline = time.monotonic() + timeout
        hard_stop = deadline + 1.0
        n = 0
        while True:
            now = time.monotonic()
            if now >= hard_stop:
                return n
            msg = self.bus.recv(timeout=max(0.0, deadline - now))
            if msg is None:
                return n
            for item in self._receiver.feed_frame(
                msg.arbitration_id, bytes(msg.data), is_extended=msg.is_extended_id, is_remote=msg.is_remote_frame
            ):
                if isinstance(item, StreamError):
                    self.errors.append(item)
                    continue
                request = self._sent.get(item.seq) if item.is_reply else None
                d = decode(item, request=request)
                if d.is_reply:
                    self.raw_replies.append(d)
                self.inbox.append(d)
                n += 1
            if until_packet and n:
                return n

    def pushes(self, kind: type[Push] | None = None) -> list[Push]:
        """Take the pushes (optionally of one type) out of :attr:`inbox`, oldest first."""
        out: list[Push] = []
        keep: deque[Decoded] = deque()
        for d in self.inbox:
            if isinstance(d.message, Push) and (kind is None or isinstance(d.message, kind)):
                out.append(d.message)
            else:
                keep.append(d)
        self.inbox = keep
        return out

    @property
    def foreign_frames(self) -> int:
        """Frames seen on IDs other than 0x222."""
        return self._receiver.foreign_frames
