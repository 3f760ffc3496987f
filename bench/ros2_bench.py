#!/usr/bin/env python3
"""ROS 2 over DDS: discovery, joint-state rate and latency, rate command to CAN, deadman.

Three processes, loopback only (Cyclone DDS on ``lo``, unicast discovery, multicast off, a
private domain): two ``djir ros2 --sim`` nodes and this console. Then, for the figures that
need to see the CAN bus, a third node runs in this process on the emulator, and the
console that commands it runs in a subprocess (so every command crosses DDS between two
processes, as on a rig):

- discovery: from both nodes printing their first line to ``discover()`` listing both;
- joint states: messages per second per node, and latency = arrival here minus the header
  stamp (both the machine's wall clock);
- rate command to first CAN speed frame: the console publishes ``cmd/rate`` with a new
  value and prints the time; the first 0E/01 frame carrying that value on the bus is timed
  here;
- deadman: the console streams a rate and is killed with SIGKILL; the time until the
  emulator has lost speed control.

Targets (issue 13): discovery <= 3 s, latency p99 <= 10 ms, rate -> CAN p99 <= 10 ms,
console killed -> stopped <= 300 ms. Usage: ``python bench/ros2_bench.py [--seconds S]``.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import random
import signal
import statistics
import subprocess
import sys
import textwrap
import threading
import time
from typing import Any

import can

from djir.core import GimbalCore
from djir.protocol import Reassembler
from djir.protocol.packet import Packet
from djir.ros2 import Remote, Ros2Node, cyclonedds_config, discover

CONFIG = cyclonedds_config("lo", ["127.0.0.1"])


def pct(values: list[float], p: float) -> float:
    if not values:
        return float("nan")
    s = sorted(values)
    return s[min(len(s) - 1, round(p / 100 * (len(s) - 1)))]


def env(domain: int) -> dict[str, str]:
    e = dict(os.environ)
    e["CYCLONEDDS_URI"] = CONFIG
    e["ROS_DOMAIN_ID"] = str(domain)
    return e


def start_node(ns: str, domain: int) -> subprocess.Popen[str]:
    p = subprocess.Popen(
        [sys.executable, "-m", "djir.cli.main", "ros2", "--sim", "--namespace", ns],
        env=env(domain),
        stdout=subprocess.PIPE,
        text=True,
    )
    assert p.stdout is not None
    line = p.stdout.readline()
    if not line.startswith("djir ros2:"):
        raise SystemExit(f"node {ns} did not start: {line!r}")
    return p


def three_processes(domain: int, seconds: float) -> dict[str, Any]:
    nodes = [start_node("/bench/a", domain), start_node("/bench/b", domain)]
    ready = time.monotonic()
    try:
        found: list[str] = []
        while found != ["/bench/a", "/bench/b"]:
            found = discover(domain, timeout=0.1, dds_config=CONFIG)
            if time.monotonic() - ready > 30:
                raise SystemExit(f"discovery failed: {found}")
        discovery = time.monotonic() - ready
        lat: dict[str, list[float]] = {"/bench/a": [], "/bench/b": []}
        remotes = [Remote(ns, domain=domain, dds_config=CONFIG) for ns in found]
        # Latency per joint state: a listener on the node's topic, stamped on arrival.
        from cyclonedds.core import Listener
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic

        from djir.ros2.dds import ROS_DEFAULT_QOS, participant
        from djir.ros2.msg import JointState, topic_name

        dp, _dom = participant(domain, CONFIG)
        readers = []
        for ns in found:

            def on_data(reader: Any, ns: str = ns) -> None:
                now = time.time()
                for m in reader.take(N=64):
                    if isinstance(m, JointState):
                        lat[ns].append((now - m.header.stamp.to_seconds()) * 1000)

            t = Topic(dp, topic_name(ns, "joint_states"), JointState, qos=ROS_DEFAULT_QOS)
            readers.append(DataReader(dp, t, qos=ROS_DEFAULT_QOS, listener=Listener(on_data_available=on_data)))
        time.sleep(1.0)
        for v in lat.values():
            v.clear()
        time.sleep(seconds)
        rates = {ns: len(v) / seconds for ns, v in lat.items()}
        all_lat = [x for v in lat.values() for x in v]
        for r in remotes:
            r.close()
        del readers, dp
        return {"discovery_s": discovery, "rates": rates, "lat": all_lat}
    finally:
        for p in nodes:
            p.send_signal(signal.SIGTERM)
        for p in nodes:
            p.wait(10)
            if p.stdout:
                p.stdout.close()


PUBLISHER = textwrap.dedent(
    """
    import sys, time
    from djir.ros2 import Remote
    r = Remote("/bench/k", domain=int(sys.argv[1]))
    assert r.wait_ready(10)
    n = int(sys.argv[2])
    for i in range(n):
        r.speed(yaw=1.0 + i % 50)
        print(i, time.time(), flush=True)
        time.sleep(0.04)
    r.speed(0, 0, 0)
    """
)

STREAMER = textwrap.dedent(
    """
    import sys, time
    from djir.ros2 import Remote
    r = Remote("/bench/k", domain=int(sys.argv[1]))
    assert r.wait_ready(10)
    with r.speed_stream(rate_hz=20) as s:
        s.set(yaw=30)
        print("streaming", flush=True)
        time.sleep(60)
    """
)


async def in_process(domain: int, commands: int, kills: int) -> dict[str, Any]:
    async with GimbalCore.open(sim=True) as core, Ros2Node(core, "/bench/k", domain=domain, dds_config=CONFIG):
        emu = core.emulator
        # Watch the host's frames on the emulator's virtual channel.
        spy = can.Bus(interface="virtual", channel=core.gimbal.channel)
        first_seen: dict[float, float] = {}
        stop = threading.Event()

        def watch() -> None:
            r = Reassembler()
            while not stop.is_set():
                msg = spy.recv(0.1)
                if msg is None or msg.arbitration_id != 0x223:
                    continue
                now = time.time()
                for p in r.feed(bytes(msg.data)):
                    if isinstance(p, Packet) and p.data[:2] == b"\x0e\x01":
                        yaw = int.from_bytes(p.data[2:4], "little", signed=True) / 10
                        first_seen.setdefault(yaw, now)

        th = threading.Thread(target=watch, daemon=True)
        th.start()
        try:
            pub = subprocess.Popen(
                [sys.executable, "-c", PUBLISHER, str(domain), str(commands)],
                env=env(domain),
                stdout=subprocess.PIPE,
                text=True,
            )
            assert pub.stdout is not None
            sent: list[tuple[int, float]] = []
            lat: list[float] = []
            for line in await asyncio.to_thread(pub.stdout.readlines):
                i, t = line.split()
                sent.append((int(i), float(t)))
            pub.wait(30)
            pub.stdout.close()
            # The 50 commands carry 50 distinct speeds: each one's latency is from its
            # publication to the first CAN frame on the bus carrying that speed.
            await asyncio.sleep(0.1)
            for i, t in sent:
                seen = first_seen.get(1.0 + i % 50)
                if seen is not None and seen >= t:
                    lat.append((seen - t) * 1000)
            # Deadman after SIGKILL of a streaming console.
            stops: list[float] = []
            for _ in range(kills):
                c = subprocess.Popen(
                    [sys.executable, "-c", STREAMER, str(domain)], env=env(domain), stdout=subprocess.PIPE, text=True
                )
                assert c.stdout is not None
                await asyncio.to_thread(c.stdout.readline)
                t0 = time.monotonic()
                while not emu.state.speed_control and time.monotonic() - t0 < 5:
                    await asyncio.sleep(0.005)
                await asyncio.sleep(0.5)
                os.kill(c.pid, signal.SIGKILL)
                killed = time.monotonic()
                while emu.state.speed_control and time.monotonic() - killed < 5:
                    await asyncio.sleep(0.002)
                stops.append((time.monotonic() - killed) * 1000)
                c.wait(10)
                c.stdout.close()
                await asyncio.sleep(0.3)
            return {"rate_to_can": lat, "deadman": stops, "commands": len(sent)}
        finally:
            stop.set()
            th.join()
            spy.shutdown()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=5.0, help="joint-state measurement window")
    ap.add_argument("--kills", type=int, default=5, help="consoles killed for the deadman figure")
    args = ap.parse_args()
    domain = random.randint(100, 229)
    a = three_processes(domain, args.seconds)
    b = asyncio.run(in_process(domain, 50, args.kills))

    def line(label: str, value: float, target: float | None, unit: str, *, at_least: bool = False) -> None:
        ok = value >= target if (target is not None and at_least) else (target is not None and value <= target)
        rel = ">=" if at_least else "<="
        mark = "" if target is None else ("  ok" if ok else f"  MISSED (target {rel} {target:g})")
        print(f"  {label:<46} {value:8.2f} {unit}{mark}")

    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(
        f"ros2_bench: Python {sys.version.split()[0]}, {os.cpu_count()} CPUs, load average {load}, DDS domain {domain}"
    )
    print("two `djir ros2 --sim` nodes and a console, three processes:")
    line("discovery of both nodes", a["discovery_s"], 3.0, "s")
    for ns, r in a["rates"].items():
        line(f"joint_states rate {ns} (node at 50 Hz)", r, 20.0, "Hz", at_least=True)
    line("joint_states latency p50", pct(a["lat"], 50), None, "ms")
    line("joint_states latency p99", pct(a["lat"], 99), 10.0, "ms")
    print("node in this process, console in a subprocess:")
    line(f"cmd/rate -> first CAN speed frame p50 ({len(b['rate_to_can'])})", pct(b["rate_to_can"], 50), None, "ms")
    line("cmd/rate -> first CAN speed frame p99", pct(b["rate_to_can"], 99), 10.0, "ms")
    line(f"console SIGKILL -> speed control lost, worst of {len(b['deadman'])}", max(b["deadman"]), 300.0, "ms")
    line("console SIGKILL -> speed control lost, median", statistics.median(b["deadman"]), None, "ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
