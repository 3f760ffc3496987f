"""``djir serve``: one process owns the gimbal; the web dashboard, the HTTP/WebSocket API and
every other surface plug-in drive it through one :class:`~djir.core.GimbalCore`.

The first line on stdout is the dashboard's URL (``--http 127.0.0.1:0`` picks a free
port), so scripts can find it. Ctrl-C and SIGTERM stop every surface, release control and
exit 0.

Surfaces are plug-ins: :data:`SURFACES` lists a :class:`SurfaceSpec` per kind (the HTTP one
here; the bridges and the ROS 2 node add theirs with one line in that list: the options
are attached to the command when this module is imported, so appending later has no
effect). A spec contributes its command-line options and a factory that returns a
:class:`SurfacePlugin` (``start(core)`` / ``stop()``), or None when its options leave it
off; ``check`` validates the options before the bus is opened. Keep the spec's module
light (click only) and import heavy libraries inside ``make``. Plug-ins start in list order
after the core and stop in reverse order before it (also on Ctrl-C/SIGTERM, and if one
fails to start); they never touch the gimbal except through core surfaces::

    VISCA_SURFACE = SurfaceSpec(
        "visca", [click.Option(["--visca"], metavar="HOST:PORT", help="...")], make_visca, check_visca
    )
    SURFACES: list[SurfaceSpec] = [HTTP_SURFACE, VISCA_SURFACE]
"""

from __future__ import annotations

import asyncio
import signal
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import click

from ._exit import CliError, UsageFailure
from ._limits import ApiRange
from ._session import run
from ._settings import Settings, get_settings, global_options
from .listen import is_loopback, parse_listen

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal
    from ..core import GimbalCore

__all__ = ["serve_cmd", "SURFACES", "SurfaceSpec", "SurfacePlugin", "ServeContext", "ENV_TOKEN", "DEFAULT_HTTP"]

ENV_TOKEN = "DJIR_SERVE_TOKEN"
DEFAULT_HTTP = "127.0.0.1:8042"


class SurfacePlugin(Protocol):
    """A control surface run by ``djir serve``. ``start`` returns a line describing where it
    listens (printed on stderr; the HTTP surface's URL is also stdout's first line)."""

    name: str

    async def start(self, core: GimbalCore) -> str | None: ...
    async def stop(self) -> None: ...


@dataclass
class ServeContext:
    """What every factory gets besides its own options."""

    settings: Settings
    token: str | None
    params: dict[str, Any] = field(default_factory=dict)


@dataclass
class SurfaceSpec:
    """A plug-in kind: its options (added to ``djir serve``) and its factory. ``check`` runs
    before the bus is opened and raises :class:`click.UsageError` for bad options."""

    name: str
    options: list[click.Option]
    make: Callable[[ServeContext], SurfacePlugin | None]
    check: Callable[[ServeContext], None] | None = None


def _check_http(ctx: ServeContext) -> None:
    try:
        host, _port = parse_listen(ctx.params["http"])
    except ValueError as exc:
        raise UsageFailure(f"invalid value for --http: {exc}") from None
    if not is_loopback(host) and ctx.token is None:
        raise UsageFailure(
            f"refusing to listen on {host} without a token: anyone who can reach it could move the gimbal.\n"
            f"Set a token with --token TOKEN or the {ENV_TOKEN} environment variable (clients then send "
            "'Authorization: Bearer TOKEN'), or listen on loopback only (--http 127.0.0.1:8042)."
        )


def _make_http(ctx: ServeContext) -> SurfacePlugin:
    from ..serve.app import ServeOptions
    from ..serve.server import HttpSurface

    host, port = parse_listen(ctx.params["http"])
    opts = ServeOptions(token=ctx.token, loopback=is_loopback(host))
    return HttpSurface(host, port, opts)


HTTP_SURFACE = SurfaceSpec(
    "http",
    [
        click.Option(
            ["--http", "http"],
            default=DEFAULT_HTTP,
            show_default=True,
            metavar="HOST:PORT",
            help="Where the dashboard and API listen; port 0 picks a free one. Non-loopback needs --token.",
        )
    ],
    _make_http,
    _check_http,
)

#: The surface plug-ins of ``djir serve``, started in this order (HTTP first: its URL is
#: the first line on stdout). Bridges and the ROS 2 node append theirs.
SURFACES: list[SurfaceSpec] = [HTTP_SURFACE]

# --- bridges: VISCA, OSC, FreeD, gamepad (djir.bridges.serve_plugins; owned by the bridges) ---
from ..bridges.serve_plugins import specs as _bridge_specs  # noqa: E402

SURFACES += _bridge_specs(SurfaceSpec)


def _validate_token(token: str | None) -> str | None:
    if token is None or token == "":
        return None
    if len(token) > 256 or not all(33 <= ord(c) <= 126 for c in token):
        raise UsageFailure("invalid token: use 1..256 visible ASCII characters (no spaces)")
    return token


def _serve_options(f: Callable[..., Any]) -> Callable[..., Any]:
    for spec in reversed(SURFACES):
        for opt in reversed(spec.options):
            f.__click_params__ = [*getattr(f, "__click_params__", []), opt]  # type: ignore[attr-defined]
    return f


def _core_range(lo: str, hi: str, unit: str) -> ApiRange:
    def bounds() -> tuple[float, float]:
        from ..core import core

        return (float(getattr(core, lo)), float(getattr(core, hi)))

    return ApiRange(bounds, unit=unit, source=f"djir.core.core:{lo},{hi}")


@click.command("serve")
@click.option(
    "--token",
    envvar=ENV_TOKEN,
    metavar="TOKEN",
    help=f"Require 'Authorization: Bearer TOKEN' on every request (page: ?token=TOKEN) [env {ENV_TOKEN}].",
)
@click.option(
    "--lock-owner",
    type=_core_range("LOCK_OWNER_MIN_S", "LOCK_OWNER_MAX_S", "seconds"),
    default=0.0,
    show_default=True,
    metavar="SECONDS",
    help="Refuse other clients' motion for this long after the owner's last command (0: last writer wins).",
)
@click.option(
    "--poll-hz",
    type=_core_range("POLL_MIN_HZ", "POLL_MAX_HZ", "Hz"),
    default=50.0,
    show_default=True,
    metavar="HZ",
    help="How often the attitude is read from the gimbal.",
)
@click.option(
    "--presets",
    "presets_file",
    type=click.Path(dir_okay=False),
    metavar="FILE",
    help="Preset file shared with `djir preset` [default: ~/.config/djir/presets.json; env DJIR_PRESETS].",
)
@global_options(subcommand=True)
@_serve_options
def serve_cmd(token: str | None, lock_owner: float, poll_hz: float, presets_file: str | None, **params: Any) -> None:
    """Serve the web dashboard, the REST + WebSocket API and other surfaces on one gimbal.

    \b
    Examples:
      djir serve --sim                              # emulator; open http://127.0.0.1:8042/
      djir serve -i slcan -c /dev/ttyACM0 --http 127.0.0.1:0
      DJIR_SERVE_TOKEN=s3cret djir serve --http 0.0.0.0:8042 -i socketcan -c can0
    """
    settings = get_settings()
    ctx = ServeContext(settings, _validate_token(token), dict(params))
    for spec in SURFACES:
        if spec.check is not None:
            spec.check(ctx)
    try:
        import djir.serve  # noqa: F401  (FastAPI, uvicorn, websockets)
    except ImportError as exc:
        raise CliError(f"djir serve needs the serve extra: pip install 'djir[serve]' ({exc})") from None

    from ..core import CoreConfig
    from ..motion import PresetStore

    config = CoreConfig(lock_owner_s=lock_owner, poll_hz=poll_hz)
    presets = PresetStore(presets_file)

    async def body(g: Gimbal) -> None:
        from ..core import GimbalCore

        loop = asyncio.get_running_loop()
        stop = asyncio.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, stop.set)
        plugins: list[SurfacePlugin] = []
        try:
            async with GimbalCore(g, config, presets=presets) as core:
                try:
                    for spec in SURFACES:
                        plugin = spec.make(ctx)
                        if plugin is None:
                            continue
                        where = await plugin.start(core)
                        plugins.append(plugin)
                        if spec is HTTP_SURFACE and where:
                            sys.stdout.write(where + "\n")
                            sys.stdout.flush()
                            hint = " (browsers: add ?token=TOKEN)" if ctx.token else ""
                            click.echo(f"djir serve: dashboard and API at {where}{hint}; Ctrl-C to stop", err=True)
                        elif where:
                            click.echo(f"djir serve: {plugin.name}: {where}", err=True)
                    waiters = [asyncio.ensure_future(stop.wait())]
                    waiters += [t for p in plugins if (t := getattr(p, "task", None)) is not None]
                    await asyncio.wait(waiters, return_when=asyncio.FIRST_COMPLETED)
                    waiters[0].cancel()
                finally:
                    for plugin in reversed(plugins):
                        try:
                            await plugin.stop()
                        except Exception as exc:  # stopping the others and the core matters more
                            click.echo(f"djir serve: stopping {plugin.name} failed: {exc}", err=True)
            click.echo("djir serve: stopped; control released", err=True)
        except OSError as exc:
            raise UsageFailure(f"cannot listen: {exc}") from None
        finally:
            for sig in (signal.SIGINT, signal.SIGTERM):
                loop.remove_signal_handler(sig)

    run(settings, body)
