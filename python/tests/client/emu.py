"""Helpers to run the real emulator next to the client in tests."""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator
from typing import Any

import can

from djir.emulator import Emulator, EmulatorConfig

#: Short timings so tests stay fast (real clock).
FAST_CONFIG = EmulatorConfig(
    recenter_time_s=0.1,
    autotune_duration_s=0.3,
    autotune_push_hz=20.0,
    focus_calibration_s=0.05,
    push_rate_hz=100.0,
)


@contextlib.contextmanager
def virtual_emulator(channel: str, **config: Any) -> Iterator[Emulator]:
    """An emulator on a virtual channel; the bus is shut down afterwards."""
    bus = can.Bus(interface="virtual", channel=channel)
    try:
        with Emulator(bus, dataclasses.replace(FAST_CONFIG, **config)) as emu:
            yield emu
    finally:
        bus.shutdown()


@contextlib.contextmanager
def pty_emulator(**config: Any) -> Iterator[Emulator]:
    """An emulator behind an slcan pseudo-terminal (``emu.pty_path``)."""
    with Emulator.on_pty(dataclasses.replace(FAST_CONFIG, **config)) as emu:
        yield emu
