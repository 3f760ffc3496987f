"""Generate djir_messages.lua, the per-command field table of the Wireshark dissector, from the
djir Python package: the declaration of every message (``djir.protocol.spec``: CmdSet/CmdID,
names, pushes, replies, and each message's parts in wire order with wire types, scale, units,
enumerations and bit fields), checked against the codec classes themselves.

Nothing in the table is written by hand. Each field's place comes from the declaration
(offsets by walking the parts); then the codec is asked too: each field of a sample message
(the shared vectors' packets) is changed to every value its validation accepts from a probe
list, the message re-encoded, and the bits that move must be the declared bits, and every
probe must decode back from them. A declaration and a codec that disagree, or a layout the
dissector would read wrong, stop the generator. The few fields the declaration leaves to a
hand-written codec (0E/0B's ID list, the TLV lists) are located by the probe alone.

    python tools/wireshark/gen_fields.py            # rewrite tools/wireshark/djir_messages.lua
    python tools/wireshark/gen_fields.py --check    # exit 1 if the committed file differs
"""

from __future__ import annotations

import dataclasses
import json
import sys
import typing
from pathlib import Path
from typing import Any

from djir.errors import DjirError
from djir.protocol import spec
from djir.protocol.commands import _base
from djir.protocol.commands import user_params as up
from djir.protocol.registry import REGISTRY, command_from_fields, reply_from_fields

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
OUT = HERE / "djir_messages.lua"

FLOAT_PROBES = [0.0, 0.1, -0.1, 1.0, 25.6, -25.6, 100.0, 179.0, -180.0, 255.0, 300.0, 1000.0]
INT_PROBES = [0, 1, 2, 3, 7, 100, 254, 255, 256, 4095, 0x7FFF, -1, -100, 65535, 0x01020304, 0xFFFFFFFF]


def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _unit(cls: type, sample: Any, name: str) -> str:
    try:
        dataclasses.replace(sample, **{name: 1e9})
    except DjirError as exc:
        allowed = str(getattr(exc, "allowed", ""))
        for word, unit in (("degrees per second", "deg/s"), ("degrees", "deg"), ("seconds", "s")):
            if allowed.endswith(word):
                return unit
    return ""


def _probe(sample: Any, name: str, values: list[Any]) -> list[tuple[Any, bytes]]:
    base = sample.encode()
    out = []
    for v in values:
        try:
            b = dataclasses.replace(sample, **{name: v}).encode()
        except (DjirError, ValueError, TypeError, OverflowError):
            continue
        if len(b) == len(base):
            out.append((v, b))
    return out


def _locate(base: bytes, probes: list[tuple[Any, bytes]]) -> tuple[int, int, int] | None:
    """(offset, width, mask) of the bits that move, or None when nothing moved."""
    diff = [0] * len(base)
    for _, b in probes:
        for i, (x, y) in enumerate(zip(base, b, strict=True)):
            diff[i] |= x ^ y
    moved = [i for i, d in enumerate(diff) if d]
    if not moved:
        return None
    off, end = moved[0], moved[-1] + 1
    width = {1: 1, 2: 2, 3: 4, 4: 4}[end - off]
    mask = int.from_bytes(bytes(diff[off : off + width]).ljust(width, b"\0"), "little")
    return off, width, mask


def _fit(f: dict[str, Any], moved: int, bits: int | None, probes: list[bytes], wants: list[int], what: str) -> None:
    """Choose mask and shift: the whole field from bit 0 if every probe reads back so, else
    from the lowest moved bit; ``bits`` is the field's width in bits when the type knows it."""
    full = (1 << (8 * f["width"])) - 1
    low = (moved & -moved).bit_length() - 1
    for shift in (0, low):
        width_bits = bits if bits is not None else 8 * f["width"] - shift
        f["mask"], f["shift"] = ((1 << width_bits) - 1) << shift & full, shift
        if moved & ~f["mask"] == 0 and all(_read(b, f) == w for b, w in zip(probes, wants, strict=True)):
            return
    raise SystemExit(f"{what}: no mask reads every probe back")


def _read(data: bytes, f: dict[str, Any]) -> int:
    raw = int.from_bytes(data[f["off"] : f["off"] + f["width"]], "little")
    v = (raw & f["mask"]) >> f["shift"]
    if f["signed"] and v >= 1 << (f["mask"].bit_length() - f["shift"] - 1):
        v -= 1 << (f["mask"].bit_length() - f["shift"])
    return v


def _wire(kind: str, value: Any) -> int:
    if kind == "tenths":
        return _base.round_half_away(value * 10)
    return int(value)


def layout(sample: Any) -> list[dict[str, Any]]:
    """The fields of one codec class, in its to_fields order, with their wire positions."""
    cls = type(sample)
    hints = _hints(cls)
    optional = [f.name for f in dataclasses.fields(cls) if getattr(sample, f.name) is None]
    if optional:  # learn an optional field's place from a sample that carries it
        fields_ = layout(dataclasses.replace(sample, **dict.fromkeys(optional, 1)))
        for f in fields_:
            if f["name"] in optional:
                f["optional"] = True
        return fields_
    base = sample.encode()
    fields: list[dict[str, Any]] = []
    claimed: set[int] = set()
    pending: list[dict[str, Any]] = []
    for dfield in dataclasses.fields(cls):
        name = dfield.name
        hint = hints[name]
        value = getattr(sample, name)
        f: dict[str, Any] = {"name": name}
        origin = typing.get_origin(hint)
        args = typing.get_args(hint)
        if isinstance(hint, type) and issubclass(hint, _base.DjirEnum):
            f["kind"] = "enum"
            f["values"] = {m.value: m.name.lower() for m in hint}
            probes = _probe(sample, name, list(hint))
        elif hint is bool:
            f["kind"] = "bool"
            probes = _probe(sample, name, [not value])
        elif hint is float:
            f["kind"] = "tenths"
            f["unit"] = _unit(cls, sample, name)
            probes = _probe(sample, name, FLOAT_PROBES)
        elif hint is int or (origin in (typing.Union, getattr(__import__("types"), "UnionType", None)) and int in args):
            to = sample.to_fields()[name]
            f["kind"] = "version" if isinstance(to, str) or (to is None and name == "version") else "int"
            probes = _probe(sample, name, INT_PROBES)
        elif name == "ids":
            fields.append({"name": name, "kind": "u8_list", "off": 0})
            continue
        elif name == "params":
            fields.append({"name": name, "kind": "tlv_list", "off": len(base) - sum(2 + len(p.value) for p in value)})
            continue
        else:
            raise SystemExit(f"{cls.__name__}.{name}: no rule for type {hint!r}")
        loc = _locate(base, probes)
        if loc is None:
            f["fixed"] = _wire(f["kind"], value.value if isinstance(value, _base.DjirEnum) else value)
            pending.append(f)
            fields.append(f)
            continue
        f["off"], f["width"], moved = loc
        f["signed"] = any(_wire(f["kind"], v) < 0 for v, _ in probes if not isinstance(v, _base.DjirEnum))
        wants = [int(v) if isinstance(v, (_base.DjirEnum, bool)) else _wire(f["kind"], v) for v, _ in probes]
        bits = hint.max_value().bit_length() if f["kind"] == "enum" else 1 if f["kind"] == "bool" else None
        if bits is not None and bits > 8 * f["width"] and f["off"] + (bits + 7) // 8 <= len(base):
            f["width"] = (bits + 7) // 8  # a uint16 enum whose known values fit one byte
        _fit(f, moved, bits, [b for _, b in probes], wants, f"{cls.__name__}.{name}")
        claimed |= set(range(f["off"], f["off"] + f["width"]))
        fields.append(f)
    for f in pending:  # a field that takes one value only: found by that value
        fixed = f.pop("fixed")
        spots = [i for i, byte in enumerate(base) if i not in claimed and byte == fixed]
        if not spots:
            raise SystemExit(f"{cls.__name__}.{f['name']}: cannot locate its byte")
        f.update(off=spots[0], width=1, mask=0xFF, shift=0, signed=False)
        claimed.add(spots[0])
    for f in fields:
        if f["kind"] == "version" and f.get("width") != 4:
            raise SystemExit(f"{cls.__name__}.{f['name']}: a version is 4 bytes")
    return fields


_UNITS = {"degrees": "deg", "degrees/s": "deg/s", "seconds": "s", "percent": "%"}


def spec_layout(ms: spec.MessageSpec) -> list[dict[str, Any]]:
    """The fields of one declared message with their wire positions (offsets from the parts)."""
    out: list[dict[str, Any]] = []
    off = 0
    for part in ms.parts:
        if isinstance(part, spec.Const):
            off += len(part.value)
        elif isinstance(part, spec.Field):
            size = part.size
            f: dict[str, Any] = {"name": part.name}
            if part.enum is not None:
                f["kind"] = "enum"
                f["values"] = {v: n.lower() for n, v in spec.enum_spec(part.enum).values}
            elif part.fmt == "version":
                f["kind"] = "version"
            elif part.scale == 10:
                f["kind"] = "tenths"
            else:
                f["kind"] = "int"
            if part.unit:
                f["unit"] = _UNITS.get(part.unit, part.unit)
            f.update(off=off, width=size, signed=part.wire == "i16", mask=(1 << (8 * size)) - 1, shift=0)
            if part.default is None:
                f["optional"] = True
            out.append(f)
            off += size
        else:
            for bit in part.bits:
                b: dict[str, Any] = {"name": bit.name}
                if bit.enum is not None:
                    b["kind"] = "enum"
                    b["values"] = {v: n.lower() for n, v in spec.enum_spec(bit.enum).values}
                else:
                    b["kind"] = "bool" if bit.width == 1 else "int"
                b.update(off=off, width=1, signed=False, mask=bit.mask, shift=bit.shift)
                out.append(b)
            off += 1
    return out


_CHECKED = ("kind", "off", "width", "signed", "mask", "shift", "values", "optional")


def reconcile(cls_name: str, declared: list[dict[str, Any]], probed: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The declared fields, each checked against what probing the codec found; fields only
    the codec has (hand-written parts) from the probe. Order: the codec's attributes."""
    by_name = {f["name"]: f for f in declared}
    out = []
    for p in probed:
        d = by_name.pop(p["name"], None)
        if d is None:
            if p["kind"] not in ("u8_list", "tlv_list"):
                raise SystemExit(f"{cls_name}.{p['name']}: in the codec but not in the declaration")
            out.append(p)
            continue
        for key in _CHECKED:
            # a whole-byte enum field: the probe sees only the bits its known values use
            whole_enum = key == "mask" and p["kind"] == "enum" and d["mask"] == (1 << (8 * d["width"])) - 1
            if whole_enum and p["mask"] & ~d["mask"] == 0 and p["shift"] == 0:
                continue
            if d.get(key) != p.get(key):
                raise SystemExit(
                    f"{cls_name}.{p['name']}: the declaration says {key}={d.get(key)!r}, the codec {p.get(key)!r}"
                )
        out.append(d)
    if by_name:
        raise SystemExit(f"{cls_name}: declared but not in the codec: {', '.join(by_name)}")
    return out


def _samples() -> dict[tuple[str, bool], list[Any]]:
    """Codec instances from the shared vectors: (name, is_reply) -> one per class."""
    out: dict[tuple[str, bool], dict[type, Any]] = {}
    for vec in json.loads((REPO / "vectors" / "packets.json").read_text()):
        d = vec["decoded"]
        fields = d["fields"]
        msg = reply_from_fields(d["name"], fields) if d["is_reply"] else command_from_fields(d["name"], fields)
        if isinstance(msg, _base.StatusReply):
            continue  # the status reply (or a failed reply cut short): one entry, below
        out.setdefault((d["name"], d["is_reply"]), {}).setdefault(type(msg), msg)
    return {k: list(v.values()) for k, v in out.items()}


def _variants(samples: list[Any]) -> list[dict[str, Any]]:
    encoded = [s.encode() for s in samples]
    match_off = None
    if len(samples) > 1:  # the first byte where every layout differs picks the layout
        n = min(len(e) for e in encoded)
        match_off = next(i for i in range(n) if len({e[i] for e in encoded}) == len(encoded))
    out = []
    for s, e in sorted(zip(samples, encoded, strict=True), key=lambda se: se[1]):
        name = type(s).__name__
        v: dict[str, Any] = {
            "class": name,
            "len": len(e),
            "fields": reconcile(name, spec_layout(spec.message_spec(name)), layout(s)),
        }
        if any(f["kind"] in ("u8_list", "tlv_list") for f in v["fields"]):
            v["len"] = None
        if type(s).__name__ == "ModuleVersion":
            v["len"] = None  # 4-byte query or 8-byte announcement
        if match_off is not None:
            v["match_off"], v["match"] = match_off, e[match_off]
        out.append(v)
    return out


def build() -> dict[str, Any]:
    samples = _samples()
    messages = []
    for entry in sorted(spec.COMMANDS, key=lambda e: e.key):
        assert entry.key in REGISTRY and REGISTRY[entry.key].name == entry.name, entry
        cmd = samples.get((entry.name, False))
        if cmd is None or {type(c).__name__ for c in cmd} != set(entry.commands):
            raise SystemExit(f"{entry.name}: the vectors do not hold every declared layout {entry.commands}")
        m: dict[str, Any] = {
            "cmd_set": entry.cmd_set,
            "cmd_id": entry.cmd_id,
            "name": entry.name,
            "summary": entry.summary,
            "push": entry.push,
            "answered": bool(entry.replies),
            "command": _variants(cmd),
        }
        rep = samples.get((entry.name, True))
        if rep is not None:
            m["reply"] = _variants(rep)
        messages.append(m)
    status = _base.StatusReply(return_code=_base.ReturnCode.SUCCESS)
    params = []
    for cls, sample in ((up.ParameterTable, up.ParameterTable(1)), (up.FollowFunction, None), (up.MotorFunction, None)):
        inst = sample if sample is not None else cls()
        params.append({"id": cls.ID, "name": cls.NAME, "len": 1, "fields": _param_layout(inst)})
    return {
        "messages": messages,
        "status_reply": {
            "class": "StatusReply",
            "len": 1,
            "fields": reconcile("StatusReply", spec_layout(spec.message_spec("StatusReply")), layout(status)),
        },
        "params": params,
        "cmd_sets": sorted({e.cmd_set for e in spec.COMMANDS}),
    }


class _ParamAsMessage:
    """Lets layout() probe a TLV parameter's one value byte."""

    def __init__(self, param: Any) -> None:
        self.param = param

    def encode(self) -> bytes:
        return bytes(self.param.value)


def _param_layout(param: Any) -> list[dict[str, Any]]:
    cls = type(param)
    fields = []
    for dfield in dataclasses.fields(cls):
        hint = _hints(cls)[dfield.name]
        probes_in: list[Any] = list(hint) if isinstance(hint, type) and issubclass(hint, _base.DjirEnum) else INT_PROBES
        if hint is bool:
            probes_in = [True, False]
        base = bytes(param.value)
        probes = []
        for v in probes_in:
            try:
                b = bytes(dataclasses.replace(param, **{dfield.name: v}).value)
            except (DjirError, ValueError, TypeError):
                continue
            probes.append((v, b))
        loc = _locate(base, probes)
        assert loc is not None, (cls, dfield.name)
        f: dict[str, Any] = {"name": dfield.name, "off": loc[0], "width": loc[1], "signed": False}
        bits = None
        if isinstance(hint, type) and issubclass(hint, _base.DjirEnum):
            f["kind"], f["values"] = "enum", {m.value: m.name.lower() for m in hint}
            bits = hint.max_value().bit_length()
        else:
            f["kind"] = "bool" if hint is bool else "int"
            bits = 1 if hint is bool else None
        _fit(f, loc[2], bits, [b for _, b in probes], [int(v) for v, _ in probes], f"{cls.__name__}.{dfield.name}")
        fields.append(f)
    # "reserved" is every bit of the value byte that no named field holds
    for f in fields:
        if f["name"] == "reserved":
            f["mask"] = 0xFF & ~sum(g["mask"] for g in fields if g is not f)
            f["shift"] = 0
    return fields


def lua(value: Any, indent: int = 0) -> str:
    pad = "  " * (indent + 1)
    if value is None:
        return "nil"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        if not value:
            return "{}"
        if all(not isinstance(v, (dict, list)) for v in value):
            return "{" + ", ".join(lua(v) for v in value) + "}"
        return "{\n" + "".join(f"{pad}{lua(v, indent + 1)},\n" for v in value) + "  " * indent + "}"
    if isinstance(value, dict):
        items = []
        for k, v in value.items():
            if v is None:
                continue
            key = f"[{k}]" if isinstance(k, int) else k
            items.append(f"{key} = {lua(v, indent + 1)}")
        flat = "{" + ", ".join(items) + "}"
        if len(flat) + indent * 2 < 150 and "\n" not in flat:
            return flat
        return "{\n" + "".join(f"{pad}{it},\n" for it in items) + "  " * indent + "}"
    raise TypeError(value)


def render() -> str:
    return (
        "-- djir_messages.lua: the message table of the djir Wireshark dissector (djir.lua).\n"
        "-- GENERATED by tools/wireshark/gen_fields.py from the djir Python package; do not edit.\n"
        "-- Offsets count from the start of the payload (command: after CmdSet/CmdID; reply: the\n"
        "-- body, starting with the return code). value = (LE uint at off, width bytes & mask) >> shift.\n"
        f"return {lua(build())}\n"
    )


def main() -> int:
    text = render()
    if "--check" in sys.argv[1:]:
        if OUT.read_text() != text:
            print(f"{OUT} is out of date: run python tools/wireshark/gen_fields.py", file=sys.stderr)
            return 1
        return 0
    OUT.write_text(text)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
