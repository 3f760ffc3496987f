"""Basic move: connect, move to angles, read them back, recenter.

python examples/basic_move.py --interface socketcan --channel can0
python examples/basic_move.py --interface slcan --channel /dev/ttyACM0
djir sim --pty   # then: --interface slcan --channel <the printed path>
"""

from __future__ import annotations

import argparse
import asyncio

from djir import Gimbal


async def run(interface: str, channel: str, duration: float = 1.0) -> None:
    async with Gimbal.connect(interface=interface, channel=channel, bitrate=1_000_000) as g:
        layout = g.reply_layout.value if g.reply_layout else "unknown"
        print(f"gimbal firmware {g.version}, reply layout {layout}")

        # Absolute move of two axes (roll untouched), and wait until it is done.
        await g.move_to(yaw=30.0, pitch=-10.0, duration=duration, wait=True)
        attitude = await g.get_attitude()
        print(f"attitude: yaw {attitude.yaw:.1f} roll {attitude.roll:.1f} pitch {attitude.pitch:.1f}")

        # Relative move: 15 degrees more yaw.
        await g.move_by(yaw=15.0, duration=duration, wait=True)
        print(f"joint angles: {await g.get_joint_angles()}")

        await g.recenter()


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument(
        "--interface",
        default="socketcan",
        help="python-can interface (socketcan, slcan, pcan, ...)",
    )
    p.add_argument(
        "--channel",
        default="can0",
        help="adapter channel (can0, /dev/ttyACM0, PCAN_USBBUS1, ...)",
    )
    p.add_argument("--duration", type=float, default=1.0, help="seconds per move")
    args = p.parse_args(argv)
    asyncio.run(run(args.interface, args.channel, args.duration))


if __name__ == "__main__":
    main()
