"""``djir watch``: a live view of attitude, joint angles, limits and stiffness.

Angles are polled (0E/02) at ``--rate``, because pushes are slow on real firmware (about
1 Hz on an RS 5); limits and stiffness are read once a second. The parameter push is
enabled while watching, its count shown, and disabled at the end. The view refreshes in
place (rich ``Live``); with ``--json`` each refresh is one JSON line instead.
"""

from __future__ import annotations

import asyncio
import sys
import time
from typing import TYPE_CHECKING, Any

import click
from rich.console import Group
from rich.live import Live
from rich.table import Table
from rich.text import Text

from ._command import SILENT, Action, execute
from ._exit import Terminated
from ._limits import cli_range
from ._output import console, dumps
from ._session import jsonable
from ._settings import get_settings, global_options

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["watch_cmd", "render"]


def render(snap: dict[str, Any]) -> Group:
    """The view of one snapshot (a table per axis, then a status line)."""
    table = Table("axis", "attitude", "joint", "limit min", "limit max", "stiffness", title="djir watch")
    att = snap.get("attitude") or {}
    joint = snap.get("joint") or {}
    limits = snap.get("limits") or {}
    stiff = snap.get("stiffness") or {}

    def deg(value: Any) -> str:
        return "-" if value is None else f"{value:7.1f}°"

    for axis in ("yaw", "roll", "pitch"):
        lo = limits.get(f"{axis}_min")
        hi = limits.get(f"{axis}_max")
        table.add_row(
            axis,
            deg(att.get(axis)),
            deg(joint.get(axis)),
            "-" if lo is None else f"-{lo}°",
            "-" if hi is None else f"+{hi}°",
            "-" if stiff.get(axis) is None else str(stiff[axis]),
        )
    status = Text(
        f"{snap['polls']} polls at {snap['rate']:g} Hz, {snap['pushes']} pushes, reply layout "
        f"{snap['reply_layout']}, up {snap['elapsed']:.1f} s. Ctrl-C to stop.",
        style="dim",
    )
    if snap.get("error"):
        status = Text(f"last error: {snap['error']}", style="red")
    return Group(table, status)


@click.command("watch")
@click.option(
    "--rate",
    type=cli_range(1.0, 50.0, "Hz", why="how often to poll the angles"),
    default=10.0,
    show_default=True,
    metavar="HZ",
    help="Angle polls per second (1..50).",
)
@click.option(
    "--duration",
    "-d",
    type=cli_range(0.0, 1e9, "s", why="how long to watch", min_open=True),
    metavar="SECONDS",
    help="Stop after this long.",
)
@global_options(subcommand=True)
def watch_cmd(rate: float, duration: float | None) -> None:
    """Live view of attitude, joint angles, limits and stiffness, refreshed in place."""
    settings = get_settings()

    async def body(g: Gimbal) -> None:
        from ..errors import CommandTimeoutError, GimbalRejectedError, NotReadyError

        start = time.monotonic()
        snap: dict[str, Any] = {"polls": 0, "pushes": 0, "rate": rate, "elapsed": 0.0}
        await g.set_push(True)
        live: Live | None = None
        if not settings.json:
            live = Live(render({**snap, "reply_layout": "?"}), console=console(), auto_refresh=False, transient=False)
            live.start()
        last_slow = 0.0
        try:
            while duration is None or time.monotonic() - start < duration:
                tick = time.monotonic()
                try:
                    snap["attitude"] = jsonable(await g.get_attitude())
                    snap["joint"] = jsonable(await g.get_joint_angles())
                    if tick - last_slow >= 1.0:
                        snap["limits"] = jsonable(await g.get_limits())
                        snap["stiffness"] = jsonable(await g.get_stiffness())
                        last_slow = tick
                    snap.pop("error", None)
                except (CommandTimeoutError, NotReadyError, GimbalRejectedError) as exc:
                    snap["error"] = str(exc)
                snap["polls"] += 1
                snap["pushes"] = g.pushes_received
                snap["elapsed"] = round(time.monotonic() - start, 3)
                layout = g.reply_layout
                snap["reply_layout"] = layout.value if layout is not None else None
                if live is not None:
                    live.update(render(snap), refresh=True)
                else:
                    sys.stdout.write(dumps(snap) + "\n")
                    sys.stdout.flush()
                await asyncio.sleep(max(0.0, 1.0 / rate - (time.monotonic() - tick)))
        finally:
            if live is not None:
                live.stop()
            try:
                await asyncio.shield(g.set_push(False))
            except Exception:  # the session may be ending because the bus failed
                pass

    try:
        execute(settings, Action(body, SILENT, json=lambda obj: None))
    except (KeyboardInterrupt, Terminated):
        # Ctrl-C (or SIGTERM) is how a watch normally ends; push was disabled on the way out.
        pass
