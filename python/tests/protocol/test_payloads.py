"""Payloads worked out by hand from the document's tables and the facts in docs/protocol.md.

These do not come from the codecs (unlike the generated vectors), so they check the field
order, widths, signedness, byte order and bit positions independently. Each comment shows
the arithmetic.
"""

from __future__ import annotations

import pytest

from djir.protocol import commands as c

rc = c.ReturnCode

CASES: list[tuple[c.Message, str]] = [
    # 0E/00: yaw -1800 = 0xF8F8, roll 300 = 0x012C, pitch -560 = 0xFDD0 (LE), ctrl bit0|bit2, 255 x 0.1 s.
    (
        c.PositionControl(-180.0, 30.0, -56.0, True, False, True, False, 25.5),
        "f8f82c01d0fd05ff",
    ),
    # Document 3.3 sample: 32, 48, 64 tenths, absolute, 2.0 s.
    (c.PositionControl(3.2, 4.8, 6.4, True, False, False, False, 2.0), "2000300040000114"),
    # 0E/01: 3600 = 0x0E10, -1 = 0xFFFF, -3600 = 0xF1F0; ctrl bit7 take over | bit3 ignore focal.
    (c.SpeedControl(360.0, -0.1, -360.0, True, True), "100efffff0f188"),
    (c.SpeedControl(0.0, 0.0, 0.0, True, False), "00000000000080"),
    (c.SpeedControl(0.0, 0.0, 0.0, False, False), "00000000000000"),
    (c.GetAngles(c.AngleQuery.JOINT), "02"),
    # Reply: rc, data_type, yaw 123 = 0x007B, roll -5 = 0xFFFB, pitch -450 = 0xFE3E.
    (c.AnglesReply(rc.SUCCESS, c.AngleType.ATTITUDE, 12.3, -0.5, -45.0), "00017b00fbff3efe"),
    # 0E/03: ctrl, pitch max/min, yaw max/min, roll max/min: 145 = 0x91, 55 = 0x37, 179 = 0xB3, 30 = 0x1E.
    (c.SetAngleLimits(True, 145, 55, 179, 179, 30, 30), "019137b3b31e1e"),
    (c.AngleLimitsReply(rc.SUCCESS, 145, 55, 179, 179, 30, 30), "009137b3b31e1e"),
    # 0E/05 set order pitch, roll, yaw; 0E/06 reply order pitch, yaw, roll.
    (c.SetMotorStiffness(True, pitch=10, roll=20, yaw=30), "010a141e"),
    (c.MotorStiffnessReply(rc.SUCCESS, pitch=10, yaw=30, roll=20), "000a1e14"),
    (c.SetPush(c.PushAction.DISABLE), "02"),
    # 0E/08: flags bit0|bit2 = 0x05; 15, -25 = 0xFFE7, 300, 100, -200 = 0xFF38, 455 = 0x01C7;
    # limits; stiffness pitch 60, yaw 50, roll 40. 22 bytes.
    (
        c.ParameterPush(True, False, True, 1.5, -2.5, 30.0, 10.0, -20.0, 45.5, 145, 55, 179, 179, 30, 30, 60, 50, 40),
        "050f00e7ff2c01640038ffc7019137b3b31e1e3c3228",
    ),
    # 0E/09: u32 LE device ID; v2.5 announcement adds the u32 version 0x01020304.
    (c.ModuleVersion(1), "01000000"),
    (c.ModuleVersion(2, version="01.02.03.04"), "0200000004030201"),
    (c.ModuleVersionReply(rc.SUCCESS, 1, "01.02.03.04"), "000100000004030201"),
    # 0E/0A: type, pitch 1000 = 0x03E8, roll 0, yaw -2000 = 0xF830; dial -2048 = 0xF800.
    (c.JoystickControl(c.ControllerType.JOYSTICK, 1000, 0, -2000), "01e803000030f8"),
    (c.DialControl(c.ControllerType.DIAL, -2048), "0200f8"),
    # 0E/0B ids; 0E/0C TLVs: id, length (1 byte), value. ROLL_360 = 2 in bits 5..3 = 0x10.
    (c.GetUserParams([0x00, 0x22, 0x23]), "002223"),
    (
        c.SetUserParams([c.ParameterTable(1), c.FollowFunction(c.RollMode.ROLL_360), c.MotorFunction(True)]),
        "000101220110230101",
    ),
    (c.UserParamsReply(rc.SUCCESS, [c.RawParam(0x14, b"\x01\x02")]), "0014020102"),
    # 0E/0D, 0E/0E.
    (c.SetOperatingMode(0xFE, c.Orientation.PORTRAIT_90), "fe03"),
    (c.RecenterSelfieFollow(c.FollowMode.UNCHANGED, c.ModeAction.SELFIE), "fe02"),
    (c.RecenterSelfieFollow(c.FollowMode.SPORT, c.ModeAction.NONE), "0300"),
    # 0E/0F TLV 00 01: bit0 start, bits 7..1 type; 0E/10 TLV 00 06: status, progress, u32 error.
    (c.AutoTune(True, c.AutoTuneType.SINGLE_ATTITUDE), "000103"),
    (c.AutoTune(False, c.AutoTuneType.DEFAULT), "000100"),
    (c.AutoTuneStatus(c.AutoTuneState.RUNNING, 42, 0x01020304), "0006012a04030201"),
    (c.ActiveTrack(), "03"),
    # 0E/12: set position 01 00 02 + u16 4095 = 0x0FFF; calibrate 02 00 op; read 15 00.
    (c.FocusSetPosition(position=4095), "010002ff0f"),
    (c.FocusCalibrate(operation=c.FocusCalibration.SET_MAX), "020005"),
    (c.FocusGetPosition(), "1500"),
    (c.FocusCalibrateReply(rc.SUCCESS, c.FocusSubCommand.CALIBRATE, 1, c.FocusResult.FAILED), "00020101"),
    (
        c.FocusPositionReply(rc.SUCCESS, c.FocusSubCommand.GET_POSITION, 2, c.FocusCalibrationState.DONE, 4095),
        "00150203ff0f0000",
    ),
    # 0D/00 u16 LE command; 0D/01.
    (c.CameraControl(c.CameraCommand.END_CENTER_FOCUS), "0b00"),
    (c.GetCameraStatus(), "01"),
    (c.CameraStatusReply(rc.SUCCESS, c.RecordingState.RECORDING), "0002"),
    (c.StatusReply(rc.EXECUTION_FAILED), "02"),
]


@pytest.mark.parametrize(("message", "payload"), CASES, ids=[f"{type(m).__name__}-{p}" for m, p in CASES])
def test_hand_computed_payload(message: c.Message, payload: str) -> None:
    assert message.encode().hex() == payload
    assert type(message).decode(bytes.fromhex(payload)) == message
