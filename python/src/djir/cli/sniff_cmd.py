"""``djir sniff``: decode a live bus as it happens.

It only listens (python-can opens the adapter; nothing is ever sent). Frames on 0x222 and
0x223 go through the same decode driver as ``djir decode``, so ``--json`` prints exactly
the objects ``djir decode`` would print for a candump log of the same traffic. Other IDs
(an RS 5's 0x426 broadcast, a Focus Wheel's 0x530) are filtered in the adapter where
python-can can, and counted, unless ``--all`` asks to see them.
"""

from __future__ import annotations

import sys
import time
from typing import Any

import can
import click
from can.typechecking import CanFilter
from rich.markup import escape

from ..decode import DecodeDriver, dumps
from ..protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID
from ._bus import bus_session
from ._limits import cli_range
from ._output import console, err_console
from ._session import adapter_gone, sigterm_as_interrupt
from ._settings import get_settings, global_options

__all__ = ["sniff_cmd", "format_event"]

#: Matches 0x222 and 0x223 (standard IDs) and nothing else.
OUR_FILTER: list[CanFilter] = [{"can_id": GIMBAL_TX_ID & 0x7FE, "can_mask": 0x7FE, "extended": False}]


def format_event(obj: dict[str, Any], t: float) -> str:
    """One decode-driver object as a line of rich markup, for people."""
    if "name" not in obj:
        kind = obj.get("error", "?")
        rest = " ".join(f"{k}={v}" for k, v in obj.items() if k != "error")
        colour = "dim" if kind == "foreign_id" else "red"
        if kind == "foreign_id":
            rest = f"can_id=0x{obj['can_id']:03X}"
        return f"[{colour}]{t:10.4f}  {escape(kind)} {escape(rest)}[/]"
    direction = "gimbal→host" if obj["can_id"] == GIMBAL_TX_ID else "host→gimbal"
    name = obj["name"] or f"0x{obj['cmd_set'] or 0:02X}/0x{obj['cmd_id'] or 0:02X}"
    if obj["is_reply"]:
        kind, colour = f"reply ({obj['layout']})", "green"
    elif obj["can_id"] == GIMBAL_TX_ID:
        kind, colour = "push", "magenta"
    else:
        kind, colour = "command", "cyan"
    head = f"{t:10.4f}  {direction}  [{colour}]{escape(name)}[/] {kind} seq={obj['seq']}"
    if obj.get("error"):
        return f"{head}  [red]{escape(obj['error'])}[/] payload={obj['payload']}"
    fields = obj.get("fields") or {}
    return head + "  " + escape(" ".join(f"{k}={_short(v)}" for k, v in fields.items()))


def _short(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ",".join(_short(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ",".join(f"{k}:{_short(v)}" for k, v in value.items() if k != "raw" or len(value) <= 3) + "}"
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


@click.command("sniff")
@click.option(
    "--count",
    "-n",
    type=cli_range(1, 2**31, why="how many packets", integer=True),
    help="Stop after this many packets.",
)
@click.option(
    "--duration",
    "-d",
    type=cli_range(0.0, 1e9, "s", why="how long to listen", min_open=True),
    help="Stop after this many seconds.",
)
@click.option("--all", "show_all", is_flag=True, help="Also show frames on other IDs (no adapter filter).")
@click.option("--stats", is_flag=True, help='End with a {"stats": ...} line of counters (as djir decode --stats).')
@global_options(subcommand=True)
def sniff_cmd(count: int | None, duration: float | None, show_all: bool, stats: bool) -> None:
    """Decode the live bus: every packet on 0x222/0x223 as it happens, until Ctrl-C.

    Only listens, never sends. With --json, one object per line exactly as `djir decode`
    prints them (vectors/README.md). Without it, one readable line per packet.
    """
    settings = get_settings()
    driver = DecodeDriver()
    out = sys.stdout
    human = None if settings.json else console()
    packets = 0
    foreign = 0
    unreadable = 0
    deadline = None if duration is None else time.monotonic() + duration
    t0: float | None = None

    def show(obj: dict[str, Any], t: float) -> None:
        if settings.json:
            out.write(dumps(obj) + "\n")
            out.flush()
        elif human is not None:
            human.print(format_event(obj, t))

    cfg = settings.bus_config()
    with sigterm_as_interrupt(), bus_session(settings) as bus:
        if not show_all:
            try:
                bus.set_filters(OUR_FILTER)
            except (NotImplementedError, can.CanError):  # filtered in software below anyway
                pass
        if human is not None and not settings.json:
            err_console().print(f"[dim]listening on {escape(settings.bus_config().describe())}; Ctrl-C to stop[/]")
        try:
            while True:
                wait = 0.2 if deadline is None else min(0.2, deadline - time.monotonic())
                if wait <= 0:
                    break
                try:
                    msg = bus.recv(wait)
                except (ValueError, IndexError):  # a garbled slcan line: lose the frame (counted), go on
                    unreadable += 1
                    continue
                except (can.CanError, OSError) as exc:
                    raise adapter_gone(cfg, exc) from None
                if msg is None:
                    continue
                if msg.is_error_frame or msg.is_remote_frame:
                    continue
                if t0 is None:
                    t0 = msg.timestamp
                t = msg.timestamp - t0
                ours = not msg.is_extended_id and msg.arbitration_id in (GIMBAL_TX_ID, HOST_TX_ID)
                if not ours:
                    foreign += 1
                    driver.foreign_frames += 1
                    if show_all:
                        show({"error": "foreign_id", "can_id": msg.arbitration_id}, t)
                    continue
                for obj in driver.feed_line(f"{msg.arbitration_id:03X}#{bytes(msg.data).hex()}"):
                    show(obj, t)
                    if "name" in obj:
                        packets += 1
                if count is not None and packets >= count:
                    break
        except KeyboardInterrupt:
            pass
    if stats:
        totals = driver.stats()
        if settings.json:
            out.write(dumps({"stats": totals}) + "\n")
        elif human is not None:
            human.print("stats: " + " ".join(f"{k}={v}" for k, v in totals.items()))
    if unreadable:
        err_console().print(f"[dim]{unreadable} frames the adapter sent were unreadable (lost)[/]")
    if not stats and human is not None and foreign and not show_all:
        err_console().print(f"[dim]{packets} packets, {foreign} frames on other IDs not shown (--all shows them)[/]")
