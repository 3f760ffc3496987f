"""Running one command against a gimbal: bus, client session, and errors as exit codes.

Commands validate their arguments *before* calling :func:`run` (building the codec
objects raises :class:`~djir.errors.FieldRangeError`, which becomes exit 2), so a bad value
never opens the adapter, let alone sends a frame. :func:`run` then opens the bus (and the
``--sim`` emulator), starts a :class:`~djir.client.gimbal.Gimbal` session, which asks for
the version and so proves a gimbal answers, runs the command's coroutine, and closes
everything on every path. asyncio turns Ctrl-C into cancellation of that coroutine, so
streams release control before the process exits 130.
"""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Callable
from typing import TYPE_CHECKING, Any, TypeVar

from ..errors import (
    AutoTuneFailedError,
    ClientClosedError,
    CommandTimeoutError,
    DjirError,
    FieldRangeError,
    GimbalRejectedError,
    NotReadyError,
    ProtocolError,
    TransportError,
)
from ._bus import adapter_hint, bus_session
from ._exit import TIMEOUT_CAUSES, AdapterError, CliError, GimbalRefusedError, NoReplyError, range_error
from ._settings import Settings

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["run", "validate"]

T = TypeVar("T")


def validate(build: Callable[[], T], options: dict[str, str] | None = None) -> T:
    """Build a codec object from arguments; a :class:`FieldRangeError` is exit 2."""
    try:
        return build()
    except FieldRangeError as exc:
        raise range_error(exc, options) from None


def run(settings: Settings, body: Callable[[Gimbal], Awaitable[T]], *, check: bool = True) -> T:
    """Open a session, run ``body(gimbal)``, map every failure to its exit code."""
    from ..client.gimbal import Gimbal

    cfg = settings.bus_config()

    async def main() -> T:
        with bus_session(settings) as bus:
            g = Gimbal(bus, timeout=settings.timeout, interface=cfg.interface, channel=cfg.channel)
            try:
                await g.start(check=check)
                return await body(g)
            finally:
                await g.close()

    try:
        return asyncio.run(main())
    except CliError:
        raise
    except TransportError as exc:
        cause = exc.__cause__
        if isinstance(cause, CommandTimeoutError):
            tries = "" if cause.attempts == 1 else f" (each of {cause.attempts} attempts)"
            raise NoReplyError(
                f"no gimbal answered the version request on {cfg.describe()} within {settings.timeout:g} s"
                f"{tries}.\n{TIMEOUT_CAUSES}"
            ) from None
        raise AdapterError(f"{exc}\n{adapter_hint(cfg)}") from None
    except CommandTimeoutError as exc:
        raise NoReplyError(f"{exc}.\n{TIMEOUT_CAUSES}") from None
    except GimbalRejectedError as exc:
        raise GimbalRefusedError(str(exc)) from None
    except FieldRangeError as exc:  # normally caught by validate() before connecting
        raise range_error(exc) from None
    except (NotReadyError, AutoTuneFailedError, ProtocolError, ClientClosedError) as exc:
        raise CliError(str(exc)) from None
    except DjirError as exc:
        raise CliError(str(exc)) from None


def jsonable(value: Any) -> Any:
    """Client result dataclasses and enums as JSON values."""
    import dataclasses
    import enum

    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return value.name.lower()
    return value
