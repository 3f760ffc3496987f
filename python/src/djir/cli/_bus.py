"""Opening the CAN bus for a command: the adapter (with errors that say how to fix it),
the ``--sim`` emulator, and the ``-v`` frame log.

:func:`bus_session` stacks the layers (emulator, adapter, frame log) and undoes them in
reverse order on every path, Ctrl-C and SIGTERM included. Each layer is closed exactly once
and by itself (the frame log does not close the adapter under it), and a close that fails
(python-can's slcan writes to a port that is gone) is logged on logger ``djir.cli`` and
ignored: the error that ended the command is the one the user sees, never a second one
raised while cleaning up.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any, TextIO

import can

from ..decode import DecodeDriver
from ..errors import FieldRangeError, TransportError
from ..protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID
from ..transport import open_bus
from ._exit import AdapterError
from ._settings import BusConfig, Settings

__all__ = ["open_adapter", "adapter_hint", "FrameLogBus", "sim_emulator", "bus_session", "close_quietly"]

log = logging.getLogger("djir.cli")


def close_quietly(what: str, close: Callable[[], object]) -> None:
    """Call ``close()``; an exception is logged (debug) and dropped. For exit paths only:
    a layer that fails to close must not replace the error that made the command end."""
    try:
        close()
    except Exception as exc:
        log.debug("closing %s failed (ignored): %s: %s", what, type(exc).__name__, exc)


def adapter_hint(cfg: BusConfig) -> str:
    """What to check for this kind of adapter."""
    ch = cfg.channel or "can0"
    rate = cfg.bitrate or 1_000_000
    if cfg.interface == "socketcan":
        return (
            f"hint: bring the interface up at {rate} bit/s with\n"
            f"  sudo ip link set {ch} up type can bitrate {rate}\n"
            f"and check it with `ip -details link show {ch}` (state UP, bitrate {rate}). "
            "A candleLight/gs_usb adapter appears as can0 once its kernel driver is loaded. "
            "If this kernel has no CAN support (no AF_CAN), use an slcan adapter: "
            "--interface slcan --channel /dev/ttyACM0"
        )
    if cfg.interface == "slcan":
        return (
            "hint: the channel is the adapter's serial device, e.g. --channel /dev/ttyACM0 "
            "(see `ls /dev/ttyACM* /dev/ttyUSB*`; add @115200 for a fixed baud rate, e.g. /dev/ttyUSB0@115200). "
            "Is the adapter plugged in, running slcan firmware, and not held by another program? "
            "You may need to be in the dialout group."
        )
    if cfg.interface == "gs_usb":
        return (
            "hint: gs_usb needs pyusb and libusb and access to the USB device (udev rule or root); "
            "on Linux the gs_usb kernel driver is simpler: --interface socketcan --channel can0"
        )
    if cfg.interface == "pcan":
        return "hint: install PEAK's PCAN-Basic library; the channel is e.g. PCAN_USBBUS1"
    if cfg.interface == "kvaser":
        return "hint: install Kvaser CANlib; the channel is the channel number, e.g. 0"
    if cfg.interface == "vector":
        return "hint: install the Vector XL driver library and assign the channel in Vector Hardware Config"
    return "hint: see python-can's documentation of this interface for its channel names and drivers"


def open_adapter(cfg: BusConfig, *, receive_own_messages: bool = False) -> can.BusABC:
    """Open the adapter with :func:`djir.transport.open_bus` (the one function that opens
    python-can buses) or raise :class:`AdapterError` (exit 3) naming interface and channel,
    with a hint for this kind of adapter."""
    kwargs = cfg.kwargs()
    if receive_own_messages:
        kwargs["receive_own_messages"] = True
    interface = kwargs.pop("interface")
    channel = kwargs.pop("channel", None)
    bitrate = kwargs.pop("bitrate", None)
    try:
        return open_bus(interface, channel, bitrate, **kwargs)
    except (TransportError, FieldRangeError) as exc:
        cause = exc.__cause__ if exc.__cause__ is not None else exc
        detail = str(cause) or type(cause).__name__
        raise AdapterError(f"cannot open the CAN adapter ({cfg.describe()}): {detail}\n{adapter_hint(cfg)}") from None


class FrameLogBus(can.BusABC):  # type: ignore[misc]
    """Wraps a bus and logs every frame sent and received, and each packet they complete.

    The log goes to stderr so ``--json`` output on stdout stays machine-readable.
    """

    def __init__(self, inner: can.BusABC, out: TextIO | None = None) -> None:
        self.inner = inner
        self.out = out or sys.stderr
        self._decoders = {"tx": DecodeDriver(), "rx": DecodeDriver()}
        self._t0 = time.monotonic()
        super().__init__(channel=getattr(inner, "channel_info", "log"))
        self.channel_info = f"log({getattr(inner, 'channel_info', '?')})"

    def _log(self, direction: str, msg: can.Message) -> None:
        t = time.monotonic() - self._t0
        ident = f"{msg.arbitration_id:08X}" if msg.is_extended_id else f"{msg.arbitration_id:03X}"
        self.out.write(f"{t:9.4f} {direction} {ident}#{bytes(msg.data).hex().upper()}\n")
        if not msg.is_extended_id and msg.arbitration_id in (HOST_TX_ID, GIMBAL_TX_ID):
            # One decoder per direction; replies pair with commands seen on the other one.
            for obj in self._decoders[direction].feed_line(f"{msg.arbitration_id:03X}#{bytes(msg.data).hex()}"):
                self.out.write(f"{'':9} {direction} = {_summary(obj)}\n")
        self.out.flush()

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        self.inner.send(msg, timeout)
        self._log("tx", msg)

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        msg = self.inner.recv(timeout)
        if msg is not None:
            self._log("rx", msg)
        return msg, True

    def _apply_filters(self, filters: Any) -> None:
        self.inner.set_filters(filters)

    def shutdown(self) -> None:
        # Only this layer: the adapter under it is closed by its owner (bus_session), once.
        super().shutdown()


def _summary(obj: dict[str, Any]) -> str:
    if "name" not in obj:
        return " ".join(f"{k}={v}" for k, v in obj.items())
    kind = "reply" if obj["is_reply"] else "cmd"
    name = obj["name"] or f"{obj['cmd_set']}/{obj['cmd_id']}"
    text = f"{kind} {name} seq={obj['seq']}"
    if obj.get("fields") is not None:
        text += " " + " ".join(f"{k}={v}" for k, v in obj["fields"].items())
    if "error" in obj:
        text += f" error={obj['error']}"
    return text


@contextlib.contextmanager
def sim_emulator(settings: Settings) -> Iterator[Any]:
    """Run the emulator in this process on the ``--sim`` virtual channel."""
    try:
        emulator_mod: Any = importlib.import_module("djir.emulator")
        if not hasattr(emulator_mod, "Emulator"):
            emulator_mod = importlib.import_module("djir.emulator.emulator")
    except ImportError as exc:  # pragma: no cover - the emulator ships with the package
        raise AdapterError(f"--sim needs djir.emulator, which is not available: {exc}") from None
    bus = can.Bus(interface="virtual", channel=settings.sim_channel)
    try:
        emu = emulator_mod.Emulator(bus)
        emu.start()
        try:
            yield emu
        finally:
            close_quietly("the emulator", emu.stop)
    finally:
        close_quietly("the emulator's bus", bus.shutdown)


@contextlib.contextmanager
def bus_session(settings: Settings, *, receive_own_messages: bool = False) -> Iterator[can.BusABC]:
    """The bus a command works on: the emulator first (with ``--sim``), then the adapter,
    then the frame log (with ``-v``)."""
    cfg = settings.bus_config()
    with contextlib.ExitStack() as stack:
        if settings.sim:
            stack.enter_context(sim_emulator(settings))
        bus = open_adapter(cfg, receive_own_messages=receive_own_messages)
        stack.callback(close_quietly, f"the CAN adapter ({cfg.describe()})", bus.shutdown)
        if settings.verbose:
            bus = FrameLogBus(bus)
            stack.callback(close_quietly, "the frame log", bus.shutdown)
        yield bus
