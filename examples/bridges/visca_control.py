"""A VISCA-over-IP controller in 60 lines of standard library: what a PTZ keyboard sends.

Use it to check a ``djir serve --visca`` setup before pointing Companion, vMix or OBS at it::

    python examples/bridges/visca_control.py 127.0.0.1:52381 position 30 -10   # pan 30, tilt -10 degrees
    python examples/bridges/visca_control.py 127.0.0.1:52381 drive right 12 1.5 # speed byte 12 for 1.5 s
    python examples/bridges/visca_control.py 127.0.0.1:52381 inquiry            # prints pan tilt (degrees)
    python examples/bridges/visca_control.py 127.0.0.1:52381 home

Every datagram is Sony's 8-byte header (payload type, payload length, sequence number) and a
VISCA message ``81 .. FF``; the replies are printed in hex (``90 41 FF`` ACK, ``90 51 FF``
completion, ``90 6y ee FF`` error). Positions are 0.1 degree per VISCA unit (docs/visca.md).
"""

from __future__ import annotations

import argparse
import socket
import struct
import time

COMMAND, INQUIRY = 0x0100, 0x0110
DRIVE = {"left": (1, 3), "right": (2, 3), "up": (3, 1), "down": (3, 2), "stop": (3, 3)}


def nibbles(value: int) -> bytes:
    """int16 -> four bytes 0p 0q 0r 0s."""
    v = value & 0xFFFF
    return bytes((v >> s) & 0x0F for s in (12, 8, 4, 0))


class Visca:
    def __init__(self, host: str, port: int) -> None:
        self.addr = (host, port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1" if host.startswith("127.") else "", 0))
        self.sock.settimeout(0.5)
        self.seq = 0

    def send(self, body: bytes, kind: int = COMMAND) -> list[bytes]:
        """Send ``8x <body> FF``; return the replies' VISCA payloads (ACK and completion)."""
        self.seq += 1
        msg = b"\x81" + body + b"\xff"
        self.sock.sendto(struct.pack(">HHI", kind, len(msg), self.seq) + msg, self.addr)
        replies = []
        while True:
            try:
                data = self.sock.recv(64)
            except TimeoutError:
                return replies
            if struct.unpack(">I", data[4:8])[0] == self.seq:
                replies.append(data[8:])
                if data[9] >> 4 != 4:  # anything but an ACK ends the exchange
                    return replies

    def position(self, pan_deg: float, tilt_deg: float, speed: int = 0x18) -> list[bytes]:
        units = nibbles(round(pan_deg * 10)) + nibbles(round(tilt_deg * 10))
        return self.send(bytes((0x01, 0x06, 0x02, speed, speed)) + units)

    def drive(self, direction: str, speed: int) -> list[bytes]:
        p, q = DRIVE[direction]
        return self.send(bytes((0x01, 0x06, 0x01, speed, speed, p, q)))

    def inquiry(self) -> tuple[float, float]:
        (reply,) = self.send(b"\x09\x06\x12", INQUIRY)
        pan, tilt = (int("".join(f"{b:x}" for b in reply[i : i + 4]), 16) for i in (2, 6))
        return (pan - (pan >> 15) * 0x10000) / 10, (tilt - (tilt >> 15) * 0x10000) / 10


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("address", help="HOST:PORT of djir serve --visca")
    ap.add_argument("action", choices=["position", "drive", "inquiry", "home"])
    ap.add_argument("args", nargs="*")
    a = ap.parse_args(argv)
    host, _, port = a.address.rpartition(":")
    v = Visca(host, int(port))
    if a.action == "position":
        out = v.position(float(a.args[0]), float(a.args[1]))
    elif a.action == "drive":
        direction, speed, seconds = a.args[0], int(a.args[1]), float(a.args[2])
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:  # repeat the drive: djir stops one that is not refreshed
            out = v.drive(direction, speed)
            time.sleep(0.2)
        out = v.drive("stop", 1)
    elif a.action == "home":
        out = v.send(b"\x01\x06\x04")
    else:
        pan, tilt = v.inquiry()
        print(f"pan {pan:.1f} tilt {tilt:.1f}")
        return
    print(" | ".join(r.hex(" ") for r in out))


if __name__ == "__main__":
    main()
