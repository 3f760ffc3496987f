"""Print the FreeD D1 messages arriving on a UDP port: check ``djir serve --freed`` before
pointing Unreal's Live Link FreeD (or Aximmetry, Zero Density) at it::

    python examples/bridges/freed_monitor.py 127.0.0.1:40000 --count 5

Each line: camera id, pan, tilt, roll (degrees), focus (encoder), and whether the checksum
was right. The message layout is in docs/freed.md.
"""

from __future__ import annotations

import argparse
import socket


def s24(b: bytes) -> int:
    v = int.from_bytes(b, "big")
    return v - (1 << 24) if v & 0x800000 else v


def describe(p: bytes) -> str:
    if len(p) != 29 or p[0] != 0xD1:
        return f"not a D1 message ({len(p)} bytes)"
    ok = (0x40 - sum(p[:28])) % 256 == p[28]
    pan, tilt, roll = (s24(p[i : i + 3]) / 32768 for i in (2, 5, 8))
    focus = int.from_bytes(p[23:26], "big")
    return (
        f"camera {p[1]} pan {pan:8.3f} tilt {tilt:8.3f} roll {roll:8.3f} "
        f"focus {focus:5d} checksum {'ok' if ok else 'BAD'}"
    )


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("address", help="HOST:PORT to listen on (where --freed sends)")
    ap.add_argument("--count", type=int, default=0, help="stop after this many messages (0: never)")
    a = ap.parse_args(argv)
    host, _, port = a.address.rpartition(":")
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind((host, int(port)))
        n = 0
        while a.count == 0 or n < a.count:
            print(describe(sock.recv(64)), flush=True)
            n += 1


if __name__ == "__main__":
    main()
