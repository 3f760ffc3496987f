#!/usr/bin/env python3
"""Turn vectors/*.json into a C header for the C tests (host build step; nothing on the
target parses JSON).

    gen_vectors_header.py VECTORS_DIR OUT.h

Every vector becomes data (crc, packets, can, streams) or code (invalid: one block per
vector that builds the command with the C API and asserts the refusal). A field value the
C API cannot even express (a string where a number goes, a number outside the C type, a
non-bool for a bool) is emitted as a TYPE_REFUSED case with the reason; it is counted and
listed by the test, not silently dropped.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any


def cstr(s: str) -> str:
    out = []
    for ch in s:
        o = ord(ch)
        if ch == "\\":
            out.append("\\\\")
        elif ch == '"':
            out.append('\\"')
        elif ch == "\n":
            out.append("\\n")
        elif ch == "?":
            out.append("\\?")  # no trigraphs
        elif 32 <= o < 127:
            out.append(ch)
        else:
            out.append("".join(f"\\{b:03o}" for b in ch.encode("utf-8")))
    return '"' + "".join(out) + '"'


def dumps(obj: Any) -> str:
    return json.dumps(obj, separators=(",", ":"), ensure_ascii=True)


# <codegen:tables> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
ENUMS: dict[str, dict[str, int]] = {
    "angle_query": {"none": 0, "attitude": 1, "joint": 2},
    "angle_type": {"not_ready": 0, "attitude": 1, "joint": 2},
    "push_action": {"none": 0, "enable": 1, "disable": 2},
    "controller_type": {"unknown": 0, "joystick": 1, "dial": 2},
    "orientation": {
        "none": 0,
        "landscape": 1,
        "landscape_180": 2,
        "portrait_90": 3,
        "portrait_minus_90": 4,
        "toggle": 5,
        "default": 255,
    },
    "follow_mode": {"lock": 0, "yaw_follow": 2, "sport": 3, "unchanged": 254},
    "mode_action": {"none": 0, "recenter": 1, "selfie": 2},
    "auto_tune_type": {"default": 0, "single_attitude": 1},
    "auto_tune_state": {"none": 0, "running": 1, "done": 2, "error": 3},
    "track_action": {"toggle": 3},
    "focus_sub_command": {"set_position": 1, "calibrate": 2, "get_position": 21},
    "focus_calibration": {"none": 0, "auto": 1, "manual": 2, "set_min": 4, "set_max": 5, "stop": 6},
    "focus_result": {"ok": 0, "failed": 1},
    "focus_calibration_state": {"none": 1, "calibrating": 2, "done": 3},
    "camera_command": {
        "shutter": 1,
        "stop_shutter": 2,
        "start_recording": 3,
        "stop_recording": 4,
        "center_focus": 5,
        "end_center_focus": 11,
    },
    "camera_status_query": {"recording_state": 1},
    "recording_state": {"not_recording": 0, "recording": 2},
    "roll_mode": {"three_axis": 0, "two_axis": 1, "roll_360": 2, "roll_360_3d": 3},
}

# command -> (C type, pack function, defaults (C statements), {field: kind})
COMMANDS: dict[str, tuple[str, str, list[str], dict[str, Any]]] = {
    "position_control": (
        "djir_position_control_t",
        "djir_position_control_pack",
        ["m.absolute = true;", "m.time_for_action = 10;"],
        {
            "yaw": ("tenths", -32768, 32767),
            "roll": ("tenths", -32768, 32767),
            "pitch": ("tenths", -32768, 32767),
            "absolute": ("bool",),
            "ignore_yaw": ("bool",),
            "ignore_roll": ("bool",),
            "ignore_pitch": ("bool",),
            "time_for_action": ("tenths", 0, 255),
        },
    ),
    "speed_control": (
        "djir_speed_control_t",
        "djir_speed_control_pack",
        ["m.take_control = true;", "m.ignore_focal_length = true;"],
        {
            "yaw_speed": ("tenths", -32768, 32767),
            "roll_speed": ("tenths", -32768, 32767),
            "pitch_speed": ("tenths", -32768, 32767),
            "take_control": ("bool",),
            "ignore_focal_length": ("bool",),
        },
    ),
    "get_angles": ("djir_get_angles_t", "djir_get_angles_pack", ["m.query = 1;"], {"query": ("enum", "angle_query")}),
    "set_angle_limits": (
        "djir_set_angle_limits_t",
        "djir_set_angle_limits_pack",
        [
            "m.apply = true;",
            "m.pitch_max = 145;",
            "m.pitch_min = 55;",
            "m.yaw_max = 179;",
            "m.yaw_min = 179;",
            "m.roll_max = 30;",
            "m.roll_min = 30;",
        ],
        {
            "apply": ("bool",),
            "pitch_max": ("int", 0, 255),
            "pitch_min": ("int", 0, 255),
            "yaw_max": ("int", 0, 255),
            "yaw_min": ("int", 0, 255),
            "roll_max": ("int", 0, 255),
            "roll_min": ("int", 0, 255),
        },
    ),
    "get_angle_limits": (
        "djir_get_angle_limits_t",
        "djir_get_angle_limits_pack",
        ["m.query = true;"],
        {"query": ("bool",)},
    ),
    "set_motor_stiffness": (
        "djir_set_motor_stiffness_t",
        "djir_set_motor_stiffness_pack",
        ["m.apply = true;"],
        {"apply": ("bool",), "pitch": ("int", 0, 255), "roll": ("int", 0, 255), "yaw": ("int", 0, 255)},
    ),
    "get_motor_stiffness": (
        "djir_get_motor_stiffness_t",
        "djir_get_motor_stiffness_pack",
        ["m.query = true;"],
        {"query": ("bool",)},
    ),
    "set_push": ("djir_set_push_t", "djir_set_push_pack", ["m.action = 1;"], {"action": ("enum", "push_action")}),
    "module_version": (
        "djir_module_version_t",
        "djir_module_version_pack",
        ["m.device_id = 1;"],
        {"device_id": ("int", 0, 4294967295), "version": ("version",)},
    ),
    "set_operating_mode": (
        "djir_set_operating_mode_t",
        "djir_set_operating_mode_pack",
        ["m.operating_mode = 254;"],
        {"operating_mode": ("int", 0, 255), "orientation": ("enum", "orientation")},
    ),
    "recenter_selfie_follow": (
        "djir_recenter_selfie_follow_t",
        "djir_recenter_selfie_follow_pack",
        ["m.mode = 254;", "m.action = 1;"],
        {"mode": ("enum", "follow_mode"), "action": ("enum", "mode_action")},
    ),
    "auto_tune": (
        "djir_auto_tune_t",
        "djir_auto_tune_pack",
        ["m.start = true;"],
        {"start": ("bool",), "tune_type": ("enum", "auto_tune_type")},
    ),
    "active_track": (
        "djir_active_track_t",
        "djir_active_track_pack",
        ["m.action = 3;"],
        {"action": ("enum", "track_action")},
    ),
    "camera_control": (
        "djir_camera_control_t",
        "djir_camera_control_pack",
        ["m.command = 1;"],
        {"command": ("enum16", "camera_command")},
    ),
    "camera_status": (
        "djir_get_camera_status_t",
        "djir_get_camera_status_pack",
        ["m.query = 1;"],
        {"query": ("enum", "camera_status_query")},
    ),
}
VARIANTS = {
    ("external_control", "joystick"): (
        "djir_joystick_control_t",
        "djir_joystick_control_pack",
        [],
        {
            "pitch_speed": ("int", -32768, 32767),
            "roll_speed": ("int", -32768, 32767),
            "yaw_speed": ("int", -32768, 32767),
        },
    ),
    ("external_control", "dial"): (
        "djir_dial_control_t",
        "djir_dial_control_pack",
        [],
        {"dial_speed": ("int", -32768, 32767)},
    ),
    ("focus_motor", "calibrate"): (
        "djir_focus_calibrate_t",
        "djir_focus_calibrate_pack",
        ["m.operation = 1;"],
        {"operation": ("enum", "focus_calibration")},
    ),
    ("focus_motor", "set_position"): (
        "djir_focus_set_position_t",
        "djir_focus_set_position_pack",
        [],
        {"position": ("int", 0, 65535)},
    ),
}
# </codegen:tables>


class TypeRefused(Exception):
    pass


def py_round_tenths(value: Any) -> int:
    # Python's round(value * 10): ties to even; the C helper does the same.
    return round(value * 10)


def assign(field: str, kind: tuple[Any, ...], value: Any) -> list[str]:
    """C statements setting m.<field> from a JSON value, or TypeRefused."""
    k = kind[0]
    if k == "bool":
        if not isinstance(value, bool):
            raise TypeRefused(f"{field}={value!r}: a C bool holds only true/false")
        return [f"m.{field} = {'true' if value else 'false'};"]
    if k == "tenths":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeRefused(f"{field}={value!r}: the C field is an integer count of tenths")
        lo, hi = kind[1], kind[2]
        # Real units go through the documented helper; it must refuse what does not fit.
        return [
            f"rc = djir_to_tenths({value!r}, {lo}, {hi}, &t);",
            f'if (rc != DJIR_OK) {{ HELPER_REFUSED("djir_to_tenths({field})"); }}',
            f"m.{field} = ({'uint8_t' if lo == 0 else 'int16_t'})t;",
        ]
    if k == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise TypeRefused(f"{field}={value!r}: the C field is an integer")
        if not kind[1] <= value <= kind[2]:
            raise TypeRefused(f"{field}={value!r}: outside the C type's range {kind[1]}..{kind[2]}")
        return [f"m.{field} = {value};"]
    if k in ("enum", "enum16"):
        names = ENUMS[kind[1]]
        if isinstance(value, str):
            if value not in names:
                raise TypeRefused(f"{field}={value!r}: no such DJIR_* constant")
            value = names[value]
        if (
            isinstance(value, bool)
            or not isinstance(value, int)
            or not 0 <= value <= (0xFFFF if k == "enum16" else 0xFF)
        ):
            raise TypeRefused(f"{field}={value!r}: outside the C type")
        return [f"m.{field} = {value};"]
    if k == "version":
        if isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= 0xFFFFFFFF:
            return ["m.has_version = true;", f"m.version = {value}u;"]
        raise TypeRefused(f"{field}={value!r}: the C field is a uint32 (0xAABBCCDD)")
    raise AssertionError(k)


def tlv_statements(params: Any) -> list[str]:
    if not isinstance(params, list):
        raise TypeRefused("params: not a list")
    out = ["tlv_len = 0;"]
    for p in params:
        pid = p.get("id")
        if pid == 0 and "table" in p:
            t = p["table"]
            if isinstance(t, bool) or not isinstance(t, int) or not 0 <= t <= 255:
                raise TypeRefused(f"table={t!r}: outside uint8")
            out.append(f"rc = djir_tlv_append_parameter_table(tlv, sizeof(tlv), &tlv_len, {t}, &bad);")
        elif pid == 0x22 and "roll_mode" in p:
            rm = p["roll_mode"]
            rm = ENUMS["roll_mode"].get(rm, rm) if isinstance(rm, str) else rm
            if not isinstance(rm, int):
                raise TypeRefused(f"roll_mode={p['roll_mode']!r}: no such constant")
            out.append(
                f"rc = djir_tlv_append_follow_function(tlv, sizeof(tlv), &tlv_len, {rm}, {p.get('reserved', 0)}, &bad);"
            )
        elif pid == 0x23 and "motor_off" in p:
            mo = "true" if p["motor_off"] else "false"
            out.append(
                f"rc = djir_tlv_append_motor_function(tlv, sizeof(tlv), &tlv_len, {mo}, {p.get('reserved', 0)}, &bad);"
            )
        else:
            raw = bytes.fromhex(p.get("raw", ""))
            if len(raw) > 255:
                raise TypeRefused(f"value: {len(raw)} bytes, a TLV LENGTH is one byte (djir_tlv_append takes uint8_t)")
            arr = ", ".join(str(b) for b in raw) or "0"
            append = f"rc = djir_tlv_append(tlv, sizeof(tlv), &tlv_len, {pid}, v, {len(raw)});"
            out.append(f"{{ static const uint8_t v[] = {{{arr}}}; {append} }}")
        out.append("if (rc == DJIR_E_RANGE) { PACK_REFUSED_AT(bad); }")
        out.append("CHECK(rc == DJIR_OK);")
    return out


def invalid_case(v: dict[str, Any]) -> str:
    name, fields, want = v["command"], v["fields"], v["field"]
    head = f"    BEGIN_CASE({cstr(v['name'])}, {cstr(want)});\n"
    try:
        if name == "get_user_params":
            ids = fields.get("ids", [0])
            if not isinstance(ids, list) or any(
                isinstance(i, bool) or not isinstance(i, int) or not 0 <= i <= 255 for i in ids
            ):
                raise TypeRefused(f"ids={ids!r}: the C field is a uint8_t array")
            arr = ", ".join(str(i) for i in ids) or "0"
            body = [
                f"{{ static const uint8_t ids[] = {{{arr}}};",
                "djir_get_user_params_t m; m.ids = ids; m.count = 1;",
                "PACK_OK(djir_get_user_params_pack);",
                f"m.count = {len(ids)};",
                "PACK_EXPECT_REFUSED(djir_get_user_params_pack); }",
            ]
        elif name == "set_user_params":
            stmts = tlv_statements(fields.get("params", []))
            body = [
                "{ static const uint8_t def[] = {0, 1, 0};",
                "djir_set_user_params_t m; m.params = def; m.len = sizeof(def);",
                "PACK_OK(djir_set_user_params_pack);",
                *stmts,
                "m.params = tlv; m.len = tlv_len;",
                "PACK_EXPECT_REFUSED(djir_set_user_params_pack); }",
            ]
        else:
            if name in ("external_control", "focus_motor"):
                key = "device_type" if name == "external_control" else "sub_command"
                sel = fields.get(key)
                spec = VARIANTS.get((name, sel))
                if spec is None:
                    raise TypeRefused(f"{key}={sel!r}: there is no pack function for it")
                fields = {k: val for k, val in fields.items() if k != key}
            else:
                spec = COMMANDS[name]
            ctype, fn, defaults, kinds = spec
            body = [f"{{ {ctype} m; memset(&m, 0, sizeof(m));", *defaults, f"PACK_OK({fn});"]
            for f, val in fields.items():
                body += assign(f, kinds[f], val)
            body.append(f"PACK_EXPECT_REFUSED({fn}); }}")
    except TypeRefused as exc:
        return head + f"    TYPE_REFUSED({cstr(str(exc))});\n    END_CASE();\n"
    return head + "".join(f"        {s}\n" for s in body) + "    END_CASE();\n"


def main() -> int:
    src, out = Path(sys.argv[1]), Path(sys.argv[2])
    crc = json.loads((src / "crc.json").read_text())
    packets = json.loads((src / "packets.json").read_text())
    invalid = json.loads((src / "invalid.json").read_text())
    can = json.loads((src / "can.json").read_text())
    streams = json.loads((src / "streams.json").read_text())
    w = [
        "/* Generated from the vectors/ JSON files by tools/gen_vectors_header.py. Do not edit. */",
        "#ifndef DJIR_VECTORS_DATA_H",
        "#define DJIR_VECTORS_DATA_H",
        "",
    ]
    w.append("static const vec_crc_t vec_crc[] = {")
    for v in crc:
        w.append(f"    {{{cstr(v['name'])}, {cstr(v['data'])}, {v['crc16']}u, {v['crc32']}uL}},")
    w.append("};")
    w.append("static const vec_packet_t vec_packets[] = {")
    for v in packets:
        req = cstr(v["request"]) if "request" in v else "NULL"
        w.append(f"    {{{cstr(v['name'])}, {cstr(v['hex'])}, {req}, {cstr(dumps(v['decoded']))}}},")
    w.append("};")
    w.append("static const vec_can_t vec_can[] = {")
    for v in can:
        w.append(f"    {{{cstr(v['name'])}, {v['can_id']}u, {cstr(v['packet'])}, {cstr(','.join(v['frames']))}}},")
    w.append("};")
    w.append("static const vec_stream_t vec_streams[] = {")
    for v in streams:
        lines = [dumps(o) for o in v["output"]] + [dumps({"stats": v["stats"]})]
        inp = "".join(line + "\n" for line in v["input"])
        w.append(f"    {{{cstr(v['name'])}, {cstr(inp)}, {cstr(''.join(s + chr(10) for s in lines))}}},")
    w.append("};")
    w.append("")
    w.append("static void run_invalid_vectors(void)\n{")
    w.append(
        "    int rc = 0;\n    int32_t t = 0;\n    const char *bad = NULL;\n"
        "    uint8_t tlv[1024];\n    size_t tlv_len = 0;\n"
        "    (void)rc; (void)t; (void)bad; (void)tlv; (void)tlv_len;"
    )
    for v in invalid:
        w.append(invalid_case(v))
    w.append("}")
    w.append("")
    w.append("#endif")
    out.write_text("\n".join(w) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
