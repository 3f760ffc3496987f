#!/usr/bin/env python3
"""Write the shared test vectors (``vectors/*.json``) from the Python reference.

Usage: ``python/tools/gen_vectors.py OUTDIR`` (``make vectors`` passes ``vectors``).

The format of every file is specified in ``vectors/README.md``. Output is deterministic
(fixed SEQ counter, fixed seeds, stable order) so that the committed files can be compared
with a fresh run: ``python/tests/protocol/test_vectors.py`` fails if they differ.

Each vector's ``source`` says where its truth comes from: ``document`` (the v2.2 text,
section in the name), ``notes`` (later revisions and real firmware, see docs/protocol.md),
``derived`` (computed from the rules of those two; check by hand with the README's field
tables).
"""

from __future__ import annotations

import json
import random
import sys
import zlib
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from djir.decode import DecodeDriver, decode_lines, packet_from_object
from djir.errors import FieldRangeError
from djir.protocol import commands as c
from djir.protocol import crc16, crc32, segment
from djir.protocol.message import ReplyLayout, command_packet, reply_packet
from djir.protocol.packet import Packet, encode_packet
from djir.protocol.registry import BY_NAME, command_from_fields

Vector = dict[str, Any]

HOST = 0x223
GIMBAL = 0x222

#: The document's section 3.3 sample (position control, yaw 3.2°, roll 4.8°, pitch 6.4°).
DOC_SAMPLE = bytes.fromhex("aa1a0003000000002211a2420e0020003000400001147b4097be")


def seq_for(name: str) -> int:
    """A SEQ that depends only on the vector's name (in DJI's 0x0003..0xFFFD), so adding a
    vector does not renumber all the others and the diff stays readable."""
    return zlib.crc32(name.encode()) % 0xFFFB + 3


class Seq:
    """Deterministic SEQ numbers (DJI's demo keeps them in 0x0003..0xFFFD)."""

    def __init__(self, start: int = 0x0003) -> None:
        self.value = start

    def __call__(self) -> int:
        v = self.value
        self.value = v + 1 if v < 0xFFFD else 0x0003
        return v


# --- helpers ------------------------------------------------------------------------------


def decode_hex(*packets: bytes) -> list[dict[str, Any]]:
    """Run the real decode driver over hex lines; return its objects."""
    driver = DecodeDriver()
    out: list[dict[str, Any]] = []
    for p in packets:
        out += driver.feed_line(p.hex())
    out += driver.finish()
    return out


#: Where the document specifies each command (for the names of ``document`` vectors).
SECTIONS = {
    **{(0x0E, i): f"2.3.4.{i + 1}" for i in range(0x12)},
    (0x0D, 0x00): "2.3.5.1",
    (0x0D, 0x01): "2.3.5.2",
}


def cite(name: str, source: str, cmd_set: int | None, cmd_id: int | None) -> str:
    """Append the document section to a ``document`` vector's name."""
    section = SECTIONS.get((cmd_set or 0, cmd_id or 0)) if cmd_set is not None else None
    if source != "document" or section is None or name.startswith("document"):
        return name
    return f"{name} [document {section}]"


def packet_vector(name: str, source: str, raw: bytes, request: bytes | None = None) -> Vector:
    objs = decode_hex(*([request] if request is not None else []), raw)
    decoded = objs[-1]
    name = cite(name, source, decoded.get("cmd_set"), decoded.get("cmd_id"))
    if "error" in decoded or decoded.get("fields") is None:
        raise AssertionError(f"{name}: packet does not decode cleanly: {decoded}")
    if packet_from_object(decoded).encode() != raw:
        raise AssertionError(f"{name}: re-encoding does not reproduce the packet")
    vec: Vector = {"name": name, "source": source, "hex": raw.hex()}
    if request is not None:
        vec["request"] = request.hex()
    vec["decoded"] = decoded
    return vec


def cmd_bytes(cmd: c.Command, seq: int, cmd_type: int | None = None) -> bytes:
    return command_packet(cmd, seq, cmd_type).encode()


# --- crc.json -----------------------------------------------------------------------------


def crc_vectors() -> list[Vector]:
    rng = random.Random(0x3AA3)
    cases: list[tuple[str, str, bytes]] = [
        ("document 3.3 sample: header bytes 0..9 (CRC16 0x42A2)", "document", DOC_SAMPLE[:10]),
        ("document 3.3 sample: all bytes before the CRC32 (CRC32 0xBE97407B)", "document", DOC_SAMPLE[:-4]),
        ("empty input: both CRCs are their reflected init 0x3AA3", "notes", b""),
        ("one byte 0x00", "derived", b"\x00"),
        ("one byte 0xAA (SOF)", "derived", b"\xaa"),
        ("one byte 0xFF", "derived", b"\xff"),
        ("ASCII 123456789 (the usual check string)", "derived", b"123456789"),
        ("sixteen 0x00 bytes", "derived", bytes(16)),
        ("sixteen 0xFF bytes", "derived", b"\xff" * 16),
        ("bytes 0x00..0xFF", "derived", bytes(range(256))),
        ("1019 pseudo-random bytes (seed 0x3AA3): the longest CRC32 input", "derived", rng.randbytes(1019)),
    ]
    return [
        {"name": name, "source": source, "data": data.hex(), "crc16": crc16(data), "crc32": crc32(data)}
        for name, source, data in cases
    ]


# --- packets.json -------------------------------------------------------------------------


def command_cases() -> list[tuple[str, str, c.Command, int | None]]:
    """(name, source, command, cmd_type or None for the default)."""
    g = c
    cases: list[tuple[str, str, c.Command, int | None]] = [
        # 0E/00
        ("position_control: incremental, all zero", "derived", g.PositionControl(absolute=False), None),
        ("position_control: yaw -180.0 (edge)", "derived", g.PositionControl(yaw=-180.0), None),
        ("position_control: yaw 180.0 (edge)", "derived", g.PositionControl(yaw=180.0), None),
        ("position_control: roll -180.0 (edge)", "derived", g.PositionControl(roll=-180.0), None),
        ("position_control: roll 180.0 (edge)", "derived", g.PositionControl(roll=180.0), None),
        ("position_control: pitch -180.0 (edge)", "derived", g.PositionControl(pitch=-180.0), None),
        ("position_control: pitch 180.0 (edge)", "derived", g.PositionControl(pitch=180.0), None),
        ("position_control: smallest step -0.1 on every axis", "derived", g.PositionControl(-0.1, -0.1, -0.1), None),
        (
            "position_control: ignore yaw, roll and pitch (ctrl 0x0f)",
            "derived",
            g.PositionControl(ignore_yaw=True, ignore_roll=True, ignore_pitch=True),
            None,
        ),
        ("position_control: ignore yaw only (ctrl 0x03)", "derived", g.PositionControl(ignore_yaw=True), None),
        ("position_control: time_for_action 0.0 (edge)", "derived", g.PositionControl(time_for_action=0.0), None),
        ("position_control: time_for_action 25.5 (edge)", "derived", g.PositionControl(time_for_action=25.5), None),
        (
            "position_control: v2.5 ranges, roll -30.0 pitch 146.0",
            "notes",
            g.PositionControl(yaw=90.5, roll=-30.0, pitch=146.0),
            None,
        ),
        (
            "position_control: cmd_type 0x00 (no reply wanted)",
            "derived",
            g.PositionControl(yaw=10.0, time_for_action=0.5),
            0x00,
        ),
        (
            "position_control: cmd_type 0x01 (reply optional)",
            "derived",
            g.PositionControl(yaw=-10.0, time_for_action=0.5),
            0x01,
        ),
        (
            "position_control: cmd_type 0x1f (highest reply-required type)",
            "derived",
            g.PositionControl(pitch=-56.0),
            0x1F,
        ),
        # 0E/01
        (
            "speed_control: take control, ignore focal length (ctrl 0x88)",
            "notes",
            g.SpeedControl(30.0, 0.0, -15.5),
            None,
        ),
        (
            "speed_control: take control, focal length considered (ctrl 0x80)",
            "notes",
            g.SpeedControl(10.0, 0.0, 0.0, ignore_focal_length=False),
            None,
        ),
        (
            "speed_control: release (ctrl 0x00)",
            "notes",
            g.SpeedControl(take_control=False, ignore_focal_length=False),
            None,
        ),
        ("speed_control: -360.0 on every axis (edge)", "notes", g.SpeedControl(-360.0, -360.0, -360.0), None),
        ("speed_control: 360.0 on every axis (edge)", "notes", g.SpeedControl(360.0, 360.0, 360.0), None),
        (
            "speed_control: release, ignore focal length (ctrl 0x08)",
            "derived",
            g.SpeedControl(take_control=False),
            None,
        ),
        # 0E/02
        ("get_angles: attitude", "document", g.GetAngles(g.AngleQuery.ATTITUDE), None),
        ("get_angles: joint", "document", g.GetAngles(g.AngleQuery.JOINT), None),
        ("get_angles: no operation", "document", g.GetAngles(g.AngleQuery.NONE), None),
        # 0E/03, 0E/04
        ("set_angle_limits: v2.5 widest", "notes", g.SetAngleLimits(), None),
        ("set_angle_limits: all 0 (edge)", "derived", g.SetAngleLimits(True, 0, 0, 0, 0, 0, 0), None),
        (
            "set_angle_limits: all 179 (edge)",
            "derived",
            g.SetAngleLimits(True, 179, 179, 179, 179, 179, 179),
            None,
        ),
        ("set_angle_limits: no operation (ctrl 0x00)", "document", g.SetAngleLimits(False, 1, 2, 3, 4, 5, 6), None),
        ("get_angle_limits: get", "document", g.GetAngleLimits(True), None),
        ("get_angle_limits: no operation", "document", g.GetAngleLimits(False), None),
        # 0E/05, 0E/06
        (
            "set_motor_stiffness: pitch 10 roll 20 yaw 30 (set order)",
            "notes",
            g.SetMotorStiffness(True, 10, 20, 30),
            None,
        ),
        ("set_motor_stiffness: all 0 (edge)", "derived", g.SetMotorStiffness(True, 0, 0, 0), None),
        ("set_motor_stiffness: all 100 (edge)", "derived", g.SetMotorStiffness(True, 100, 100, 100), None),
        ("set_motor_stiffness: no operation", "document", g.SetMotorStiffness(False, 50, 50, 50), None),
        ("get_motor_stiffness: get", "document", g.GetMotorStiffness(True), None),
        ("get_motor_stiffness: no operation", "document", g.GetMotorStiffness(False), None),
        # 0E/07
        ("set_push: enable", "document", g.SetPush(g.PushAction.ENABLE), None),
        ("set_push: disable", "document", g.SetPush(g.PushAction.DISABLE), None),
        ("set_push: no operation", "document", g.SetPush(g.PushAction.NONE), None),
        # 0E/09
        ("module_version: query DJI R SDK (device 1)", "document", g.ModuleVersion(1), None),
        ("module_version: query remote controller (device 2)", "document", g.ModuleVersion(2), None),
        ("module_version: device 0 (reserved, still encodable)", "derived", g.ModuleVersion(0), None),
        ("module_version: device 0xFFFFFFFF (edge)", "derived", g.ModuleVersion(0xFFFFFFFF), None),
        (
            "module_version: v2.5 host announcement 01.02.03.04 (no reply)",
            "notes",
            g.ModuleVersion(1, version="01.02.03.04"),
            None,
        ),
        (
            "module_version: host announcement 255.255.255.255 (edge)",
            "notes",
            g.ModuleVersion(1, version="255.255.255.255"),
            None,
        ),
        # 0E/0A
        (
            "external_control: joystick pitch 1000 yaw -2000",
            "document",
            g.JoystickControl(pitch_speed=1000, yaw_speed=-2000),
            None,
        ),
        (
            "external_control: joystick -15000 on every axis (edge)",
            "document",
            g.JoystickControl(pitch_speed=-15000, roll_speed=-15000, yaw_speed=-15000),
            None,
        ),
        (
            "external_control: joystick 15000 on every axis (edge)",
            "document",
            g.JoystickControl(pitch_speed=15000, roll_speed=15000, yaw_speed=15000),
            None,
        ),
        ("external_control: dial 100", "document", g.DialControl(dial_speed=100), None),
        ("external_control: dial -2048 (edge)", "document", g.DialControl(dial_speed=-2048), None),
        ("external_control: dial 2048 (edge)", "document", g.DialControl(dial_speed=2048), None),
        # 0E/0B
        ("get_user_params: parameter table", "document", c.GetUserParams([0x00]), None),
        ("get_user_params: table, follow, motor", "document", c.GetUserParams([0x00, 0x22, 0x23]), None),
        ("get_user_params: RS 5 push-pan/tilt IDs 0x14 0x15", "notes", c.GetUserParams([0x14, 0x15]), None),
        ("get_user_params: IDs 0x00 and 0xFF (edges)", "derived", c.GetUserParams([0x00, 0xFF]), None),
        (
            "get_user_params: 1005 IDs, the longest packet (1023 bytes)",
            "derived",
            c.GetUserParams([i % 256 for i in range(1005)]),
            None,
        ),
        # 0E/0C
        ("set_user_params: parameter table 0", "document", c.SetUserParams([c.ParameterTable(0)]), None),
        ("set_user_params: parameter table 2 (edge)", "document", c.SetUserParams([c.ParameterTable(2)]), None),
        *[
            (
                f"set_user_params: follow function {m.name.lower()}",
                "notes",
                c.SetUserParams([c.FollowFunction(m)]),
                None,
            )
            for m in c.RollMode
        ],
        (
            "set_user_params: follow function roll_360 with reserved bits 0xc7",
            "derived",
            c.SetUserParams([c.FollowFunction(c.RollMode.ROLL_360, 0xC7)]),
            None,
        ),
        ("set_user_params: motors off (sleep)", "notes", c.SetUserParams([c.MotorFunction(True)]), None),
        ("set_user_params: motors on (wake)", "notes", c.SetUserParams([c.MotorFunction(False)]), None),
        (
            "set_user_params: table 1 and unknown 0x14 kept raw",
            "notes",
            c.SetUserParams([c.ParameterTable(1), c.RawParam(0x14, b"\x01\x02")]),
            None,
        ),
        (
            "set_user_params: known ID 0x23 with 2 bytes is kept raw",
            "derived",
            c.SetUserParams([c.RawParam(0x23, b"\x01\x00")]),
            None,
        ),
        (
            "set_user_params: parameter table 3 (no name) is kept raw",
            "derived",
            c.SetUserParams([c.RawParam(0x00, b"\x03")]),
            None,
        ),
        (
            "set_user_params: a 255-byte value (LENGTH edge)",
            "derived",
            c.SetUserParams([c.RawParam(0x15, bytes(range(255)))]),
            None,
        ),
        (
            "set_user_params: unknown ID with an empty value",
            "derived",
            c.SetUserParams([c.RawParam(0x15, b"")]),
            None,
        ),
        # 0E/0D
        *[
            (f"set_operating_mode: {o.name.lower()}", "document", g.SetOperatingMode(orientation=o), None)
            for o in g.Orientation
        ],
        # 0E/0E
        (
            "recenter_selfie_follow: recenter",
            "document",
            g.RecenterSelfieFollow(g.FollowMode.UNCHANGED, g.ModeAction.RECENTER),
            None,
        ),
        (
            "recenter_selfie_follow: selfie",
            "document",
            g.RecenterSelfieFollow(g.FollowMode.UNCHANGED, g.ModeAction.SELFIE),
            None,
        ),
        (
            "recenter_selfie_follow: lock",
            "document",
            g.RecenterSelfieFollow(g.FollowMode.LOCK, g.ModeAction.NONE),
            None,
        ),
        (
            "recenter_selfie_follow: yaw follow",
            "document",
            g.RecenterSelfieFollow(g.FollowMode.YAW_FOLLOW, g.ModeAction.NONE),
            None,
        ),
        (
            "recenter_selfie_follow: sport",
            "document",
            g.RecenterSelfieFollow(g.FollowMode.SPORT, g.ModeAction.NONE),
            None,
        ),
        # 0E/0F
        ("auto_tune: start, default", "document", g.AutoTune(True, g.AutoTuneType.DEFAULT), None),
        ("auto_tune: start, single attitude", "document", g.AutoTune(True, g.AutoTuneType.SINGLE_ATTITUDE), None),
        ("auto_tune: stop", "document", g.AutoTune(False), None),
        # 0E/11
        ("active_track: toggle", "document", g.ActiveTrack(), None),
        # 0E/12
        ("focus_motor: set_position 0 (edge)", "notes", g.FocusSetPosition(position=0), None),
        ("focus_motor: set_position 2048", "notes", g.FocusSetPosition(position=2048), None),
        ("focus_motor: set_position 4095 (edge)", "notes", g.FocusSetPosition(position=4095), None),
        *[
            (f"focus_motor: calibrate {op.name.lower()}", "notes", g.FocusCalibrate(operation=op), None)
            for op in g.FocusCalibration
        ],
        ("focus_motor: get_position", "notes", g.FocusGetPosition(), None),
        # 0D/00, 0D/01
        *[(f"camera_control: {cmd.name.lower()}", "document", c.CameraControl(cmd), None) for cmd in c.CameraCommand],
        ("camera_status: recording state", "document", c.GetCameraStatus(), None),
    ]
    return cases


def reply_cases() -> list[tuple[str, str, c.Command, c.Reply]]:
    """(name, source, the command answered, reply)."""
    g = c
    rc = c.ReturnCode
    ok = c.StatusReply()
    cases: list[tuple[str, str, c.Command, c.Reply]] = [
        (
            "position_control: success",
            "document",
            g.PositionControl(yaw=3.2, roll=4.8, pitch=6.4, time_for_action=2.0),
            ok,
        ),
        *[
            (f"position_control: {code.name.lower()}", "document", g.PositionControl(), c.StatusReply(code))
            for code in rc
            if code != rc.SUCCESS
        ],
        (
            "position_control: return code 0x05 (no name)",
            "derived",
            g.PositionControl(),
            c.StatusReply(rc(0x05)),
        ),
        ("speed_control: success", "document", g.SpeedControl(10.0), ok),
        (
            "get_angles: attitude yaw 12.3 roll -0.5 pitch -45.0",
            "document",
            g.GetAngles(g.AngleQuery.ATTITUDE),
            g.AnglesReply(rc.SUCCESS, g.AngleType.ATTITUDE, 12.3, -0.5, -45.0),
        ),
        (
            "get_angles: joint yaw past 180 (200.0)",
            "notes",
            g.GetAngles(g.AngleQuery.JOINT),
            g.AnglesReply(rc.SUCCESS, g.AngleType.JOINT, 200.0, 1.0, -1.0),
        ),
        (
            "get_angles: data not ready",
            "document",
            g.GetAngles(g.AngleQuery.ATTITUDE),
            g.AnglesReply(rc.SUCCESS, g.AngleType.NOT_READY, 0.0, 0.0, 0.0),
        ),
        (
            "get_angles: int16 extremes -3276.8 / 3276.7",
            "derived",
            g.GetAngles(g.AngleQuery.JOINT),
            g.AnglesReply(rc.SUCCESS, g.AngleType.JOINT, -3276.8, 3276.7, 0.0),
        ),
        (
            "get_angles: failed, cut short to the return code",
            "notes",
            g.GetAngles(g.AngleQuery.ATTITUDE),
            c.StatusReply(rc.EXECUTION_FAILED),
        ),
        ("set_angle_limits: success", "document", g.SetAngleLimits(), ok),
        (
            "get_angle_limits: 145 55 179 179 30 30",
            "document",
            g.GetAngleLimits(),
            g.AngleLimitsReply(rc.SUCCESS, 145, 55, 179, 179, 30, 30),
        ),
        (
            "get_angle_limits: uint8 edges 0 and 255",
            "derived",
            g.GetAngleLimits(),
            g.AngleLimitsReply(rc.SUCCESS, 0, 255, 0, 255, 0, 255),
        ),
        ("set_motor_stiffness: success", "document", g.SetMotorStiffness(True, 10, 20, 30), ok),
        (
            "get_motor_stiffness: pitch 10 yaw 30 roll 20 (reply order)",
            "notes",
            g.GetMotorStiffness(),
            g.MotorStiffnessReply(rc.SUCCESS, 10, 30, 20),
        ),
        (
            "get_motor_stiffness: parse error, cut short",
            "notes",
            g.GetMotorStiffness(),
            c.StatusReply(rc.PARSE_ERROR),
        ),
        ("set_push: success", "document", g.SetPush(), ok),
        (
            "module_version: device 1 version 01.02.03.04",
            "document",
            g.ModuleVersion(1),
            g.ModuleVersionReply(rc.SUCCESS, 1, "01.02.03.04"),
        ),
        (
            "module_version: version 255.0.99.100 (bytes printed in decimal)",
            "derived",
            g.ModuleVersion(2),
            g.ModuleVersionReply(rc.SUCCESS, 2, "255.00.99.100"),
        ),
        (
            "get_user_params: table 1, follow roll_360, motors on",
            "document",
            c.GetUserParams([0x00, 0x22, 0x23]),
            c.UserParamsReply(
                rc.SUCCESS, [c.ParameterTable(1), c.FollowFunction(c.RollMode.ROLL_360), c.MotorFunction(False)]
            ),
        ),
        (
            "get_user_params: RS 5 undocumented 0x14 0x15 kept raw",
            "notes",
            c.GetUserParams([0x14, 0x15]),
            c.UserParamsReply(rc.SUCCESS, [c.RawParam(0x14, b"\x01"), c.RawParam(0x15, b"\x00\x10")]),
        ),
        (
            "get_user_params: follow function with roll mode 5 (no name)",
            "derived",
            c.GetUserParams([0x22]),
            c.UserParamsReply(rc.SUCCESS, [c.FollowFunction(c.RollMode(5), 0x01)]),
        ),
        (
            "get_user_params: success, empty TLV buffer",
            "derived",
            c.GetUserParams([0x99]),
            c.UserParamsReply(rc.SUCCESS, []),
        ),
        (
            "get_user_params: failed, no TLVs",
            "derived",
            c.GetUserParams([0x00]),
            c.UserParamsReply(rc.EXECUTION_FAILED, []),
        ),
        (
            "set_user_params: success, echoes motors off",
            "notes",
            c.SetUserParams([c.MotorFunction(True)]),
            c.UserParamsReply(rc.SUCCESS, [c.MotorFunction(True)]),
        ),
        ("set_operating_mode: success", "document", g.SetOperatingMode(orientation=g.Orientation.PORTRAIT_90), ok),
        ("recenter_selfie_follow: success", "document", g.RecenterSelfieFollow(), ok),
        ("auto_tune: success", "document", g.AutoTune(), ok),
        ("active_track: success", "document", g.ActiveTrack(), ok),
        (
            "focus_motor: calibrate reply ok",
            "notes",
            g.FocusCalibrate(operation=g.FocusCalibration.AUTO),
            g.FocusCalibrateReply(rc.SUCCESS, g.FocusSubCommand.CALIBRATE, 1, g.FocusResult.OK),
        ),
        (
            "focus_motor: calibrate reply failed",
            "notes",
            g.FocusCalibrate(operation=g.FocusCalibration.MANUAL),
            g.FocusCalibrateReply(rc.SUCCESS, g.FocusSubCommand.CALIBRATE, 0, g.FocusResult.FAILED),
        ),
        (
            "focus_motor: position 4095, calibrated",
            "notes",
            g.FocusGetPosition(),
            g.FocusPositionReply(rc.SUCCESS, g.FocusSubCommand.GET_POSITION, 2, g.FocusCalibrationState.DONE, 4095),
        ),
        (
            "focus_motor: position 0, not calibrated",
            "notes",
            g.FocusGetPosition(),
            g.FocusPositionReply(rc.SUCCESS, g.FocusSubCommand.GET_POSITION, 0, g.FocusCalibrationState.NONE, 0),
        ),
        (
            "focus_motor: failed, cut short",
            "notes",
            g.FocusGetPosition(),
            c.StatusReply(rc.UNDEFINED_ERROR),
        ),
        ("camera_control: success", "document", c.CameraControl(c.CameraCommand.START_RECORDING), ok),
        (
            "camera_status: recording",
            "document",
            c.GetCameraStatus(),
            c.CameraStatusReply(rc.SUCCESS, c.RecordingState.RECORDING),
        ),
        (
            "camera_status: not recording",
            "document",
            c.GetCameraStatus(),
            c.CameraStatusReply(rc.SUCCESS, c.RecordingState.NOT_RECORDING),
        ),
    ]
    return cases


def push_cases() -> list[tuple[str, str, c.Push]]:
    g = c
    return [
        (
            "parameter_push: everything valid",
            "document",
            g.ParameterPush(
                True, True, True, 1.5, -2.5, 30.0, 10.0, -20.0, 45.5, 145, 55, 179, 179, 30, 30, 60, 50, 40
            ),
        ),
        (
            "parameter_push: nothing valid (flags 0x00)",
            "document",
            g.ParameterPush(False, False, False),
        ),
        (
            "parameter_push: only angles valid, int16 extremes",
            "derived",
            g.ParameterPush(True, False, False, -3276.8, 3276.7, 0.0, 3276.7, -3276.8, 0.1),
        ),
        (
            "parameter_push: uint8 extremes",
            "derived",
            g.ParameterPush(False, True, True, 0, 0, 0, 0, 0, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255),
        ),
        ("auto_tune_status: running 42%", "document", g.AutoTuneStatus(g.AutoTuneState.RUNNING, 42, 0)),
        ("auto_tune_status: done 100% (edge)", "document", g.AutoTuneStatus(g.AutoTuneState.DONE, 100, 0)),
        ("auto_tune_status: none 0% (edge)", "document", g.AutoTuneStatus(g.AutoTuneState.NONE, 0, 0)),
        (
            "auto_tune_status: error, error bytes 0xFFFFFFFF (edge)",
            "document",
            g.AutoTuneStatus(g.AutoTuneState.ERROR, 7, 0xFFFFFFFF),
        ),
        (
            "auto_tune_status: status 4 (no name)",
            "derived",
            g.AutoTuneStatus(g.AutoTuneState(4), 1, 0x01020304),
        ),
    ]


def packet_vectors() -> list[Vector]:
    out = [packet_vector("document 3.3 sample: position_control", "document", DOC_SAMPLE)]
    for name, source, cmd, cmd_type in command_cases():
        out.append(packet_vector(f"command {name}", source, cmd_bytes(cmd, seq_for(f"command {name}"), cmd_type)))
    for name, source, cmd, reply in reply_cases():
        s = seq_for(f"reply {name}, latest layout")
        latest = reply_packet(cmd.CMD_SET, cmd.CMD_ID, reply, s, ReplyLayout.LATEST).encode()
        out.append(packet_vector(f"reply {name}, latest layout", "notes", latest))
        s = seq_for(f"reply {name}, legacy layout")
        legacy = reply_packet(cmd.CMD_SET, cmd.CMD_ID, reply, s, ReplyLayout.LEGACY).encode()
        out.append(packet_vector(f"reply {name}, legacy layout", source, legacy, request=cmd_bytes(cmd, s)))
    for name, source, push in push_cases():
        out.append(packet_vector(f"push {name}", source, cmd_bytes(push, seq_for(f"push {name}"), 0x00)))
    names = [v["name"] for v in out]
    assert len(names) == len(set(names)), "duplicate vector names"
    return out


# --- invalid.json -------------------------------------------------------------------------


def invalid_vectors() -> list[Vector]:
    cases: list[tuple[str, str, str, dict[str, Any], str]] = [
        ("yaw 180.1 (above 180.0)", "document", "position_control", {"yaw": 180.1}, "yaw"),
        ("yaw -180.1 (below -180.0)", "document", "position_control", {"yaw": -180.1}, "yaw"),
        ("roll 180.1", "document", "position_control", {"roll": 180.1}, "roll"),
        ("pitch -180.1", "document", "position_control", {"pitch": -180.1}, "pitch"),
        ("yaw not a number", "derived", "position_control", {"yaw": "north"}, "yaw"),
        ("yaw 1e308 (huge)", "derived", "position_control", {"yaw": 1e308}, "yaw"),
        (
            "time_for_action 25.6 (above 25.5)",
            "document",
            "position_control",
            {"time_for_action": 25.6},
            "time_for_action",
        ),
        ("time_for_action -0.1", "document", "position_control", {"time_for_action": -0.1}, "time_for_action"),
        ("absolute is not a boolean", "derived", "position_control", {"absolute": 1}, "absolute"),
        ("yaw_speed 360.1", "notes", "speed_control", {"yaw_speed": 360.1}, "yaw_speed"),
        ("roll_speed -360.1", "notes", "speed_control", {"roll_speed": -360.1}, "roll_speed"),
        ("pitch_speed 1000", "notes", "speed_control", {"pitch_speed": 1000}, "pitch_speed"),
        ("query 3 (no such query)", "document", "get_angles", {"query": 3}, "query"),
        ("query by unknown name", "derived", "get_angles", {"query": "euler"}, "query"),
        ("pitch_max 180 (above 179)", "document", "set_angle_limits", {"pitch_max": 180}, "pitch_max"),
        ("roll_min -1", "document", "set_angle_limits", {"roll_min": -1}, "roll_min"),
        ("yaw_max 1.5 (not an integer)", "derived", "set_angle_limits", {"yaw_max": 1.5}, "yaw_max"),
        ("pitch 101 (above 100)", "document", "set_motor_stiffness", {"pitch": 101}, "pitch"),
        ("yaw -1", "document", "set_motor_stiffness", {"yaw": -1}, "yaw"),
        ("action 3", "document", "set_push", {"action": 3}, "action"),
        ("device_id 2**32", "derived", "module_version", {"device_id": 4294967296}, "device_id"),
        ("device_id -1", "derived", "module_version", {"device_id": -1}, "device_id"),
        ("version 256.0.0.0", "derived", "module_version", {"device_id": 1, "version": "256.00.00.00"}, "version"),
        ("version with three parts", "derived", "module_version", {"device_id": 1, "version": "01.02.03"}, "version"),
        (
            "joystick pitch_speed 15001",
            "document",
            "external_control",
            {"device_type": "joystick", "pitch_speed": 15001},
            "pitch_speed",
        ),
        (
            "joystick yaw_speed -15001",
            "document",
            "external_control",
            {"device_type": "joystick", "yaw_speed": -15001},
            "yaw_speed",
        ),
        ("dial_speed 2049", "document", "external_control", {"device_type": "dial", "dial_speed": 2049}, "dial_speed"),
        (
            "dial_speed -2049",
            "document",
            "external_control",
            {"device_type": "dial", "dial_speed": -2049},
            "dial_speed",
        ),
        ("device_type unknown", "document", "external_control", {"device_type": "unknown"}, "device_type"),
        ("ids empty", "document", "get_user_params", {"ids": []}, "ids"),
        ("ids contains 256", "derived", "get_user_params", {"ids": [0, 256]}, "ids"),
        ("params empty", "derived", "set_user_params", {"params": []}, "params"),
        (
            "parameter table 3",
            "document",
            "set_user_params",
            {"params": [{"id": 0, "name": "parameter_table", "table": 3}]},
            "table",
        ),
        (
            "raw value of 256 bytes (LENGTH is one byte)",
            "notes",
            "set_user_params",
            {"params": [{"id": 20, "name": None, "raw": "00" * 256}]},
            "value",
        ),
        (
            "follow function reserved bits overlap the roll mode",
            "derived",
            "set_user_params",
            {"params": [{"id": 34, "name": "follow_function", "roll_mode": "two_axis", "reserved": 8}]},
            "reserved",
        ),
        (
            "operating_mode 0x00 (must be 0xFE)",
            "document",
            "set_operating_mode",
            {"operating_mode": 0},
            "operating_mode",
        ),
        ("orientation 0x06", "document", "set_operating_mode", {"orientation": 6}, "orientation"),
        (
            "mode unchanged without recenter/selfie",
            "document",
            "recenter_selfie_follow",
            {"mode": "unchanged", "action": "none"},
            "action",
        ),
        (
            "follow mode with recenter",
            "document",
            "recenter_selfie_follow",
            {"mode": "lock", "action": "recenter"},
            "action",
        ),
        ("mode 0x01 (no such mode)", "document", "recenter_selfie_follow", {"mode": 1, "action": "none"}, "mode"),
        ("tune_type 2", "document", "auto_tune", {"tune_type": 2}, "tune_type"),
        ("action 0x01 (only 0x03 toggles)", "document", "active_track", {"action": 1}, "action"),
        (
            "focus position 4096",
            "notes",
            "focus_motor",
            {"sub_command": "set_position", "position": 4096},
            "position",
        ),
        ("focus position -1", "notes", "focus_motor", {"sub_command": "set_position", "position": -1}, "position"),
        (
            "focus calibrate operation 3 (no such operation)",
            "notes",
            "focus_motor",
            {"sub_command": "calibrate", "operation": 3},
            "operation",
        ),
        ("focus sub_command unknown", "notes", "focus_motor", {"sub_command": "zoom"}, "sub_command"),
        ("camera command 6 (no such command)", "document", "camera_control", {"command": 6}, "command"),
        ("camera status query 2", "document", "camera_status", {"query": 2}, "query"),
    ]
    out: list[Vector] = []
    for name, source, command, fields, field in cases:
        try:
            command_from_fields(command, fields)
        except FieldRangeError as exc:
            if exc.field != field:
                raise AssertionError(f"{name}: error names {exc.field!r}, not {field!r}") from exc
        else:
            raise AssertionError(f"{name}: {command} {fields} was accepted")
        out.append(
            {
                "name": cite(f"{command}: {name}", source, BY_NAME[command].cmd_set, BY_NAME[command].cmd_id),
                "source": source,
                "command": command,
                "fields": fields,
                "field": field,
            }
        )
    return out


# --- can.json -----------------------------------------------------------------------------


def can_vectors(packets: Sequence[Vector]) -> list[Vector]:
    """One vector per packet length 17..64 (every fixed-size message of the protocol lies
    there) and a few longer TLV packets up to the maximum 1023."""
    by_len: dict[int, Vector] = {}
    for v in packets:
        by_len.setdefault(len(v["hex"]) // 2, v)
    out: list[Vector] = []
    for length in [*range(17, 65), 100, 127, 128, 255, 256, 512, 1022, 1023]:
        v = by_len.get(length)
        if v is not None:
            raw = bytes.fromhex(v["hex"])
            name = f"{length} bytes: {v['name']}"
            can_id = GIMBAL if v["decoded"]["is_reply"] or v["name"].startswith("push") else HOST
            source = "derived"
        else:
            n = length - 18  # header 12 + CmdSet/CmdID 2 + CRC32 4
            ids = [i % 256 for i in range(n)]
            raw = cmd_bytes(c.GetUserParams(ids), seq_for(f"can {length}"))
            name = f"{length} bytes: get_user_params with {n} IDs"
            can_id = HOST
            source = "derived"
        assert len(raw) == length
        out.append(
            {
                "name": name,
                "source": source,
                "can_id": can_id,
                "packet": raw.hex(),
                "frames": [f.hex() for f in segment(raw)],
            }
        )
    return out


# --- streams.json -------------------------------------------------------------------------


def candump(can_id: int, data: bytes, t: float) -> str:
    return f"({t:.6f}) can0 {can_id:03X}#{data.hex().upper()}"


def frames(can_id: int, raw: bytes, t0: float = 1700000000.0, dt: float = 0.0001) -> list[str]:
    return [candump(can_id, f, t0 + i * dt) for i, f in enumerate(segment(raw))]


def stream_vector(name: str, source: str, lines: Iterable[str]) -> Vector:
    lines = list(lines)
    output = [json.loads(line) for line in decode_lines(lines, stats=True)]
    stats = output.pop()["stats"]
    return {"name": name, "source": source, "input": lines, "output": output, "stats": stats}


def stream_vectors() -> list[Vector]:
    rng = random.Random(20201030)
    seq = Seq(0x2000)
    pos = cmd_bytes(c.PositionControl(yaw=10.0, time_for_action=1.0), seq())
    angles_seq = seq()
    angles_cmd = cmd_bytes(c.GetAngles(c.AngleQuery.ATTITUDE), angles_seq)
    angles_latest = reply_packet(
        0x0E, 0x02, c.AnglesReply(c.ReturnCode.SUCCESS, c.AngleType.ATTITUDE, 1.0, 2.0, 3.0), angles_seq
    ).encode()
    angles_legacy = reply_packet(
        0x0E, 0x02, c.AnglesReply(c.ReturnCode.SUCCESS, c.AngleType.ATTITUDE, 1.0, 2.0, 3.0), angles_seq, "legacy"
    ).encode()
    push = cmd_bytes(
        c.ParameterPush(True, True, True, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 145, 55, 179, 179, 30, 30, 50, 50, 50),
        seq(),
        0x00,
    )
    speed = cmd_bytes(c.SpeedControl(20.0), seq())
    garbage = bytes(b for b in rng.randbytes(40) if b != 0xAA)[:23]

    def corrupt(raw: bytes, index: int) -> bytes:
        b = bytearray(raw)
        b[index] ^= 0x01
        return bytes(b)

    def hexline(raw: bytes) -> str:
        return " ".join(f"{b:02X}" for b in raw)

    # A false SOF whose header passes CRC16 and claims 200 bytes; a real packet follows
    # inside it and input ends: the flush must find that packet.
    fake_head = bytearray(b"\xaa" + (200).to_bytes(2, "little") + b"\x03\x00\x00\x00\x00\x34\x12")
    fake_head += crc16(fake_head).to_bytes(2, "little")

    cases: list[tuple[str, str, list[str]]] = [
        ("document sample as a spaced hex line", "document", [hexline(DOC_SAMPLE)]),
        ("garbage before SOF", "derived", [garbage.hex() + pos.hex()]),
        (
            "0xAA inside garbage: false SOF with a length below 17",
            "derived",
            ["0102aa0500ff" + pos.hex()],
        ),
        (
            "0xAA inside garbage: false SOF with a plausible length, bad CRC16",
            "derived",
            ["11aa1a000300000000221100000e" + pos.hex()],
        ),
        ("bad CRC16 then a good packet", "derived", [corrupt(pos, 10).hex(), speed.hex()]),
        ("bad CRC32 then a good packet", "derived", [corrupt(pos, len(pos) - 1).hex(), speed.hex()]),
        ("data byte flipped (bad CRC32)", "derived", [corrupt(push, 20).hex(), speed.hex()]),
        ("truncated inside the header, then a good packet", "derived", [pos[:9].hex(), speed.hex()]),
        ("truncated after the header, then a good packet", "derived", [pos[:20].hex(), speed.hex()]),
        ("truncated at end of input", "derived", [speed.hex(), pos[:20].hex()]),
        (
            "false SOF holding a real packet, input ends: flush re-scans it",
            "derived",
            [bytes(fake_head).hex() + speed.hex()],
        ),
        ("length 0 and length 16 (below the minimum 17)", "derived", ["aa0000", "aa1000" + speed.hex()]),
        ("SOF alone at end of input", "derived", [speed.hex() + "aa"]),
        ("back-to-back packets in one line", "derived", [(pos + speed + push + angles_latest).hex()]),
        (
            "one packet split over several hex lines",
            "derived",
            [push[:1].hex(), push[1:3].hex(), push[3:12].hex(), push[12:13].hex(), push[13:].hex()],
        ),
        (
            "candump frames on 0x223 and 0x222",
            "notes",
            [*frames(HOST, angles_cmd), *frames(GIMBAL, angles_latest, 1700000000.01)],
        ),
        (
            "bare ID#HEX frames",
            "derived",
            [f"223#{f.hex()}" for f in segment(pos)],
        ),
        (
            "foreign CAN IDs 0x426 and 0x530 interleaved",
            "notes",
            [
                line
                for i, f in enumerate(frames(GIMBAL, push))
                for line in (f, candump(0x426, bytes([i, 0xAA, 0x1A, 0, 3]), 1700000000.0 + i * 1e-4), f"530#AA{i:02X}")
            ],
        ),
        (
            "an extended-ID frame is foreign even on 0x222",
            "derived",
            ["00000222#AA1A", *frames(GIMBAL, angles_latest)],
        ),
        (
            "dropped CAN frame, then the next packet",
            "derived",
            [*(f for i, f in enumerate(frames(GIMBAL, push)) if i != 1), *frames(GIMBAL, angles_latest, 1700000001.0)],
        ),
        (
            "dropped CAN frame after the header (bad CRC32), then the next packet",
            "derived",
            [*(f for i, f in enumerate(frames(GIMBAL, push)) if i != 3), *frames(GIMBAL, angles_latest, 1700000001.0)],
        ),
        (
            "legacy reply paired by SEQ with the command seen earlier",
            "notes",
            [*frames(HOST, angles_cmd), *frames(GIMBAL, angles_legacy, 1700000000.01)],
        ),
        (
            "legacy reply paired with a command on the hex stream",
            "notes",
            [angles_cmd.hex(), angles_legacy.hex()],
        ),
        (
            "unpaired legacy reply (no command with its SEQ)",
            "notes",
            [reply_packet(0x0E, 0x00, c.StatusReply(), 0x7777, "legacy").encode().hex()],
        ),
        (
            "latest most recent command for a SEQ wins",
            "derived",
            [
                cmd_bytes(c.GetAngles(), 0x0500).hex(),
                cmd_bytes(c.GetCameraStatus(), 0x0500).hex(),
                reply_packet(0x0D, 0x01, c.CameraStatusReply(), 0x0500, "legacy").encode().hex(),
            ],
        ),
        (
            "encrypted packet (ENC 0x20, AES-256): reported, not decoded",
            "notes",
            [encode_packet(Packet(data=bytes(range(16)), seq=0x0042, cmd_type=0x03, enc=0x20)).hex()],
        ),
        (
            "ENC 0x05 (padding length only) is not plain data either",
            "derived",
            [encode_packet(Packet(data=b"\x0e\x02\x01", seq=0x0043, cmd_type=0x03, enc=0x05)).hex()],
        ),
        (
            "encrypted reply",
            "notes",
            [encode_packet(Packet(data=b"\x0e\x00\x00", seq=0x0044, cmd_type=0x20, enc=0x21)).hex()],
        ),
        (
            "unknown command 0E/13 and unknown CmdSet 0x01",
            "derived",
            [
                encode_packet(Packet(data=b"\x0e\x13\x01\x02", seq=0x0045)).hex(),
                encode_packet(Packet(data=b"\x01\x00", seq=0x0046)).hex(),
            ],
        ),
        (
            "legacy reply to an unknown command",
            "derived",
            [
                encode_packet(Packet(data=b"\x0e\x13\x01", seq=0x0047)).hex(),
                encode_packet(Packet(data=b"\x00\x05", seq=0x0047, cmd_type=0x20)).hex(),
            ],
        ),
        (
            "bad payloads: wrong length, reserved ctrl bits, command without CmdID",
            "derived",
            [
                encode_packet(Packet(data=b"\x0e\x00\x00\x00", seq=0x0048)).hex(),
                encode_packet(Packet(data=b"\x0e\x00" + bytes(6) + b"\x10\x00", seq=0x0049)).hex(),
                encode_packet(Packet(data=b"\x0e", seq=0x004A)).hex(),
                encode_packet(Packet(data=b"\x0e\x02\x00\x01", seq=0x004B, cmd_type=0x20)).hex(),
            ],
        ),
        (
            "reply to a command that is never answered",
            "derived",
            [encode_packet(Packet(data=b"\x0e\x0a\x00", seq=0x004C, cmd_type=0x20)).hex()],
        ),
        (
            "failed reply with extra bytes: only the return code is decoded",
            "notes",
            [encode_packet(Packet(data=b"\x0e\x02\x02\x00\x00", seq=0x004D, cmd_type=0x20)).hex()],
        ),
        (
            "user params replies with a cut TLV: failed gives its return code, success is bad_payload",
            "notes",
            [
                encode_packet(Packet(data=b"\x0e\x0b\x02\x22", seq=0x0050, cmd_type=0x20)).hex(),
                encode_packet(Packet(data=b"\x0e\x0b\x00\x22\x02\x01", seq=0x0051, cmd_type=0x20)).hex(),
            ],
        ),
        (
            "DJI demo's one-byte camera command",
            "notes",
            [encode_packet(Packet(data=b"\x0d\x00\x03", seq=0x004E)).hex()],
        ),
        (
            "nonzero version bits are accepted",
            "derived",
            [encode_packet(Packet(data=b"\x0e\x11\x03", seq=0x004F, version=5)).hex()],
        ),
        (
            "bad lines, blank lines and comments",
            "derived",
            [
                "# a comment",
                "",
                "hello",
                "223#ABC",
                "223#00112233445566778899",
                "(1700000000.000000) can0 zz#00",
                "abc",
                "   ",
                "0x12",
                pos.hex(),
            ],
        ),
        (
            "ASCII only: a CR inside a line, Unicode digits and spaces are bad lines",
            "derived",
            ["aa1a\rxx", "(\u0661\u0667) can0 222#AA", "aa\u2003bb", "\t" + pos.hex() + " \r"],
        ),
        (
            "hex, 0x223 and 0x222 streams flushed in order of first use",
            "derived",
            [pos[:20].hex(), *frames(GIMBAL, angles_latest[:15]), *frames(HOST, speed[:13])],
        ),
        (
            "everything mixed",
            "derived",
            [
                *frames(HOST, angles_cmd),
                candump(0x426, b"\x00\x01\x02\x03\x04\x05\x06\x07", 1700000000.002),
                *frames(GIMBAL, garbage[:5] + angles_latest, 1700000000.003),
                *frames(GIMBAL, push, 1700000000.004),
                "530#0102",
                *frames(HOST, speed, 1700000000.005),
                *frames(GIMBAL, corrupt(angles_latest, 14), 1700000000.006),
                *frames(GIMBAL, angles_latest, 1700000000.007),
            ],
        ),
    ]
    return [stream_vector(name, source, lines) for name, source, lines in cases]


# --- output -------------------------------------------------------------------------------


def dump_one_per_line(vectors: Sequence[Vector]) -> str:
    """A JSON array with one vector per line: valid JSON, readable diffs."""
    body = ",\n".join(json.dumps(v, ensure_ascii=True) for v in vectors)
    return f"[\n{body}\n]\n"


def dump_indented(vectors: Sequence[Vector]) -> str:
    return json.dumps(vectors, indent=1, ensure_ascii=True) + "\n"


def generate() -> dict[str, str]:
    """File name to file text."""
    packets = packet_vectors()
    return {
        "crc.json": dump_one_per_line(crc_vectors()),
        "packets.json": dump_one_per_line(packets),
        "invalid.json": dump_one_per_line(invalid_vectors()),
        "can.json": dump_one_per_line(can_vectors(packets)),
        "streams.json": dump_indented(stream_vectors()),
    }


def main(argv: Sequence[str]) -> int:
    if len(argv) != 2:
        print(f"usage: {argv[0]} OUTDIR", file=sys.stderr)
        return 2
    outdir = Path(argv[1])
    outdir.mkdir(parents=True, exist_ok=True)
    for name, text in generate().items():
        (outdir / name).write_text(text, encoding="ascii")
        print(f"{outdir / name}: {len(json.loads(text))} vectors")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
