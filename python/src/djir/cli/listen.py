"""``--http HOST:PORT`` for ``djir serve`` and its plug-ins: parsing, loopback test, URL.

Here (not in :mod:`djir.serve`) so that refusing a bad address needs no web stack.
"""

from __future__ import annotations

import ipaddress

__all__ = ["parse_listen", "is_loopback", "url_for"]


def parse_listen(value: str) -> tuple[str, int]:
    """``HOST:PORT`` (``[::1]:8042`` for IPv6) -> (host, port); ValueError says what is wrong."""
    text = value.strip()
    if text.startswith("["):
        end = text.find("]")
        if end < 0 or not text[end + 1 :].startswith(":"):
            raise ValueError(f"{value!r}: expected [IPV6]:PORT, e.g. [::1]:8042")
        host, port_s = text[1:end], text[end + 2 :]
    else:
        host, sep, port_s = text.rpartition(":")
        if not sep or not host:
            raise ValueError(f"{value!r}: expected HOST:PORT, e.g. 127.0.0.1:8042")
        if ":" in host:
            raise ValueError(f"{value!r}: write IPv6 addresses in brackets, e.g. [::1]:8042")
    try:
        port = int(port_s)
    except ValueError:
        raise ValueError(f"{value!r}: port {port_s!r} is not a number (0..65535; 0 picks a free one)") from None
    if not 0 <= port <= 65535:
        raise ValueError(f"{value!r}: port {port} is out of range (0..65535; 0 picks a free one)")
    return host, port


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def url_for(host: str, port: int) -> str:
    shown = f"[{host}]" if ":" in host else host
    return f"http://{shown}:{port}/"
