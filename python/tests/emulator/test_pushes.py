"""Parameter pushes (0E/08) and auto-tune progress pushes (0E/10) under the virtual clock."""

from __future__ import annotations

import pytest

from djir.emulator import Emulator, HostLink, VirtualClock
from djir.protocol.commands import ReturnCode
from djir.protocol.commands import gimbal as g


def enable(host: HostLink, emu: Emulator | None = None, rate: float = 50.0) -> None:
    if emu is not None:
        emu.configure(push_rate_hz=rate)
    assert host.request(g.SetPush(action=g.PushAction.ENABLE)).ok


def test_no_pushes_until_enabled(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    virtual_clock.advance(5.0)
    host.poll(0.05)
    assert host.pushes() == [] and emulator.stats.pushes_sent == 0


def test_pushes_at_the_default_1_hz_until_disabled(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    enable(host)
    virtual_clock.advance(0.99)
    host.poll(0.05)
    assert host.pushes() == []
    virtual_clock.advance(2.02)  # t = 3.01: pushes at 1, 2, 3
    host.poll(0.05)
    assert len(host.pushes(g.ParameterPush)) == 3
    assert host.request(g.SetPush(action=g.PushAction.DISABLE)).ok
    virtual_clock.advance(5.0)
    host.poll(0.05)
    assert host.pushes() == [] and emulator.stats.pushes_sent == 3


def test_push_rate_is_configurable_and_does_not_drift(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    enable(host, emulator)
    for _ in range(100):  # advance in uneven steps: the phase must hold
        virtual_clock.advance(0.0301)
    host.poll(0.05)
    assert len(host.pushes()) == int(3.01 * 50)
    enable(host)  # re-enabling (as hosts do periodically) keeps the schedule
    virtual_clock.advance(1.0)
    host.poll(0.05)
    assert len(host.pushes()) == 50


def test_push_content_is_the_model(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.PositionControl(yaw=30.0, pitch=-10.0, time_for_action=0.0)).ok
    assert host.request(
        g.SetAngleLimits(pitch_max=100, pitch_min=40, yaw_max=170, yaw_min=160, roll_max=20, roll_min=25)
    ).ok
    assert host.request(g.SetMotorStiffness(pitch=10, roll=20, yaw=30)).ok
    emulator.set_handle(yaw=5.0)
    enable(host, emulator)
    virtual_clock.advance(0.02)
    host.poll(0.05)
    d = next(d for d in host.inbox if isinstance(d.message, g.ParameterPush))
    assert d.packet.cmd_type == 0x00 and not d.packet.is_reply  # a command frame from the gimbal
    push = d.message
    assert isinstance(push, g.ParameterPush)
    assert push.angles_valid and push.limits_valid and push.stiffness_valid
    assert (push.yaw, push.pitch, push.joint_yaw, push.joint_pitch) == (35.0, -10.0, 30.0, -10.0)
    assert (push.pitch_max, push.pitch_min, push.yaw_max, push.yaw_min, push.roll_max, push.roll_min) == (
        100,
        40,
        170,
        160,
        20,
        25,
    )
    assert (push.pitch_stiffness, push.yaw_stiffness, push.roll_stiffness) == (10, 30, 20)


def test_pushes_carry_their_own_increasing_seq(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    enable(host, emulator)
    virtual_clock.advance(0.1)
    host.poll(0.05)
    seqs = [d.packet.seq for d in host.inbox if isinstance(d.message, g.ParameterPush)]
    assert len(seqs) == 5 and seqs == sorted(seqs) and len(set(seqs)) == 5


def test_pushes_follow_motion(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    enable(host, emulator)
    assert host.request(g.PositionControl(yaw=10.0, time_for_action=1.0)).ok
    virtual_clock.advance(1.0)
    host.poll(0.05)
    yaws = [p.yaw for p in host.pushes(g.ParameterPush) if isinstance(p, g.ParameterPush)]
    assert len(yaws) == 50 and yaws[0] == pytest.approx(0.2) and yaws[-1] == pytest.approx(10.0)
    assert yaws == sorted(yaws)


def test_auto_tune_runs_and_pushes_progress_to_completion(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    assert host.request(g.AutoTune(start=True)).ok
    assert emulator.state.autotune.status == g.AutoTuneState.RUNNING
    virtual_clock.advance(1.5)
    assert emulator.state.autotune.progress == 50
    virtual_clock.advance(2.0)  # 3 s by default
    host.poll(0.05)
    pushes = [p for p in host.pushes(g.AutoTuneStatus) if isinstance(p, g.AutoTuneStatus)]
    assert pushes[0].status == g.AutoTuneState.RUNNING and pushes[0].progress == 0
    assert [p.status for p in pushes[:-1]] == [g.AutoTuneState.RUNNING] * (len(pushes) - 1)
    progress = [p.progress for p in pushes]
    assert progress == sorted(progress) and len(pushes) == 16  # 0 s, then every 0.2 s to 3 s
    assert (pushes[-1].status, pushes[-1].progress) == (g.AutoTuneState.DONE, 100)
    virtual_clock.advance(2.0)
    host.poll(0.05)
    assert host.pushes(g.AutoTuneStatus) == []  # done: no more pushes
    assert emulator.state.autotune.status == g.AutoTuneState.DONE


def test_auto_tune_stop_and_double_start(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.AutoTune(start=True, tune_type=g.AutoTuneType.SINGLE_ATTITUDE)).ok
    assert host.request(g.AutoTune(start=True)).return_code == ReturnCode.EXECUTION_FAILED
    virtual_clock.advance(1.0)
    assert host.request(g.AutoTune(start=False)).ok
    host.poll(0.05)
    last = host.pushes(g.AutoTuneStatus)[-1]
    assert isinstance(last, g.AutoTuneStatus) and last.status == g.AutoTuneState.NONE
    virtual_clock.advance(5.0)
    host.poll(0.05)
    assert host.pushes(g.AutoTuneStatus) == []
    assert emulator.state.autotune.status == g.AutoTuneState.NONE
