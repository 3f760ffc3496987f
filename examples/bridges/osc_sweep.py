"""Drive the gimbal over OSC with python-osc, as QLab or TouchOSC would, and read its
telemetry: a slow yaw sweep with ``/djir/speed`` repeated at 20 Hz (the deadman stops a
speed that is not repeated within 0.25 s), then ``/djir/recenter``::

    djir serve --sim --osc 127.0.0.1:9000 --osc-reply 127.0.0.1:9001
    python examples/bridges/osc_sweep.py 127.0.0.1:9000 --listen 127.0.0.1:9001 --seconds 3
"""

from __future__ import annotations

import argparse
import math
import socket
import time

from pythonosc.osc_message import OscMessage
from pythonosc.udp_client import SimpleUDPClient


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("address", help="HOST:PORT of djir serve --osc")
    ap.add_argument("--listen", help="HOST:PORT given to --osc-reply: print the last /djir/attitude")
    ap.add_argument("--seconds", type=float, default=3.0)
    a = ap.parse_args(argv)
    host, _, port = a.address.rpartition(":")
    client = SimpleUDPClient(host, int(port))
    rx = None
    if a.listen:
        lhost, _, lport = a.listen.rpartition(":")
        rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        rx.bind((lhost, int(lport)))
        rx.settimeout(0.0)
    last = None
    t0 = time.monotonic()
    while (t := time.monotonic() - t0) < a.seconds:
        client.send_message("/djir/speed", [20.0 * math.sin(math.pi * t / a.seconds), 0.0, 0.0])
        while rx is not None:
            try:
                m = OscMessage(rx.recv(512))
            except BlockingIOError:
                break
            if m.address == "/djir/attitude":
                last = m.params
        time.sleep(0.05)
    client.send_message("/djir/stop", [])
    if last is not None:
        yaw, roll, pitch = last
        print(f"attitude yaw {yaw:.1f} roll {roll:.1f} pitch {pitch:.1f}")
    client.send_message("/djir/recenter", [])


if __name__ == "__main__":
    main()
