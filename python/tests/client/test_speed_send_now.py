"""``SpeedStream.set(..., now=True)``: a changed target goes out at once and the period
restarts from there; an unchanged target or ``now=False`` waits for the next tick. (The
gimbal core uses it so that a surface's new speed input is not delayed by up to a period.)"""

from __future__ import annotations

import asyncio

from emu import virtual_emulator

from djir import Gimbal


async def test_set_now_sends_a_changed_target_at_once(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g, g.speed_stream(rate_hz=8) as s:
            assert s.stats.sent == 1  # the first command goes out on start
            s.set(yaw=5.0)
            assert s.stats.sent == 1  # plain set: waits for the tick (125 ms away)
            s.set(yaw=12.0, now=True)
            assert s.stats.sent == 2  # sent synchronously, before set returned
            s.set(yaw=12.0, now=True)
            assert s.stats.sent == 2  # unchanged target: nothing extra on the wire
            deadline = s._deadline
            loop = asyncio.get_running_loop()
            assert deadline - loop.time() > 0.1  # the period restarted from the immediate send
            for _ in range(100):
                if emu.state.velocity.yaw == 12.0:
                    break
                await asyncio.sleep(0.005)
            assert emu.state.velocity.yaw == 12.0
            await asyncio.sleep(0.3)
            assert 4 <= s.stats.sent <= 5  # 8 Hz from there on: no burst, no lost period
        assert not emu.state.speed_control
