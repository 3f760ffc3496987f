"""A control surface of your own on the gimbal core (what the bridges and the ROS 2 node do):
attach, command through the surface, close it when the client goes away."""

import asyncio

from djir.core import CoreConfig, GimbalCore


async def main() -> None:
    async with GimbalCore.open(sim=True, config=CoreConfig(lock_owner_s=0.0)) as core:
        pad = core.attach(name="gamepad 1", kind="gamepad")
        try:
            await pad.move(yaw=30, time=0.5)  # any subset of axes, degrees and seconds
            await asyncio.sleep(0.6)
            for _ in range(10):  # a stick held for 0.5 s: refreshed well inside the deadman
                await pad.speed(yaw=-20.0)
                await asyncio.sleep(0.05)
            print("owner:", core.snapshot().owner)
            async for t in core.subscribe(rate_hz=10):  # telemetry, newest first-come
                print("attitude:", t.attitude)
                break
        finally:
            await pad.close()  # owner leaving: zero speed and release at once
        print("deadman expiries:", core.stats["deadman_expiries"])


asyncio.run(main())
