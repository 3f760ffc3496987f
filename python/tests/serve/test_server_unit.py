"""Pieces of ``djir serve`` in this process: listen-address parsing, and the listening
socket (regression: without IPPROTO_TCP asyncio left Nagle on, +40 ms per keep-alive reply)."""

from __future__ import annotations

import socket

import httpx
import pytest

from djir.core import CoreConfig, GimbalCore
from djir.serve import HttpSurface, ServeOptions, is_loopback, parse_listen, url_for


@pytest.mark.parametrize(
    ("text", "want"),
    [("127.0.0.1:8042", ("127.0.0.1", 8042)), ("[::1]:0", ("::1", 0)), ("localhost:80", ("localhost", 80))],
)
def test_parse_listen(text: str, want: tuple[str, int]) -> None:
    assert parse_listen(text) == want


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("8042", "HOST:PORT"),
        ("::1:80", "brackets"),
        ("h:x", "not a number"),
        ("h:70000", "0..65535"),
        ("[::1]", "[IPV6]"),
    ],
)
def test_parse_listen_errors_say_what_is_wrong(text: str, problem: str) -> None:
    with pytest.raises(ValueError, match=problem.replace("[", r"\[")):
        parse_listen(text)


def test_loopback_and_urls() -> None:
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost") and is_loopback("127.5.0.1")
    assert not is_loopback("0.0.0.0") and not is_loopback("::") and not is_loopback("example.com")
    assert url_for("::1", 8042) == "http://[::1]:8042/"


async def test_listening_socket_is_tcp_so_replies_are_not_delayed_by_nagle() -> None:
    async with GimbalCore.open(sim=True, config=CoreConfig(poll_hz=10)) as core:
        http = HttpSurface("127.0.0.1", 0, ServeOptions())
        url = await http.start(core)
        try:
            assert http._sock is not None and http._sock.proto == socket.IPPROTO_TCP
            async with httpx.AsyncClient(base_url=url) as c:
                for _ in range(3):  # keep-alive: the same connection each time
                    assert (await c.get("/api/state")).json()["connected"] is True
        finally:
            await http.stop()
