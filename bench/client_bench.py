#!/usr/bin/env python3
"""Client benchmark: the python-can client against the emulator on python-can's virtual bus.

Prints three figures with their targets (issue 5):

* request/reply round trip (``get_attitude``, sequential): p50 <= 1 ms, p99 <= 5 ms;
* period jitter of a 50 Hz speed stream, measured on the wire by an independent listener
  on the same virtual channel (|period - 20 ms|): p99 <= 2 ms;
* client CPU while streaming speed at 50 Hz and receiving 0E/08 pushes at 100 Hz: <= 5 %
  of one core. The emulator runs in this process too, so CPU is summed over the client's
  own threads only (its event loop and its CAN reader), from /proc/self/task/<tid>/stat,
  in a second run of the same load without the wire listener.

Usage: ``bench/client_bench.py [--requests N] [--seconds S]``. Exit status is 0 even when
a target is missed (the machine may be loaded); the figures say so.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import sys
import threading
import time

import can

from djir import Gimbal
from djir.emulator import Emulator, EmulatorConfig
from djir.protocol import FrameReceiver, Packet, SpeedControl, decode

CHANNEL = f"djir-client-bench-{os.getpid()}"


def pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, round(q / 100 * (len(s) - 1)))]


def thread_cpu_s(native_ids: list[int]) -> float:
    """utime + stime of the given threads of this process, in seconds (Linux)."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0
    for tid in native_ids:
        try:
            with open(f"/proc/self/task/{tid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except FileNotFoundError:
            continue
        total += int(fields[11]) + int(fields[12])  # utime, stime (fields 14, 15)
    return total / tick


class WireListener:
    """Timestamps every speed-control packet the host puts on 0x223."""

    def __init__(self) -> None:
        self.bus = can.Bus(interface="virtual", channel=CHANNEL)
        self.times: list[float] = []
        self._rx = FrameReceiver(0x223)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="bench-listener", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            msg = self.bus.recv(timeout=0.05)
            if msg is None:
                continue
            for item in self._rx.feed_frame(msg.arbitration_id, msg.data):
                if not isinstance(item, Packet):
                    continue
                cmd = decode(item).message
                # Refreshes only: the stream's final zero-speed command follows the last
                # refresh at once and is not a period.
                if isinstance(cmd, SpeedControl) and cmd.take_control and cmd.yaw_speed != 0.0:
                    self.times.append(msg.timestamp)

    def close(self) -> None:
        self._stop.set()
        self._thread.join()
        self.bus.shutdown()


async def bench(requests: int, seconds: float) -> dict[str, float]:
    out: dict[str, float] = {}
    async with Gimbal.connect("virtual", CHANNEL) as g:
        # -- round trip ----------------------------------------------------------------------
        for _ in range(100):
            await g.get_attitude()
        rtts = []
        for _ in range(requests):
            t0 = time.perf_counter()
            await g.get_attitude()
            rtts.append((time.perf_counter() - t0) * 1000)
        out["rtt_p50_ms"] = statistics.median(rtts)
        out["rtt_p99_ms"] = pct(rtts, 99)
        out["rtt_max_ms"] = max(rtts)

        # -- 50 Hz speed stream with 100 Hz pushes ---------------------------------------------
        client_threads = [threading.get_native_id()]
        rx = g._transport._thread
        if rx is not None and rx.native_id is not None:
            client_threads.append(rx.native_id)
        pushes = {"n": 0}

        def on_push(_: object) -> None:
            pushes["n"] += 1

        g.on_push(on_push)
        await g.set_push(True)
        await asyncio.sleep(0.2)
        # Jitter, seen on the wire by an independent listener. The listener is left out of
        # the CPU phase: python-can's virtual bus deep-copies every frame once per receiver,
        # in the sender's thread, which would bill the instrument's cost to the client.
        listener = WireListener()
        try:
            async with g.speed_stream(rate_hz=50) as s:
                s.set(yaw=1.0)
                await asyncio.sleep(seconds)
        finally:
            listener.close()
        periods = [(b - a) * 1000 for a, b in zip(listener.times, listener.times[1:], strict=False)]
        jitter = [abs(p - 20.0) for p in periods[1:]]
        out["stream_periods"] = len(periods)
        out["jitter_p50_ms"] = statistics.median(jitter)
        out["jitter_p99_ms"] = pct(jitter, 99)
        out["jitter_max_ms"] = max(jitter)
        out["stream_acked"] = s.stats.acknowledged
        out["stream_sent"] = s.stats.sent
        # CPU, same load, no listener.
        async with g.speed_stream(rate_hz=50) as s:
            s.set(yaw=-1.0)
            await asyncio.sleep(0.1)
            cpu0, wall0, n0 = thread_cpu_s(client_threads), time.monotonic(), pushes["n"]
            await asyncio.sleep(seconds)
            cpu1, wall1, n1 = thread_cpu_s(client_threads), time.monotonic(), pushes["n"]
        await g.set_push(False)
        out["push_rate_hz"] = (n1 - n0) / (wall1 - wall0)
        out["cpu_percent"] = 100 * (cpu1 - cpu0) / (wall1 - wall0)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--requests", type=int, default=2000)
    ap.add_argument("--seconds", type=float, default=10.0, help="length of each streaming phase")
    args = ap.parse_args()
    bus = can.Bus(interface="virtual", channel=CHANNEL)
    try:
        with Emulator(bus, EmulatorConfig(push_rate_hz=100.0)):
            r = asyncio.run(bench(args.requests, args.seconds))
    finally:
        bus.shutdown()

    def line(label: str, value: float, target: float | None, unit: str) -> None:
        mark = "" if target is None else ("  ok" if value <= target else f"  MISSED (target <= {target:g})")
        print(f"  {label:<44} {value:8.3f} {unit}{mark}")

    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(
        f"client_bench: Python {sys.version.split()[0]}, python-can {can.__version__}, "
        f"{os.cpu_count()} CPUs, load average {load}"
    )
    print(f"round trip, get_attitude, {args.requests} sequential requests:")
    line("p50", r["rtt_p50_ms"], 1.0, "ms")
    line("p99", r["rtt_p99_ms"], 5.0, "ms")
    line("max", r["rtt_max_ms"], None, "ms")
    print(f"speed stream 50 Hz for {args.seconds:g} s ({int(r['stream_periods'])} periods on the wire):")
    line("period jitter p50", r["jitter_p50_ms"], None, "ms")
    line("period jitter p99", r["jitter_p99_ms"], 2.0, "ms")
    line("period jitter max", r["jitter_max_ms"], None, "ms")
    print(f"  {'refreshes acknowledged':<44} {int(r['stream_acked']):8d} of {int(r['stream_sent'])}")
    print("client CPU (event loop + CAN reader threads) while streaming:")
    line("pushes received per second", r["push_rate_hz"], None, "Hz")
    line("CPU, percent of one core", r["cpu_percent"], 5.0, "%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
