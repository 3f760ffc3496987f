"""The focus motor (0E/12): ``focus set`` (0x01, optionally held as a stream), ``focus get``
(0x15) and ``focus calibrate`` (0x02, optionally awaited to completion)."""

from __future__ import annotations

import asyncio
import time
from typing import TYPE_CHECKING, Any

import click

from ..protocol.commands import FocusCalibration
from ._command import Action, gimbal_command, names
from ._exit import CliError, NoReplyError
from ._limits import cli_range
from ._output import emit, kv_table
from ._session import validate

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal
    from ._settings import Settings

__all__ = ["focus_group"]

#: How often ``focus calibrate --wait`` reads the calibration state.
CALIBRATION_POLL_S = 0.2


@click.group("focus")
def focus_group() -> None:
    """The focus motor (0E/12): position 0..4095, calibration."""


@gimbal_command("set", group=focus_group)
@click.argument("position", type=int)
@click.option(
    "--hold",
    type=cli_range(0.0, 60.0, "s", why="how long to hold a focus position"),
    default=0.0,
    metavar="SECONDS",
    help="Keep re-sending the position for this long (0: once).",
)
def focus_set(settings: Settings, position: int, hold: float) -> Action:
    """Drive the focus motor to POSITION (0..4095). The command has no reply."""
    from ..protocol.commands import FocusSetPosition

    validate(lambda: FocusSetPosition(position=position), {"position": "POSITION"})

    async def body(g: Gimbal) -> dict[str, Any]:
        if hold > 0:
            async with g.focus_stream(position=position) as stream:
                await stream.wait_failed(hold)  # raises at once if the stream fails
        else:
            g.set_focus_position(position)
            await asyncio.sleep(0.05)  # let the frames leave before the bus closes
        return {"position": position}

    return Action(body, lambda obj: f"focus position {position} sent")


@gimbal_command("get", group=focus_group)
def focus_get(settings: Settings) -> Action:
    """Read the focus motor's position and calibration state."""

    async def body(g: Gimbal) -> dict[str, Any]:
        p = await g.get_focus_position()
        return {"position": p.position, "calibration": p.calibration.name.lower(), "motor_type": p.motor_type}

    return Action(body, lambda obj: kv_table("focus motor", obj))


@gimbal_command("calibrate", group=focus_group)
@click.argument(
    "operation",
    type=click.Choice(names(FocusCalibration, ("none",)), case_sensitive=False),
    default="auto",
)
@click.option(
    "--wait",
    "-w",
    is_flag=True,
    help="auto: return when the calibration is over (reads the state, 0E/12 15 00), not when it starts.",
)
@click.option(
    "--max-time",
    type=cli_range(0.0, 600.0, "s", why="how long --wait waits for a calibration", min_open=True),
    default=60.0,
    show_default=True,
    metavar="SECONDS",
    help="With --wait: give up after this long (exit 4).",
)
def focus_calibrate(settings: Settings, operation: str, wait: bool, max_time: float) -> Action:
    """A calibration step: auto (default), manual, set_min, set_max, stop.

    Automatic calibration runs for a while after the gimbal accepts it, and focus positions
    sent meanwhile are ignored: use --wait before a `focus set`.
    """
    from ..protocol.commands import FocusCalibrate

    validate(lambda: FocusCalibrate(operation=operation))  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..protocol.commands import FocusCalibrationState

        start = time.monotonic()
        r = await g.calibrate_focus(operation)
        out: dict[str, Any] = {"operation": operation, "result": r.result.name.lower(), "motor_type": r.motor_type}
        if out["result"] != "ok":
            if settings.json:
                emit(settings, out)
            raise CliError(f"focus calibration {operation}: the gimbal reports failure")
        if wait:
            while True:
                state = (await g.get_focus_position()).calibration
                if state != FocusCalibrationState.CALIBRATING:
                    break
                if time.monotonic() - start > max_time:
                    raise NoReplyError(
                        f"focus calibration {operation}: still calibrating after --max-time {max_time:g} s"
                    )
                await asyncio.sleep(CALIBRATION_POLL_S)
            out["calibration"] = state.name.lower()
            out["seconds"] = round(time.monotonic() - start, 2)
        return out

    def human(obj: dict[str, Any]) -> str:
        if "calibration" in obj:
            return f"focus calibration {operation}: {obj['calibration']} after {obj['seconds']:.1f} s"
        return f"focus calibration {operation}: ok"

    return Action(body, human)
