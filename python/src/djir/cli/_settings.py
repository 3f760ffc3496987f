"""Global options shared by every subcommand, and where the bus settings come from.

Precedence, highest first: the command line, the ``DJIR_*`` environment variables,
python-can's own configuration (``CAN_INTERFACE``/``CAN_CHANNEL``/``CAN_BITRATE`` and the
``[default]`` section of ``~/can.conf``, ``/etc/can.conf``, ``~/.can`` or ``~/.canrc``), then the defaults
(bitrate 1000000). The options are accepted both before and after the subcommand name
(``djir --json angles`` and ``djir angles --json``), because both are natural to type.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TypeVar

import click

from ..angle_order import LegacyAngleOrder
from ._exit import usage_error
from ._limits import cli_range, timeout_range

__all__ = [
    "Settings",
    "BusConfig",
    "global_options",
    "get_settings",
    "DEFAULT_BITRATE",
    "DEFAULT_TIMEOUT",
    "ENV_INTERFACE",
    "ENV_CHANNEL",
    "ENV_BITRATE",
    "ENV_TIMEOUT",
    "ENV_SLCAN_WAIT",
    "ENV_LEGACY_ANGLE_ORDER",
    "slcan_wait",
]

DEFAULT_BITRATE = 1_000_000
DEFAULT_TIMEOUT = 1.0
ENV_INTERFACE = "DJIR_INTERFACE"
ENV_CHANNEL = "DJIR_CHANNEL"
ENV_BITRATE = "DJIR_BITRATE"
ENV_TIMEOUT = "DJIR_TIMEOUT"
ENV_SLCAN_WAIT = "DJIR_SLCAN_WAIT"
ENV_LEGACY_ANGLE_ORDER = "DJIR_LEGACY_ANGLE_ORDER"
#: Interfaces python-can cannot open without a channel.
NEEDS_CHANNEL = ("slcan", "socketcan")

F = TypeVar("F", bound=Callable[..., Any])


@dataclass
class BusConfig:
    """What :func:`can.Bus` gets. ``extra`` holds further keys from python-can's config."""

    interface: str
    channel: str | None
    bitrate: int | None
    extra: dict[str, Any] = field(default_factory=dict)
    #: slcan: seconds to wait after opening the port (None: :func:`slcan_wait` decides).
    slcan_wait: float | None = None

    def kwargs(self) -> dict[str, Any]:
        out: dict[str, Any] = dict(self.extra)
        out["interface"] = self.interface
        if self.channel is not None:
            out["channel"] = self.channel
        if self.bitrate is not None and self.interface != "virtual":
            out["bitrate"] = self.bitrate
        if self.interface == "slcan":
            # --slcan-wait / DJIR_SLCAN_WAIT, else python-can's config (sleep_after_open), else automatic.
            configured = out.get("sleep_after_open")
            if self.slcan_wait is not None:
                out["sleep_after_open"] = self.slcan_wait
            elif configured is not None:
                try:
                    out["sleep_after_open"] = float(configured)
                except ValueError:
                    raise usage_error(
                        f"python-can configuration: sleep_after_open={configured!r} is not a number"
                    ) from None
            else:
                wait = slcan_wait(self.channel)
                if wait is not None:
                    out["sleep_after_open"] = wait
        return out

    def describe(self) -> str:
        return f"interface {self.interface!r}, channel {self.channel!r}"


@dataclass
class Settings:
    """The global options after parsing (``ctx.obj`` of every command)."""

    interface: str | None = None
    channel: str | None = None
    bitrate: int | None = None
    sim: bool = False
    json: bool = False
    timeout: float = DEFAULT_TIMEOUT
    verbose: int = 0
    #: ``--slcan-wait``: seconds to wait after opening an slcan port (None: automatic).
    slcan_wait: float | None = None
    #: ``--legacy-angle-order``: how legacy-layout 0E/02 replies are read (client option
    #: ``Gimbal(legacy_angle_order=...)``; the document's order by default).
    legacy_angle_order: str = LegacyAngleOrder.YAW_ROLL_PITCH.value
    #: The virtual-bus channel of ``--sim`` (unique per process, so parallel runs never meet).
    sim_channel: str = field(default_factory=lambda: f"djir-sim-{os.getpid()}-{uuid.uuid4().hex[:8]}")

    def bus_config(self) -> BusConfig:
        """Resolve the bus from options, environment and python-can's configuration."""
        if self.sim:
            return BusConfig("virtual", self.sim_channel, None)
        import can
        import can.util

        given: dict[str, Any] = {}
        if self.interface:
            given["interface"] = self.interface
        if self.channel:
            given["channel"] = self.channel
        if self.bitrate is not None:
            given["bitrate"] = self.bitrate
        try:
            cfg: dict[str, Any] = dict(can.util.load_config(config=given))
        except can.CanInterfaceNotImplementedError:
            if not self.interface and not _configured_interface():
                raise usage_error(
                    "no CAN adapter given: pass --interface and --channel (or set "
                    f"{ENV_INTERFACE}/{ENV_CHANNEL}, or python-can's ~/.canrc), or use --sim for the "
                    "built-in emulator. Example: djir --interface socketcan --channel can0 version"
                ) from None
            name = self.interface or _configured_interface()
            valid = ", ".join(sorted(can.VALID_INTERFACES))
            raise usage_error(
                f"invalid value for --interface: {name!r} is not a python-can interface ({valid})"
            ) from None
        except ValueError as exc:  # python-can's own config validation
            raise usage_error(f"python-can configuration: {exc}") from None
        interface = str(cfg.pop("interface"))
        channel = cfg.pop("channel", None)
        bitrate = cfg.pop("bitrate", None)
        extra = {k: v for k, v in cfg.items() if v is not None}
        if channel is None and interface in NEEDS_CHANNEL:
            example = "/dev/ttyACM0" if interface == "slcan" else "can0"
            raise usage_error(
                f"--interface {interface} needs --channel (or {ENV_CHANNEL}): "
                f"the adapter's {'serial device' if interface == 'slcan' else 'network interface'}, "
                f"e.g. --channel {example}"
            )
        return BusConfig(
            interface,
            None if channel is None else str(channel),
            int(bitrate) if bitrate is not None else DEFAULT_BITRATE,
            extra,
            slcan_wait=self.slcan_wait,
        )


def slcan_wait(channel: str | None) -> float | None:
    """The default wait after opening an slcan port: none for a pseudo-terminal (the
    emulator's, ``djir sim --pty``, also through a ``--link`` symlink), else python-can's own
    (2 s, for boards that reset when the port opens). None: python-can's default."""
    if channel is None:
        return None
    path = channel.split("@", 1)[0]
    if os.path.realpath(path).startswith("/dev/pts/"):
        return 0.0
    return None


def _configured_interface() -> str | None:
    import can.util

    for source in (can.util.load_environment_config(), can.util.load_file_config()):
        value = source.get("interface") or source.get("bustype")
        if value:
            return str(value)
    return None


def get_settings(ctx: click.Context | None = None) -> Settings:
    ctx = ctx or click.get_current_context()
    return ctx.ensure_object(Settings)


def _setter(name: str, *, subcommand: bool) -> Callable[[click.Context, click.Parameter, Any], None]:
    def callback(ctx: click.Context, param: click.Parameter, value: Any) -> None:
        settings = get_settings(ctx)
        if subcommand:
            # After the subcommand name: only what was actually typed overrides the group's value.
            source = ctx.get_parameter_source(param.name or "")
            if source is not click.core.ParameterSource.COMMANDLINE:
                return
        if name == "verbose":
            settings.verbose = max(settings.verbose, int(value))
        elif value is not None:
            setattr(settings, name, value)

    return callback


def global_options(*, subcommand: bool) -> Callable[[F], F]:
    """The bus and output options. On the group they also read the ``DJIR_*`` variables."""

    def env(name: str) -> str | None:
        return None if subcommand else name

    def decorate(f: F) -> F:
        opts = [
            click.option(
                "--interface",
                "-i",
                metavar="NAME",
                envvar=env(ENV_INTERFACE),
                expose_value=False,
                callback=_setter("interface", subcommand=subcommand),
                help="python-can interface: socketcan, slcan, gs_usb, pcan, kvaser, virtual, ... "
                f"[env {ENV_INTERFACE}]",
            ),
            click.option(
                "--channel",
                "-c",
                metavar="NAME",
                envvar=env(ENV_CHANNEL),
                expose_value=False,
                callback=_setter("channel", subcommand=subcommand),
                help=f"Adapter channel: can0, /dev/ttyACM0, PCAN_USBBUS1, ... [env {ENV_CHANNEL}]",
            ),
            click.option(
                "--bitrate",
                "-b",
                type=click.IntRange(10_000, 1_000_000),
                metavar="BIT/S",
                envvar=env(ENV_BITRATE),
                expose_value=False,
                callback=_setter("bitrate", subcommand=subcommand),
                help=f"CAN bitrate; the gimbal uses 1000000 [default: 1000000; env {ENV_BITRATE}]",
            ),
            click.option(
                "--sim",
                is_flag=True,
                default=None,
                expose_value=False,
                callback=_setter("sim", subcommand=subcommand),
                help="Talk to the built-in emulator on an in-process virtual bus (no hardware).",
            ),
            click.option(
                "--json",
                "json_",
                is_flag=True,
                default=None,
                expose_value=False,
                callback=_setter("json", subcommand=subcommand),
                help="Machine-readable output: JSON (one object per line for streams).",
            ),
            click.option(
                "--slcan-wait",
                type=cli_range(0.0, 10.0, "s", why="a serial adapter's start-up time"),
                metavar="SECONDS",
                envvar=env(ENV_SLCAN_WAIT),
                expose_value=False,
                callback=_setter("slcan_wait", subcommand=subcommand),
                help="slcan: wait this long after opening the port, for boards that reset on open "
                f"[default: 0 for pseudo-terminals, else python-can's 2 s; env {ENV_SLCAN_WAIT}]",
            ),
            click.option(
                "--timeout",
                "-t",
                type=timeout_range(),
                metavar="SECONDS",
                envvar=env(ENV_TIMEOUT),
                expose_value=False,
                callback=_setter("timeout", subcommand=subcommand),
                help=f"How long to wait for each reply [default: {DEFAULT_TIMEOUT}; env {ENV_TIMEOUT}]",
            ),
            click.option(
                "--legacy-angle-order",
                type=click.Choice([o.value for o in LegacyAngleOrder]),
                envvar=env(ENV_LEGACY_ANGLE_ORDER),
                expose_value=False,
                callback=_setter("legacy_angle_order", subcommand=subcommand),
                help="Axis order of legacy-layout 0E/02 angle replies; yaw_pitch_roll if roll and pitch "
                f"look swapped on old firmware [default: yaw_roll_pitch, the document's; env {ENV_LEGACY_ANGLE_ORDER}]",
            ),
            click.option(
                "--verbose",
                "-v",
                count=True,
                expose_value=False,
                callback=_setter("verbose", subcommand=subcommand),
                help="Log every CAN frame sent and received (and the packets they form) on stderr.",
            ),
        ]
        for opt in reversed(opts):
            f = opt(f)
        return f

    return decorate
