#!/usr/bin/env python3
"""Bridges benchmark: VISCA, OSC, FreeD and gamepad on the core, against the emulator on
python-can's virtual bus, with their clients on real UDP sockets on 127.0.0.1.

Figures and targets (issue 12):

* VISCA drive command -> first speed frame on the bus: a pan-tilt drive datagram sent from
  idle by a client thread, until an independent listener on the virtual channel sees the
  0E/01 speed command carrying that drive's speed (python-can timestamps, both time.time()):
  p99 <= 10 ms;
* FreeD output period jitter at 50 Hz, |period - 20 ms| as a receiver in another process
  sees the datagrams: p99 <= 2 ms;
* CPU each bridge adds at its nominal rate, percent of one core: <= 5 %. The event loop's
  and the CAN reader's thread CPU (from /proc/self/task/<tid>/stat) during the bridge's load,
  minus the same threads during the same gimbal motion driven by an in-process surface (so
  the core's own polling and speed stream are not billed to the bridge). Client threads and
  the emulator's threads are not counted. Nominal loads: VISCA a drive repeated at 10 Hz plus
  a position inquiry at 10 Hz; OSC /djir/speed at 50 Hz plus telemetry out at 10 Hz; FreeD
  50 Hz out; gamepad 100 stick events per second plus its 20 Hz refresh.

Usage: ``bench/bridges_bench.py [--seconds S] [--drives N]``. Exit status 0 even when a
target is missed (the machine may be loaded); the figures say so.
"""

from __future__ import annotations

import argparse
import asyncio
import itertools
import os
import socket
import statistics
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

import can

from djir import Gimbal
from djir.bridges import visca_protocol as vp
from djir.bridges.freed import FreedConfig, FreedSender
from djir.bridges.gamepad import GamepadBridge
from djir.bridges.osc import OscBridge, OscConfig, build_message
from djir.bridges.visca import ViscaBridge, ViscaConfig
from djir.core import CoreConfig, GimbalCore
from djir.emulator import Emulator
from djir.protocol import FrameReceiver, Packet, SpeedControl, decode

CHANNEL = f"djir-bridges-bench-{os.getpid()}"


def pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, round(q / 100 * (len(s) - 1)))]


def thread_cpu_s(native_ids: list[int]) -> float:
    tick = os.sysconf("SC_CLK_TCK")
    total = 0
    for tid in native_ids:
        try:
            with open(f"/proc/self/task/{tid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except FileNotFoundError:
            continue
        total += int(fields[11]) + int(fields[12])
    return total / tick


class SpeedListener:
    """Timestamps of 0E/01 speed commands (take control) on the wire, with their yaw speed."""

    def __init__(self) -> None:
        self.bus = can.Bus(interface="virtual", channel=CHANNEL)
        self.seen: list[tuple[float, float]] = []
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
                if isinstance(item, Packet):
                    cmd = decode(item).message
                    if isinstance(cmd, SpeedControl) and cmd.take_control:
                        self.seen.append((msg.timestamp, cmd.yaw_speed))

    def close(self) -> None:
        self._stop.set()
        self._thread.join()
        self.bus.shutdown()


async def visca_latency(core: GimbalCore, emu: Emulator, drives: int) -> list[float]:
    out: list[float] = []
    async with ViscaBridge(core, ViscaConfig(port=0)) as b:
        listener = SpeedListener()
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.bind(("127.0.0.1", 0))
        sock.setblocking(False)
        try:
            for i in range(drives):
                byte = 4 + i % 8
                want = vp.speed_byte_to_dps(byte, b.config.max_speed_dps)
                listener.seen.clear()
                payload = bytes((0x81, 0x01, 0x06, 0x01, byte, 0x01, 0x02, 0x03, 0xFF))  # right
                t0 = time.time()
                sock.sendto(vp.encode_packet(0x0100, 2 * i + 1, payload), b.address)
                deadline = time.monotonic() + 1.0
                while time.monotonic() < deadline:
                    hit = next((t for t, yaw in listener.seen if abs(yaw - want) < 0.05), None)
                    if hit is not None:
                        out.append((hit - t0) * 1000)
                        break
                    await asyncio.sleep(0.0005)
                stop = bytes((0x81, 0x01, 0x06, 0x01, 0x01, 0x01, 0x03, 0x03, 0xFF))
                sock.sendto(vp.encode_packet(0x0100, 2 * i + 2, stop), b.address)
                while emu.state.speed_control:
                    await asyncio.sleep(0.002)
                await asyncio.sleep(0.01)
        finally:
            sock.close()
            listener.close()
    return out


#: The FreeD receiver runs in its own process: a receiver thread in this process would
#: measure how long it waits for the GIL (the interpreter's 5 ms switch interval) as
#: much as the sender's timing. It prints one perf_counter() arrival time per datagram.
_FREED_RX = """
import socket, sys, time
rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
rx.bind(("127.0.0.1", 0))
rx.settimeout(0.5)
print(rx.getsockname()[1], flush=True)
deadline = time.perf_counter() + float(sys.argv[1])
out = []
while time.perf_counter() < deadline:
    try:
        rx.recv(64)
    except TimeoutError:
        continue
    out.append(time.perf_counter())
print(" ".join(repr(t) for t in out), flush=True)
"""


async def freed_jitter(core: GimbalCore, seconds: float) -> tuple[list[float], list[float]]:
    rx = await asyncio.create_subprocess_exec(
        sys.executable,
        "-c",
        _FREED_RX,
        str(seconds + 1.0),
        stdout=asyncio.subprocess.PIPE,
    )
    assert rx.stdout is not None
    port = int(await rx.stdout.readline())
    sender = FreedSender(core, FreedConfig(port=port, rate_hz=50.0))
    await sender.start()
    await asyncio.sleep(seconds)
    await sender.close()
    line = (await rx.stdout.readline()).decode()
    await rx.wait()
    times = [float(t) for t in line.split()]
    rx_j = [abs((b - a) * 1000 - 20.0) for a, b in itertools.pairwise(times[1:])]
    st = sender.send_times
    tx_j = [abs((b - a) * 1000 - 20.0) for a, b in itertools.pairwise(st[1:])]
    return rx_j, tx_j


class Sender:
    """A client thread sending datagrams at a rate."""

    def __init__(self, addr: tuple[str, int], make: Callable[[int], bytes], rate_hz: float) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.05)
        self._stop = threading.Event()
        self._th = threading.Thread(target=self._run, args=(addr, make, rate_hz), daemon=True)
        self._th.start()

    def _run(self, addr: tuple[str, int], make: Callable[[int], bytes], rate_hz: float) -> None:
        period = 1.0 / rate_hz
        due = time.monotonic()
        i = 0
        while not self._stop.is_set():
            self.sock.sendto(make(i), addr)
            i += 1
            due += period
            while True:  # drain replies so the socket buffer never fills
                try:
                    self.sock.recv(64)
                except (TimeoutError, BlockingIOError):
                    break
                if time.monotonic() >= due:
                    break
            time.sleep(max(0.0, due - time.monotonic()))

    def close(self) -> None:
        self._stop.set()
        self._th.join()
        self.sock.close()


async def measure(threads: list[int], seconds: float) -> float:
    await asyncio.sleep(0.3)
    c0, w0 = thread_cpu_s(threads), time.monotonic()
    await asyncio.sleep(seconds)
    c1, w1 = thread_cpu_s(threads), time.monotonic()
    return 100 * (c1 - c0) / (w1 - w0)


async def baseline_speed(core: GimbalCore, threads: list[int], seconds: float, refresh_hz: float) -> float:
    s = core.attach("baseline", "bench")
    stop = asyncio.Event()

    async def hold() -> None:
        while not stop.is_set():
            await s.speed(yaw=5.0)
            await asyncio.sleep(1 / refresh_hz)

    task = asyncio.ensure_future(hold())
    try:
        return await measure(threads, seconds)
    finally:
        stop.set()
        await task
        await s.close()


async def cpu_costs(core: GimbalCore, threads: list[int], seconds: float) -> dict[str, tuple[float, float]]:
    out: dict[str, tuple[float, float]] = {}
    idle = await measure(threads, seconds)

    # VISCA: drive refreshed at 10 Hz + pan-tilt inquiry at 10 Hz
    base = await baseline_speed(core, threads, seconds, 20.0)
    async with ViscaBridge(core, ViscaConfig(port=0)) as b:
        drive = bytes.fromhex("81 01 06 01 05 05 02 03 ff")
        inq = bytes.fromhex("81 09 06 12 ff")
        s1 = Sender(b.address, lambda i: vp.encode_packet(0x0100, i, drive), 10.0)
        s2 = Sender(b.address, lambda i: vp.encode_packet(0x0110, i, inq), 10.0)
        try:
            load = await measure(threads, seconds)
        finally:
            s1.close()
            s2.close()
    out["visca"] = (load - base, load)

    # OSC: /djir/speed at 50 Hz, telemetry at 10 Hz to a sink
    base = await baseline_speed(core, threads, seconds, 50.0)
    sink = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sink.bind(("127.0.0.1", 0))
    async with OscBridge(core, OscConfig(port=0, reply=sink.getsockname(), rate_hz=10.0)) as ob:
        msg = build_message("/djir/speed", 5.0, 0.0, 0.0)
        s1 = Sender(ob.address, lambda i: msg, 50.0)
        try:
            load = await measure(threads, seconds)
        finally:
            s1.close()
    sink.close()
    out["osc"] = (load - base, load)

    # FreeD: 50 Hz out, gimbal idle
    sink = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sink.bind(("127.0.0.1", 0))
    async with FreedSender(core, FreedConfig(port=sink.getsockname()[1], rate_hz=50.0)):
        load = await measure(threads, seconds)
    sink.close()
    out["freed"] = (load - idle, load)

    # gamepad: 100 stick events/s (synthetic evdev events) + its 20 Hz refresh
    from evdev import InputEvent, ecodes

    base = await baseline_speed(core, threads, seconds, 20.0)
    pad = GamepadBridge(core)
    stop = asyncio.Event()

    async def sticks() -> None:
        i = 0
        while not stop.is_set():
            v = 20000 + (i % 2) * 2000
            await pad.handle(InputEvent(0, 0, ecodes.EV_ABS, ecodes.ABS_X, v))
            await pad.handle(InputEvent(0, 0, ecodes.EV_SYN, ecodes.SYN_REPORT, 0))
            i += 1
            await asyncio.sleep(0.01)

    task = asyncio.ensure_future(sticks())
    try:
        load = await measure(threads, seconds)
    finally:
        stop.set()
        await task
        await pad.close()
    out["gamepad"] = (load - base, load)
    out["_idle"] = (idle, idle)
    return out


async def bench(seconds: float, drives: int, emu: Emulator) -> dict[str, Any]:
    r: dict[str, Any] = {}
    async with (
        Gimbal.connect("virtual", CHANNEL) as g,
        GimbalCore(g, CoreConfig(poll_hz=50)) as core,
    ):
        await asyncio.sleep(0.3)
        r["visca_ms"] = await visca_latency(core, emu, drives)
        r["freed_rx"], r["freed_tx"] = await freed_jitter(core, seconds)
        threads = [threading.get_native_id()]
        rx = g._transport._thread
        if rx is not None and rx.native_id is not None:
            threads.append(rx.native_id)
        r["cpu"] = await cpu_costs(core, threads, seconds)
    return r


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=5.0, help="length of each jitter/CPU phase")
    ap.add_argument("--drives", type=int, default=300, help="VISCA drive commands timed")
    args = ap.parse_args()
    bus = can.Bus(interface="virtual", channel=CHANNEL)
    try:
        with Emulator(bus) as emu:
            r = asyncio.run(bench(args.seconds, args.drives, emu))
    finally:
        bus.shutdown()

    def line(label: str, value: float, target: float | None, unit: str) -> None:
        mark = "" if target is None else ("  ok" if value <= target else f"  MISSED (target <= {target:g})")
        print(f"  {label:<52} {value:8.3f} {unit}{mark}")

    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"bridges_bench: Python {sys.version.split()[0]}, {os.cpu_count()} CPUs, load average {load}")
    lat: list[float] = r["visca_ms"]
    print(f"VISCA drive datagram -> first speed frame on the bus ({len(lat)} of {args.drives} drives seen):")
    line("p50", statistics.median(lat), None, "ms")
    line("p99", pct(lat, 99), 10.0, "ms")
    line("max", max(lat), None, "ms")
    rx_j: list[float] = r["freed_rx"]
    tx_j: list[float] = r["freed_tx"]
    print(f"FreeD 50 Hz for {args.seconds:g} s ({len(rx_j) + 1} periods received):")
    line("period jitter p50, at the receiver", statistics.median(rx_j), None, "ms")
    line("period jitter p99, at the receiver", pct(rx_j, 99), 2.0, "ms")
    line("period jitter max, at the receiver", max(rx_j), None, "ms")
    line("period jitter p99, at the sender", pct(tx_j, 99), None, "ms")
    cpu: dict[str, tuple[float, float]] = r["cpu"]
    print(f"CPU added by each bridge at its nominal rate (event loop + CAN reader; idle core {cpu['_idle'][0]:.2f} %):")
    for name, label in [
        ("visca", "VISCA: drive 10 Hz + inquiry 10 Hz"),
        ("osc", "OSC: /djir/speed 50 Hz + telemetry 10 Hz"),
        ("freed", "FreeD: 50 Hz out"),
        ("gamepad", "gamepad: 100 events/s + 20 Hz refresh"),
    ]:
        added, total = cpu[name]
        line(f"{label} (total {total:.2f} %)", added, 5.0, "%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
