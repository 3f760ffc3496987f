"""``djir gamepad``: drive the gimbal with a Linux evdev game controller, without ``djir serve``.

Opens the bus like every command, puts a :class:`~djir.core.GimbalCore` on it and runs
:class:`~djir.bridges.gamepad.GamepadBridge` until Ctrl-C or SIGTERM (exit 0 after zero
speed and release). The pad is found (or checked) before the bus is opened, so a missing pad
fails fast. ``--list`` prints the input devices that look like gamepads. See docs/gamepad.md.
"""

from __future__ import annotations

import asyncio
import contextlib
import signal
from typing import TYPE_CHECKING

import click

from ._exit import CliError, UsageFailure
from ._session import run
from ._settings import get_settings, global_options

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["gamepad_cmd"]


def _list() -> None:
    from ..bridges.gamepad import GamepadError, _evdev

    try:
        evdev = _evdev()
    except GamepadError as exc:
        raise CliError(str(exc)) from None
    found = 0
    for path in evdev.list_devices():
        try:
            dev = evdev.InputDevice(path)
        except OSError:
            continue
        try:
            caps = dev.capabilities()
            if evdev.ecodes.EV_ABS in caps and evdev.ecodes.EV_KEY in caps:
                click.echo(f"{path}\t{dev.name}")
                found += 1
        finally:
            dev.close()
    if not found:
        click.echo("no gamepads found (no readable /dev/input/event* device has sticks and buttons)", err=True)


@click.command("gamepad")
@click.argument("device", required=False, metavar="[DEVICE]")
@click.option("--mapping", metavar="FILE", help="Mapping file, JSON (docs/gamepad.md); default: common pads.")
@click.option("--list", "list_", is_flag=True, help="List the input devices that look like gamepads, then exit.")
@global_options(subcommand=True)
def gamepad_cmd(device: str | None, mapping: str | None, list_: bool) -> None:
    """Drive the gimbal with a gamepad (Linux evdev): left stick pans and tilts.

    \b
    Default mapping: left stick X -> yaw, Y -> pitch (deadzone 0.1, expo 0.5, max 90/60
    deg/s); A/cross recenter, B/circle stop, bumpers presets 1 and 2, right trigger shutter.
    Releasing the stick stops; unplugging the pad stops and releases at once.

    \b
    Examples:
      djir gamepad --sim                           # first pad found, the emulator
      djir gamepad /dev/input/event5 -i slcan -c /dev/ttyACM0 --mapping pad.json
    """
    if list_:
        _list()
        return
    from ..bridges.gamepad import GamepadBridge, GamepadError, find_gamepad, open_device
    from ..bridges.gamepad_mapping import MappingError, load_mapping

    try:
        mp = load_mapping(mapping)
    except MappingError as exc:
        raise UsageFailure(f"invalid value for --mapping: {exc}") from None
    try:
        path = device or find_gamepad()
        open_device(path).close()
    except GamepadError as exc:
        raise CliError(str(exc)) from None
    settings = get_settings()

    async def body(g: Gimbal) -> None:
        from ..core import GimbalCore

        loop = asyncio.get_running_loop()
        stop = asyncio.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, stop.set)
        try:
            async with GimbalCore(g) as core:
                bridge = GamepadBridge(core, mp, device=path, reconnect=True)
                task = asyncio.ensure_future(bridge.run())
                click.echo(f"djir gamepad: {path}; Ctrl-C to stop", err=True)
                waiter = asyncio.ensure_future(stop.wait())
                try:
                    await asyncio.wait([task, waiter], return_when=asyncio.FIRST_COMPLETED)
                finally:
                    waiter.cancel()
                    task.cancel()
                    with contextlib.suppress(asyncio.CancelledError, GamepadError):
                        await task
                    await bridge.close()
            click.echo("djir gamepad: stopped; control released", err=True)
        finally:
            for sig in (signal.SIGINT, signal.SIGTERM):
                loop.remove_signal_handler(sig)

    run(settings, body)
