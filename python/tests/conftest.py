"""Shared fixtures: the emulator on a python-can virtual bus, its virtual clock, a host
bus on the same channel, and the emulator behind an slcan pseudo-terminal (in this process
or as a ``djir sim --pty`` subprocess).

Every fixture cleans up what it made (threads joined, buses shut down, the subprocess
terminated), so tests can check for leaks. The emulator's configuration comes from the
``emulator_config`` fixture: override it in a test module (or parametrize it) to change
layout, push rate, faults, ...::

    @pytest.fixture
    def emulator_config():
        return EmulatorConfig(layout="legacy", push_rate_hz=50)
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import can
import pytest

if TYPE_CHECKING:
    from djir.emulator import Emulator, EmulatorConfig, HostLink, VirtualClock


@pytest.fixture
def can_channel() -> str:
    """A python-can ``virtual`` channel name no other test uses."""
    return f"djir-test-{os.getpid()}-{uuid.uuid4().hex[:10]}"


@pytest.fixture
def virtual_clock() -> VirtualClock:
    """The clock the ``emulator`` fixture runs on: advance it to make time pass."""
    from djir.emulator import VirtualClock

    return VirtualClock()


@pytest.fixture
def emulator_config() -> EmulatorConfig:
    """Default settings; override this fixture to change them."""
    from djir.emulator import EmulatorConfig

    return EmulatorConfig()


@pytest.fixture
def emulator(can_channel: str, virtual_clock: VirtualClock, emulator_config: EmulatorConfig) -> Iterator[Emulator]:
    """A started emulator on ``can_channel`` driven by ``virtual_clock`` (time stands still
    until the test advances it; replies are still sent at once)."""
    from djir.emulator import Emulator

    bus = can.Bus(interface="virtual", channel=can_channel)
    emu = Emulator(bus, emulator_config, virtual_clock)
    emu.start()
    try:
        yield emu
    finally:
        emu.stop()
        bus.shutdown()


@pytest.fixture
def realtime_emulator(can_channel: str, emulator_config: EmulatorConfig) -> Iterator[Emulator]:
    """A started emulator on ``can_channel`` in real time (for code that sleeps or streams)."""
    from djir.emulator import Emulator

    bus = can.Bus(interface="virtual", channel=can_channel)
    emu = Emulator(bus, emulator_config)
    emu.start()
    try:
        yield emu
    finally:
        emu.stop()
        bus.shutdown()


@pytest.fixture
def host_bus(can_channel: str) -> Iterator[can.BusABC]:
    """The host's side of ``can_channel`` (give it to the client or a HostLink)."""
    bus = can.Bus(interface="virtual", channel=can_channel)
    try:
        yield bus
    finally:
        bus.shutdown()


@pytest.fixture
def host(host_bus: can.BusABC) -> HostLink:
    """A minimal synchronous host (codecs only) on ``host_bus``."""
    from djir.emulator import HostLink

    return HostLink(host_bus)


@pytest.fixture
def pty_emulator(emulator_config: EmulatorConfig) -> Iterator[Emulator]:
    """A started real-time emulator behind an slcan pseudo-terminal in this process;
    connect with ``can.Bus(interface="slcan", channel=emu.pty_path, sleep_after_open=0)``."""
    from djir.emulator import Emulator

    emu = Emulator.on_pty(emulator_config)
    emu.start()
    try:
        yield emu
    finally:
        emu.stop()


@dataclass
class SimProcess:
    """A running ``djir sim --pty``: ``path`` of its pseudo-terminal, its ``lines`` of
    stdout so far (collected by a thread so the pipe never fills)."""

    proc: subprocess.Popen[str]
    path: str
    lines: list[str] = field(default_factory=list)
    reader: threading.Thread | None = None

    def stop(self, timeout: float = 10.0) -> int:
        """SIGTERM, wait, and return the exit code (0 when it stopped cleanly)."""
        if self.proc.poll() is None:
            self.proc.terminate()
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rc = self.proc.wait()
        if self.reader is not None:
            self.reader.join(timeout=timeout)
        return rc


def start_sim(*args: str) -> SimProcess:
    """Start ``djir sim --pty`` with extra arguments and read its first line (the path)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "djir.cli.main", "sim", "--pty", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    path = proc.stdout.readline().strip()
    if not path.startswith("/dev/"):
        proc.kill()
        _, err = proc.communicate(timeout=10)
        raise RuntimeError(f"djir sim --pty did not print a pseudo-terminal path: {path!r}; stderr: {err}")
    sim = SimProcess(proc, path)
    stdout = proc.stdout

    def read() -> None:
        for line in stdout:
            sim.lines.append(line.rstrip("\n"))

    sim.reader = threading.Thread(target=read, name="djir-sim-stdout", daemon=True)
    sim.reader.start()
    return sim


@pytest.fixture
def sim_process() -> Iterator[SimProcess]:
    """``djir sim --pty`` in a subprocess (default settings), stopped after the test."""
    sim = start_sim()
    try:
        yield sim
    finally:
        sim.stop()
        if sim.proc.stderr is not None:
            sim.proc.stderr.close()
        if sim.proc.stdout is not None:
            sim.proc.stdout.close()


@pytest.fixture
def sim_factory() -> Iterator[Callable[..., SimProcess]]:
    """``sim_factory("--layout", "legacy")`` starts ``djir sim --pty`` with those arguments;
    every process started is stopped after the test."""
    started: list[SimProcess] = []

    def make(*args: str) -> SimProcess:
        sim = start_sim(*args)
        started.append(sim)
        return sim

    try:
        yield make
    finally:
        for sim in started:
            sim.stop()
            for pipe in (sim.proc.stdout, sim.proc.stderr):
                if pipe is not None:
                    pipe.close()
