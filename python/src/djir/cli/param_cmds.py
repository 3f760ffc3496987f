"""User parameters (0E/0B read, 0E/0C write): documented ones by name, any ID raw.

A raw write to a documented ID (``0x00=05``) goes through the same typed check as the
named form (``parameter_table=5``): both are refused before the adapter is opened, naming
the parameter. A read that the gimbal answers without some of the IDs asked for prints
what came back and exits 1 naming the missing IDs.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import click

from ..client.gimbal import USER_PARAM_IDS
from ..protocol.commands.user_params import (
    FollowFunction,
    MotorFunction,
    ParameterTable,
    RawParam,
    RollMode,
    UserParam,
    parse_param,
)
from ._command import SILENT, Action, gimbal_command, names
from ._exit import CliError, usage_error
from ._output import emit
from ._session import validate

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal
    from ._settings import Settings

__all__ = ["param_group", "param_id", "param_assignment"]

#: Documented parameters by name (what `param get` accepts besides raw IDs): the client's table.
PARAM_NAMES = USER_PARAM_IDS
_NAME_OF = {v: k for k, v in PARAM_NAMES.items()}
#: Friendly write forms: NAME=VALUE.
SET_FORMS = "parameter_table=0..2, roll_mode=" + "|".join(names(RollMode)) + ", motor_off=true|false, ID=HEX"


def param_id(text: str) -> int:
    """A parameter name or ID as typed -> its ID (exit 2 naming it if neither)."""
    if text in PARAM_NAMES:
        return PARAM_NAMES[text]
    try:
        value = int(text, 0)
    except ValueError:
        raise usage_error(
            f"invalid parameter {text!r}: a name ({', '.join(PARAM_NAMES)}) or an ID 0..255 (e.g. 0x14)"
        ) from None
    if not 0 <= value <= 255:
        raise usage_error(f"invalid parameter {text!r}: ID out of range (allowed: 0..255)")
    return value


def param_assignment(text: str) -> UserParam:
    """``NAME=VALUE`` as typed -> the parameter to write, checked by its codec."""
    key, sep, value = text.partition("=")
    if not sep:
        raise usage_error(f"invalid assignment {text!r}: use NAME=VALUE ({SET_FORMS})")
    key = key.strip()
    value = value.strip()
    if key in ("parameter_table", "table"):
        try:
            table: object = int(value, 0)
        except ValueError:
            table = value
        return validate(lambda: ParameterTable(table), {"table": key})  # type: ignore[arg-type]
    if key in ("roll_mode", "follow_function"):
        return validate(lambda: FollowFunction(value), {"roll_mode": key})  # type: ignore[arg-type]
    if key in ("motor_off", "motor_function"):
        flags = {"true": True, "on": True, "1": True, "false": False, "off": False, "0": False}
        if value.lower() not in flags:
            raise usage_error(f"invalid value for {key}: {value!r} (allowed: true, false)")
        return MotorFunction(flags[value.lower()])
    pid = param_id(key)
    try:
        raw = bytes.fromhex(value)
    except ValueError:
        raise usage_error(f"invalid value for parameter 0x{pid:02x}: {value!r} is not hex bytes (e.g. 0102)") from None
    if pid in _NAME_OF:
        # A documented parameter written raw: the same typed check as its named form.
        label = f"parameter 0x{pid:02x} ({_NAME_OF[pid]})"
        if len(raw) != 1:
            raise usage_error(f"invalid value for {label}: {value!r} must be one byte")
        try:
            typed = parse_param(pid, raw)
        except ValueError as exc:  # a bit pattern the type does not define
            raise usage_error(f"invalid value for {label}: {value!r}: {exc}") from None
        if isinstance(typed, RawParam):  # e.g. a table number the type does not allow
            return validate(lambda: ParameterTable(raw[0]), {"table": label})
        return typed
    return validate(lambda: RawParam(pid, raw))


@click.group("param")
def param_group() -> None:
    """User parameters (0E/0B, 0E/0C): documented ones by name, any ID raw."""


@gimbal_command("get", group=param_group)
@click.argument("params", nargs=-1, required=True, metavar="NAME|ID...")
def param_get(settings: Settings, params: tuple[str, ...]) -> Action:
    """Read parameters: parameter_table, follow_function, motor_function, or IDs (0x14).

    Exit 1 if the gimbal's reply leaves out an ID asked for (it does not know it); what it
    did return is printed first.
    """
    from ..protocol.commands import GetUserParams

    ids = [param_id(p) for p in params]
    validate(lambda: GetUserParams(ids))

    async def body(g: Gimbal) -> dict[str, Any]:
        got = await g.get_user_params(*ids)
        obj: dict[str, Any] = {"params": [dict(p.to_fields()) for p in got.values()]}
        missing = [i for i in dict.fromkeys(ids) if i not in got]
        if missing:
            obj["missing"] = [f"0x{i:02x}" for i in missing]
        _show_params(settings, obj)
        if missing:
            raise CliError(
                "the gimbal did not return parameter " + ", ".join(obj["missing"]) + " (not a parameter it knows)"
            )
        return obj

    return Action(body, SILENT, json=lambda obj: None)


@gimbal_command("set", group=param_group)
@click.argument("assignments", nargs=-1, required=True, metavar="NAME=VALUE...")
def param_set(settings: Settings, assignments: tuple[str, ...]) -> Action:
    """Write parameters: parameter_table=1, roll_mode=roll_360, motor_off=true, or 0x14=0102."""
    params = [param_assignment(a) for a in assignments]

    async def body(g: Gimbal) -> dict[str, Any]:
        got = await g.set_user_params(*params)
        obj = {"params": [dict(p.to_fields()) for p in got.values()]}
        _show_params(settings, obj)
        return obj

    return Action(body, SILENT, json=lambda obj: None)


def _show_params(settings: Settings, obj: dict[str, Any]) -> None:
    if settings.json:
        emit(settings, obj)
        return
    from rich.table import Table

    table = Table("id", "name", "raw", "value", box=None, pad_edge=False)
    for p in obj["params"]:
        extra = " ".join(f"{k}={v}" for k, v in p.items() if k not in ("id", "name", "raw"))
        table.add_row(f"0x{p['id']:02x}", p["name"] or "-", p["raw"], extra)
    if not obj["params"]:
        table.add_row("-", "(none returned)", "", "")
    emit(settings, obj, table)
