"""``djir serve``: the HTTP/WebSocket API and web dashboard on a :class:`~djir.core.GimbalCore`.

Needs the ``serve`` extra (``pip install 'djir[serve]'``: FastAPI, uvicorn, websockets).
``docs/serve.md`` documents the API, the security model and the dashboard.
"""

from .app import FIELD_RANGES, ServeOptions, create_app
from .security import Guard
from .server import HttpSurface, is_loopback, parse_listen, url_for

__all__ = [
    "create_app",
    "ServeOptions",
    "Guard",
    "HttpSurface",
    "parse_listen",
    "is_loopback",
    "url_for",
    "FIELD_RANGES",
]
