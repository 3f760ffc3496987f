"""The C, table and documentation outputs of ``codegen.py`` (see its docstring).

Each function returns the text of one generated region (between ``<codegen:NAME>`` markers
in a file that is otherwise hand-written) or of one whole generated file.
"""

from __future__ import annotations

import re
from types import ModuleType
from typing import Any

S: Any = None  # the declaration module, set by codegen.py


def init(spec: ModuleType) -> None:
    global S
    S = spec


# --- naming ---------------------------------------------------------------------------------


def snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


_C_TYPES = {"u8": "uint8_t", "i16": "int16_t", "u16": "uint16_t", "u32": "uint32_t"}

#: Messages whose C form is not a plain struct of their fields (hand-written in C).
_C_IRREGULAR = {"ModuleVersion", "GetUserParams", "SetUserParams", "UserParamsReply", "FocusGetPosition"}


def c_struct(m: Any) -> bool:
    return m.cls not in _C_IRREGULAR


def c_pack(m: Any) -> bool:
    """Whether djir_<c>_pack is generated."""
    return (m.special is None or m.cls == "StatusReply") and m.cls != "FocusGetPosition"


def c_unpack(m: Any) -> bool:
    """Whether djir_<c>_unpack is generated: the sole codec of its CmdID (multi-layout ones
    are unpacked by the hand-written union unpack functions)."""
    if not c_pack(m):
        return False
    if m.cls == "StatusReply":
        return True
    for e in S.COMMANDS:
        if m.cls in e.commands:
            return len(e.commands) == 1
        if m.cls in e.replies:
            return len(e.replies) == 1
    return False


def c_fields(m: Any) -> list[Any]:
    return [f for f in m.fields if not (isinstance(f, S.Field) and f.const is not None)]


def c_type(f: Any) -> str:
    if isinstance(f, S.Bit):
        return "bool" if f.width == 1 and f.enum is None else "uint8_t"
    return _C_TYPES[f.wire]


def member_macro(enum: str, value: int) -> str:
    e = S.enum_spec(enum)
    for n, v in e.values:
        if v == value:
            return f"{e.c_prefix}{n}"
    raise KeyError((enum, value))


def lit(v: int) -> str:
    return f"0x{v:02X}u" if v > 9 else f"{v}u"


def entry_command_member(e: Any) -> str:
    return S.message_spec(e.commands[0]).c if len(e.commands) == 1 else e.name


def entry_reply_member(e: Any) -> str | None:
    if not e.replies:
        return None
    if len(e.replies) == 1:
        return str(S.message_spec(e.replies[0]).c)
    return str(e.c_reply)


def union_members() -> list[tuple[str, str]]:
    """(member, C type) of djir_message_t.u in order: commands, then replies."""
    out: list[tuple[str, str]] = []
    for e in S.COMMANDS:
        mem = entry_command_member(e)
        out.append((mem, f"djir_{mem}_t"))
    replies: list[str] = ["status_reply"]
    for e in S.COMMANDS:
        r = entry_reply_member(e)
        if r is not None and r not in replies:
            replies.append(r)
    out += [(r, f"djir_{r}_t") for r in replies]
    return out


def member_spec(member: str) -> Any:
    for m in S.MESSAGES:
        if m.c == member:
            return m
    return None


# --- djir_commands.h ------------------------------------------------------------------------


def gen_h_macros() -> str:
    L = ["/* --- CmdIDs ---------------------------------------------------------------------------- */"]
    last_set = None
    for e in S.COMMANDS:
        if e.cmd_set != last_set and last_set is not None:
            L.append(f"/* CmdSet 0x{e.cmd_set:02X} */")
        last_set = e.cmd_set
        L.append(f"#define DJIR_CMD_{e.c} 0x{e.cmd_id:02X}u")
    L += ["", "/* --- enumerations (lower-case JSON names in the comments) ----------------------------- */"]
    for en in S.ENUMS:
        users = sorted({f"{m.name}.{f.name}" for m in S.MESSAGES for f in m.fields if f.enum == en.name})
        where = f" ({', '.join(users[:3])}{', ...' if len(users) > 3 else ''})" if users else ""
        L.append(f"/* {en.name}{where} */")
        width = 4 if en.max_value > 0xFF else 2
        for n, v in en.values:
            L.append(f"#define {en.c_prefix}{n} 0x{v:0{width}X}u /* {n.lower()} */")
    return "\n".join(L)


def _field_doc(m: Any, f: Any) -> str:
    if isinstance(f, S.Bit):
        if f.enum is not None:
            return f"bits {f.shift + f.width - 1}..{f.shift}: {S.enum_spec(f.enum).c_prefix}*"
        return f"bit{f.shift}" + (f": {f.doc}" if f.doc else "")
    if f.enum is not None:
        e = S.enum_spec(f.enum)
        return f"{e.c_prefix}*" + (" (unknown values kept)" if m.allow_unknown and f.name != "return_code" else "")
    lo, hi = f.range
    unit = {"degrees": "tenths of a degree", "degrees/s": "tenths of a degree/s", "seconds": "tenths of a second"}
    what = unit.get(f.unit, f.unit) if f.scale != 1 else f.unit
    rng = "" if (lo, hi) == f.range and f.lo is None and f.hi is None else f"{lo}..{hi}"
    parts = [p for p in (what, rng) if p]
    if f.fmt == "version":
        parts.append("0xAABBCCDD = AA.BB.CC.DD")
    return ", ".join(parts)


def _wire_line(m: Any) -> str:
    items = []
    for p in m.parts:
        if isinstance(p, S.Const):
            items.append(" ".join(f"{b:02X}" for b in p.value))
        elif isinstance(p, S.Bits):
            items.append(p.name)
        elif p.const is not None:
            items.append(f"{p.const:02X}")
        else:
            items.append(f"{p.name} ({p.wire}{' LE' if p.size > 1 else ''})")
    return " | ".join(items)


def gen_h_structs() -> str:
    L: list[str] = []
    for m in S.MESSAGES:
        if not c_struct(m):
            continue
        t = f"djir_{m.c}_t"
        n = m.wire_len
        kind = {"command": "command", "reply": "reply body", "push": "push, gimbal to host"}[m.kind]
        where = f"{m.cmd_set:02X}/{m.cmd_id:02X}" if m.cmd_set else "any"
        L.append(f"/* --- {m.c} " + "-" * max(3, 84 - len(m.c)) + " */")
        if n is not None:
            L.append(f"#define DJIR_{m.c.upper()}_LEN {n}u")
        first = m.doc.split("\n")[0].rstrip(".")
        L.append(f"/** {where} {kind}: {first}. Wire: {_wire_line(m)}. */")
        L.append(f"typedef struct djir_{m.c} {{")
        for f in c_fields(m):
            doc = _field_doc(m, f)
            L.append(f"    {c_type(f)} {f.name};" + (f" /**< {doc} */" if doc else ""))
        L.append(f"}} {t};")
        arg = "payload" if m.kind != "reply" else "body"
        if c_pack(m) or m.cls in ("RecenterSelfieFollow", "CameraControl"):
            L.append(f"int djir_{m.c}_pack(const {t} *m, uint8_t *out, size_t cap, const char **bad_field);")
        if c_unpack(m) or m.cls in ("RecenterSelfieFollow", "CameraControl"):
            L.append(f"int djir_{m.c}_unpack(const uint8_t *{arg}, size_t len, {t} *out);")
        L.append("")
    return "\n".join(L).rstrip()


# --- djir_commands.c ------------------------------------------------------------------------


def _runs(values: list[int]) -> list[tuple[int, int]]:
    out: list[tuple[int, int]] = []
    for v in sorted(values):
        if out and v == out[-1][1] + 1:
            out[-1] = (out[-1][0], v)
        else:
            out.append((v, v))
    return out


def ok_expr(enum: str, var: str = "v") -> str:
    terms = []
    for a, b in _runs([v for _, v in S.enum_spec(enum).values]):
        if a == b:
            terms.append(f"{var} == {lit(a)}")
        elif a == 0:
            terms.append(f"{var} <= {lit(b)}")
        else:
            terms.append(f"({var} >= {lit(a)} && {var} <= {lit(b)})")
    return " || ".join(terms)


def checked_enums() -> list[str]:
    """Enums with an ``_ok`` function: those a command carries (hand code uses some too)."""
    out: list[str] = []
    for m in S.MESSAGES:
        if m.allow_unknown:
            continue
        for f in m.fields:
            if f.enum is not None and not (isinstance(f, S.Field) and f.const is not None) and f.enum not in out:
                out.append(f.enum)
    return out


def _offsets(m: Any) -> list[tuple[int, Any]]:
    out, o = [], 0
    for p in m.parts:
        out.append((o, p))
        o += p.size if isinstance(p, S.Field) else len(p.value) if isinstance(p, S.Const) else 1
    return out


def _range_cond_ok(f: Any, expr: str, m: Any) -> str | None:
    """C condition that holds when field value ``expr`` is valid (None: always valid)."""
    if f.enum is not None:
        if m.allow_unknown:
            return None
        return f"{snake(f.enum)}_ok({expr})"
    lo, hi = f.range
    _, _, wlo, whi = S.WIRE_TYPES[f.wire]
    if (lo, hi) == (wlo, whi):
        return None
    if lo == hi:
        return f"{expr} == {lit(lo)}"
    if f.wire in ("i16",):
        return f"in_range({expr}, {lo}, {hi})"
    if lo == 0:
        return f"{expr} <= {lit(hi)}"
    return f"({expr} >= {lit(lo)} && {expr} <= {lit(hi)})"


def _bits_value(p: Any) -> str:
    terms = []
    for b in p.bits:
        if b.width == 1 and b.enum is None:
            terms.append(f"(m->{b.name} ? {lit(1 << b.shift)} : 0u)")
        else:
            terms.append(f"((unsigned)m->{b.name} << {b.shift})" if b.shift else f"(unsigned)m->{b.name}")
    return f"(uint8_t)({' | '.join(terms)})" if len(terms) > 1 else f"(uint8_t){terms[0]}"


def _pack_fn(m: Any) -> list[str]:
    t = f"djir_{m.c}_t"
    checks: list[str] = []
    for p in m.parts:
        if isinstance(p, S.Field) and p.const is None and not p.c_fixed:
            c = _range_cond_ok(p, f"m->{p.name}", m)
            if c is not None:
                checks.append(f'CHECK({c}, "{p.name}");')
        elif isinstance(p, S.Bits):
            for b in p.bits:
                if b.enum is not None and not m.allow_unknown:
                    checks.append(f'CHECK({snake(b.enum)}_ok(m->{b.name}), "{b.name}");')
    L = [f"int djir_{m.c}_pack(const {t} *m, uint8_t *out, size_t cap, const char **bad_field)", "{"]
    if checks:
        L.append("    ARGS();")
        L += [f"    {c}" for c in checks]
    else:
        L.append("    (void)bad_field;")
    L.append(f"    ROOM(DJIR_{m.c.upper()}_LEN);")
    for o, p in _offsets(m):
        at = "out" if o == 0 else f"out + {o}"
        if isinstance(p, S.Const):
            for k, byte in enumerate(p.value):
                L.append(f"    out[{o + k}] = {lit(byte)};")
        elif isinstance(p, S.Bits):
            L.append(f"    out[{o}] = {_bits_value(p)};")
        elif p.const is not None or p.c_fixed:
            value = p.const if p.const is not None else _default_value(p)
            L.append(f"    out[{o}] = {member_macro(p.enum, value)};")
        elif p.wire == "u8":
            L.append(f"    out[{o}] = m->{p.name};")
        elif p.wire in ("i16", "u16"):
            L.append(f"    put16({at}, m->{p.name});")
        else:
            L.append(f"    put32({at}, m->{p.name});")
    L += [f"    return (int)DJIR_{m.c.upper()}_LEN;", "}"]
    return L


def _default_value(f: Any) -> int:
    for n, v in S.enum_spec(f.enum).values:
        if n == f.default:
            return int(v)
    raise KeyError(f.default)


def _get(p: Any, o: int) -> str:
    at = "p" if o == 0 else f"p + {o}"
    return {"u8": f"p[{o}]", "i16": f"get_i16({at})", "u16": f"get_u16({at})", "u32": f"get_u32({at})"}[p.wire]


def _negate(c: str) -> str:
    if re.fullmatch(r"\S+ <= \S+", c):
        return c.replace(" <= ", " > ")
    if re.fullmatch(r"\S+ == \S+", c):
        return c.replace(" == ", " != ")
    if re.fullmatch(r"\w+\([^()]*(\([^()]*\))?[^()]*\)", c):
        return "!" + c
    return f"!({c})"


def _unpack_fn(m: Any) -> list[str]:
    t = f"djir_{m.c}_t"
    bad: list[str] = []
    sets: list[str] = []
    for o, p in _offsets(m):
        if isinstance(p, S.Const):
            bad += [f"p[{o + k}] != {lit(b)}" for k, b in enumerate(p.value)]
        elif isinstance(p, S.Bits):
            if p.reserved == "zero" and p.reserved_mask:
                bad.append(f"(p[{o}] & {lit(p.reserved_mask)}) != 0u")
            for b in p.bits:
                if b.width == 1 and b.enum is None:
                    sets.append(f"out->{b.name} = (p[{o}] & {lit(b.mask)}) != 0u;")
                else:
                    raw = f"p[{o}] >> {b.shift}"
                    if b.shift + b.width != 8:
                        raw = f"({raw}) & {lit((1 << b.width) - 1)}"
                    if b.enum is not None and not m.allow_unknown:
                        bad.append(f"!{snake(b.enum)}_ok((unsigned)({raw}))")
                    sets.append(f"out->{b.name} = (uint8_t)({raw});")
        else:
            expr = _get(p, o)
            if p.const is not None:
                bad.append(f"p[{o}] != {member_macro(p.enum, p.const)}")
                continue
            c = _range_cond_ok(p, expr, m)
            if c is not None:
                bad.append(_negate(c))
            sets.append(f"out->{p.name} = {expr};")
    arg = "p"
    L = [f"int djir_{m.c}_unpack(const uint8_t *{arg}, size_t len, {t} *out)", "{", "    UNPACK_ARGS();"]
    L += [f"    if (len != DJIR_{m.c.upper()}_LEN) {{", "        return DJIR_E_LENGTH;", "    }"]
    if bad:
        L += [f"    if ({' || '.join(bad)}) {{", "        return DJIR_E_VALUE;", "    }"]
    L += [f"    {s}" for s in sets]
    L += ["    return DJIR_OK;", "}"]
    return L


def gen_c_codecs() -> str:
    L: list[str] = []
    for en in checked_enums():
        L += [f"static int {snake(en)}_ok(unsigned v)", "{", f"    return {ok_expr(en)};", "}", ""]
    for m in S.MESSAGES:
        if not c_pack(m):
            continue
        L.append(f"/* {m.c} */")
        L += _pack_fn(m)
        L.append("")
        if c_unpack(m):
            L += _unpack_fn(m)
            L.append("")
    return "\n".join(L).rstrip()


# --- djir_message.h / djir_message.c --------------------------------------------------------


def gen_msg_enum() -> str:
    members = union_members()
    n_cmd = len(S.COMMANDS)
    L = ["    DJIR_MSG_NONE = 0,", "    /* commands and pushes */"]
    for i, (mem, _) in enumerate(members):
        if i == n_cmd:
            L.append("    /* replies */")
        L.append(f"    DJIR_MSG_{mem.upper()}" + ("," if i < len(members) - 1 else ""))
    return "\n".join(L)


def gen_msg_union() -> str:
    return "\n".join(f"        {t} {mem};" for mem, t in union_members())


def gen_registry_tables() -> str:
    L: list[str] = []
    for cs, name in ((0x0E, "gimbal_entries"), (0x0D, "camera_entries")):
        L.append(f"static const djir_registry_entry_t {name}[] = {{")
        for e in S.COMMANDS:
            if e.cmd_set != cs:
                continue
            flags = "P" if e.push else ("R" if e.replies else "0")
            L.append(f'    {{0x{e.cmd_set:02X}, 0x{e.cmd_id:02X}, {flags}, "{e.name}"}},')
        L += ["};", ""]
    return "\n".join(L).rstrip()


def gen_decode_switches() -> str:
    L = [
        "/* (CmdSet << 8 | CmdID) of a command to its unpack function and union member. */",
        "static int decode_command_switch(unsigned key, const uint8_t *p, size_t len, djir_message_t *msg)",
        "{",
        "    switch (key) {",
    ]
    for e in S.COMMANDS:
        mem = entry_command_member(e)
        L += [
            f"    case 0x{e.cmd_set:02X}{e.cmd_id:02X}u:",
            f"        msg->type = DJIR_MSG_{mem.upper()};",
            f"        return djir_{mem}_unpack(p, len, &msg->u.{mem});",
        ]
    L += ["    default: return DJIR_E_UNKNOWN;", "    }", "}", ""]
    L += [
        "/* A reply body to its unpack function and union member (registered commands only). */",
        "static int decode_reply_switch(unsigned key, const uint8_t *p, size_t len, djir_message_t *msg)",
        "{",
        "    switch (key) {",
    ]
    for e in S.COMMANDS:
        mem = entry_reply_member(e)
        if mem is None or mem == "status_reply":
            continue
        L += [
            f"    case 0x{e.cmd_set:02X}{e.cmd_id:02X}u:",
            f"        msg->type = DJIR_MSG_{mem.upper()};",
            f"        return djir_{mem}_unpack(p, len, &msg->u.{mem});",
        ]
    L += [
        "    default:",
        "        msg->type = DJIR_MSG_STATUS_REPLY;",
        "        return djir_status_reply_unpack(p, len, &msg->u.status_reply);",
        "    }",
        "}",
    ]
    return "\n".join(L)


# --- decode renderer, msg_pack, fuzz ids ------------------------------------------------------


def e_table(enum: str) -> str:
    return "E_" + snake(enum).upper()


def gen_name_tables() -> str:
    L: list[str] = []
    for en in S.ENUMS:
        items = ", ".join(f'{{0x{v:02X}, "{n.lower()}"}}' for n, v in en.values)
        L.append(f"static const enum_name_t {e_table(en.name)}[] = {{{items}, {{0, NULL}}}};")
    return "\n".join(L)


def _render_field(f: Any) -> str:
    x = f"x->{f.name}"
    if f.enum is not None:
        return f'f_enum(d, "{f.name}", {e_table(f.enum)}, {x});'
    if isinstance(f, S.Bit):
        return f'f_bool(d, "{f.name}", {x});' if f.width == 1 else f'f_int(d, "{f.name}", {x});'
    if f.fmt == "version":
        return f'f_version(d, "{f.name}", {x});'
    if f.scale != 1:
        return f'f_tenths(d, "{f.name}", {x});'
    if f.wire == "u32":
        return f'f_int(d, "{f.name}", (long){x});'
    return f'f_int(d, "{f.name}", {x});'


def gen_render_cases() -> str:
    L: list[str] = []
    for mem, t in union_members():
        m = member_spec(mem)
        if m is None or not c_struct(m):
            continue
        L += [f"    case DJIR_MSG_{mem.upper()}: {{", f"        const {t} *x = &m->u.{mem};"]
        L += [f"        {_render_field(f)}" for f in c_fields(m)]
        L += ["        break;", "    }"]
    return "\n".join(L)


def gen_msg_pack_cases() -> str:
    L: list[str] = []
    for mem, _ in union_members():
        if mem in ("external_control", "focus_motor", "focus_reply"):
            continue  # several layouts: hand-written below
        L.append(f"    case DJIR_MSG_{mem.upper()}: return djir_{mem}_pack(&m->u.{mem}, out, cap, &bad);")
    return "\n".join(L)


def gen_fuzz_ids() -> str:
    pairs = [f"{{0x{e.cmd_set:02X}, 0x{e.cmd_id:02X}}}," for e in S.COMMANDS]
    lines, cur = [], "       "
    for p in pairs:
        if len(cur) + len(p) + 1 > 112:
            lines.append(cur)
            cur = "       "
        cur += " " + p
    lines.append(cur)
    return "\n".join(lines)


# --- c/tools/gen_vectors_header.py tables ---------------------------------------------------


def gen_vector_tables() -> str:
    enums = {snake(e.name): {n.lower(): v for n, v in e.values} for e in S.ENUMS if e.name != "ReturnCode"}
    L = ["ENUMS: dict[str, dict[str, int]] = {"]
    for k, v in enums.items():
        L.append(f"    {k!r}: {v!r},")
    L += ["}", ""]
    L += ["# command -> (C type, pack function, defaults (C statements), {field: kind})"]
    L += ["COMMANDS: dict[str, tuple[str, str, list[str], dict[str, Any]]] = {"]
    variants: list[str] = []
    for e in S.COMMANDS:
        for cls in e.commands:
            m = S.message_spec(cls)
            if not c_struct(m) and m.cls != "ModuleVersion":
                continue
            if e.push:
                continue
            row = f'("djir_{m.c}_t", "djir_{m.c}_pack", {_c_defaults(m)!r}, {_vector_kinds(m)!r})'
            if len(e.commands) == 1:
                L.append(f"    {e.name!r}: {row},")
            else:
                disc = next(f for f in m.fields if isinstance(f, S.Field) and f.const is not None)
                sel = next(n.lower() for n, v in S.enum_spec(disc.enum).values if v == disc.const)
                variants.append(f"    ({e.name!r}, {sel!r}): {row},")
    L += ["}", "VARIANTS = {", *variants, "}"]
    return "\n".join(L)


def _c_defaults(m: Any) -> list[str]:
    out = []
    for f in c_fields(m):
        if isinstance(f, S.Bit):
            if f.enum is None and f.width == 1:
                if f.default:
                    out.append(f"m.{f.name} = true;")
            elif f.enum is not None:
                v = _default_value(f)
                if v:
                    out.append(f"m.{f.name} = {v};")
            continue
        if f.enum is not None:
            v = _default_value(f)
        elif f.default is None:
            continue
        else:
            v = int(f.default)
        if v:
            out.append(f"m.{f.name} = {v};")
    return out


def _vector_kinds(m: Any) -> dict[str, tuple[Any, ...]]:
    out: dict[str, tuple[Any, ...]] = {}
    for f in c_fields(m):
        if isinstance(f, S.Bit):
            out[f.name] = ("bool",) if f.width == 1 and f.enum is None else ("enum", snake(f.enum))
        elif f.fmt == "version":
            out[f.name] = ("version",)
        elif f.enum is not None:
            out[f.name] = ("enum16" if f.wire == "u16" else "enum", snake(f.enum))
        elif f.scale != 1:
            _, _, lo, hi = S.WIRE_TYPES[f.wire]
            out[f.name] = ("tenths", lo, hi)
        else:
            _, _, lo, hi = S.WIRE_TYPES[f.wire]
            out[f.name] = ("int", lo, hi)
    return out


# --- vectors/README.md and the Wireshark field table -------------------------------------------


def _md_field(f: Any, m: Any) -> str:
    if isinstance(f, S.Bit):
        if f.enum is not None:
            vals = ", ".join(f"`{n.lower()}` {v}" for n, v in S.enum_spec(f.enum).values)
            return f"`{f.name}` (bits {f.shift + f.width - 1}..{f.shift}: {vals})"
        return f"`{f.name}` (bit{f.shift})"
    if f.enum is not None:
        if f.const is not None:
            return f"`{f.name}` = `{member_macro(f.enum, f.const)[len(S.enum_spec(f.enum).c_prefix) :].lower()}`"
        if f.name == "return_code":
            return "`return_code`"
        vals = ", ".join(f"`{n.lower()}` 0x{v:02X}" for n, v in S.enum_spec(f.enum).values)
        return f"`{f.name}` ({vals})"
    lo, hi = f.range
    unit = {"degrees": "°", "degrees/s": "°/s", "seconds": "s", "percent": "%"}.get(f.unit, f.unit)
    if f.fmt == "version":
        return f'`{f.name}` ({f.wire}, printed `"AA.BB.CC.DD"`)'
    wlo, whi = S.WIRE_TYPES[f.wire][2:]
    if f.scale != 1:
        rng = "" if (lo, hi) == (wlo, whi) else f", {lo / f.scale:.1f}..{hi / f.scale:.1f}"
        return f"`{f.name}` ({unit} {f.wire} \u00d70.1{rng})"
    rng = "" if (lo, hi) == (wlo, whi) else f", {lo}..{hi}"
    return f"`{f.name}` ({(unit + ' ') if unit else ''}{f.wire}{rng})"


def _md_message(m: Any) -> str:
    parts = []
    for p in m.parts:
        if isinstance(p, S.Const):
            parts.append("`" + " ".join(f"{b:02x}" for b in p.value) + "`")
        elif isinstance(p, S.Bits):
            inner = ", ".join(_md_field(b, m) for b in p.bits)
            note = f"; other bits {'must be 0' if p.reserved == 'zero' and p.reserved_mask else 'ignored'}"
            parts.append(f"{p.name}: {inner}{note if p.reserved_mask else ''}")
        else:
            parts.append(_md_field(p, m))
    text = ", ".join(parts) if parts else "(see below)"
    if m.special is not None and m.cls != "StatusReply":
        text += f" — hand-written: {m.special.split(': ', 1)[-1]}"
    return text


def gen_readme_table() -> str:
    L = [
        "| CmdSet/ID | name | command fields (payload, wire order) | reply fields (body) | read |",
        "| --- | --- | --- | --- | --- |",
    ]
    for e in S.COMMANDS:
        cmds = "; ".join((f"{c}: " if len(e.commands) > 1 else "") + _md_message(S.message_spec(c)) for c in e.commands)
        if e.push:
            kind = " (push, no reply)"
        elif not e.replies:
            kind = " (no reply)"
        else:
            kind = ""
        reps = (
            "; ".join((f"{r}: " if len(e.replies) > 1 else "") + _md_message(S.message_spec(r)) for r in e.replies)
            or "none"
        )
        read = "yes" if e.read else ""
        L.append(f"| {e.cmd_set:02X}/{e.cmd_id:02X} | `{e.name}`{kind} | {cmds} | {reps} | {read} |")
    return "\n".join(L)


STAMP = ""
