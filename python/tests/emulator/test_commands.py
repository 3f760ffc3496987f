"""Every command against the emulator: reply content, state change, return codes."""

from __future__ import annotations

import struct

import pytest

from djir.emulator import Emulator, EmulatorConfig, HostLink, HostTimeout, VirtualClock
from djir.protocol.commands import ReturnCode, StatusReply
from djir.protocol.commands import camera as cam
from djir.protocol.commands import gimbal as g
from djir.protocol.commands import user_params as up
from djir.protocol.packet import Packet

# --- 0E/09 version ----------------------------------------------------------------------


def test_version_for_both_device_ids(emulator: Emulator, host: HostLink) -> None:
    sdk = host.request(g.ModuleVersion(device_id=g.DEVICE_ID_SDK))
    rc = host.request(g.ModuleVersion(device_id=g.DEVICE_ID_REMOTE_CONTROLLER))
    assert isinstance(sdk, g.ModuleVersionReply) and isinstance(rc, g.ModuleVersionReply)
    assert (sdk.device_id, sdk.version_string) == (1, "01.04.08.00")
    assert (rc.device_id, rc.version_string) == (2, "01.00.02.00")


def test_version_of_unknown_device_fails(emulator: Emulator, host: HostLink) -> None:
    reply = host.request(g.ModuleVersion(device_id=7))
    assert reply.return_code == ReturnCode.EXECUTION_FAILED
    assert emulator.stats.execution_failures == 1


def test_host_version_announcement_is_stored_and_not_answered(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    # The v2.5 host announcement carries a version; even with CmdType 0x03 it gets no reply.
    seq = host.send(g.ModuleVersion(device_id=0x1234, version="01.02.03.04"), cmd_type=0x03)
    with pytest.raises(HostTimeout):
        host.wait_reply(seq, timeout=0.1)
    state = emulator.state
    assert state.host_device_id == 0x1234 and state.host_version == 0x01020304


# --- 0E/02 angles -----------------------------------------------------------------------


def test_angles_attitude_and_joint_differ_by_handle(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    assert host.request(g.PositionControl(yaw=20.0, pitch=10.0, time_for_action=0.0)).ok
    emulator.set_handle(yaw=30.0, roll=0.0, pitch=0.0)  # yaw follow: camera turns with the handle
    att = host.request(g.GetAngles(query=g.AngleQuery.ATTITUDE))
    joint = host.request(g.GetAngles(query=g.AngleQuery.JOINT))
    assert isinstance(att, g.AnglesReply) and isinstance(joint, g.AnglesReply)
    assert att.data_type == g.AngleType.ATTITUDE and joint.data_type == g.AngleType.JOINT
    assert (joint.yaw, joint.pitch) == (20.0, 10.0)
    assert (att.yaw, att.pitch) == (50.0, 10.0)


def test_angles_noop_query_is_not_ready(emulator: Emulator, host: HostLink) -> None:
    reply = host.request(g.GetAngles(query=g.AngleQuery.NONE))
    assert isinstance(reply, g.AnglesReply) and reply.data_type == g.AngleType.NOT_READY


def test_angles_bad_query_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x02\x07", seq=seq).encode())
    d = host.wait_reply(seq)
    assert isinstance(d.message, StatusReply) and d.message.return_code == ReturnCode.PARSE_ERROR
    assert emulator.stats.parse_errors == 1


# --- 0E/03, 0E/04 limits ------------------------------------------------------------------


def test_limits_set_and_read(emulator: Emulator, host: HostLink) -> None:
    new = g.SetAngleLimits(pitch_max=40, pitch_min=20, yaw_max=90, yaw_min=60, roll_max=10, roll_min=5)
    assert host.request(new).ok
    got = host.request(g.GetAngleLimits())
    assert isinstance(got, g.AngleLimitsReply)
    assert (got.pitch_max, got.pitch_min, got.yaw_max, got.yaw_min, got.roll_max, got.roll_min) == (
        40,
        20,
        90,
        60,
        10,
        5,
    )
    assert emulator.state.limits.yaw_max == 90


def test_limits_outside_v25_ranges_fail_and_change_nothing(emulator: Emulator, host: HostLink) -> None:
    before = emulator.state.limits
    reply = host.request(g.SetAngleLimits(pitch_max=170))  # codec allows 179, v2.5 firmware 145
    assert reply.return_code == ReturnCode.EXECUTION_FAILED
    assert emulator.state.limits == before


def test_limits_noop_ctrl_changes_nothing(emulator: Emulator, host: HostLink) -> None:
    before = emulator.state.limits
    assert host.request(g.SetAngleLimits(apply=False, pitch_max=1)).ok
    assert emulator.state.limits == before


def test_limits_value_above_179_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x03\x01" + bytes([200, 10, 10, 10, 10, 10]), seq=seq).encode())
    d = host.wait_reply(seq)
    assert d.message is not None and d.message.return_code == ReturnCode.PARSE_ERROR


# --- 0E/05, 0E/06 stiffness -------------------------------------------------------------


def test_stiffness_orders_set_pitch_roll_yaw_get_pitch_yaw_roll(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    # Set, raw: ctrl, pitch 11, roll 22, yaw 33.
    host.send_raw(Packet(data=b"\x0e\x05\x01" + bytes([11, 22, 33]), seq=seq).encode())
    assert host.wait_reply(seq).payload[-1:] == b"\x00"
    st = emulator.state.stiffness
    assert (st.pitch, st.roll, st.yaw) == (11, 22, 33)
    seq = host.send(g.GetMotorStiffness())
    d = host.wait_reply(seq)
    assert d.payload == bytes([0, 11, 33, 22])  # return code, pitch, yaw, roll
    assert isinstance(d.message, g.MotorStiffnessReply) and d.message.roll == 22


def test_stiffness_above_100_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x05\x01" + bytes([101, 0, 0]), seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x01"


# --- 0E/07 push settings ------------------------------------------------------------------


def test_push_enable_disable_and_noop(emulator: Emulator, host: HostLink) -> None:
    assert host.request(g.SetPush(action=g.PushAction.ENABLE)).ok
    assert emulator.state.push_enabled
    assert host.request(g.SetPush(action=g.PushAction.NONE)).ok
    assert emulator.state.push_enabled
    assert host.request(g.SetPush(action=g.PushAction.DISABLE)).ok
    assert not emulator.state.push_enabled


# --- 0E/0B, 0E/0C user parameters -----------------------------------------------------------


def test_user_params_defaults(emulator: Emulator, host: HostLink) -> None:
    reply = host.request(up.GetUserParams(ids=[0x00, 0x22, 0x23]))
    assert isinstance(reply, up.UserParamsReply) and reply.ok
    assert reply.get(0x00) == up.ParameterTable(0)
    assert reply.get(0x22) == up.FollowFunction(up.RollMode.THREE_AXIS)
    assert reply.get(0x23) == up.MotorFunction(motor_off=False)


def test_user_params_write_typed_and_unknown_raw(emulator: Emulator, host: HostLink) -> None:
    params = [up.ParameterTable(2), up.FollowFunction(up.RollMode.ROLL_360), up.RawParam(0x14, b"\x01\x02\x03")]
    wrote = host.request(up.SetUserParams(params=params))
    assert isinstance(wrote, up.UserParamsReply) and wrote.ok
    assert [p.id for p in wrote.params] == [0x00, 0x22, 0x14]
    got = host.request(up.GetUserParams(ids=[0x14, 0x00, 0x22, 0x99]))
    assert isinstance(got, up.UserParamsReply)
    assert got.get(0x14) == up.RawParam(0x14, b"\x01\x02\x03")  # unknown ID round-trips as raw bytes
    assert got.get(0x00) == up.ParameterTable(2)
    assert got.get(0x22) == up.FollowFunction(up.RollMode.ROLL_360)
    assert got.get(0x99) is None  # never set: not in the reply
    assert emulator.state.user_params[0x14] == b"\x01\x02\x03"


@pytest.mark.parametrize(
    ("tlv", "code"),
    [
        (b"\x00\x01\x03", ReturnCode.EXECUTION_FAILED),  # table 3 does not exist
        (b"\x00\x02\x00\x00", ReturnCode.PARSE_ERROR),  # known ID, wrong length
        (b"\x22\x01\x20", ReturnCode.EXECUTION_FAILED),  # roll mode 4
        (b"\x23\x01", ReturnCode.PARSE_ERROR),  # TLV cut short
    ],
)
def test_user_params_invalid_writes_are_refused_atomically(
    emulator: Emulator, host: HostLink, tlv: bytes, code: ReturnCode
) -> None:
    before = dict(emulator.state.user_params)
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x0c\x14\x01\x05" + tlv, seq=seq).encode())
    d = host.wait_reply(seq)
    assert d.message is not None and d.message.return_code == code
    assert dict(emulator.state.user_params) == before  # the valid 0x14 TLV was not written either


def test_motor_off_puts_the_gimbal_to_sleep(emulator: Emulator, host: HostLink) -> None:
    assert host.request(up.SetUserParams(params=[up.MotorFunction(motor_off=True)])).ok
    assert not emulator.state.motors_on
    assert host.request(g.PositionControl(yaw=10)).return_code == ReturnCode.EXECUTION_FAILED
    assert host.request(g.SpeedControl(yaw_speed=10)).return_code == ReturnCode.EXECUTION_FAILED
    assert host.request(up.SetUserParams(params=[up.MotorFunction(motor_off=False)])).ok
    assert host.request(g.PositionControl(yaw=10)).ok


# --- 0E/0D, 0E/0E, 0E/11 modes --------------------------------------------------------------


def test_orientation_modes(emulator: Emulator, host: HostLink) -> None:
    o = g.Orientation
    assert emulator.state.orientation == o.LANDSCAPE
    assert host.request(g.SetOperatingMode(orientation=o.PORTRAIT_MINUS_90)).ok
    assert emulator.state.orientation == o.PORTRAIT_MINUS_90
    assert host.request(g.SetOperatingMode(orientation=o.TOGGLE)).ok
    assert emulator.state.orientation == o.LANDSCAPE
    assert host.request(g.SetOperatingMode(orientation=o.TOGGLE)).ok
    assert emulator.state.orientation == o.PORTRAIT_90
    assert host.request(g.SetOperatingMode(orientation=o.NONE)).ok
    assert emulator.state.orientation == o.PORTRAIT_90
    assert host.request(g.SetOperatingMode(orientation=o.DEFAULT)).ok
    assert emulator.state.orientation == o.LANDSCAPE


def test_operating_mode_other_than_unchanged_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x0d\x01\x01", seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x01"


def test_follow_modes(emulator: Emulator, host: HostLink) -> None:
    for mode in (g.FollowMode.LOCK, g.FollowMode.SPORT, g.FollowMode.YAW_FOLLOW):
        assert host.request(g.RecenterSelfieFollow(mode=mode, action=g.ModeAction.NONE)).ok
        assert emulator.state.follow_mode == mode


def test_recenter_with_mode_and_action_both_set_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x0e\x00\x01", seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x01"


def test_active_track_toggles(emulator: Emulator, host: HostLink) -> None:
    assert host.request(g.ActiveTrack()).ok
    assert emulator.state.active_track
    assert host.request(g.ActiveTrack()).ok
    assert not emulator.state.active_track


# --- 0E/12 focus motor --------------------------------------------------------------------


def test_focus_set_position_has_no_reply_and_moves_the_motor(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    seq = host.send(g.FocusSetPosition(position=1234), cmd_type=0x03)
    with pytest.raises(HostTimeout):
        host.wait_reply(seq, timeout=0.1)
    virtual_clock.advance(0)
    assert emulator.state.focus.position == 1234
    reply = host.request(g.FocusGetPosition())
    assert isinstance(reply, g.FocusPositionReply)
    assert (reply.position, reply.calibration) == (1234, g.FocusCalibrationState.DONE)


def test_focus_auto_calibration_takes_time(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    reply = host.request(g.FocusCalibrate(operation=g.FocusCalibration.AUTO))
    assert isinstance(reply, g.FocusCalibrateReply) and reply.result == g.FocusResult.OK
    pos = host.request(g.FocusGetPosition())
    assert isinstance(pos, g.FocusPositionReply) and pos.calibration == g.FocusCalibrationState.CALIBRATING
    host.send(g.FocusSetPosition(position=999))  # ignored while calibrating
    virtual_clock.advance(0.99)
    assert emulator.state.focus.calibration == g.FocusCalibrationState.CALIBRATING
    virtual_clock.advance(0.02)
    pos = host.request(g.FocusGetPosition())
    assert isinstance(pos, g.FocusPositionReply)
    assert pos.calibration == g.FocusCalibrationState.DONE and pos.position == 0


def test_focus_manual_calibration(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    fc = g.FocusCalibration
    failed = host.request(g.FocusCalibrate(operation=fc.SET_MIN))  # no manual calibration running
    assert isinstance(failed, g.FocusCalibrateReply) and failed.result == g.FocusResult.FAILED
    assert host.request(g.FocusCalibrate(operation=fc.MANUAL)).ok
    host.send(g.FocusSetPosition(position=100))
    virtual_clock.advance(0)
    r = host.request(g.FocusCalibrate(operation=fc.SET_MIN))
    assert isinstance(r, g.FocusCalibrateReply) and r.result == g.FocusResult.OK
    host.send(g.FocusSetPosition(position=3900))
    virtual_clock.advance(0)
    assert host.request(g.FocusCalibrate(operation=fc.SET_MAX)).ok
    assert host.request(g.FocusCalibrate(operation=fc.STOP)).ok
    focus = emulator.state.focus
    assert (focus.calibration, focus.minimum, focus.maximum) == (g.FocusCalibrationState.DONE, 100, 3900)


def test_focus_unknown_subcommand_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0e\x12\x07\x00", seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x01"


# --- 0D/00, 0D/01 camera --------------------------------------------------------------------


def test_camera_shutter_record_status(emulator: Emulator, host: HostLink) -> None:
    c = cam.CameraCommand
    assert host.request(cam.CameraControl(command=c.SHUTTER)).ok
    assert emulator.state.photos == 1
    status = host.request(cam.GetCameraStatus())
    assert isinstance(status, cam.CameraStatusReply) and not status.recording
    assert host.request(cam.CameraControl(command=c.START_RECORDING)).ok
    status = host.request(cam.GetCameraStatus())
    assert isinstance(status, cam.CameraStatusReply) and status.status == cam.RecordingState.RECORDING
    assert host.request(cam.CameraControl(command=c.STOP_RECORDING)).ok
    assert not emulator.state.recording
    assert host.request(cam.CameraControl(command=c.CENTER_FOCUS)).ok
    assert emulator.state.center_focus
    assert host.request(cam.CameraControl(command=c.END_CENTER_FOCUS)).ok
    assert not emulator.state.center_focus


def test_camera_one_byte_command_as_djis_demo_sends(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0d\x00\x03", seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x00"
    assert emulator.state.recording


def test_camera_unknown_command_is_parse_error(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(Packet(data=b"\x0d\x00" + struct.pack("<H", 0x0009), seq=seq).encode())
    assert host.wait_reply(seq).payload == b"\x01"


def test_camera_commands_fail_without_camera(can_channel: str, host: HostLink) -> None:
    import can

    bus = can.Bus(interface="virtual", channel=can_channel)
    with Emulator(bus, EmulatorConfig(camera_connected=False), VirtualClock()):
        assert host.request(cam.CameraControl()).return_code == ReturnCode.EXECUTION_FAILED
        assert host.request(cam.GetCameraStatus()).return_code == ReturnCode.EXECUTION_FAILED
    bus.shutdown()


def test_a_model_failure_is_answered_0xff_and_the_gimbal_lives_on(
    emulator: Emulator, host: HostLink, monkeypatch: pytest.MonkeyPatch
) -> None:
    import djir.emulator.model as model

    def broken(self: model.GimbalModel, cmd: object, now: float) -> object:
        raise ZeroDivisionError("model bug")

    monkeypatch.setitem(model._HANDLERS, g.ActiveTrack, broken)
    assert host.request(g.ActiveTrack()).return_code == ReturnCode.UNDEFINED_ERROR
    assert isinstance(emulator.error, ZeroDivisionError)
    assert host.request(g.GetAngles()).ok


def test_noise_on_reported_angles_is_seeded(can_channel: str, host: HostLink) -> None:
    import can

    def readings(seed: int) -> list[float]:
        bus = can.Bus(interface="virtual", channel=can_channel)
        try:
            with Emulator(bus, EmulatorConfig(noise_deg=0.5, seed=seed), VirtualClock()) as emu:
                out = []
                for _ in range(20):
                    r = host.request(g.GetAngles())
                    assert isinstance(r, g.AnglesReply)
                    out.append(r.pitch)
                assert emu.state.attitude.pitch == 0.0  # the model itself is still
                return out
        finally:
            bus.shutdown()

    a, b = readings(1), readings(1)
    assert a == b and len(set(a)) > 3 and max(abs(x) for x in a) < 3.0
    assert readings(2) != a


@pytest.mark.parametrize(
    ("name", "data"),
    [
        ("position_control, reserved ctrl bits", b"\x0e\x00" + bytes(6) + b"\x11\x0a"),
        ("speed_control, short", b"\x0e\x01\x00\x00\x80"),
        ("get_angles, long", b"\x0e\x02\x01\x01"),
        ("set_angle_limits, ctrl 2", b"\x0e\x03\x02" + bytes(6)),
        ("get_angle_limits, ctrl 5", b"\x0e\x04\x05"),
        ("set_motor_stiffness, short", b"\x0e\x05\x01\x10"),
        ("get_motor_stiffness, empty", b"\x0e\x06"),
        ("set_push, action 3", b"\x0e\x07\x03"),
        ("module_version, 3 bytes", b"\x0e\x09\x01\x00\x00"),
        ("get_user_params, no IDs", b"\x0e\x0b"),
        ("set_user_params, no TLV", b"\x0e\x0c"),
        ("set_operating_mode, orientation 9", b"\x0e\x0d\xfe\x09"),
        ("recenter_selfie_follow, mode 1", b"\x0e\x0e\x01\x00"),
        ("auto_tune, wrong TLV id", b"\x0e\x0f\x01\x01\x01"),
        ("active_track, not 03", b"\x0e\x11\x01"),
        ("focus_motor, calibrate op 3", b"\x0e\x12\x02\x00\x03"),
        ("camera_control, empty", b"\x0d\x00"),
        ("camera_status, query 2", b"\x0d\x01\x02"),
    ],
)
def test_malformed_payloads_get_parse_error(emulator: Emulator, host: HostLink, name: str, data: bytes) -> None:
    before = emulator.state
    seq = host.next_seq()
    host.send_raw(Packet(data=data, seq=seq).encode())
    d = host.wait_reply(seq)
    assert d.packet.data == data[:2] + b"\x01", name  # CmdSet, CmdID, 0x01 parse error
    after = emulator.state
    assert (after.attitude, after.limits, after.stiffness, after.push_enabled) == (
        before.attitude,
        before.limits,
        before.stiffness,
        before.push_enabled,
    )
    assert emulator.stats.parse_errors == 1
