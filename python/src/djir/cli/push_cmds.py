"""The parameter push (0E/07 on/off, 0E/08 pushes): ``push on|off|listen``."""

from __future__ import annotations

import sys
import time
from typing import TYPE_CHECKING, Any

import click

from ._command import SILENT, Action, gimbal_command
from ._exit import usage_error
from ._limits import cli_range
from ._output import dumps

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal
    from ._settings import Settings

__all__ = ["push_cmd"]


@gimbal_command("push")
@click.argument("state", type=click.Choice(["on", "off", "listen"]))
@click.option(
    "--count",
    "-n",
    type=cli_range(1, 2**31, why="how many pushes to print", integer=True),
    help="listen: stop after this many pushes.",
)
@click.option(
    "--duration",
    "-d",
    type=cli_range(0.0, 1e9, "s", why="how long to listen", min_open=True),
    help="listen: stop after this many seconds.",
)
def push_cmd(settings: Settings, state: str, count: int | None, duration: float | None) -> Action:
    """Parameter push (0E/08): on, off, or listen (enable, print pushes, disable at the end)."""
    if state != "listen" and (count is not None or duration is not None):
        raise usage_error("--count and --duration apply to `push listen` only")

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..errors import DjirError
        from ..protocol.commands import ParameterPush

        if state in ("on", "off"):
            await g.set_push(state == "on")
            return {"push": state}
        received = 0
        sub = g.subscribe(ParameterPush)
        await g.set_push(True)
        deadline = None if duration is None else time.monotonic() + duration
        finished = False
        try:
            while count is None or received < count:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    break
                try:
                    p = await sub.get(timeout=left)
                except TimeoutError:
                    break
                received += 1
                if settings.json:
                    sys.stdout.write(dumps(dict(p.to_fields())) + "\n")
                    sys.stdout.flush()
                else:
                    click.echo(
                        f"attitude {p.yaw:7.1f} {p.roll:7.1f} {p.pitch:7.1f}   joint {p.joint_yaw:7.1f} "
                        f"{p.joint_roll:7.1f} {p.joint_pitch:7.1f}"
                    )
            finished = True
        finally:
            sub.close()
            # Also when cancelled (Ctrl-C, SIGTERM); not when the adapter is gone.
            if g.failed is None:
                try:
                    await g.set_push(False)
                except DjirError:
                    if finished:
                        raise  # else the error that ended the listen is the one to report
        if not settings.json:
            click.echo(f"{received} pushes; push disabled", err=True)
        return {"push": "off", "received": received}

    if state == "listen":
        return Action(body, SILENT, json=lambda obj: None)
    return Action(body, lambda obj: f"parameter push {state}")
