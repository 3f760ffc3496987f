"""Who is there: ``version`` / ``info`` (0E/09) and ``announce`` (the v2.5 host announcement)."""

from __future__ import annotations

import asyncio
from typing import TYPE_CHECKING, Any

import click

from ._command import Action, gimbal_command
from ._limits import cli_range
from ._output import kv_table
from ._session import validate
from ._settings import Settings

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["version_cmd", "info_cmd", "announce_cmd"]

DEVICES = ("sdk", "remote_controller")  # 0E/09 device IDs 1 and 2


def _device_id(name: str) -> int:
    from ..protocol.commands import DEVICE_ID_REMOTE_CONTROLLER, DEVICE_ID_SDK

    return DEVICE_ID_SDK if name == "sdk" else DEVICE_ID_REMOTE_CONTROLLER


def _version(name: str) -> click.Command:
    @gimbal_command(name)
    @click.option(
        "--device",
        type=click.Choice(list(DEVICES)),
        default="sdk",
        show_default=True,
        help="Which module to ask (0E/09 device ID 1 or 2).",
    )
    def cmd(settings: Settings, device: str) -> Action:
        """The gimbal's R SDK version and which reply layout its firmware uses (alias: info)."""

        async def body(g: Gimbal) -> dict[str, Any]:
            v = g.version if device == "sdk" and g.version is not None else await g.get_version(_device_id(device))
            layout = g.reply_layout
            return {
                "device_id": v.device_id,
                "version": str(v),
                "reply_layout": layout.value if layout is not None else None,
                "interface": g.interface,
                "channel": str(g.channel) if g.channel is not None else None,
                "hardware_filter": g.hardware_filter,
            }

        return Action(body, lambda obj: kv_table("gimbal", obj))

    return cmd


version_cmd = _version("version")
info_cmd = _version("info")


@gimbal_command("announce")
@click.argument("version", default="01.00.00.00")
@click.option(
    "--count",
    type=cli_range(1, 3600, why="how many announcements", integer=True),
    default=1,
    show_default=True,
    help="How many, at 1 Hz.",
)
def announce_cmd(settings: Settings, version: str, count: int) -> Action:
    """Send the host's own version (v2.5 0E/09 announcement, AA.BB.CC.DD, no reply) at 1 Hz."""
    from ..protocol.commands import DEVICE_ID_SDK, ModuleVersion

    validate(lambda: ModuleVersion(DEVICE_ID_SDK, version), {"version": "VERSION"})  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        for i in range(count):
            g.announce_version(version)
            await asyncio.sleep(1.0 if i + 1 < count else 0.02)
        return {"announced": version, "count": count}

    return Action(body, lambda obj: f"announced host version {version} x{count}")
