"""``djir frame``: offline packets from real-unit options, checked against the document's
known answer and round-tripped through ``djir decode``."""

from __future__ import annotations

import json
from typing import Any

from click.testing import CliRunner

from djir.cli.main import cli
from djir.protocol import REGISTRY, decode_packet

KNOWN = "aa 1a 00 03 00 00 00 00 22 11 a2 42 0e 00 20 00 30 00 40 00 01 14 7b 40 97 be"


def test_known_answer_hex_can_and_json(djir: Any) -> None:
    args = ["frame", "position_control", "--yaw", "3.2", "--roll", "4.8", "--pitch", "6.4"]
    args += ["--time-for-action", "2", "--seq", "0x1122"]
    r = djir(*args)
    assert r.code == 0, r.err
    assert r.out.strip() == KNOWN
    r = djir(*args, "--can")
    assert r.out.splitlines() == ["223#AA1A000300000000", "223#2211A2420E002000", "223#3000400001147B40", "223#97BE"]
    r = djir("--json", *args)
    obj = r.json()
    assert obj["hex"] == KNOWN.replace(" ", "")
    assert obj["can_id"] == 0x223 and obj["seq"] == 0x1122 and obj["name"] == "position_control"
    assert obj["fields"]["yaw"] == 3.2 and obj["fields"]["time_for_action"] == 2.0


def test_frames_decode_back_through_djir_decode(djir: Any) -> None:
    frames = djir("frame", "get-angles", "--reply", "--data-type", "joint", "--yaw", "-12.5", "--seq", "7", "--can")
    assert frames.code == 0, frames.err
    assert all(line.startswith("222#") for line in frames.out.splitlines())
    decoded = djir("decode", "-", input=frames.out).json_lines()
    assert len(decoded) == 1
    assert decoded[0]["name"] == "get_angles" and decoded[0]["layout"] == "latest" and decoded[0]["seq"] == 7
    fields = {"return_code": "success", "data_type": "joint", "yaw": -12.5, "roll": 0.0, "pitch": 0.0}
    assert decoded[0]["fields"] == fields


def test_every_registry_command_frames_and_decodes() -> None:
    """In-process for speed: every command (and every reply, both layouts) of the registry."""
    runner = CliRunner()
    for spec in REGISTRY.values():
        extra = ["--param", "0x00=01"] if spec.name == "set_user_params" else []
        r = runner.invoke(cli, ["--json", "frame", spec.name, "--seq", "42", *extra])
        assert r.exit_code == 0, (spec.name, r.output)
        obj = json.loads(r.output)
        pkt = decode_packet(bytes.fromhex(obj["hex"]))
        assert pkt.seq == 42 and pkt.data[:2] == bytes([spec.cmd_set, spec.cmd_id])
        assert obj["can_id"] == (0x222 if spec.is_push else 0x223)
        if spec.decode_reply_body is None:
            r = runner.invoke(cli, ["frame", spec.name, "--reply"])
            assert r.exit_code == 2 and "never answered" in r.output
            continue
        for layout in ([], ["--legacy"]):
            r = runner.invoke(cli, ["--json", "frame", spec.name, "--reply", *layout])
            assert r.exit_code == 0, (spec.name, layout, r.output)
            obj = json.loads(r.output)
            assert obj["is_reply"] and obj["layout"] == ("legacy" if layout else "latest")
            assert obj["fields"]["return_code"] == "success"


def test_multi_layout_commands_pick_the_layout_from_the_options() -> None:
    runner = CliRunner()
    r = runner.invoke(cli, ["--json", "frame", "focus_motor", "--position", "4095"])
    assert json.loads(r.output)["fields"] == {"sub_command": "set_position", "position": 4095}
    r = runner.invoke(cli, ["--json", "frame", "external_control", "--dial-speed", "-2048"])
    assert json.loads(r.output)["fields"] == {"device_type": "dial", "dial_speed": -2048}
    r = runner.invoke(cli, ["--json", "frame", "set_user_params", "--param", "0x22=10", "--param", "0x14=0102"])
    params = json.loads(r.output)["fields"]["params"]
    assert params[0]["roll_mode"] == "roll_360" and params[1] == {"id": 20, "name": None, "raw": "0102"}
    version = '{"device_id": 1, "version": "01.02.03.04"}'
    r = runner.invoke(cli, ["--json", "frame", "module_version", "--fields", version])
    assert json.loads(r.output)["fields"] == {"device_id": 1, "version": "01.02.03.04"}


def test_frame_errors_exit_2_naming_option_and_range(djir: Any) -> None:
    r = djir("frame", "position_control", "--yaw", "180.1")
    assert r.code == 2 and r.out == ""
    assert "--yaw" in r.err and "-180.0..180.0 degrees" in r.err
    runner = CliRunner()
    cases = [
        (["frame", "speed_control", "--yaw-speed", "400"], "--yaw-speed", "-360.0..360.0"),
        (["frame", "set_motor_stiffness", "--pitch", "101"], "--pitch", "0..100"),
        (["frame", "focus_motor", "--position", "4096"], "--position", "0..4095"),
        (["frame", "get_user_params", "--id", "256"], "--id", "0..255"),
        (["frame", "position_control", "--legacy"], "--legacy", "--reply"),
        (["frame", "position_control", "--seq", "70000"], "--seq", "0..65535"),
        (["frame", "focus_motor", "--position", "1", "--operation", "auto"], "--position", "does not apply"),
        (["frame", "get_angles", "--position", "1"], "--position", "No such option"),
        (["frame", "camera_control", "--command", "zoom"], "--command", "shutter"),
    ]
    for args, option, allowed in cases:
        res = runner.invoke(cli, args)
        assert res.exit_code == 2, (args, res.output)
        assert option in res.output and allowed in res.output, (args, res.output)
