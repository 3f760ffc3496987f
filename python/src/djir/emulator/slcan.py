"""A pseudo-terminal that behaves like a CANable-style slcan (Lawicel ASCII) USB-CAN adapter.

:class:`SlcanPtyBus` is a python-can bus: what the emulator sends on it is written to the
pseudo-terminal as slcan frames (``t2228...\\r``), and what a program on the other side
writes as ``t...``/``T...`` lines is what the emulator receives. So the gimbal sits "on
the far side of the adapter", and any slcan host (python-can's own
``can.Bus(interface="slcan", channel=path)``, the C library's slcan example, ``slcand``)
reaches it across a process boundary on a kernel without SocketCAN.

Lawicel commands understood (each answered with CR, or BEL on error, as the Lawicel
document says):

=============  ==========================================================================
``O`` / ``L``  open the channel (``L``: listen only, transmitting is refused); BEL if open
``C``          close the channel (always CR, so a host may close defensively first)
``S0``..``S8`` bit rate 10k..1M (``S9``: 83.3k, as python-can knows it); BEL while open
``sxxyy``      BTR0/BTR1 bit timing (accepted, treated as 1 Mbit/s); BEL while open
``V`` ``v``    hardware/software version: ``V1013``, ``v1013``
``N``          serial number: ``NDJIR``
``F``          status flags: ``F00``
``Z0``/``Z1``  timestamps off/on (on: 4 hex digits of milliseconds 0..EA5F per frame)
``M`` ``m``    acceptance code/mask (accepted; no hardware filtering is modelled)
``X`` ``W``    auto-poll, filter mode (accepted, no effect)
empty line     CR (python-can sends one after ``S8`` when no data bitrate is set)
``tiiiL..``    standard frame: ``z`` CR on success; BEL when closed, listen-only or malformed
``Tiiiiiiii``  extended frame: ``Z`` CR; ``r``/``R`` remote frames likewise
others         BEL (CAN FD ``d``/``D``/``b``/``B``/``Y`` included: a classic adapter)
=============  ==========================================================================

Frames are exchanged only while the channel is open at 1 Mbit/s (the gimbal's rate); at
any other bit rate the adapter accepts frames but nothing reaches the gimbal, as on a real
bus with mismatched rates. The bit rate before any ``S`` command is taken as 1 Mbit/s.
Opening (``O``/``L``) or closing discards frames not yet read by the host, so a new
session never sees a previous session's traffic.
"""

from __future__ import annotations

import collections
import contextlib
import itertools
import logging
import os
import select
import threading
import time
import tty
from collections.abc import Callable
from typing import Any

import can

__all__ = ["SlcanPtyBus", "BITRATES"]

_log = logging.getLogger("djir.emulator.slcan")

#: slcan ``S`` codes and their bit rates.
BITRATES = {
    "0": 10_000,
    "1": 20_000,
    "2": 50_000,
    "3": 100_000,
    "4": 125_000,
    "5": 250_000,
    "6": 500_000,
    "7": 750_000,
    "8": 1_000_000,
    "9": 83_300,
}
GIMBAL_BITRATE = 1_000_000

_OK = b"\r"
_BEL = b"\a"
_MAX_LINE = 64
_MAX_OUT = 256 * 1024
_HEX = frozenset("0123456789abcdefABCDEF")


def _is_hex(s: str) -> bool:
    return all(c in _HEX for c in s)


class SlcanPtyBus(can.BusABC):  # type: ignore[misc]
    """The gimbal side of a virtual slcan adapter, as a python-can bus.

    ``pty_path`` is the pseudo-terminal to give the host (``/dev/pts/N``). The bus keeps
    its own handle on the terminal, so hosts may open and close it as often as they like
    while the bus lives. :meth:`shutdown` closes the pseudo-terminal. ``max_pending`` bytes
    of frames are held for a host that stops reading; further frames are dropped and
    counted (``counters["overruns"]``), never torn.
    """

    def __init__(self, channel: Any = None, *, max_pending: int = _MAX_OUT, **kwargs: Any) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)
        os.set_blocking(master, False)
        self._master = master
        self._slave = slave
        self.pty_path: str = os.ttyname(slave)
        self.channel_info = f"slcan pseudo-terminal {self.pty_path}"
        self._inbuf = bytearray()
        self._skipping = False
        #: Lines waiting for the host to read: (bytes, is_frame); the head may be partly written.
        self._out: collections.deque[tuple[bytes, bool]] = collections.deque()
        self._out_off = 0
        self._out_bytes = 0
        #: Bytes of frames held for a host that does not read; beyond that frames are dropped.
        self.max_pending = max_pending
        self._rxq: collections.deque[can.Message] = collections.deque()
        self._write_lock = threading.Lock()
        self._closed_fds = False
        self.is_open = False
        self.listen_only = False
        self.bitrate: int | None = None
        self.timestamps = False
        #: Counters: commands (Lawicel lines), errors (BEL answers), frames_in (host to
        #: gimbal), frames_out (gimbal to host), dropped_closed (gimbal frames while the
        #: channel was closed or at a wrong bit rate), overruns (host not reading).
        self.counters = {
            "commands": 0,
            "errors": 0,
            "frames_in": 0,
            "frames_out": 0,
            "dropped_closed": 0,
            "overruns": 0,
        }
        self._listeners: list[Callable[[str], None]] = []
        super().__init__(channel=channel or self.pty_path, **kwargs)

    # --- python-can bus interface ------------------------------------------------------

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        """Hand a frame from the gimbal to the host (dropped while the channel is closed)."""
        if self._closed_fds:
            raise can.CanOperationError(f"{self.channel_info} is shut down")
        if not self.is_open or not self._rate_ok():
            self.counters["dropped_closed"] += 1
            return
        line = self._format(msg)
        with self._write_lock:
            if self._out_bytes + len(line) > self.max_pending:
                self.counters["overruns"] += 1
                return
            self._queue(line, frame=True)
            self.counters["frames_out"] += 1
            self._flush_locked()

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            if self._rxq:
                return self._rxq.popleft(), False
            if self._closed_fds:
                raise can.CanOperationError(f"{self.channel_info} is shut down")
            with self._write_lock:
                self._flush_locked()
                want_write = bool(self._out)
            remaining = None if deadline is None else max(0.0, deadline - time.monotonic())
            if want_write:
                remaining = 0.01 if remaining is None else min(remaining, 0.01)
            try:
                readable, _, _ = select.select([self._master], [], [], remaining)
            except (OSError, ValueError) as exc:
                raise can.CanOperationError(f"{self.channel_info}: {exc}") from exc
            if readable:
                try:
                    data = os.read(self._master, 4096)
                except BlockingIOError:
                    data = b""
                except OSError as exc:  # EIO: no host has it open (cannot happen while we hold it)
                    _log.debug("pty read: %s", exc)
                    data = b""
                    time.sleep(0.01)
                if data:
                    self._feed(data)
                    continue
            if deadline is not None and time.monotonic() >= deadline and not self._rxq:
                return None, False

    def shutdown(self) -> None:
        super().shutdown()
        if not self._closed_fds:
            self._closed_fds = True
            for fd in (self._master, self._slave):
                with contextlib.suppress(OSError):
                    os.close(fd)

    def fileno(self) -> int:
        return self._master

    def add_listener(self, listener: Callable[[str], None]) -> None:
        """Call ``listener(line)`` on adapter events (open, close, bit rate, errors)."""
        self._listeners.append(listener)

    # --- the Lawicel side ----------------------------------------------------------------

    def _rate_ok(self) -> bool:
        return self.bitrate is None or self.bitrate == GIMBAL_BITRATE

    def _say(self, line: str) -> None:
        _log.info("%s", line)
        for listener in list(self._listeners):
            with contextlib.suppress(Exception):
                listener(line)

    def _format(self, msg: can.Message) -> bytes:
        data = bytes(msg.data)[: min(8, msg.dlc)]
        if msg.is_remote_frame:
            head = (
                f"R{msg.arbitration_id:08X}{msg.dlc}" if msg.is_extended_id else f"r{msg.arbitration_id:03X}{msg.dlc}"
            )
            body = ""
        else:
            head = (
                f"T{msg.arbitration_id:08X}{len(data)}"
                if msg.is_extended_id
                else f"t{msg.arbitration_id:03X}{len(data)}"
            )
            body = data.hex().upper()
        stamp = f"{int(time.monotonic() * 1000) % 60000:04X}" if self.timestamps else ""
        return (head + body + stamp).encode() + _OK

    def _answer(self, reply: bytes) -> None:
        with self._write_lock:
            self._queue(reply, frame=False)
            self._flush_locked()

    def _flush_locked(self) -> None:
        """Write pending lines without blocking; a line cut short by a full pseudo-terminal
        stays at the head with ``_out_off`` bytes already written."""
        while self._out and not self._closed_fds:
            batch = b"".join(line for line, _ in itertools.islice(self._out, 64))
            try:
                n = os.write(self._master, batch[self._out_off :])
            except BlockingIOError:
                return
            except OSError as exc:
                _log.debug("pty write: %s", exc)
                return
            n += self._out_off
            self._out_off = 0
            while self._out and n >= len(self._out[0][0]):
                line, _ = self._out.popleft()
                n -= len(line)
                self._out_bytes -= len(line)
            self._out_off = n
            if n:
                return  # the pseudo-terminal is full

    def _queue(self, line: bytes, *, frame: bool) -> None:
        self._out.append((line, frame))
        self._out_bytes += len(line)

    def _discard_pending(self) -> None:
        """Forget frames the host has not been given yet (answers to its commands stay,
        and so does a line already half written, so the host never sees a torn line)."""
        with self._write_lock:
            keep: collections.deque[tuple[bytes, bool]] = collections.deque()
            for i, (line, frame) in enumerate(self._out):
                if not frame or (i == 0 and self._out_off):
                    keep.append((line, frame))
            self._out = keep
            self._out_bytes = sum(len(line) for line, _ in keep)

    def _feed(self, data: bytes) -> None:
        """Split the host's bytes into CR-terminated commands and answer each. A line
        longer than any Lawicel command gets one BEL, and is skipped up to its CR."""
        self._inbuf += data
        while True:
            i = self._inbuf.find(b"\r")
            if i < 0:
                if len(self._inbuf) > _MAX_LINE:
                    self._inbuf.clear()
                    if not self._skipping:
                        self._skipping = True
                        self.counters["errors"] += 1
                        self._answer(_BEL)
                return
            raw = bytes(self._inbuf[:i])
            del self._inbuf[: i + 1]
            if self._skipping:  # the tail of an overlong line, already answered
                self._skipping = False
                continue
            try:
                line = raw.decode("ascii").strip("\n")
            except UnicodeDecodeError:
                line = "\x00"  # answered BEL below
            self.counters["commands"] += 1
            reply = _BEL if len(line) > _MAX_LINE else self._command(line)
            if reply == _BEL:
                self.counters["errors"] += 1
            self._answer(reply)

    def _command(self, line: str) -> bytes:
        if not line:
            return _OK
        c, arg = line[0], line[1:]
        if c in "tTrR":
            return self._frame(c, arg)
        if c in "OL" and not arg:
            if self.is_open:
                return _BEL
            self._discard_pending()
            self.is_open, self.listen_only = True, c == "L"
            rate = "1 Mbit/s (default)" if self.bitrate is None else f"{self.bitrate / 1000:g} kbit/s"
            self._say(f"slcan: channel opened{' (listen only)' if self.listen_only else ''} at {rate}")
            if not self._rate_ok():
                self._say("slcan: the gimbal talks at 1 Mbit/s: no frames will pass at this bit rate")
            return _OK
        if c == "C" and not arg:
            if self.is_open:
                self._say("slcan: channel closed")
            self.is_open = False
            self._discard_pending()
            return _OK
        if c == "S":
            if self.is_open or arg not in BITRATES:
                return _BEL
            self.bitrate = BITRATES[arg]
            return _OK
        if c == "s":
            if self.is_open or len(arg) != 4 or not _is_hex(arg):
                return _BEL
            self.bitrate = GIMBAL_BITRATE
            return _OK
        if c in "Vv" and not arg:
            return f"{c}1013".encode() + _OK
        if c == "N" and not arg:
            return b"NDJIR" + _OK
        if c == "F" and not arg:
            return b"F00" + _OK
        if c == "Z" and arg in ("0", "1"):
            self.timestamps = arg == "1"
            return _OK
        if c in "Mm" and len(arg) == 8 and _is_hex(arg):
            return _OK
        if c in "XW" and len(arg) == 1 and arg.isdigit():
            return _OK
        return _BEL

    def _frame(self, c: str, arg: str) -> bytes:
        extended = c in "TR"
        remote = c in "rR"
        id_len = 8 if extended else 3
        if not self.is_open or self.listen_only or len(arg) < id_len + 1:
            return _BEL
        ident, dlc_s, rest = arg[:id_len], arg[id_len], arg[id_len + 1 :]
        if not _is_hex(ident) or not dlc_s.isdigit():
            return _BEL
        can_id, dlc = int(ident, 16), int(dlc_s)
        if dlc > 8 or can_id > (0x1FFFFFFF if extended else 0x7FF):
            return _BEL
        if remote:
            if rest:
                return _BEL
            data = b""
        else:
            if len(rest) != 2 * dlc or not _is_hex(rest):
                return _BEL
            data = bytes.fromhex(rest)
        if self._rate_ok():
            self._rxq.append(
                can.Message(
                    timestamp=time.time(),
                    arbitration_id=can_id,
                    is_extended_id=extended,
                    is_remote_frame=remote,
                    dlc=dlc,
                    data=data,
                    channel=self.pty_path,
                )
            )
            self.counters["frames_in"] += 1
        return b"Z\r" if extended else b"z\r"
