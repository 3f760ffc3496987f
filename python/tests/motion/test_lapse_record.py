"""Timelapse, panorama, record and replay against the emulator (dynamics on, virtual clock)."""

from __future__ import annotations

import itertools
import math

import pytest

from djir import Gimbal
from djir.emulator import Emulator, VirtualClock
from djir.errors import FieldRangeError
from djir.motion import Pose, Sequence, VirtualTime, execute, plan
from djir.motion.lapse import NotStillError, Shot, ShotResult, panorama_poses, shoot, timelapse_poses
from djir.motion.record import Recorder, record

from .conftest import LAG


def test_timelapse_poses_are_exact() -> None:
    poses = timelapse_poses([Pose(-40, 0), Pose(40, -20)], 5)
    assert [(p.yaw, p.pitch) for p in poses] == [(-40, 0), (-20, -5), (0, -10), (20, -15), (40, -20)]
    via = timelapse_poses([Pose(0), Pose(10), Pose(0)], 5)
    assert [p.yaw for p in via] == [0, 5, 10, 5, 0]
    wrap = timelapse_poses([Pose(170), Pose(-170)], 3)
    assert [p.yaw for p in wrap] == [170, 180, 190]  # the short way round
    with pytest.raises(FieldRangeError, match="shots"):
        timelapse_poses([Pose(0), Pose(1)], 1)
    with pytest.raises(FieldRangeError, match="same axes"):
        timelapse_poses([Pose(0), Pose(1, 2)], 3)


def test_panorama_grid_is_serpentine() -> None:
    poses = panorama_poses(2, 3, fov_h=60, fov_v=40, overlap=0.25)
    assert [(p.yaw, p.pitch) for p in poses] == [
        (-45, 15), (0, 15), (45, 15),
        (45, -15), (0, -15), (-45, -15),
    ]  # fmt: skip
    for a, b in itertools.pairwise(poses):  # neighbours only
        assert abs((a.yaw or 0) - (b.yaw or 0)) + abs((a.pitch or 0) - (b.pitch or 0)) == pytest.approx(
            45 if a.pitch == b.pitch else 30
        )
    with pytest.raises(FieldRangeError, match="overlap"):
        panorama_poses(1, 2, 60, 40, overlap=1.0)


async def test_timelapse_shoots_still_and_resumes(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock
) -> None:
    poses = timelapse_poses([Pose(-20, 0), Pose(20, -10)], 5)
    at_shutter: list[tuple[int, float, float]] = []

    def on_shot(s: Shot) -> None:
        st = emulator.state  # the true state when the shutter was sent
        off = max(abs(st.attitude.yaw - (s.pose.yaw or 0)), abs(st.attitude.pitch - (s.pose.pitch or 0)))
        at_shutter.append((s.index, off, abs(st.velocity.yaw) + abs(st.velocity.pitch)))

    tb = VirtualTime(virtual_clock)
    res = ShotResult()
    start = virtual_clock.now()
    with pytest.raises(RuntimeError, match="interrupted"):

        def interrupt(s: Shot) -> None:
            on_shot(s)
            if s.index == 2:
                raise RuntimeError("interrupted")

        await shoot(gimbal, poses, interval=2.0, settle=0.2, timebase=tb, on_shot=interrupt, result=res)
    assert res.next_shot == 3 and emulator.state.photos == 3
    more = await shoot(gimbal, poses, interval=2.0, settle=0.2, timebase=tb, on_shot=on_shot, start_at=res.next_shot)
    assert [s.index for s in more.shots] == [3, 4] and more.next_shot == 5
    assert emulator.state.photos == 5  # every shot exactly once
    assert [i for i, _, _ in at_shutter] == [0, 1, 2, 3, 4]
    assert all(off <= 0.1 and v == 0.0 for _, off, v in at_shutter), at_shutter
    assert virtual_clock.now() - start >= 3 * 2.0  # the interval is kept (none after the interruption)


async def test_no_shutter_when_the_gimbal_cannot_get_still_there(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock
) -> None:
    from djir import AngleLimits

    await gimbal.set_limits(AngleLimits(pitch_max=10, pitch_min=55, yaw_max=179, yaw_min=179, roll_max=30, roll_min=30))
    with pytest.raises(NotStillError, match=r"shot 1.*no shutter sent.*start_at=1"):
        await shoot(
            gimbal, [Pose(0, 0), Pose(0, 20)], settle=0.1, settle_timeout=0.5, timebase=VirtualTime(virtual_clock)
        )
    assert emulator.state.photos == 1


async def test_record_then_replay_with_the_same_timing(
    gimbal: Gimbal, emulator: Emulator, virtual_clock: VirtualClock, tmp_path: object
) -> None:
    """The operator moves the gimbal with a joystick; the recording replays it."""
    tb = VirtualTime(virtual_clock)

    def stick(t: float) -> None:
        gimbal.joystick(yaw=0.4 * math.sin(t * 1.3), pitch=0.15 * math.sin(t * 2.1 + 1))

    original: list[tuple[float, float, float]] = []

    def keep(kf: object) -> None:
        st = emulator.state
        original.append((kf.t, st.attitude.yaw, st.attitude.pitch))  # type: ignore[attr-defined]

    rec = await record(gimbal, 3.0, rate_hz=20, timebase=tb, before_sample=stick, on_sample=keep)
    assert len(rec.keyframes) == 61 and rec.keyframes[-1].t == pytest.approx(3.0)
    virtual_clock.advance(1.0)  # the joystick lapses (fail-safe)
    path = tmp_path / "take.json"  # type: ignore[operator]
    rec.dump(path)
    again = Sequence.load(path)  # a recording is a valid sequence
    assert again.recorded is not None and again.recorded["rate_hz"] == 20.0
    p = plan(again)
    replayed: list[tuple[float, float, float]] = []
    t0: list[float] = []

    def on_progress(ev: object) -> None:
        if getattr(ev, "kind", "") == "keyframe" and getattr(ev, "keyframe", -1) == 0:
            t0.append(virtual_clock.now())

    def on_step(now: float) -> None:
        if t0:
            st = emulator.state
            replayed.append((now - t0[0], st.attitude.yaw, st.attitude.pitch))

    await execute(
        gimbal,
        p,
        timebase=VirtualTime(virtual_clock, substep=0.05, on_step=on_step),
        latency=LAG,
        on_progress=on_progress,
    )
    # compare at the recording's sample times
    errs = []
    for t, y, pi in original:
        near = min(replayed, key=lambda r: abs(r[0] - t))
        assert abs(near[0] - t) < 0.03
        errs.append(max(abs(near[1] - y), abs(near[2] - pi)))
    rms = math.sqrt(sum(e * e for e in errs) / len(errs))
    assert rms < 0.5, rms
    assert not emulator.state.speed_control


def test_recorder_rejects_bad_rates() -> None:
    with pytest.raises(FieldRangeError, match="rate_hz"):
        Recorder(0)
    with pytest.raises(FieldRangeError, match="at least one"):
        Recorder().sequence()
