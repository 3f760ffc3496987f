"""The python-can transport: packets in, packets out, one bus.

Why a thread: python-can buses are blocking objects, and not every interface has a file
descriptor an event loop could watch (slcan on Windows, PCAN, Kvaser, Vector, virtual). One
reader thread per bus calls ``bus.recv``, reassembles frames into packets with
:class:`~djir.protocol.segmentation.FrameReceiver` and hands whole packets (not frames) to
the consumer, so the consumer wakes once per packet, not once per 8 bytes.

Sending takes a lock around all the frames of one packet, so the frames of two packets can
never interleave on the wire, whichever thread sends.
"""

from __future__ import annotations

import logging
import os
import threading
import weakref
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

import can

from ..errors import FieldRangeError, TransportError
from ..protocol.packet import Packet
from ..protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID, FrameReceiver, segment
from ..protocol.stream import StreamError

__all__ = ["CanTransport", "TransportStats", "open_bus", "shutdown_bus"]

log = logging.getLogger("djir.transport")

#: How long the reader blocks in ``bus.recv`` before checking whether it should stop; it
#: bounds how long :meth:`CanTransport.close` takes.
RECV_POLL_S = 0.05
#: How long one frame may wait for room in the adapter's transmit queue.
SEND_TIMEOUT_S = 0.2
#: Unparseable frames in a row after which the adapter is considered broken.
MAX_GARBLED_IN_A_ROW = 100


def open_bus(interface: str, channel: object, bitrate: int | None = 1_000_000, **kwargs: Any) -> can.BusABC:
    """Open a python-can bus, or raise :class:`TransportError` naming the interface and
    channel and saying why (no such interface, adapter not plugged in, no permission).

    ``bitrate`` is passed only when not None (some interfaces, like ``virtual`` or a
    SocketCAN device configured with ``ip link``, ignore or refuse it).
    """
    if not isinstance(interface, str) or not interface:
        raise FieldRangeError("interface", interface, "a python-can interface name, e.g. 'socketcan', 'slcan'")
    if bitrate is not None and interface != "virtual":
        kwargs["bitrate"] = bitrate
    if interface == "slcan" and os.path.realpath(str(channel).split("@", 1)[0]).startswith("/dev/pts/"):
        # python-can waits 2 s after opening a serial port, for boards that reset on open
        # (Arduino-style); a pseudo-terminal (the emulator's, ``djir sim --pty``, also behind
        # a ``--link`` symlink) never does. Pass ``sleep_after_open`` to choose yourself.
        kwargs.setdefault("sleep_after_open", 0.0)
    try:
        return can.Bus(interface=interface, channel=channel, **kwargs)  # type: ignore[arg-type]
    except Exception as exc:
        raise TransportError(interface, channel, f"cannot open the adapter: {type(exc).__name__}: {exc}") from exc


def shutdown_bus(bus: can.BusABC, stats: TransportStats | None = None) -> None:
    """Shut ``bus`` down exactly once and never raise: on an error path the first error is
    the one to report, and a vanished adapter often fails to shut down too (python-can's
    slcan writes its close command to the dead port, then never closes the port). A failure
    is logged on ``djir.transport`` and counted in ``stats.close_errors``; the serial port
    underneath an slcan bus is then closed directly, so no file descriptor leaks."""
    if getattr(bus, "_is_shutdown", False) and not _serial_open(bus):
        return
    try:
        bus.shutdown()
    except Exception as exc:
        if stats is not None:
            stats.close_errors += 1
        log.warning("shutting the CAN bus down failed (adapter gone?): %s: %s", type(exc).__name__, exc)
        port = getattr(bus, "serialPortOrig", None)
        if port is not None:
            try:
                port.close()
            except Exception as exc2:  # pragma: no cover - pyserial's close only releases the fd
                if stats is not None:
                    stats.close_errors += 1
                log.warning("closing the serial port failed: %s: %s", type(exc2).__name__, exc2)


def _serial_open(bus: can.BusABC) -> bool:
    port = getattr(bus, "serialPortOrig", None)
    return bool(port is not None and getattr(port, "is_open", False))


@dataclass
class TransportStats:
    """Counters of one transport; they only ever grow."""

    frames_in: int = 0
    frames_out: int = 0
    packets_in: int = 0
    packets_out: int = 0
    #: Frames on other IDs (or extended / remote / error frames) that reached us anyway.
    foreign_frames: int = 0
    #: Bytes on 0x222 that did not form a valid packet (noise, corruption).
    stream_errors: int = 0
    #: Frames the python-can interface could not parse (e.g. a garbled slcan line).
    rx_errors: int = 0
    #: Errors while shutting the bus down (logged, never raised over the first error).
    close_errors: int = 0

    def as_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: Buses carrying a live transport (one session per bus object).
_IN_USE: weakref.WeakSet[can.BusABC] = weakref.WeakSet()
_IN_USE_LOCK = threading.Lock()

PacketSink = Callable[[list[Packet]], None]
ErrorSink = Callable[[TransportError], None]


class CanTransport:
    """Packets over one python-can bus.

    ``owns_bus``: shut the bus down on :meth:`close` (true when djir opened it).
    ``set_filters``: install a receive filter for ``rx_id`` on the bus. python-can puts it
    in the adapter where the interface supports it (``hardware_filter`` tells), and filters
    in software otherwise. Turn it off when you share the bus with other software that needs
    other IDs.
    """

    def __init__(
        self,
        bus: can.BusABC,
        *,
        interface: str | None = None,
        channel: object = None,
        owns_bus: bool = False,
        rx_id: int = GIMBAL_TX_ID,
        tx_id: int = HOST_TX_ID,
        set_filters: bool = True,
    ) -> None:
        if not 0 <= tx_id <= 0x7FF:
            raise FieldRangeError("tx_id", tx_id, "standard 11-bit ID 0x000..0x7FF")
        with _IN_USE_LOCK:
            if bus in _IN_USE:
                # Two readers would each get only some of the frames, and two senders could
                # interleave the frames of their packets.
                raise TransportError(
                    interface if interface is not None else _bus_interface(bus),
                    channel if channel is not None else getattr(bus, "channel_info", None),
                    "this bus object already carries a djir session; close it first, or open a second bus",
                )
            _IN_USE.add(bus)
        self.bus = bus
        self.interface = interface if interface is not None else _bus_interface(bus)
        self.channel = channel if channel is not None else getattr(bus, "channel_info", None)
        self.owns_bus = owns_bus
        self.rx_id = rx_id
        self.tx_id = tx_id
        self.stats = TransportStats()
        self.hardware_filter = False
        self._receiver = FrameReceiver(rx_id)
        self._send_lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._closed = False
        self._failed: TransportError | None = None
        if set_filters:
            try:
                bus.set_filters([{"can_id": rx_id, "can_mask": 0x7FF, "extended": False}])
                self.hardware_filter = bool(getattr(bus, "_is_filtered", False))
            except Exception as exc:
                self._release_bus()
                raise self._error(f"cannot set the receive filter: {exc}") from exc

    # -- life cycle ---------------------------------------------------------------------------

    def start(self, on_packets: PacketSink, on_error: ErrorSink) -> None:
        """Start the reader thread. ``on_packets`` and ``on_error`` are called *from that
        thread*: the client wraps them in ``loop.call_soon_threadsafe``."""
        if self._thread is not None:
            raise RuntimeError("transport already started")
        if self._closed:
            raise self._error("the transport is closed")
        self._thread = threading.Thread(
            target=self._reader, args=(on_packets, on_error), name=f"djir-rx-{self.channel}", daemon=True
        )
        self._thread.start()

    def close(self) -> None:
        """Stop the reader thread and, when owned, shut the bus down. Idempotent, and
        never raises: a bus that fails to shut down (a vanished adapter) is logged and
        counted in ``stats.close_errors`` (see :func:`shutdown_bus`)."""
        if self._closed:
            return
        self._closed = True
        self._stop.set()
        thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=max(2.0, 10 * RECV_POLL_S))
        self._release_bus()
        if self.owns_bus:
            shutdown_bus(self.bus, self.stats)

    def _release_bus(self) -> None:
        with _IN_USE_LOCK:
            _IN_USE.discard(self.bus)

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def failed(self) -> TransportError | None:
        """The error that ended the reader, if the adapter failed."""
        return self._failed

    # -- sending ------------------------------------------------------------------------------

    def send_packet(self, raw: bytes) -> None:
        """Send one framed packet as consecutive CAN frames; raise :class:`TransportError`
        if the adapter refuses a frame (then the rest of the packet is not sent)."""
        if self._closed:
            raise self._error("the transport is closed")
        if self._failed is not None:
            f = self._failed
            raise TransportError(f.interface, f.channel, f.detail)
        frames = [
            can.Message(arbitration_id=self.tx_id, data=chunk, is_extended_id=False, dlc=len(chunk))
            for chunk in segment(raw)
        ]
        with self._send_lock:
            for msg in frames:
                try:
                    self.bus.send(msg, timeout=SEND_TIMEOUT_S)
                except Exception as exc:
                    raise self._error(f"send failed: {type(exc).__name__}: {exc}") from exc
                self.stats.frames_out += 1
            self.stats.packets_out += 1

    # -- receiving ----------------------------------------------------------------------------

    def _reader(self, on_packets: PacketSink, on_error: ErrorSink) -> None:
        receiver = self._receiver
        stats = self.stats
        bus = self.bus
        stop = self._stop
        garbled_in_a_row = 0
        while not stop.is_set():
            try:
                msg = bus.recv(timeout=RECV_POLL_S)
            except (ValueError, IndexError) as exc:
                # The interface could not parse what the adapter sent (a garbled slcan line
                # after serial noise): lose that frame, keep the session, unless it never ends.
                stats.rx_errors += 1
                garbled_in_a_row += 1
                if garbled_in_a_row < MAX_GARBLED_IN_A_ROW:
                    continue
                exc_text = f"{garbled_in_a_row} unreadable frames in a row, last: {type(exc).__name__}: {exc}"
                self._failed = self._error(exc_text)
                on_error(self._failed)
                return
            except Exception as exc:
                if stop.is_set():
                    return
                err = self._error(f"receive failed, adapter gone? {type(exc).__name__}: {exc}")
                self._failed = err
                on_error(err)
                return
            garbled_in_a_row = 0
            if msg is None:
                continue
            stats.frames_in += 1
            if msg.is_error_frame or msg.is_fd:
                receiver.foreign_frames += 1  # not ours either; one counter for all of them
                stats.foreign_frames = receiver.foreign_frames
                continue
            out = receiver.feed_frame(
                msg.arbitration_id, msg.data, is_extended=msg.is_extended_id, is_remote=msg.is_remote_frame
            )
            stats.foreign_frames = receiver.foreign_frames
            if not out:
                continue
            packets: list[Packet] = []
            for item in out:
                if isinstance(item, StreamError):
                    stats.stream_errors += 1
                else:
                    packets.append(item)
            if packets:
                stats.packets_in += len(packets)
                on_packets(packets)

    def _error(self, detail: str) -> TransportError:
        return TransportError(self.interface, self.channel, detail)


def _bus_interface(bus: can.BusABC) -> str | None:
    """A readable interface name for a bus the caller built (``VirtualBus`` -> ``virtual``)."""
    name = type(bus).__name__
    return name[:-3].lower() if name.endswith("Bus") and len(name) > 3 else name
