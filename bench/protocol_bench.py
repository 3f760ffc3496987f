#!/usr/bin/env python3
"""Protocol benchmark: stream-decode throughput and encode rate of the pure-Python layers.

Prints MB/s for reassembly alone (framing, CRC16, CRC32) and for the full decode path
(reassembly plus typed message decoding) on a mixed stream of realistic packets, fed in
CAN-frame-sized chunks (8 bytes, as a bus delivers them) and in 64 KiB chunks; and packets
encoded per second (typed command to framed bytes). Target: >= 3 MB/s decode (a saturated
1 Mbit/s bus carries about 60 kB/s of packet bytes), aim 10.

The first figures are issue 14's target: typed decode of what a host receives (gimbal
replies and pushes as 8-byte CAN frames on 0x222, other nodes' frames mixed in), >= 10 MB/s
through ``FrameReceiver.feed_frames``, with a printed verdict.

Usage: ``bench/protocol_bench.py [--size BYTES]`` (each figure is the best of several runs).
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import time
from collections.abc import Callable

from djir.decode import decode_lines
from djir.protocol import (
    GIMBAL_TX_ID,
    AngleLimitsReply,
    AnglesReply,
    AngleType,
    AutoTuneState,
    AutoTuneStatus,
    FrameReceiver,
    GetAngles,
    JoystickControl,
    MotorStiffnessReply,
    Packet,
    ParameterPush,
    PositionControl,
    Reassembler,
    ReplyLayout,
    ReturnCode,
    SpeedControl,
    StatusReply,
    command_packet,
    decode,
    reply_packet,
    segment,
)

#: Issue 14's target for typed decode of gimbal traffic fed as CAN frames.
TARGET_GIMBAL_MBS = 10.0
#: Issue 14's target for ``import djir.protocol`` (ms).
TARGET_IMPORT_MS = 60.0


def bench_import(runs: int = 7) -> float:
    """``import djir.protocol`` in a fresh interpreter, by ``-X importtime`` (best of
    ``runs``; bytecode caching on, as an installed package has it)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    best = float("inf")
    for _ in range(runs + 1):  # the first run may write the bytecode caches
        r = subprocess.run(
            [sys.executable, "-X", "importtime", "-c", "import djir.protocol"],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        last = [ln for ln in r.stderr.splitlines() if ln.rstrip().endswith("| djir.protocol")][-1]
        best = min(best, int(last.split("|")[1]) / 1000)
    return best


def realistic_stream(total: int = 1 << 20, seed: int = 1) -> bytes:
    """Roughly what a control loop's bus carries: speed commands, angle polls and their
    replies, status replies, joystick input, the odd parameter push, a little noise."""
    rng = random.Random(seed)
    out = bytearray()
    seq = 3
    while len(out) < total:
        seq = seq + 1 if seq < 0xFFFD else 3
        r = rng.random()
        if r < 0.30:
            p = command_packet(
                SpeedControl(rng.randint(-3600, 3600) / 10, 0.0, rng.randint(-3600, 3600) / 10),
                seq,
            )
        elif r < 0.50:
            p = command_packet(GetAngles(), seq)
        elif r < 0.70:
            reply = AnglesReply(
                ReturnCode.SUCCESS,
                AngleType.ATTITUDE,
                rng.randint(-1800, 1800) / 10,
                0.5,
                -12.3,
            )
            p = reply_packet(
                0x0E,
                0x02,
                reply,
                seq,
                rng.choice([ReplyLayout.LATEST, ReplyLayout.LEGACY]),
            )
        elif r < 0.80:
            p = reply_packet(0x0E, 0x01, StatusReply(), seq)
        elif r < 0.90:
            p = command_packet(JoystickControl(pitch_speed=rng.randint(-15000, 15000)), seq)
        elif r < 0.97:
            p = command_packet(
                PositionControl(yaw=rng.randint(-1800, 1800) / 10, time_for_action=1.0),
                seq,
            )
        else:
            p = command_packet(ParameterPush(yaw=1.0, pitch=-2.0), seq, 0x00)
        out += p.encode()
        if rng.random() < 0.02:
            out += rng.randbytes(rng.randint(1, 8))  # line noise between packets
    return bytes(out)


def best_of(n: int, fn: Callable[[], float]) -> float:
    return min(fn() for _ in range(n))


def bench_reassembly(stream: bytes, chunk: int, full_decode: bool) -> tuple[float, int]:
    chunks = [stream[i : i + chunk] for i in range(0, len(stream), chunk)]
    count = 0

    def run() -> float:
        nonlocal count
        reasm = Reassembler()
        count = 0
        t0 = time.perf_counter()
        for c in chunks:
            for ev in reasm.feed(c):
                if isinstance(ev, Packet):
                    count += 1
                    if full_decode:
                        decode(ev, (0x0E, 0x02) if ev.is_reply else None)
        reasm.flush()
        return time.perf_counter() - t0

    elapsed = best_of(5, run)
    return len(stream) / elapsed / 1e6, count


def bench_encode(n: int = 50_000) -> float:
    cmds = [SpeedControl(10.0 + i % 7, 0.0, -5.0) for i in range(64)]

    def run() -> float:
        t0 = time.perf_counter()
        for i in range(n):
            command_packet(cmds[i & 63], (i % 0xFFFB) + 3).encode()
        return time.perf_counter() - t0

    return n / best_of(3, run)


def bench_encode_construct(n: int = 50_000) -> float:
    """Including validation of the typed command (what a control loop pays per packet)."""

    def run() -> float:
        t0 = time.perf_counter()
        for i in range(n):
            command_packet(SpeedControl((i % 3600) / 10, 0.0, -5.0), (i % 0xFFFB) + 3).encode()
        return time.perf_counter() - t0

    return n / best_of(3, run)


def bench_driver(stream: bytes) -> tuple[float, float]:
    """The ``djir decode`` path: candump text lines in, JSON lines out (MB/s of packet
    bytes, and input lines per second)."""
    lines = [
        f"(1700000000.{k:06d}) can0 222#{stream[i : i + 8].hex().upper()}"
        for k, i in enumerate(range(0, len(stream), 8))
    ]

    def run() -> float:
        t0 = time.perf_counter()
        for _ in decode_lines(lines):
            pass
        return time.perf_counter() - t0

    elapsed = best_of(3, run)
    return len(stream) / elapsed / 1e6, len(lines) / elapsed


def gimbal_frames(total: int = 1 << 20, seed: int = 2) -> tuple[list[tuple[int, bytes]], int]:
    """What a host receives: replies (latest layout) and pushes from the gimbal, cut into
    8-byte CAN frames on 0x222, with other nodes' frames mixed in (an RS 5 broadcasts on
    0x426, a Focus Wheel talks on 0x530): about one foreign frame in eight. Returns the
    frames and the number of gimbal packet bytes they carry."""
    rng = random.Random(seed)
    frames: list[tuple[int, bytes]] = []
    nbytes = 0
    seq = 3
    while nbytes < total:
        seq = seq + 1 if seq < 0xFFFD else 3
        r = rng.random()
        if r < 0.35:
            reply = AnglesReply(ReturnCode.SUCCESS, AngleType.ATTITUDE, rng.randint(-1800, 1800) / 10, 0.5, -12.3)
            p = reply_packet(0x0E, 0x02, reply, seq)
        elif r < 0.60:
            p = reply_packet(0x0E, 0x01, StatusReply(), seq)
        elif r < 0.85:
            push = ParameterPush(yaw=rng.randint(-1800, 1800) / 10, pitch=-2.0, pitch_max=145, roll_stiffness=40)
            p = command_packet(push, seq, 0x00)
        elif r < 0.92:
            p = reply_packet(0x0E, 0x04, AngleLimitsReply(ReturnCode.SUCCESS, 145, 55, 179, 179, 30, 30), seq)
        elif r < 0.97:
            p = reply_packet(0x0E, 0x06, MotorStiffnessReply(ReturnCode.SUCCESS, 40, 50, 30), seq)
        else:
            p = command_packet(AutoTuneStatus(AutoTuneState.RUNNING, rng.randint(0, 100), 0), seq, 0x00)
        raw = p.encode()
        nbytes += len(raw)
        for data in segment(raw):
            frames.append((GIMBAL_TX_ID, data))
            if rng.random() < 0.125:
                frames.append((rng.choice((0x426, 0x530)), rng.randbytes(8)))
    return frames, nbytes


def bench_gimbal_typed(frames: list[tuple[int, bytes]], nbytes: int, batch: int) -> tuple[float, float, int]:
    """Typed decode of gimbal traffic: frames in, typed messages out. ``batch`` frames go to
    ``FrameReceiver.feed_frames`` at once (what one read of a bus driver returns); batch 1
    is the frame-by-frame ``feed_frame`` path. Returns MB/s by wall clock and by CPU time
    (the best of 7 runs each) and the number of messages."""
    batches = [frames[i : i + batch] for i in range(0, len(frames), batch)]
    count = 0

    def run() -> tuple[float, float]:
        nonlocal count
        rx = FrameReceiver()
        count = 0
        c0, t0 = time.process_time(), time.perf_counter()
        if batch == 1:
            for can_id, data in frames:
                for ev in rx.feed_frame(can_id, data):
                    if type(ev) is Packet and decode(ev).message is not None:
                        count += 1
        else:
            for chunk in batches:
                for ev in rx.feed_frames(chunk):
                    if type(ev) is Packet and decode(ev).message is not None:
                        count += 1
        return time.perf_counter() - t0, time.process_time() - c0

    runs = [run() for _ in range(7)]
    wall = min(w for w, _ in runs)
    cpu = min(c for _, c in runs)
    return nbytes / wall / 1e6, nbytes / cpu / 1e6, count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1 << 20, help="stream size in bytes (default 1 MiB)")
    args = parser.parse_args()
    ms = bench_import()
    verdict = "PASS" if ms <= TARGET_IMPORT_MS else "FAIL"
    print(f"protocol: import djir.protocol {ms:.1f} ms (best of 7), target <= {TARGET_IMPORT_MS:.0f} ms: {verdict}")
    frames, nbytes = gimbal_frames(args.size)
    print(f"protocol: gimbal replies and pushes, {nbytes} packet bytes in {len(frames)} CAN frames (1 in 8 foreign)")
    wall1, cpu1, n1 = bench_gimbal_typed(frames, nbytes, 1)
    print(f"  typed decode, feed_frame per frame        : {wall1:6.2f} MB/s wall, {cpu1:6.2f} MB/s CPU ({n1} messages)")
    wall, cpu, n = bench_gimbal_typed(frames, nbytes, 64)
    print(f"  typed decode, feed_frames (64 frames/call): {wall:6.2f} MB/s wall, {cpu:6.2f} MB/s CPU ({n} messages)")
    verdict = "PASS" if cpu >= TARGET_GIMBAL_MBS else "FAIL"
    print(f"  target >= {TARGET_GIMBAL_MBS:.0f} MB/s (CPU time, feed_frames): {verdict}")
    print(
        "  (best of 7 runs each; CPU time is the time the decoder itself ran: on a shared machine the wall"
        " clock also counts other processes' time slices)"
    )
    stream = realistic_stream(args.size)
    print(f"protocol: mixed stream of {len(stream)} bytes")
    for chunk, label in ((8, "8-byte CAN frames"), (65536, "64 KiB chunks")):
        mbs, count = bench_reassembly(stream, chunk, full_decode=False)
        print(f"  reassembly (framing + CRCs), {label:17}: {mbs:6.2f} MB/s  ({count} packets)")
        mbs, _ = bench_reassembly(stream, chunk, full_decode=True)
        print(f"  full decode (+ typed messages), {label:13}: {mbs:6.2f} MB/s")
    mbs, lps = bench_driver(stream[: len(stream) // 4])
    print(f"  decode driver (candump lines -> JSON lines)   : {mbs:6.2f} MB/s  ({lps:.0f} lines/s)")
    print(f"  encode, prebuilt command -> packet bytes      : {bench_encode():9.0f} packets/s")
    print(f"  encode, construct + validate + frame          : {bench_encode_construct():9.0f} packets/s")


if __name__ == "__main__":
    main()
