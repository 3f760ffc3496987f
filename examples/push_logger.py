"""Push logger: enable the parameter push and log each one as a CSV line.

Shows both ways of receiving pushes: an async iterator (the log) and a callback (a
counter). The latest values also land in ``g.state`` with their timestamp and source.

    python examples/push_logger.py --interface socketcan --channel can0 --count 20
"""

from __future__ import annotations

import argparse
import asyncio
import sys
import time
from typing import TextIO

from djir import Gimbal
from djir.protocol import ParameterPush


async def run(interface: str, channel: str, count: int = 10, out: TextIO = sys.stdout) -> None:
    async with Gimbal.connect(interface=interface, channel=channel) as g:
        seen = {"pushes": 0}

        def count_push(push: ParameterPush) -> None:
            seen["pushes"] += 1

        g.on_push(count_push, ParameterPush)
        await g.set_push(True)
        print("time,yaw,roll,pitch,joint_yaw,joint_roll,joint_pitch", file=out)
        async with g.subscribe(ParameterPush) as pushes:
            n = 0
            async for p in pushes:
                print(
                    f"{time.time():.3f},{p.yaw},{p.roll},{p.pitch},{p.joint_yaw},{p.joint_roll},{p.joint_pitch}",
                    file=out,
                )
                n += 1
                if n >= count:
                    break
        await g.set_push(False)
        attitude = g.state.attitude
        if attitude is not None:
            print(
                f"# {seen['pushes']} pushes; last attitude from {attitude.source}, {attitude.age:.3f} s old",
                file=out,
            )


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--interface", default="socketcan")
    p.add_argument("--channel", default="can0")
    p.add_argument("--count", type=int, default=10, help="pushes to log")
    args = p.parse_args(argv)
    asyncio.run(run(args.interface, args.channel, args.count))


if __name__ == "__main__":
    main()
