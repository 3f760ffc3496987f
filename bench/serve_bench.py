#!/usr/bin/env python3
"""``djir serve`` figures against the emulator, with the server in its own process:

- telemetry fan-out: 50 WebSocket clients at 50 Hz each for 10 s against
  ``djir serve --sim``: per-message latency (the snapshot's time to its arrival at the
  client, same clock) p50/p99 (target p99 <= 20 ms), messages per client per second, and
  the server process's CPU (user + system, /proc) as a share of one core (target <= 50 %);
- REST: ``POST /api/move`` accepted (request sent to 200 received) over a keep-alive
  connection, 300 moves: p50 (target <= 5 ms) and p99;
- deadman: a client driving at 20 Hz is killed with ``kill -9`` mid-drag; time from the kill
  to the emulator (behind an slcan pseudo-terminal in this process) leaving speed control,
  worst of 5 (target <= 300 ms); and a client that goes silent without closing (the 250 ms
  deadman alone), worst of 5.

Run: ``.venv/bin/python bench/serve_bench.py`` (``make bench`` runs it too). Needs the
``serve`` extra. Exit 1 if a target is missed.
"""

from __future__ import annotations

import asyncio
import json
import os
import signal
import statistics
import subprocess
import sys
import textwrap
import time
from typing import Any

import httpx
import websockets

from djir.emulator import Emulator

CLIENTS = 50
RATE_HZ = 50
FANOUT_S = 10.0
MOVES = 300
KILLS = 5
TICK = os.sysconf("SC_CLK_TCK")


def start_server(*args: str) -> tuple[subprocess.Popen[str], str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DJIR_SERVE_TOKEN",)}
    env["DJIR_PRESETS"] = "/tmp/djir-serve-bench-presets.json"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "djir.cli.main",
            "serve",
            "--http",
            "127.0.0.1:0",
            *args,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env=env,
    )
    assert proc.stdout is not None
    url = proc.stdout.readline().strip()
    if not url.startswith("http://"):
        proc.kill()
        raise SystemExit(f"djir serve did not start (first line {url!r})")
    return proc, url


def stop(proc: subprocess.Popen[str]) -> None:
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    if proc.stdout is not None:
        proc.stdout.close()


def cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK  # utime + stime


def pct(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


async def fanout(url: str, pid: int) -> dict[str, float]:
    ws_url = "ws" + url[4:] + f"api/ws?rate={RATE_HZ}"
    latencies: list[float] = []
    counts = [0] * CLIENTS
    measuring = asyncio.Event()
    done = asyncio.Event()

    async def client(i: int) -> None:
        async with websockets.connect(ws_url + f"&client=bench{i}", max_queue=None) as ws:
            await ws.recv()  # hello
            while not done.is_set():
                try:
                    raw = await asyncio.wait_for(ws.recv(), 1.0)
                except asyncio.TimeoutError:
                    continue
                now = time.time()
                if measuring.is_set():
                    m = json.loads(raw)
                    if m.get("type") == "telemetry":
                        latencies.append((now - m["time"]) * 1000.0)
                        counts[i] += 1

    tasks = [asyncio.create_task(client(i)) for i in range(CLIENTS)]
    await asyncio.sleep(2.0)  # everyone connected and settled
    c0, t0 = cpu_seconds(pid), time.monotonic()
    measuring.set()
    await asyncio.sleep(FANOUT_S)
    measuring.clear()
    c1, t1 = cpu_seconds(pid), time.monotonic()
    done.set()
    await asyncio.gather(*tasks, return_exceptions=True)
    elapsed = t1 - t0
    return {
        "p50": pct(latencies, 0.50),
        "p99": pct(latencies, 0.99),
        "max": max(latencies),
        "per_client_hz": statistics.mean(counts) / elapsed,
        "min_client_hz": min(counts) / elapsed,
        "cpu": 100.0 * (c1 - c0) / elapsed,
        "messages": float(len(latencies)),
    }


def rest_moves(url: str) -> dict[str, float]:
    times: list[float] = []
    with httpx.Client(base_url=url, timeout=5) as c:
        for i in range(MOVES + 20):
            body = {"yaw": 10.0 if i % 2 else -10.0, "time": 0.5}
            t0 = time.perf_counter()
            r = c.post("/api/move", json=body)
            dt = (time.perf_counter() - t0) * 1000.0
            if r.status_code != 200:
                raise SystemExit(f"move refused: {r.status_code} {r.text}")
            if i >= 20:  # warm-up excluded
                times.append(dt)
    return {"p50": statistics.median(times), "p99": pct(times, 0.99)}


DRAGGER = textwrap.dedent(
    """
    import json, sys, time
    from websockets.sync.client import connect
    with connect(sys.argv[1]) as ws:
        ws.recv(timeout=5)
        print("driving", flush=True)
        quiet = sys.argv[2] == "quiet"
        t0 = time.monotonic()
        while True:
            if not (quiet and time.monotonic() - t0 > 0.4):
                ws.send(json.dumps({"type": "speed", "yaw": 30}))
            else:
                print("silent", flush=True)
                time.sleep(3600)
            time.sleep(0.05)
    """
)


def wait(pred: Any, timeout: float) -> float | None:
    t0 = time.monotonic()
    while not pred():
        if time.monotonic() - t0 > timeout:
            return None
        time.sleep(0.001)
    return time.monotonic() - t0


def deadman(url: str, emu: Emulator, quiet: bool) -> list[float]:
    ws_url = "ws" + url[4:] + "api/ws?rate=0"
    out: list[float] = []
    for _ in range(KILLS):
        p = subprocess.Popen(
            [sys.executable, "-c", DRAGGER, ws_url, "quiet" if quiet else "drag"],
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            assert p.stdout is not None
            assert p.stdout.readline().strip() == "driving"
            if wait(lambda: emu.state.speed_control, 3.0) is None:
                raise SystemExit("the emulator never came under speed control")
            if quiet:
                assert p.stdout.readline().strip() == "silent"
                t0 = time.monotonic()
            else:
                time.sleep(0.3)
                t0 = time.monotonic()
                os.kill(p.pid, signal.SIGKILL)
            took = wait(lambda: not emu.state.speed_control, 2.0)
            out.append(float("inf") if took is None else (time.monotonic() - t0) * 1000.0)
        finally:
            p.kill()
            p.wait()
            if p.stdout is not None:
                p.stdout.close()
        time.sleep(0.2)
    return out


def main() -> int:
    ok = True

    def verdict(cond: bool) -> str:
        nonlocal ok
        ok = ok and cond
        return "ok" if cond else "MISSED"

    print(f"serve bench on {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}")
    proc, url = start_server("--sim")
    try:
        f = asyncio.run(fanout(url, proc.pid))
        print(
            f"telemetry fan-out: {CLIENTS} WebSocket clients x {RATE_HZ} Hz for {FANOUT_S:g} s: "
            f"{f['messages']:.0f} messages, {f['per_client_hz']:.1f} Hz per client (slowest {f['min_client_hz']:.1f})"
        )
        print(
            f"  latency p50 {f['p50']:.2f} ms, p99 {f['p99']:.2f} ms (target <= 20 ms: {verdict(f['p99'] <= 20)}), "
            f"max {f['max']:.1f} ms"
        )
        print(f"  server CPU {f['cpu']:.1f} % of one core (target <= 50 %: {verdict(f['cpu'] <= 50)})")
        rate_ok = verdict(f["per_client_hz"] >= 0.9 * RATE_HZ)
        print(f"  delivered rate {f['per_client_hz']:.1f} Hz of {RATE_HZ} ({rate_ok})")
        r = rest_moves(url)
        rest_ok = verdict(r["p50"] <= 5)
        print(f"REST move accepted: p50 {r['p50']:.2f} ms (target <= 5 ms: {rest_ok}), p99 {r['p99']:.2f} ms")
    finally:
        stop(proc)

    emu = Emulator.on_pty()
    emu.start()
    try:
        proc, url = start_server("-i", "slcan", "-c", str(emu.pty_path))
        try:
            k = deadman(url, emu, quiet=False)
            print(
                f"kill -9 mid-drag -> gimbal released: worst {max(k):.0f} ms of {KILLS} "
                f"(median {statistics.median(k):.0f} ms; target <= 300 ms: {verdict(max(k) <= 300)})"
            )
            q = deadman(url, emu, quiet=True)
            print(
                f"silent client (socket open) -> deadman release: worst {max(q):.0f} ms of {KILLS} "
                f"(median {statistics.median(q):.0f} ms; deadman 250 ms + release; target <= 300 ms: "
                f"{verdict(max(q) <= 300)})"
            )
        finally:
            stop(proc)
    finally:
        emu.stop()
    print("serve bench:", "all targets met" if ok else "some targets MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
