"""What the bridges share: HOST:PORT parsing, a UDP endpoint, counters that log once."""

from __future__ import annotations

import asyncio
import contextlib
import ipaddress
import logging
from collections import Counter
from collections.abc import Callable, Coroutine
from typing import Any

from ..errors import FieldRangeError

__all__ = ["parse_hostport", "OnceLog", "UdpEndpoint", "cancel_and_wait"]


def parse_hostport(text: str, *, default_port: int | None = None, field: str = "address") -> tuple[str, int]:
    """``HOST:PORT`` (``[v6]:PORT``; ``:PORT`` = 127.0.0.1) -> (host, port).

    Raises FieldRangeError naming ``field``. The host must be an IP address (no name lookup:
    a bridge should not stall on DNS at start)."""
    text = text.strip()
    host, port_s = text, ""
    if text.startswith("["):
        end = text.find("]")
        if end < 0:
            raise FieldRangeError(field, text, "HOST:PORT with [v6] in brackets")
        host, port_s = text[1:end], text[end + 1 :].removeprefix(":")
    elif text.count(":") == 1:
        host, port_s = text.split(":")
    elif text.count(":") > 1:
        raise FieldRangeError(field, text, "HOST:PORT (an IPv6 host goes in brackets: [::1]:PORT)")
    host = host or "127.0.0.1"
    if not port_s:
        if default_port is None:
            raise FieldRangeError(field, text, "HOST:PORT")
        port_s = str(default_port)
    try:
        ipaddress.ip_address(host)
    except ValueError:
        raise FieldRangeError(field, text, "an IP address such as 127.0.0.1 or [::1], then :PORT") from None
    if not port_s.isdigit() or not 0 <= int(port_s) <= 65535:
        raise FieldRangeError(field, text, "a port 0..65535 after the colon")
    return host, int(port_s)


class OnceLog:
    """Counts events per key and logs each key only the first time (a hostile or broken
    client cannot flood the log)."""

    def __init__(self, logger: logging.Logger) -> None:
        self.log = logger
        self.counts: Counter[str] = Counter()

    def __call__(self, key: str, message: str, *args: object) -> None:
        self.counts[key] += 1
        if self.counts[key] == 1:
            self.log.warning(message + " (logged once; counted in stats)", *args)


class _Proto(asyncio.DatagramProtocol):
    def __init__(self, on_datagram: Callable[[bytes, Any], None], on_error: Callable[[Exception], None]) -> None:
        self._on_datagram = on_datagram
        self._on_error = on_error

    def datagram_received(self, data: bytes, addr: Any) -> None:
        self._on_datagram(data, addr)

    def error_received(self, exc: Exception) -> None:
        self._on_error(exc)


class UdpEndpoint:
    """A UDP socket on the loop: ``await open(local=..., remote=...)``, ``send``, ``close``."""

    def __init__(self) -> None:
        self.transport: asyncio.DatagramTransport | None = None
        self.errors = 0
        self.send_errors = 0

    async def open(
        self,
        on_datagram: Callable[[bytes, Any], None],
        *,
        local: tuple[str, int] | None = None,
        remote: tuple[str, int] | None = None,
    ) -> None:
        loop = asyncio.get_running_loop()

        def on_error(exc: Exception) -> None:
            self.errors += 1

        transport, _ = await loop.create_datagram_endpoint(
            lambda: _Proto(on_datagram, on_error), local_addr=local, remote_addr=remote
        )
        self.transport = transport

    @property
    def local(self) -> tuple[str, int]:
        assert self.transport is not None
        sock = self.transport.get_extra_info("sockname")
        return str(sock[0]), int(sock[1])

    def send(self, data: bytes, addr: Any = None) -> None:
        t = self.transport
        if t is None or t.is_closing():
            return
        try:
            t.sendto(data, addr)
        except OSError:
            self.send_errors += 1

    def close(self) -> None:
        if self.transport is not None:
            self.transport.close()


async def cancel_and_wait(*tasks: asyncio.Task[Any] | None) -> None:
    for t in tasks:
        if t is not None:
            t.cancel()
    for t in tasks:
        if t is not None:
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await t


def spawn(coro: Coroutine[Any, Any, None], name: str) -> asyncio.Task[None]:
    return asyncio.get_running_loop().create_task(coro, name=name)
