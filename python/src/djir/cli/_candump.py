"""candump ``-l`` log lines, as can-utils writes them and ``canplayer``, ``log2asc``,
``cansniffer``-style tools, Wireshark and ``djir decode`` read them::

    (1700000000.123456) can0 223#AA1A000300000000

``(seconds.microseconds) interface ID#DATA``: a 3-digit ID for standard frames, 8 digits for
extended ones, ``ID#R`` for a remote frame, data in upper-case hex.
"""

from __future__ import annotations

import re

import can

__all__ = ["candump_line", "iface_name"]

_IFACE = re.compile(r"[A-Za-z0-9_.-]{1,15}\Z")


def iface_name(channel: object) -> str:
    """The interface field: the channel when it reads as a network interface name
    (``can0``, ``vcan0``), else ``can0`` (a serial device path or a PCAN channel name)."""
    text = str(channel) if channel is not None else ""
    return text if _IFACE.match(text) else "can0"


def candump_line(timestamp: float, iface: str, msg: can.Message) -> str:
    micros = round(timestamp * 1_000_000)
    ident = f"{msg.arbitration_id:08X}" if msg.is_extended_id else f"{msg.arbitration_id:03X}"
    data = "R" if msg.is_remote_frame else bytes(msg.data).hex().upper()
    return f"({micros // 1_000_000:010d}.{micros % 1_000_000:06d}) {iface} {ident}#{data}"
