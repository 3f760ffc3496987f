"""Speed joystick loop: stream speeds from a control loop, released safely on exit.

A real program reads a joystick or a tracker here; this one sweeps yaw back and forth
with a sine. Press Ctrl-C at any time: the stream sends zero speed and releases control
on the way out. If the process is killed outright, the gimbal stops by itself 0.5 s after
the last speed command (its fail-safe).

    python examples/speed_joystick.py --interface socketcan --channel can0 --seconds 10
"""

from __future__ import annotations

import argparse
import asyncio
import math

from djir import Gimbal


def stick(t: float) -> tuple[float, float]:
    """The "joystick": yaw and pitch speeds in degrees/s at time t."""
    return 30.0 * math.sin(2 * math.pi * 0.25 * t), 5.0 * math.cos(2 * math.pi * 0.25 * t)


async def run(interface: str, channel: str, seconds: float = 5.0, rate_hz: float = 50.0) -> None:
    async with Gimbal.connect(interface=interface, channel=channel) as g:
        loop = asyncio.get_running_loop()
        t0 = loop.time()
        async with g.speed_stream(rate_hz=rate_hz) as stream:
            while (t := loop.time() - t0) < seconds:
                yaw, pitch = stick(t)
                stream.set(yaw=yaw, pitch=pitch)
                await asyncio.sleep(0.02)
        # Leaving the block sent zero speed and released control, both acknowledged.
        print(f"sent {stream.stats.sent} speed commands, {stream.stats.acknowledged} acknowledged")
        print(f"final attitude: {await g.get_attitude()}")


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--interface", default="socketcan")
    p.add_argument("--channel", default="can0")
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--rate", type=float, default=50.0, help="refresh rate in Hz (8..200)")
    args = p.parse_args(argv)
    try:
        asyncio.run(run(args.interface, args.channel, args.seconds, args.rate))
    except KeyboardInterrupt:
        print("interrupted: speed control was released")


if __name__ == "__main__":
    main()
