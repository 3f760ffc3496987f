"""The scaffolding every gimbal subcommand shares: one decorator instead of a copy per command.

A command is a function that receives the parsed :class:`~djir.cli._settings.Settings` and
its own options, checks them (raising exit 2 before anything is opened), and returns an
:class:`Action`: the coroutine to run against the gimbal and how to show its result.
:func:`gimbal_command` adds the global options, runs the action through
:func:`~djir.cli._session.run` (bus, session, signals, exit codes, the one exit path) and
prints the result with :func:`~djir.cli._output.emit`::

    @gimbal_command("angles")
    @click.option("--joint", is_flag=True)
    def angles_cmd(settings: Settings, joint: bool) -> Action:
        async def body(g: Gimbal) -> dict[str, Any]:
            return jsonable(await g.get_joint_angles())
        return Action(body, human=lambda obj: kv_table("joint", obj))

``group.command`` works the same way: ``@gimbal_command("get", group=limits_group)``.
"""

from __future__ import annotations

import functools
from collections.abc import Awaitable, Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import click

from ._output import emit
from ._session import run
from ._settings import Settings, get_settings, global_options

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["Action", "gimbal_command", "names", "angles_obj", "DEG"]

#: ``human`` renders the result for people: text, a rich renderable, or SILENT when the
#: command printed its own output as it went (streams).
Human = Callable[[Any], Any]
SILENT: Human = lambda obj: None  # noqa: E731


@dataclass
class Action:
    """What a command does once its arguments are valid."""

    body: Callable[[Gimbal], Awaitable[Any]]
    #: Result -> what people see (None: a key/value table of the result; SILENT: nothing).
    human: Human | None = None
    #: Ask for the version before the body (proves a gimbal answers).
    check: bool = True
    #: Result -> what ``--json`` prints (default: the result itself; None prints nothing).
    json: Callable[[Any], Mapping[str, Any] | None] | None = None


def gimbal_command(
    name: str, *, group: click.Group | None = None, **attrs: Any
) -> Callable[[Callable[..., Action]], click.Command]:
    """Make ``f(settings, **options) -> Action`` a click command with the global options."""

    def decorate(f: Callable[..., Action]) -> click.Command:
        @functools.wraps(f)
        def callback(**options: Any) -> None:
            settings = get_settings()
            action = f(settings, **options)
            execute(settings, action)

        make = group.command if group is not None else click.command
        return make(name, **attrs)(global_options(subcommand=True)(callback))

    return decorate


def execute(settings: Settings, action: Action) -> Any:
    """Run an action and print its result; returns the result."""
    obj = run(settings, action.body, check=action.check)
    if settings.json:
        shown = obj if action.json is None else action.json(obj)
        if shown is not None:
            emit(settings, shown)
    elif action.human is not SILENT:
        emit(settings, obj, None if action.human is None else action.human(obj))
    return obj


def names(enum_cls: Any, skip: tuple[str, ...] = ()) -> list[str]:
    """An enum's member names as the CLI spells them (lower case)."""
    return [m.name.lower() for m in enum_cls if m.name.lower() not in skip]


def angles_obj(a: Any) -> dict[str, float]:
    return {"yaw": a.yaw, "roll": a.roll, "pitch": a.pitch}


DEG = {"yaw": "°", "roll": "°", "pitch": "°"}
