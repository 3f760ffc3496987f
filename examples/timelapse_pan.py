"""Timelapse-style slow pan, with the blocking API (no asyncio needed).

Moves the yaw axis in equal steps from --start to --end degrees, lets each move settle,
then fires the camera shutter: one frame per step.

    python examples/timelapse_pan.py --interface socketcan --channel can0 --steps 120 --interval 5
"""

from __future__ import annotations

import argparse
import time

from djir import SyncGimbal


def run(
    interface: str,
    channel: str,
    start: float = -60.0,
    end: float = 60.0,
    steps: int = 10,
    interval: float = 2.0,
    pitch: float = 0.0,
) -> int:
    """Returns the number of frames taken."""
    frames = 0
    with SyncGimbal.connect(interface=interface, channel=channel) as g:
        move_time = min(interval / 2, 25.0)
        g.move_to(yaw=start, pitch=pitch, roll=0.0, duration=move_time, wait=True)
        for i in range(steps + 1):
            yaw = start + (end - start) * i / steps
            g.move_to(yaw=yaw, duration=move_time, wait=True)
            g.shutter()
            frames += 1
            print(f"frame {frames}: yaw {yaw:.1f} (gimbal reports {g.get_attitude().yaw:.1f})")
            time.sleep(max(0.0, interval - move_time))
        g.recenter()
    return frames


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--interface", default="socketcan")
    p.add_argument("--channel", default="can0")
    p.add_argument("--start", type=float, default=-60.0, help="first yaw, degrees")
    p.add_argument("--end", type=float, default=60.0, help="last yaw, degrees")
    p.add_argument("--steps", type=int, default=10)
    p.add_argument("--interval", type=float, default=2.0, help="seconds per frame")
    args = p.parse_args(argv)
    run(args.interface, args.channel, args.start, args.end, args.steps, args.interval)


if __name__ == "__main__":
    main()
