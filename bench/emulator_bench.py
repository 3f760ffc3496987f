#!/usr/bin/env python3
"""Emulator figures: reply round trip seen by a codec-only host (virtual bus and slcan
pseudo-terminal), emulator CPU under pushes and heavy background traffic, and how fast a
virtual clock runs simulated time.

Run: ``.venv/bin/python bench/emulator_bench.py`` (``make bench`` runs it too).
"""

from __future__ import annotations

import statistics
import time
import uuid

import can

from djir.emulator import Emulator, EmulatorConfig, HostLink, VirtualClock
from djir.protocol.commands import gimbal as g


def percentiles(samples: list[float]) -> str:
    s = sorted(samples)
    p50 = statistics.median(s)
    p99 = s[min(len(s) - 1, int(len(s) * 0.99))]
    return f"p50 {p50 * 1000:.3f} ms, p99 {p99 * 1000:.3f} ms, max {s[-1] * 1000:.3f} ms (n={len(s)})"


def round_trips(host: HostLink, n: int) -> list[float]:
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        host.request(g.GetAngles())
        out.append(time.perf_counter() - t0)
    return out


def bench_virtual(n: int = 2000) -> None:
    ch = f"bench-{uuid.uuid4().hex[:8]}"
    ebus, hbus = can.Bus(interface="virtual", channel=ch), can.Bus(interface="virtual", channel=ch)
    with Emulator(ebus):
        host = HostLink(hbus)
        round_trips(host, 100)
        print(f"round trip 0E/02 on python-can virtual, real clock:   {percentiles(round_trips(host, n))}")
    with Emulator(ebus, clock=VirtualClock()):
        host = HostLink(hbus)
        round_trips(host, 100)
        print(f"round trip 0E/02 on python-can virtual, virtual clock: {percentiles(round_trips(host, n))}")
    ebus.shutdown()
    hbus.shutdown()


def bench_pty(n: int = 1000) -> None:
    with Emulator.on_pty() as emu:
        bus = can.Bus(interface="slcan", channel=emu.pty_path, sleep_after_open=0)
        host = HostLink(bus)
        round_trips(host, 50)
        print(f"round trip 0E/02 via slcan pty (python-can slcan):   {percentiles(round_trips(host, n))}")
        bus.shutdown()


def bench_cpu(seconds: float = 3.0) -> None:
    ch = f"bench-{uuid.uuid4().hex[:8]}"
    ebus, hbus = can.Bus(interface="virtual", channel=ch), can.Bus(interface="virtual", channel=ch)
    for label, cfg in (
        ("idle", EmulatorConfig()),
        ("100 Hz pushes", EmulatorConfig(push_rate_hz=100.0)),
        ("100 Hz pushes + 7000 frames/s on 0x426", EmulatorConfig(push_rate_hz=100.0, heartbeat_hz=7000.0)),
    ):
        with Emulator(ebus, cfg) as emu:
            HostLink(hbus).request(g.SetPush())
            c0, t0 = time.process_time(), time.perf_counter()
            end = t0 + seconds
            while time.perf_counter() < end:  # keep the host queue from growing
                hbus.recv(timeout=0.05)
            cpu = time.process_time() - c0
            wall = time.perf_counter() - t0
            s = emu.stats
        print(
            f"process CPU, {label}: {cpu / wall * 100:.1f}% of one core "
            f"(host draining included; {s.pushes_sent} pushes, {s.background_frames} background frames)"
        )
    ebus.shutdown()
    hbus.shutdown()


def bench_virtual_time() -> None:
    ch = f"bench-{uuid.uuid4().hex[:8]}"
    ebus = can.Bus(interface="virtual", channel=ch)
    clock = VirtualClock()
    with Emulator(ebus, EmulatorConfig(push_rate_hz=100.0), clock) as emu:
        emu.configure()
        hbus = can.Bus(interface="virtual", channel=ch)
        HostLink(hbus).request(g.SetPush())
        hbus.shutdown()
        t0 = time.perf_counter()
        for _ in range(600):
            clock.advance(0.1)
        wall = time.perf_counter() - t0
        print(
            f"virtual clock: 60 s of simulated time with 100 Hz pushes in {wall:.2f} s "
            f"({60 / wall:.0f}x real time, {emu.stats.pushes_sent} pushes, 600 advance() calls)"
        )
    ebus.shutdown()


if __name__ == "__main__":
    bench_virtual()
    bench_pty()
    bench_cpu()
    bench_virtual_time()
