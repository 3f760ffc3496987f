"""Running one command against a gimbal: bus, client session, signals, and errors as exit codes.

Commands validate their arguments *before* calling :func:`run` (building the codec
objects raises :class:`~djir.errors.FieldRangeError`, which becomes exit 2), so a bad value
never opens the adapter, let alone sends a frame. :func:`run` then opens the bus (and the
``--sim`` emulator), starts a :class:`~djir.client.gimbal.Gimbal` session, which asks for
the version and so proves a gimbal answers, runs the command's coroutine, and closes
everything on every path.

The one exit path, whatever ends the command:

- **Ctrl-C and SIGTERM** cancel the command's coroutine (asyncio does it for SIGINT; a
  loop signal handler does the same for SIGTERM, so ``systemctl stop``, ``docker stop`` and
  ``timeout`` stop a command as Ctrl-C does). Its ``async with`` blocks and ``finally``
  clauses then release what it holds: zero speed and release, joystick centred, push
  disabled, auto-tune stopped. Exit 130 (Ctrl-C) or 143 (SIGTERM).
- **The adapter vanishing** (USB pulled, emulator killed) fails the session; the coroutine
  is raced against :meth:`Gimbal.wait_failed`, so even a command that is only sleeping
  (``speed --for 60``, ``move --wait``) is cancelled at once, and the command exits 3 with
  one message naming interface and channel.
- Closing the session and the bus never raises a second error (see ``_bus.py``).
"""

from __future__ import annotations

import asyncio
import contextlib
import signal
from collections.abc import Awaitable, Callable, Iterator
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
from ._bus import adapter_hint, bus_session, log
from ._exit import (
    TIMEOUT_CAUSES,
    AdapterError,
    CliError,
    GimbalRefusedError,
    NoReplyError,
    Terminated,
    range_error,
)
from ._settings import BusConfig, Settings

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["run", "validate", "jsonable", "until_failed", "sigterm_as_interrupt", "adapter_gone"]

T = TypeVar("T")


def validate(build: Callable[[], T], options: dict[str, str] | None = None) -> T:
    """Build a codec object from arguments; a :class:`FieldRangeError` is exit 2."""
    try:
        return build()
    except FieldRangeError as exc:
        raise range_error(exc, options) from None


async def until_failed(g: Gimbal, work: Awaitable[T]) -> T:
    """Run ``work`` until it ends or the session fails, whichever comes first. On a
    failure, ``work`` is cancelled (so its cleanup runs) and the transport error raised."""
    task = asyncio.ensure_future(work)
    failed = asyncio.ensure_future(g.wait_failed())
    try:
        await asyncio.wait({task, failed}, return_when=asyncio.FIRST_COMPLETED)
    except BaseException:  # cancelled (Ctrl-C, SIGTERM): let the work clean up first
        failed.cancel()
        task.cancel()
        with contextlib.suppress(BaseException):
            await task
        raise
    if task.done():
        failed.cancel()
        return task.result()
    task.cancel()
    with contextlib.suppress(BaseException):
        await task
    err = failed.result()
    assert err is not None  # wait_failed() without a timeout returns only an error
    raise err


def adapter_gone(cfg: BusConfig, exc: BaseException) -> AdapterError:
    """Exit 3 for an adapter that failed under a running command."""
    detail = str(exc) or type(exc).__name__
    if not isinstance(exc, TransportError):
        detail = f"CAN adapter {cfg.describe()}: {type(exc).__name__}: {detail}"
    return AdapterError(f"{detail}\n{adapter_hint(cfg)}")


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """For commands without an event loop (``sniff``): SIGTERM raises KeyboardInterrupt,
    so it ends the command exactly as Ctrl-C does."""

    def on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, on_term)
    except ValueError:  # not the main thread (an embedding program): leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run(settings: Settings, body: Callable[[Gimbal], Awaitable[T]], *, check: bool = True) -> T:
    """Open a session, run ``body(gimbal)``, map every failure to its exit code."""
    from ..client.gimbal import Gimbal

    cfg = settings.bus_config()
    terminated = False

    async def main() -> T:
        nonlocal terminated
        loop = asyncio.get_running_loop()
        me = asyncio.current_task()

        def on_term() -> None:
            nonlocal terminated
            if not terminated and me is not None:
                terminated = True
                me.cancel()

        try:
            loop.add_signal_handler(signal.SIGTERM, on_term)
        except (NotImplementedError, RuntimeError, ValueError):  # Windows, or not the main thread
            pass
        try:
            with bus_session(settings) as bus:
                g = Gimbal(
                    bus,
                    timeout=settings.timeout,
                    interface=cfg.interface,
                    channel=cfg.channel,
                    legacy_angle_order=settings.legacy_angle_order,
                )
                try:
                    await g.start(check=check)
                    return await until_failed(g, body(g))
                finally:
                    await _close(g)
        finally:
            with contextlib.suppress(Exception):
                loop.remove_signal_handler(signal.SIGTERM)

    try:
        return asyncio.run(main())
    except asyncio.CancelledError:
        if terminated:
            raise Terminated() from None
        raise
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
        raise adapter_gone(cfg, exc) from None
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


async def _close(g: Gimbal) -> None:
    """Close the session (releasing streams) without letting a close failure replace the
    command's own error."""
    try:
        await g.close()
    except Exception as exc:
        log.debug("closing the session failed (ignored): %s: %s", type(exc).__name__, exc)


def jsonable(value: Any) -> Any:
    """Client result dataclasses and enums as JSON values."""
    import dataclasses
    import enum

    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return value.name.lower()
    return value
