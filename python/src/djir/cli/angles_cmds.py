"""Angles and what bounds them: ``angles`` (0E/02), ``limits`` (0E/03, 0E/04) and
``stiffness`` (0E/05, 0E/06)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

import click

from ._command import Action, angles_obj, gimbal_command
from ._exit import usage_error
from ._output import kv_table
from ._session import jsonable, validate
from ._settings import Settings

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["angles_cmd", "limits_group", "stiffness_group"]

F = TypeVar("F", bound=Callable[..., Any])


@gimbal_command("angles")
@click.option("--attitude", "which", flag_value="attitude", help="Only the attitude (camera orientation in space).")
@click.option("--joint", "which", flag_value="joint", help="Only the joint angles (motor positions).")
def angles_cmd(settings: Settings, which: str | None) -> Action:
    """Read attitude and joint angles, in degrees."""

    async def body(g: Gimbal) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if which in (None, "attitude"):
            out["attitude"] = angles_obj(await g.get_attitude())
        if which in (None, "joint"):
            out["joint"] = angles_obj(await g.get_joint_angles())
        return out

    def human(obj: dict[str, Any]) -> Any:
        from rich.table import Table

        table = Table("", "yaw", "roll", "pitch", box=None, pad_edge=False)
        for name, a in obj.items():
            table.add_row(name, *(f"{a[k]:7.1f}°" for k in ("yaw", "roll", "pitch")))
        return table

    return Action(body, human)


# --- limits -----------------------------------------------------------------------------------

_LIMIT_FIELDS = ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")


def _limits_table(obj: dict[str, Any]) -> Any:
    return kv_table("angle limits", obj, dict.fromkeys(obj, "°"))


@click.group("limits")
def limits_group() -> None:
    """Angle limits, in whole degrees (magnitudes)."""


@gimbal_command("get", group=limits_group)
def limits_get(settings: Settings) -> Action:
    """Read the angle limits."""

    async def body(g: Gimbal) -> dict[str, Any]:
        return dict(jsonable(await g.get_limits()))

    return Action(body, _limits_table)


def _limit_option(name: str) -> Callable[[F], F]:
    return click.option(
        "--" + name.replace("_", "-"),
        name,
        type=int,
        metavar="DEG",
        help=f"{name.replace('_', ' ')} (0..179; firmware: pitch max ≤145, pitch min ≤55, roll ≤30)",
    )


@gimbal_command("set", group=limits_group)
@_limit_option("pitch_max")
@_limit_option("pitch_min")
@_limit_option("yaw_max")
@_limit_option("yaw_min")
@_limit_option("roll_max")
@_limit_option("roll_min")
def limits_set(settings: Settings, **given: int | None) -> Action:
    """Set angle limits; limits not given keep their current value."""
    from ..protocol.commands import SetAngleLimits

    values = {k: v for k, v in given.items() if v is not None}
    if not values:
        raise usage_error("limits set: give at least one of " + ", ".join("--" + f.replace("_", "-") for f in given))
    validate(lambda: SetAngleLimits(True, **{**dict.fromkeys(_LIMIT_FIELDS, 0), **values}))

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..client.results import AngleLimits

        current = jsonable(await g.get_limits())
        await g.set_limits(AngleLimits(**{**current, **values}))
        return dict(jsonable(await g.get_limits()))

    return Action(body, _limits_table)


# --- stiffness --------------------------------------------------------------------------------


def _stiffness_table(obj: dict[str, Any]) -> Any:
    return kv_table("motor stiffness", obj)


@click.group("stiffness")
def stiffness_group() -> None:
    """Motor stiffness per axis, 0..100."""


@gimbal_command("get", group=stiffness_group)
def stiffness_get(settings: Settings) -> Action:
    """Read the motor stiffness."""

    async def body(g: Gimbal) -> dict[str, Any]:
        return dict(jsonable(await g.get_stiffness()))

    return Action(body, _stiffness_table)


@gimbal_command("set", group=stiffness_group)
@click.option("--pitch", type=int, help="Pitch stiffness 0..100.")
@click.option("--roll", type=int, help="Roll stiffness 0..100.")
@click.option("--yaw", type=int, help="Yaw stiffness 0..100.")
def stiffness_set(settings: Settings, pitch: int | None, roll: int | None, yaw: int | None) -> Action:
    """Set motor stiffness; axes not given keep their current value."""
    from ..protocol.commands import SetMotorStiffness

    values = {k: v for k, v in {"pitch": pitch, "roll": roll, "yaw": yaw}.items() if v is not None}
    if not values:
        raise usage_error("stiffness set: give at least one of --pitch, --roll, --yaw")
    validate(lambda: SetMotorStiffness(True, **{"pitch": 0, "roll": 0, "yaw": 0, **values}))

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..client.results import Stiffness

        current = jsonable(await g.get_stiffness())
        await g.set_stiffness(Stiffness(**{**current, **values}))
        return dict(jsonable(await g.get_stiffness()))

    return Action(body, _stiffness_table)
