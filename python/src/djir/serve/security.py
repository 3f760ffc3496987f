"""The ASGI layer in front of the app: bearer token, Host/Origin checks, body size limit,
security headers. Pure ASGI (no framework), so it covers every route, the static files,
the OpenAPI document and the WebSocket alike.

* **Token.** With a token set, every request needs ``Authorization: Bearer <token>``. A
  browser cannot put a header on a page load or a WebSocket, so two more ways are accepted
  there only: ``?token=<token>`` on the page (``/``) and on ``/api/ws``, and the
  ``djir_token`` cookie (HttpOnly, SameSite=Strict) that a successful page load sets, for
  the page and its static files. The REST API takes the header only (no ambient
  credentials, so no cross-site request forgery). Otherwise: 401, nothing moves.
* **Host** (DNS rebinding): on a loopback bind the ``Host`` header must name a loopback
  host, else 400 naming the header.
* **Origin**: a request that carries an ``Origin`` header (browsers do for WebSockets and
  cross-site requests) must come from the same host and port, else 403. There is no CORS
  at all: no ``Access-Control-Allow-Origin`` header is ever sent.
* **Size**: request bodies over ``max_body`` bytes get 413 (checked on the
  Content-Length and on what actually arrives); POST/PUT bodies must be
  ``application/json`` (415 otherwise: no "simple" cross-site form posts).
"""

from __future__ import annotations

import hmac
import json
from collections.abc import Awaitable, Callable, MutableMapping
from dataclasses import dataclass, field
from http.cookies import SimpleCookie
from typing import Any
from urllib.parse import parse_qs, urlsplit

__all__ = ["Guard", "GuardStats", "COOKIE", "LOOPBACK_HOSTS"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]

COOKIE = "djir_token"
LOOPBACK_HOSTS = frozenset({"127.0.0.1", "localhost", "::1", "[::1]"})

_SECURITY_HEADERS = [
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"DENY"),
    (b"referrer-policy", b"no-referrer"),
    (
        b"content-security-policy",
        b"default-src 'self'; connect-src 'self'; img-src 'self' data:; style-src 'self'; "
        b"script-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'",
    ),
]


@dataclass
class GuardStats:
    unauthorized: int = 0
    bad_host: int = 0
    bad_origin: int = 0
    too_large: int = 0
    bad_content_type: int = 0

    def as_dict(self) -> dict[str, int]:
        return dict(self.__dict__)


def _host_only(host: str) -> str:
    host = host.strip().lower()
    if host.startswith("["):
        return host[: host.find("]") + 1] if "]" in host else host
    return host.rsplit(":", 1)[0] if host.count(":") == 1 else host


@dataclass
class Guard:
    """Wraps the app. ``token`` None: no authentication (loopback only, enforced at start).
    ``loopback``: the server is bound to a loopback address (then Host must be loopback)."""

    app: ASGIApp
    token: str | None = None
    loopback: bool = True
    max_body: int = 16 * 1024
    #: Larger limits for some paths (a keyframe sequence may be long).
    path_limits: dict[str, int] = field(default_factory=lambda: {"/api/sequences/run": 256 * 1024})
    stats: GuardStats = field(default_factory=GuardStats)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        path: str = scope.get("path", "/")
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        host = headers.get("host", "")

        if self.loopback and _host_only(host) not in LOOPBACK_HOSTS:
            self.stats.bad_host += 1
            await self._reject(
                scope, send, 400, f"Host header {host!r} is not a loopback name (127.0.0.1, localhost, [::1])"
            )
            return
        origin = headers.get("origin")
        if origin is not None and origin != "null":
            o = urlsplit(origin)
            if o.netloc.lower() != host.lower():
                self.stats.bad_origin += 1
                await self._reject(scope, send, 403, f"cross-origin request from {origin!r} refused (no CORS)")
                return
        elif origin == "null":
            self.stats.bad_origin += 1
            await self._reject(scope, send, 403, "requests with Origin: null are refused")
            return

        set_cookie = False
        if self.token is not None:
            ok, set_cookie = self._authorized(kind, path, headers, query)
            if not ok:
                self.stats.unauthorized += 1
                await self._reject(
                    scope,
                    send,
                    401,
                    "missing or wrong token: send 'Authorization: Bearer <token>' "
                    "(the page and /api/ws also accept ?token=<token>)",
                    extra=[(b"www-authenticate", b'Bearer realm="djir"')],
                )
                return

        if kind == "websocket":
            await self.app(scope, receive, send)
            return

        method = scope.get("method", "GET")
        if method in ("POST", "PUT", "PATCH"):
            ctype = headers.get("content-type", "").split(";")[0].strip().lower()
            if ctype != "application/json":
                self.stats.bad_content_type += 1
                await self._reject(scope, send, 415, f"Content-Type must be application/json (got {ctype!r})")
                return
        limit = self.path_limits.get(path, self.max_body)
        length = headers.get("content-length")
        if length is not None:
            try:
                n = int(length)
            except ValueError:
                await self._reject(scope, send, 400, f"Content-Length {length!r} is not a number")
                return
            if n > limit:
                self.stats.too_large += 1
                await self._reject(scope, send, 413, f"request body of {n} bytes exceeds the limit of {limit}")
                return

        # Read the (small) body here, so a chunked body over the limit is refused too.
        chunks: list[bytes] = []
        size = 0
        if method not in ("GET", "HEAD", "OPTIONS") or length is not None:
            while True:
                msg = await receive()
                if msg["type"] == "http.disconnect":
                    return
                body = msg.get("body", b"")
                size += len(body)
                if size > limit:
                    self.stats.too_large += 1
                    await self._reject(scope, send, 413, f"request body exceeds the limit of {limit} bytes")
                    return
                chunks.append(body)
                if not msg.get("more_body", False):
                    break
        replay: list[Message] = [{"type": "http.request", "body": b"".join(chunks), "more_body": False}]

        async def receive_again() -> Message:
            if replay:
                return replay.pop()
            return await receive()

        api = path.startswith("/api/")

        async def send_with_headers(msg: Message) -> None:
            if msg["type"] == "http.response.start":
                hdrs = list(msg.get("headers", []))
                hdrs.extend(_SECURITY_HEADERS)
                if api:
                    hdrs.append((b"cache-control", b"no-store"))
                if set_cookie and self.token is not None:
                    hdrs.append(
                        (
                            b"set-cookie",
                            f"{COOKIE}={self.token}; Path=/; HttpOnly; SameSite=Strict".encode("latin-1"),
                        )
                    )
                msg = {**msg, "headers": hdrs}
            await send(msg)

        await self.app(scope, receive_again, send_with_headers)

    def _authorized(
        self, kind: str, path: str, headers: dict[str, str], query: dict[str, list[str]]
    ) -> tuple[bool, bool]:
        """(allowed, set the cookie)."""
        assert self.token is not None
        want = self.token.encode()

        def same(given: str | None) -> bool:
            return given is not None and hmac.compare_digest(given.encode("utf-8", "replace"), want)

        auth = headers.get("authorization", "")
        if auth[:7].lower() == "bearer " and same(auth[7:].strip()):
            return True, False
        page = kind == "http" and not path.startswith("/api/")
        if (page and path == "/") or (kind == "websocket" and path == "/api/ws"):
            q = query.get("token")
            if q and same(q[-1]):
                return True, page
        if page:
            cookie = SimpleCookie()
            try:
                cookie.load(headers.get("cookie", ""))
            except Exception:
                return False, False
            c = cookie.get(COOKIE)
            if c is not None and same(c.value):
                return True, False
        return False, False

    async def _reject(
        self, scope: Scope, send: Send, status: int, message: str, extra: list[tuple[bytes, bytes]] | None = None
    ) -> None:
        body = json.dumps({"error": message, "status": status}).encode()
        headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
        headers += extra or []
        headers += _SECURITY_HEADERS
        if scope["type"] == "websocket":
            if "websocket.http.response" in scope.get("extensions", {}):
                await send({"type": "websocket.http.response.start", "status": status, "headers": headers})
                await send({"type": "websocket.http.response.body", "body": body})
            else:  # pragma: no cover - servers without the extension answer 403
                await send({"type": "websocket.close", "code": 1008})
            return
        await send({"type": "http.response.start", "status": status, "headers": headers})
        await send({"type": "http.response.body", "body": body})
