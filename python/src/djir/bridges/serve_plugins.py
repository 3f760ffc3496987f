"""The bridges as ``djir serve`` surface plug-ins: their options and factories.

``djir.cli.serve_cmd`` appends :func:`specs` to its ``SURFACES`` list (one line); this module
gets the ``SurfaceSpec`` class passed in, so neither imports the other at import time::

    --visca HOST:PORT  [--visca-max-speed DEG/S] [--visca-drive-timeout S] [--visca-lens focus|zoom]
                       [--visca-invert-pan] [--visca-invert-tilt]
    --osc HOST:PORT    [--osc-reply HOST:PORT] [--osc-rate HZ]
    --freed HOST:PORT  [--freed-camera-id N] [--freed-rate HZ] [--freed-invert-pan] [--freed-invert-tilt]
    --gamepad [DEVICE] [--gamepad-mapping FILE]

VISCA and OSC have no authentication: listening beyond loopback lets anyone on that network
move the gimbal, so a non-loopback address prints a warning (it is what studios do, on a
closed control network).
"""

from __future__ import annotations

import asyncio
import contextlib
import ipaddress
from typing import Any

import click

from ..core import GimbalCore
from ..errors import DjirError, FieldRangeError
from ._base import parse_hostport

__all__ = ["specs", "ViscaPlugin", "OscPlugin", "FreedPlugin", "GamepadPlugin"]


def _addr(value: str, option: str, default_port: int | None = None) -> tuple[str, int]:
    from ..cli._exit import UsageFailure

    try:
        return parse_hostport(value, default_port=default_port, field=option)
    except FieldRangeError as exc:
        raise UsageFailure(f"invalid value for {option}: {value!r}: expected {exc.allowed}") from None


def _warn_if_open(host: str, what: str) -> None:
    if not ipaddress.ip_address(host).is_loopback:
        click.echo(
            f"djir serve: warning: {what} listens on {host}: it has no authentication, anyone who can reach "
            "this address can move the gimbal",
            err=True,
        )


class ViscaPlugin:
    name = "visca"

    def __init__(self, config: Any) -> None:
        self.config = config
        self.bridge: Any = None

    async def start(self, core: GimbalCore) -> str:
        from .visca import ViscaBridge

        self.bridge = await ViscaBridge(core, self.config).start()
        host, port = self.bridge.address
        return f"VISCA over IP on udp {host}:{port}"

    async def stop(self) -> None:
        if self.bridge is not None:
            await self.bridge.close()


class OscPlugin:
    name = "osc"

    def __init__(self, config: Any) -> None:
        self.config = config
        self.bridge: Any = None

    async def start(self, core: GimbalCore) -> str:
        from .osc import OscBridge

        self.bridge = await OscBridge(core, self.config).start()
        host, port = self.bridge.address
        reply = self.config.reply
        to = f", telemetry to {reply[0]}:{reply[1]} at {self.config.rate_hz:g} Hz" if reply else ""
        return f"OSC on udp {host}:{port}{to}"

    async def stop(self) -> None:
        if self.bridge is not None:
            await self.bridge.close()


class FreedPlugin:
    name = "freed"

    def __init__(self, config: Any) -> None:
        self.config = config
        self.sender: Any = None

    async def start(self, core: GimbalCore) -> str:
        from .freed import FreedSender

        self.sender = await FreedSender(core, self.config).start()
        c = self.config
        return f"FreeD D1 to udp {c.host}:{c.port} at {c.rate_hz:g} Hz, camera id {c.camera_id}"

    async def stop(self) -> None:
        if self.sender is not None:
            await self.sender.close()


class GamepadPlugin:
    name = "gamepad"

    def __init__(self, device: str | None, mapping: Any) -> None:
        self.device = device
        self.mapping = mapping
        self.bridge: Any = None
        self._task: asyncio.Task[None] | None = None

    async def start(self, core: GimbalCore) -> str:
        from .gamepad import GamepadBridge, find_gamepad, open_device

        path = self.device or find_gamepad()
        open_device(path).close()  # fail now, with a clear message, if it cannot be opened
        self.bridge = GamepadBridge(core, self.mapping, device=path, reconnect=True)
        self._task = asyncio.ensure_future(self.bridge.run())
        return f"gamepad {path}"

    async def stop(self) -> None:
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError, DjirError):
                await self._task
        if self.bridge is not None:
            await self.bridge.close()


def _make_visca(ctx: Any, warn: bool = True) -> ViscaPlugin | None:
    p = ctx.params
    if p.get("visca") is None:
        return None
    from .visca import DEFAULT_PORT, ViscaConfig

    host, port = _addr(p["visca"], "--visca", DEFAULT_PORT)
    if warn:
        _warn_if_open(host, "VISCA")
    return ViscaPlugin(
        ViscaConfig(
            host=host,
            port=port,
            max_speed_dps=p["visca_max_speed"],
            drive_timeout_s=p["visca_drive_timeout"],
            lens=p["visca_lens"],
            invert_pan=p["visca_invert_pan"],
            invert_tilt=p["visca_invert_tilt"],
        )
    )


def _make_osc(ctx: Any, warn: bool = True) -> OscPlugin | None:
    p = ctx.params
    if p.get("osc") is None:
        if p.get("osc_reply") is not None:
            from ..cli._exit import UsageFailure

            raise UsageFailure("--osc-reply needs --osc HOST:PORT")
        return None
    from .osc import OscConfig

    host, port = _addr(p["osc"], "--osc")
    reply = _addr(p["osc_reply"], "--osc-reply") if p.get("osc_reply") else None
    if warn:
        _warn_if_open(host, "OSC")
    return OscPlugin(OscConfig(host=host, port=port, reply=reply, rate_hz=p["osc_rate"]))


def _make_freed(ctx: Any, warn: bool = True) -> FreedPlugin | None:
    p = ctx.params
    if p.get("freed") is None:
        return None
    from .freed import FreedConfig

    host, port = _addr(p["freed"], "--freed")
    if port == 0:
        from ..cli._exit import UsageFailure

        raise UsageFailure("invalid value for --freed: the port is where FreeD goes, it cannot be 0")
    cfg = FreedConfig(
        host=host,
        port=port,
        camera_id=p["freed_camera_id"],
        rate_hz=p["freed_rate"],
        invert_pan=p["freed_invert_pan"],
        invert_tilt=p["freed_invert_tilt"],
    )
    return FreedPlugin(cfg)


def _make_gamepad(ctx: Any, warn: bool = True) -> GamepadPlugin | None:
    p = ctx.params
    if p.get("gamepad") is None:
        return None
    from ..cli._exit import UsageFailure
    from .gamepad_mapping import MappingError, load_mapping

    try:
        mapping = load_mapping(p.get("gamepad_mapping"))
    except MappingError as exc:
        raise UsageFailure(f"invalid value for --gamepad-mapping: {exc}") from None
    return GamepadPlugin(p["gamepad"] or None, mapping)


def _check(ctx: Any) -> None:
    """All bridge options, before the bus is opened (usage errors exit 2, nothing opened)."""
    for make in (_make_visca, _make_osc, _make_freed, _make_gamepad):
        make(ctx, warn=False)
    if ctx.params.get("gamepad") is not None:  # fail before the bus is opened
        from ..cli._exit import CliError
        from .gamepad import GamepadError, find_gamepad, open_device

        try:
            ctx.params["gamepad"] = ctx.params["gamepad"] or find_gamepad()
            open_device(ctx.params["gamepad"]).close()
        except GamepadError as exc:
            raise CliError(f"--gamepad: {exc}") from None
    if ctx.params.get("osc") is not None:
        try:
            import pythonosc  # noqa: F401
        except ImportError:
            from ..cli._exit import CliError

            raise CliError("--osc needs python-osc: pip install 'djir[bridges]'") from None


def specs(spec_cls: Any) -> list[Any]:
    """The bridges' ``SurfaceSpec`` entries for ``djir serve`` (pass the SurfaceSpec class)."""
    from ..cli._limits import ApiRange
    from . import freed as fm
    from . import osc as om
    from . import visca as vm

    v, o, f = "djir.bridges.visca", "djir.bridges.osc", "djir.bridges.freed"
    visca = [
        click.Option(["--visca"], metavar="HOST:PORT", help="Serve VISCA over IP (UDP; Sony's port is 52381)."),
        click.Option(["--visca-max-speed"], default=120.0, show_default=True, metavar="DEG/S",
                     type=ApiRange(vm.MIN_MAX_SPEED_DPS, vm.MAX_MAX_SPEED_DPS, "deg/s",
                                   source=f"{v}:MIN_MAX_SPEED_DPS,MAX_MAX_SPEED_DPS"),
                     help="Speed of VISCA speed byte 0x18 (byte 1 is 0.5 deg/s)."),
        click.Option(["--visca-drive-timeout"], default=1.0, show_default=True, metavar="S",
                     type=ApiRange(vm.MIN_DRIVE_TIMEOUT_S, vm.MAX_DRIVE_TIMEOUT_S, "s",
                                   source=f"{v}:MIN_DRIVE_TIMEOUT_S,MAX_DRIVE_TIMEOUT_S"),
                     help="A VISCA pan-tilt drive not repeated or stopped within this stops."),
        click.Option(["--visca-lens"], type=click.Choice(["focus", "zoom"]), default="focus", show_default=True,
                     help="Which VISCA lens commands drive the focus motor."),
        click.Option(["--visca-invert-pan"], is_flag=True, help="Swap VISCA left and right (drives, positions)."),
        click.Option(["--visca-invert-tilt"], is_flag=True, help="Swap VISCA up and down."),
    ]  # fmt: skip
    osc_opts = [
        click.Option(["--osc"], metavar="HOST:PORT", help="Receive OSC on this UDP address."),
        click.Option(["--osc-reply"], metavar="HOST:PORT", help="Send OSC telemetry (/djir/attitude ...) here."),
        click.Option(["--osc-rate"], default=10.0, show_default=True, metavar="HZ",
                     type=ApiRange(om.MIN_RATE_HZ, om.MAX_RATE_HZ, "Hz", source=f"{o}:MIN_RATE_HZ,MAX_RATE_HZ"),
                     help="OSC telemetry rate."),
    ]  # fmt: skip
    freed_opts = [
        click.Option(["--freed"], metavar="HOST:PORT", help="Send FreeD D1 camera tracking to this UDP address."),
        click.Option(["--freed-camera-id"], default=1, show_default=True, metavar="N",
                     type=ApiRange(fm.MIN_CAMERA_ID, fm.MAX_CAMERA_ID, integer=True,
                                   source=f"{f}:MIN_CAMERA_ID,MAX_CAMERA_ID"),
                     help="FreeD camera ID."),
        click.Option(["--freed-rate"], default=50.0, show_default=True, metavar="HZ",
                     type=ApiRange(fm.MIN_RATE_HZ, fm.MAX_RATE_HZ, "Hz", source=f"{f}:MIN_RATE_HZ,MAX_RATE_HZ"),
                     help="FreeD messages per second."),
        click.Option(["--freed-invert-pan"], is_flag=True, help="Send FreeD pan as minus the gimbal's yaw."),
        click.Option(["--freed-invert-tilt"], is_flag=True, help="Send FreeD tilt as minus the gimbal's pitch."),
    ]  # fmt: skip
    gamepad = [
        click.Option(["--gamepad"], is_flag=False, flag_value="", default=None, metavar="[DEVICE]",
                     help="Drive with a Linux evdev gamepad (DEVICE: /dev/input/eventN; default: the first pad)."),
        click.Option(["--gamepad-mapping"], metavar="FILE", help="Gamepad mapping, JSON (docs/gamepad.md)."),
    ]  # fmt: skip
    return [
        spec_cls("visca", visca, _make_visca, _check),
        spec_cls("osc", osc_opts, _make_osc),
        spec_cls("freed", freed_opts, _make_freed),
        spec_cls("gamepad", gamepad, _make_gamepad),
    ]
