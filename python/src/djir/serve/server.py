"""Running the app with uvicorn inside our own event loop, as a ``djir serve`` surface plug-in.

We bind the socket ourselves (so ``--http 127.0.0.1:0`` can report the port it got before
serving), run :class:`uvicorn.Server` as a task, and let ``djir serve`` own the signals:
uvicorn's own handlers are turned off, so Ctrl-C and SIGTERM go through the command, which
stops every surface and then the core (releasing control) and exits 0.
"""

from __future__ import annotations

import asyncio
import contextlib
import socket
from collections.abc import Iterator
from typing import Any

import uvicorn

from ..cli.listen import is_loopback, parse_listen, url_for
from ..core import GimbalCore
from .app import WS_MAX_MESSAGE, ServeOptions, create_app
from .security import Guard

__all__ = ["HttpSurface", "parse_listen", "is_loopback", "url_for"]


class _Server(uvicorn.Server):
    """uvicorn without its signal handling (``djir serve`` owns SIGINT/SIGTERM)."""

    @contextlib.contextmanager
    def capture_signals(self) -> Iterator[None]:
        yield

    def install_signal_handlers(self) -> None:  # uvicorn < 0.29
        pass


class HttpSurface:
    """The HTTP/WebSocket API and the dashboard, as a plug-in of ``djir serve``."""

    name = "http"

    def __init__(self, host: str, port: int, options: ServeOptions) -> None:
        self.host = host
        self.port = port
        self.options = options
        self.url: str | None = None
        self._server: _Server | None = None
        self._task: asyncio.Task[Any] | None = None
        self._sock: socket.socket | None = None

    async def start(self, core: GimbalCore) -> str:
        app = create_app(core, self.options)
        guard = Guard(app, token=self.options.token, loopback=self.options.loopback, max_body=self.options.max_body)
        app.state.guard_stats = guard.stats
        family = socket.AF_INET6 if ":" in self.host else socket.AF_INET
        # IPPROTO_TCP explicitly: asyncio sets TCP_NODELAY on accepted connections only for
        # sockets whose proto says TCP (proto 0 left Nagle on: +40 ms per keep-alive response)
        sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
        try:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            sock.bind((self.host, self.port))
            sock.listen(128)
            sock.setblocking(False)
        except OSError:
            sock.close()
            raise
        self._sock = sock
        port = sock.getsockname()[1]
        config = uvicorn.Config(
            guard,
            log_level="warning",
            access_log=False,
            lifespan="off",
            ws="websockets-sansio" if _has_sansio() else "websockets",
            http="h11",
            ws_max_size=WS_MAX_MESSAGE,
            ws_ping_interval=5.0,
            ws_ping_timeout=5.0,
            timeout_keep_alive=10,
            timeout_graceful_shutdown=2,
            limit_concurrency=512,
            h11_max_incomplete_event_size=16 * 1024,
            server_header=False,
        )
        self._server = _Server(config)
        self._task = asyncio.create_task(self._server.serve(sockets=[sock]), name="djir-serve-http")
        while not self._server.started:
            if self._task.done():
                self._task.result()  # raises why it could not start
                raise RuntimeError("the HTTP server stopped while starting")
            await asyncio.sleep(0.01)
        self.url = url_for(self.host, port)
        self.port = port
        return self.url

    @property
    def task(self) -> asyncio.Task[Any] | None:
        return self._task

    async def stop(self) -> None:
        server, task = self._server, self._task
        if server is None or task is None:
            return
        server.should_exit = True
        try:
            await asyncio.wait_for(asyncio.shield(task), 5.0)
        except (asyncio.TimeoutError, TimeoutError):
            server.force_exit = True
            task.cancel()
            with contextlib.suppress(BaseException):
                await task
        except Exception:
            pass
        if self._sock is not None:
            self._sock.close()


def _has_sansio() -> bool:
    try:
        import uvicorn.protocols.websockets.websockets_sansio_impl  # noqa: F401
    except ImportError:
        return False
    return True
