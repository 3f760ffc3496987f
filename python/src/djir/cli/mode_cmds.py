"""Modes and one-shot actions: ``orientation`` (0E/0D), ``recenter``, ``selfie``, ``follow``
(0E/0E), ``activetrack`` (0E/11) and ``autotune`` (0E/0F with its 0E/10 progress)."""

from __future__ import annotations

import sys
from collections.abc import Awaitable, Callable
from typing import TYPE_CHECKING, Any

import click

from ..protocol.commands import AutoTuneType, FollowMode, Orientation
from ._command import Action, gimbal_command, names
from ._exit import NoReplyError
from ._limits import cli_range
from ._output import dumps
from ._session import validate
from ._settings import Settings

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["orientation_cmd", "recenter_cmd", "selfie_cmd", "follow_cmd", "activetrack_cmd", "autotune_cmd"]


@gimbal_command("orientation")
@click.argument("mode", type=click.Choice(names(Orientation, ("none",)), case_sensitive=False))
def orientation_cmd(settings: Settings, mode: str) -> Action:
    """Landscape/portrait orientation (0E/0D)."""
    from ..protocol.commands import SetOperatingMode

    validate(lambda: SetOperatingMode(orientation=mode))  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        await g.set_orientation(mode)
        return {"orientation": mode}

    return Action(body, lambda obj: f"orientation: {mode}")


def _simple(name: str, help_text: str, action: Callable[[Gimbal], Awaitable[object]], done: str) -> click.Command:
    @gimbal_command(name, help=help_text)
    def cmd(settings: Settings) -> Action:
        async def body(g: Gimbal) -> dict[str, Any]:
            await action(g)
            return {"done": name}

        return Action(body, lambda obj: done)

    return cmd


recenter_cmd = _simple("recenter", "Recenter the gimbal (0E/0E FE 01).", lambda g: g.recenter(), "recentering")
selfie_cmd = _simple(
    "selfie", "Selfie: turn the camera towards the operator (0E/0E FE 02).", lambda g: g.selfie(), "selfie"
)
activetrack_cmd = _simple(
    "activetrack", "Toggle ActiveTrack (0E/11 03).", lambda g: g.toggle_active_track(), "ActiveTrack toggled"
)


@gimbal_command("follow")
@click.argument("mode", type=click.Choice(names(FollowMode, ("unchanged",)), case_sensitive=False))
def follow_cmd(settings: Settings, mode: str) -> Action:
    """Follow mode (0E/0E): lock, yaw_follow or sport."""
    from ..protocol.commands import ModeAction, RecenterSelfieFollow

    validate(lambda: RecenterSelfieFollow(mode, ModeAction.NONE))  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        await g.set_follow_mode(mode)
        return {"follow_mode": mode}

    return Action(body, lambda obj: f"follow mode: {mode}")


@gimbal_command("autotune")
@click.option(
    "--type",
    "tune_type",
    type=click.Choice(names(AutoTuneType), case_sensitive=False),
    default="default",
    show_default=True,
)
@click.option(
    "--max-time",
    type=cli_range(1.0, 3600.0, "s", why="how long to let auto-tune run"),
    default=300.0,
    show_default=True,
    metavar="SECONDS",
    help="Give up (and send stop) after this long.",
)
def autotune_cmd(settings: Settings, tune_type: str, max_time: float) -> Action:
    """Run auto-tune with a progress bar (stopped on Ctrl-C and SIGTERM). Keep the gimbal still."""
    from ..errors import CommandTimeoutError

    async def tune(g: Gimbal, on_progress: Callable[[Any], None]) -> Any:
        unanswered = g.transaction_stats.timeouts
        try:
            return await g.auto_tune(tune_type=tune_type, on_progress=on_progress, timeout=max_time)
        except CommandTimeoutError:
            if g.transaction_stats.timeouts != unanswered:
                raise  # a command went unanswered: a bus or gimbal problem (the usual causes)
            # Every command was answered and auto-tune ran: our limit ran out, not the bus.
            raise NoReplyError(
                f"auto-tune did not finish within --max-time {max_time:g} s; it was stopped "
                f"(last progress {g.state.auto_tune.value.progress if g.state.auto_tune else 0}%). "
                "Auto-tune takes a few minutes on a real gimbal: give it a longer --max-time."
            ) from None

    async def body(g: Gimbal) -> dict[str, Any]:
        if settings.json:

            def on_json(p: Any) -> None:
                sys.stdout.write(dumps({"state": p.state.name.lower(), "progress": p.progress}) + "\n")
                sys.stdout.flush()

            final = await tune(g, on_json)
        else:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            with Progress(
                TextColumn("auto-tune"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn()
            ) as bar:
                task = bar.add_task("auto-tune", total=100)

                def on_bar(p: Any) -> None:
                    bar.update(task, completed=p.progress)

                final = await tune(g, on_bar)
        return {"state": final.state.name.lower(), "progress": final.progress, "error_code": final.error_code}

    return Action(body, lambda obj: "auto-tune done")
