#!/usr/bin/env python3
"""Motion figures against the emulator with its dynamics on (acceleration 720 °/s², response
lag 40 ms), on the virtual clock (deterministic) except the cancel latency (real time):

- a 20 s spline through 6 keyframes spanning 120° of yaw and 40° of pitch: RMS path error
  (target <= 0.3°), end error (<= 0.1°), keyframe times (within 20 ms), total duration
  (within 0.5%), all from the emulator's true state sampled every 5 ms;
- a timelapse of 50 shots: every shutter sent while the gimbal is within 0.1° and still;
- replay of a 30 s joystick recording: RMS distance from the original path (<= 0.5°);
- cancel to release: task.cancel() to the gimbal's acknowledgement of the release (<= 100 ms).

Run: ``.venv/bin/python bench/motion_bench.py`` (``make bench`` runs it too). Exit 1 if a
target is missed.
"""

from __future__ import annotations

import asyncio
import math
import statistics
import sys
import time
import uuid
from typing import Any

import can

from djir import Gimbal
from djir.emulator import Emulator, EmulatorConfig, VirtualClock
from djir.motion import Pose, Progress, Sequence, VirtualTime, execute, plan, wrap180
from djir.motion.lapse import Shot, shoot, timelapse_poses
from djir.motion.record import record

ACCEL, LAG = 720.0, 0.04
CONFIG = EmulatorConfig(accel_limit_dps2=ACCEL, response_lag_s=LAG)
SPLINE: dict[str, Any] = {
    "name": "bench spline",
    "keyframes": [
        {"t": 0, "yaw": 0, "pitch": 0},
        {"t": 4, "yaw": 35, "pitch": -15, "ease": "spline"},
        {"t": 8, "yaw": 90, "pitch": 10, "ease": "spline"},
        {"t": 12, "yaw": 120, "pitch": 20, "ease": "spline"},
        {"t": 16, "yaw": 60, "pitch": -20, "ease": "spline"},
        {"t": 20, "yaw": 30, "pitch": 0, "ease": "spline"},
    ],
}
results: list[tuple[str, bool]] = []


def verdict(label: str, value: str, ok: bool, target: str) -> None:
    results.append((label, ok))
    print(f"{label:<44} {value:<22} target {target:<12} {'ok' if ok else 'MISSED'}")


class Rig:
    """Emulator + client on a private virtual channel."""

    def __init__(self, clock: VirtualClock | None) -> None:
        ch = f"motion-bench-{uuid.uuid4().hex[:8]}"
        self.ebus = can.Bus(interface="virtual", channel=ch)
        self.hbus = can.Bus(interface="virtual", channel=ch)
        self.clock = clock
        self.emu = Emulator(self.ebus, CONFIG, clock)
        self.emu.start()
        self.g = Gimbal(self.hbus)

    async def __aenter__(self) -> Rig:
        await self.g.start()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.g.close()
        self.emu.stop()
        self.ebus.shutdown()
        self.hbus.shutdown()


def time_shift(p: Any, true: list[tuple[float, float, float]], lo: float, hi: float) -> float:
    """The shift tau (s) minimising the squared distance between true(t) and plan(t - tau)."""
    window = [x for x in true if lo <= x[0] <= hi]

    def cost(tau: float) -> float:
        total = 0.0
        for t, y, pi in window:
            pose = p.sample(t - tau).pose
            total += wrap180(pose.yaw - y) ** 2 + (pose.pitch - pi) ** 2
        return total

    return min((k / 1000 for k in range(-60, 61)), key=cost)


async def bench_spline(latency: float = LAG, check: bool = True) -> None:
    clock = VirtualClock()
    async with Rig(clock) as rig:
        p = plan(Sequence.from_dict(SPLINE))
        assert (
            p.peaks["yaw"]["max"] - p.peaks["yaw"]["min"] >= 120
            and p.peaks["pitch"]["max"] - p.peaks["pitch"]["min"] >= 40
        )
        t0: list[float] = []
        true: list[tuple[float, float, float]] = []

        def on_step(now: float) -> None:
            if t0:
                a = rig.emu.state.attitude
                true.append((now - t0[0], a.yaw, a.pitch))

        def on_progress(ev: Progress) -> None:
            if ev.kind == "keyframe" and ev.keyframe == 0:
                t0.append(clock.now())

        wall = time.perf_counter()
        res = await execute(
            rig.g,
            p,
            timebase=VirtualTime(clock, substep=0.005, on_step=on_step),
            latency=latency,
            on_progress=on_progress,
        )
        wall = time.perf_counter() - wall
        clock.advance(0.5)
        end = rig.emu.state.attitude
        errs = []
        for t, y, pi in true:
            if t <= p.duration:
                pose = p.sample(t).pose
                assert pose is not None and pose.yaw is not None and pose.pitch is not None
                errs.append(math.hypot(wrap180(pose.yaw - y), pose.pitch - pi))
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        end_pose = p.end_pose()
        assert end_pose is not None and end_pose.yaw is not None and end_pose.pitch is not None
        end_err = math.hypot(wrap180(end_pose.yaw - end.yaw), end_pose.pitch - end.pitch)
        # keyframe times: the time shift that best aligns the true path with the plan
        # around each keyframe (+-0.5 s; the last: the second before it), in 1 ms steps
        offsets = [time_shift(p, true, k["t"] - 0.5, min(k["t"] + 0.5, p.duration)) for k in SPLINE["keyframes"][1:]]
        reached = p.duration + offsets[-1]
        worst = max(offsets, key=abs)
        if not check:
            print(
                f"(for comparison, without the {LAG * 1000:.0f} ms look-ahead: RMS {rms:.3f}°, end {end_err:.3f}°, "
                f"worst keyframe shift {worst * 1000:+.1f} ms)"
            )
            return
        print(
            f"spline 20 s, 6 keyframes, yaw span {p.peaks['yaw']['max'] - p.peaks['yaw']['min']:.0f}°, pitch span "
            f"{p.peaks['pitch']['max'] - p.peaks['pitch']['min']:.0f}°: {len(true)} true samples, {wall:.1f} s wall "
            f"(executor's own figures: rms {res.rms_error:.3f}°, end {res.end_error:.3f}°)"
        )
        verdict("spline: RMS path error", f"{rms:.3f}°", rms <= 0.3, "<= 0.3°")
        verdict("spline: end error", f"{end_err:.3f}°", end_err <= 0.1, "<= 0.1°")
        verdict(
            "spline: worst keyframe time shift",
            f"{worst * 1000:+.1f} ms",
            abs(worst) <= 0.020,
            "within 20 ms",
        )
        dur_err = (reached - p.duration) / p.duration
        verdict(
            "spline: total duration",
            f"{reached:.3f} s ({dur_err * 100:+.2f}%)",
            abs(dur_err) <= 0.005,
            "within 0.5%",
        )


async def bench_timelapse() -> None:
    clock = VirtualClock()
    async with Rig(clock) as rig:
        poses = timelapse_poses([Pose(-60, 0), Pose(60, -10)], 50)
        good = 0
        worst = 0.0

        def on_shot(s: Shot) -> None:
            nonlocal good, worst
            st = rig.emu.state
            assert s.pose.yaw is not None and s.pose.pitch is not None
            off = max(abs(st.attitude.yaw - s.pose.yaw), abs(st.attitude.pitch - s.pose.pitch))
            still = st.velocity.yaw == 0 and st.velocity.pitch == 0 and st.motion == "idle"
            worst = max(worst, off)
            good += off <= 0.1 and still

        res = await shoot(
            rig.g,
            poses,
            interval=2.0,
            settle=0.3,
            timebase=VirtualTime(clock),
            on_shot=on_shot,
        )
        photos = rig.emu.state.photos
        print(f"timelapse: {len(res.shots)} shots, {photos} photos taken, worst offset at shutter {worst:.3f}°")
        verdict(
            "timelapse: shutters sent still within 0.1°",
            f"{good}/50",
            good == 50 and photos == 50,
            "50/50",
        )


async def bench_replay() -> None:
    clock = VirtualClock()
    async with Rig(clock) as rig:
        tb = VirtualTime(clock)

        def stick(t: float) -> None:  # an operator's smooth joystick moves
            rig.g.joystick(
                yaw=0.35 * math.sin(t * 0.7) + 0.15 * math.sin(t * 1.9),
                pitch=0.12 * math.sin(t * 1.1 + 0.5) + 0.05 * math.sin(t * 2.7),
            )

        original: list[tuple[float, float, float]] = []

        def keep(kf: Any) -> None:
            a = rig.emu.state.attitude
            original.append((kf.t, a.yaw, a.pitch))

        rec = await record(rig.g, 30.0, rate_hz=20, timebase=tb, before_sample=stick, on_sample=keep)
        clock.advance(1.0)
        p = plan(rec)
        t0: list[float] = []
        replayed: dict[int, tuple[float, float]] = {}

        def on_step(now: float) -> None:
            if t0:
                k = round((now - t0[0]) * 20)
                if abs((now - t0[0]) * 20 - k) < 1e-6:
                    a = rig.emu.state.attitude
                    replayed[k] = (a.yaw, a.pitch)

        def on_progress(ev: Progress) -> None:
            if ev.kind == "keyframe" and ev.keyframe == 0:
                t0.append(clock.now())

        await execute(
            rig.g,
            p,
            timebase=VirtualTime(clock, substep=0.01, on_step=on_step),
            latency=LAG,
            on_progress=on_progress,
        )
        errs = []
        for t, y, pi in original:
            got = replayed.get(round(t * 20))
            if got is not None:
                errs.append(math.hypot(wrap180(got[0] - y), got[1] - pi))
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        span = max(o[1] for o in original) - min(o[1] for o in original)
        print(f"replay: {len(rec.keyframes)} samples over 30 s (yaw span {span:.0f}°), {len(errs)} compared")
        verdict(
            "replay of a 30 s recording: RMS",
            f"{rms:.3f}°",
            rms <= 0.5 and len(errs) >= 590,
            "<= 0.5°",
        )


async def bench_cancel(n: int = 20) -> None:
    async with Rig(None) as rig:
        p = plan(
            Sequence.from_dict(
                {
                    "keyframes": [
                        {"t": 0, "yaw": 0},
                        {"t": 30, "yaw": 60, "ease": "in-out"},
                    ]
                }
            )
        )
        lat: list[float] = []
        for _ in range(n):
            task = asyncio.ensure_future(execute(rig.g, p, lead_in_speed=None))
            await asyncio.sleep(0.3)
            t = time.perf_counter()
            task.cancel()
            try:
                await task
            except asyncio.CancelledError:
                pass
            lat.append(time.perf_counter() - t)
            assert not rig.emu.state.speed_control
        p50, worst = statistics.median(lat), max(lat)
        print(f"cancel to release (zero speed + release acknowledged), real time, n={n}: p50 {p50 * 1000:.1f} ms")
        verdict(
            "cancel to release, worst",
            f"{worst * 1000:.1f} ms",
            worst <= 0.1,
            "<= 100 ms",
        )


async def main() -> int:
    await bench_spline()
    await bench_spline(latency=0.0, check=False)
    await bench_timelapse()
    await bench_replay()
    await bench_cancel()
    missed = [label for label, ok in results if not ok]
    print(f"motion: {'all targets met' if not missed else 'MISSED: ' + '; '.join(missed)}")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(asyncio.run(main()))
