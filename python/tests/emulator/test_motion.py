"""Motion over (virtual) time: position moves, speed control and its fail-safe, joystick,
limits, handle and follow modes, recenter and selfie. No sleeping: the clock is advanced."""

from __future__ import annotations

import pytest

from djir.emulator import Emulator, HostLink, VirtualClock
from djir.protocol.commands import ReturnCode
from djir.protocol.commands import gimbal as g


def angles(emu: Emulator) -> tuple[float, float, float]:
    a = emu.state.attitude
    return (round(a.yaw, 6), round(a.roll, 6), round(a.pitch, 6))


def test_absolute_move_runs_at_constant_speed(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.PositionControl(yaw=40.0, roll=10.0, pitch=-20.0, time_for_action=2.0)).ok
    assert emulator.state.motion == "position"
    virtual_clock.advance(0.5)
    assert angles(emulator) == (10.0, 2.5, -5.0)
    virtual_clock.advance(1.0)
    assert angles(emulator) == (30.0, 7.5, -15.0)
    virtual_clock.advance(0.5)
    assert angles(emulator) == (40.0, 10.0, -20.0)
    assert emulator.state.motion == "idle" and emulator.state.target is None
    virtual_clock.advance(5.0)
    assert angles(emulator) == (40.0, 10.0, -20.0)


def test_incremental_move_adds_to_the_current_position(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    assert host.request(g.PositionControl(yaw=10.0, pitch=5.0, time_for_action=0.0)).ok
    assert host.request(g.PositionControl(yaw=15.0, pitch=-10.0, absolute=False, time_for_action=1.0)).ok
    virtual_clock.advance(1.0)
    assert angles(emulator) == (25.0, 0.0, -5.0)


def test_ignore_bits_leave_axes_alone(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.PositionControl(yaw=10.0, roll=5.0, pitch=5.0, time_for_action=0.0)).ok
    cmd = g.PositionControl(yaw=-50.0, roll=-20.0, pitch=30.0, ignore_yaw=True, ignore_pitch=True, time_for_action=1.0)
    assert host.request(cmd).ok
    virtual_clock.advance(1.0)
    assert angles(emulator) == (10.0, -20.0, 5.0)


def test_absolute_yaw_takes_the_short_way_round(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    assert host.request(g.PositionControl(yaw=170.0, time_for_action=0.0)).ok
    assert host.request(g.PositionControl(yaw=-170.0, time_for_action=1.0)).ok
    virtual_clock.advance(0.5)
    assert emulator.state.attitude.yaw == pytest.approx(180.0)
    virtual_clock.advance(0.5)
    assert emulator.state.attitude.yaw == pytest.approx(-170.0)
    assert emulator.state.joint.yaw == pytest.approx(190.0)  # joint yaw passes ±180


def test_targets_outside_v25_ranges_are_refused(emulator: Emulator, host: HostLink) -> None:
    assert host.request(g.PositionControl(roll=31.0)).return_code == ReturnCode.EXECUTION_FAILED
    assert host.request(g.PositionControl(pitch=-60.0)).return_code == ReturnCode.EXECUTION_FAILED
    assert emulator.state.motion == "idle"


def test_limits_stop_motion_at_the_limit(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(
        g.SetAngleLimits(pitch_max=30, pitch_min=20, yaw_max=45, yaw_min=45, roll_max=10, roll_min=10)
    ).ok
    assert host.request(g.PositionControl(yaw=90.0, pitch=80.0, time_for_action=1.0)).ok
    virtual_clock.advance(2.0)
    assert angles(emulator) == (45.0, 0.0, 30.0)
    assert host.request(g.SpeedControl(pitch_speed=-100.0)).ok
    virtual_clock.advance(0.4)
    assert emulator.state.attitude.pitch == pytest.approx(-10.0)
    assert host.request(g.SpeedControl(pitch_speed=-100.0)).ok
    virtual_clock.advance(0.4)
    assert emulator.state.attitude.pitch == pytest.approx(-20.0)  # clamped at -pitch_min


def test_narrowing_limits_pulls_the_gimbal_inside(emulator: Emulator, host: HostLink) -> None:
    assert host.request(g.PositionControl(pitch=60.0, time_for_action=0.0)).ok
    assert host.request(g.SetAngleLimits(pitch_max=45)).ok
    assert emulator.state.joint.pitch == 45.0


def test_speed_control_moves_and_fails_safe_after_half_a_second(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    assert host.request(g.SpeedControl(yaw_speed=20.0, pitch_speed=-10.0)).ok
    assert emulator.state.speed_control
    virtual_clock.advance(0.25)
    assert angles(emulator) == (5.0, 0.0, -2.5)
    virtual_clock.advance(0.24)
    assert emulator.state.speed_control
    virtual_clock.advance(0.02)  # 0.51 s after the last command: the gimbal let go at 0.5 s
    state = emulator.state
    assert not state.speed_control and state.motion == "idle"
    assert angles(emulator) == (10.0, 0.0, -5.0)
    virtual_clock.advance(1.0)
    assert angles(emulator) == (10.0, 0.0, -5.0)


def test_streamed_speed_keeps_control(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    for _ in range(10):  # 10 Hz for 1 s
        assert host.request(g.SpeedControl(yaw_speed=30.0)).ok
        virtual_clock.advance(0.1)
    assert emulator.state.speed_control
    assert emulator.state.attitude.yaw == pytest.approx(30.0)


def test_speed_release_stops_at_once(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.SpeedControl(yaw_speed=30.0)).ok
    virtual_clock.advance(0.2)
    assert host.request(g.SpeedControl(take_control=False)).ok
    virtual_clock.advance(0.2)
    assert not emulator.state.speed_control
    assert emulator.state.attitude.yaw == pytest.approx(6.0)


def test_speed_takes_over_from_a_position_move(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.PositionControl(yaw=90.0, time_for_action=9.0)).ok
    virtual_clock.advance(1.0)
    assert host.request(g.SpeedControl(yaw_speed=-10.0)).ok
    virtual_clock.advance(0.5)
    assert emulator.state.attitude.yaw == pytest.approx(5.0)
    virtual_clock.advance(5.0)
    assert emulator.state.attitude.yaw == pytest.approx(5.0)  # the old move does not resume


def test_joystick_moves_without_reply_and_times_out(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    host.send(g.JoystickControl(yaw_speed=15000, pitch_speed=-7500))  # full right, half down
    virtual_clock.advance(0.25)
    state = emulator.state
    assert state.motion == "joystick"
    assert (state.attitude.yaw, state.attitude.pitch) == pytest.approx((22.5, -11.25))  # 90 and -45 deg/s
    virtual_clock.advance(1.0)
    assert emulator.state.motion == "idle"
    assert emulator.state.attitude.yaw == pytest.approx(45.0)
    host.poll(0.05)
    assert not host.raw_replies
    assert emulator.stats.no_reply == 1


def test_dial_turns_the_focus_motor(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    host.send(g.DialControl(dial_speed=1024))  # half of full scale: 1024 steps/s
    virtual_clock.advance(0.25)
    assert emulator.state.focus.position == 256
    virtual_clock.advance(1.0)
    assert emulator.state.focus.position == 512  # dial input lapses after 0.5 s too


def test_handle_in_lock_mode_keeps_the_camera_still(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    assert host.request(g.RecenterSelfieFollow(mode=g.FollowMode.LOCK, action=g.ModeAction.NONE)).ok
    assert host.request(g.PositionControl(yaw=10.0, pitch=5.0, time_for_action=0.0)).ok
    emulator.set_handle(yaw=30.0, roll=0.0, pitch=-10.0)
    state = emulator.state
    assert (state.attitude.yaw, state.attitude.pitch) == pytest.approx((10.0, 5.0))
    assert (state.joint.yaw, state.joint.pitch) == pytest.approx((-20.0, 15.0))


def test_handle_in_yaw_follow_turns_the_camera(emulator: Emulator, host: HostLink) -> None:
    assert emulator.state.follow_mode == g.FollowMode.YAW_FOLLOW
    emulator.set_handle(yaw=-40.0, roll=0.0, pitch=10.0)
    state = emulator.state
    assert state.attitude.yaw == pytest.approx(-40.0) and state.joint.yaw == 0.0
    assert state.attitude.pitch == pytest.approx(0.0) and state.joint.pitch == pytest.approx(-10.0)


def test_recenter_and_selfie_move_the_model(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.PositionControl(yaw=60.0, pitch=20.0, time_for_action=0.0)).ok
    assert host.request(g.RecenterSelfieFollow(action=g.ModeAction.RECENTER)).ok
    virtual_clock.advance(0.5)
    assert angles(emulator) == (30.0, 0.0, 10.0)
    virtual_clock.advance(0.5)
    assert angles(emulator) == (0.0, 0.0, 0.0)
    assert host.request(g.RecenterSelfieFollow(action=g.ModeAction.SELFIE)).ok
    virtual_clock.advance(1.0)
    assert emulator.state.selfie and emulator.state.joint.yaw == pytest.approx(180.0)
    assert host.request(g.RecenterSelfieFollow(action=g.ModeAction.SELFIE)).ok
    virtual_clock.advance(1.0)
    assert not emulator.state.selfie and emulator.state.joint.yaw == pytest.approx(0.0)


def test_absolute_yaw_stays_inside_pan_limits(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.SetAngleLimits(yaw_max=170, yaw_min=170)).ok
    assert host.request(g.PositionControl(yaw=160.0, time_for_action=0.0)).ok
    assert host.request(g.PositionControl(yaw=-160.0, time_for_action=1.0)).ok  # short way: through the stop
    virtual_clock.advance(0.5)
    assert emulator.state.joint.yaw == pytest.approx(0.0)  # so it goes the long way round
    virtual_clock.advance(0.5)
    assert emulator.state.attitude.yaw == pytest.approx(-160.0)


def test_speed_with_the_wrong_ctrl_bits_never_takes_control(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    import struct

    from djir.protocol.packet import Packet

    seq = host.next_seq()
    payload = struct.pack("<hhhB", 300, 0, 0, 0x44)  # 30 deg/s yaw, ctrl 0x40|0x04: a known peer bug
    host.send_raw(Packet(data=b"\x0e\x01" + payload, seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x00"  # accepted, as firmware does ...
    virtual_clock.advance(0.3)
    assert not emulator.state.speed_control and emulator.state.attitude.yaw == 0.0  # ... but it does not move


@pytest.mark.parametrize("zero", ["focus_calibration_s", "recenter_time_s", "autotune_duration_s"])
def test_zero_durations_complete_at_once(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock, zero: str
) -> None:
    emulator.configure(**{zero: 0.0})
    assert host.request(g.PositionControl(yaw=20.0, time_for_action=0.0)).ok
    assert host.request(g.FocusCalibrate(operation=g.FocusCalibration.AUTO)).ok
    assert host.request(g.RecenterSelfieFollow(action=g.ModeAction.RECENTER)).ok
    assert host.request(g.AutoTune()).ok
    virtual_clock.advance(0.0)  # must not spin on timers due "now"
    state = emulator.state
    if zero == "focus_calibration_s":
        assert state.focus.calibration == g.FocusCalibrationState.DONE
    if zero == "recenter_time_s":
        assert state.attitude.yaw == 0.0 and state.motion == "idle"
    if zero == "autotune_duration_s":
        assert state.autotune.status == g.AutoTuneState.DONE
    virtual_clock.advance(5.0)
    assert emulator.state.motion == "idle"


def test_joint_yaw_sign_quirk(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    emulator.configure(joint_yaw_reversed=True)
    assert host.request(g.SpeedControl(yaw_speed=20.0)).ok
    virtual_clock.advance(0.5)
    joint = host.request(g.GetAngles(query=g.AngleQuery.JOINT))
    att = host.request(g.GetAngles(query=g.AngleQuery.ATTITUDE))
    assert isinstance(joint, g.AnglesReply) and isinstance(att, g.AnglesReply)
    assert (att.yaw, joint.yaw) == (10.0, -10.0)  # positive speed, decreasing reported joint yaw
