"""Push subscriptions and callbacks: buffering, slow consumers, endings, failing callbacks."""

from __future__ import annotations

import asyncio

import pytest
from emu import pty_emulator, virtual_emulator

from djir import Gimbal, TransportError
from djir.protocol import AutoTuneStatus, ParameterPush


async def test_get_times_out_with_builtin_timeout_error(channel: str) -> None:
    with virtual_emulator(channel):
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g, g.subscribe(ParameterPush) as sub:
            with pytest.raises(TimeoutError):  # pushes are off
                await sub.get(timeout=0.05)


async def test_slow_consumer_loses_oldest_pushes_only(channel: str) -> None:
    with virtual_emulator(channel, push_rate_hz=200.0):
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g:
            fast = g.subscribe(ParameterPush)
            slow = g.subscribe(ParameterPush, maxsize=3)
            await g.set_push(True)
            got = [await fast.get(timeout=1.0) for _ in range(10)]
            await g.set_push(False)
            await asyncio.sleep(0.05)
            assert len(got) == 10 and fast.dropped == 0
            assert slow.dropped >= 7
            kept = [await slow.get(timeout=0.1) for _ in range(3)]
            assert all(isinstance(p, ParameterPush) for p in kept)
            assert g.transaction_stats.timeouts == 0  # replies never waited behind pushes
            with pytest.raises(ValueError):
                g.subscribe(ParameterPush, maxsize=0)
            with pytest.raises(ValueError):
                g.subscribe(int)  # type: ignore[call-overload]


async def test_subscription_ends_when_client_closes(channel: str) -> None:
    with virtual_emulator(channel):
        g = await Gimbal.connect("virtual", channel, timeout=2.0)
        sub = g.subscribe()

        async def consume() -> int:
            n = 0
            async for _ in sub:
                n += 1
            return n

        task = asyncio.ensure_future(consume())
        await asyncio.sleep(0.02)
        await g.close()
        assert await asyncio.wait_for(task, 1.0) == 0


async def test_subscription_raises_when_adapter_vanishes() -> None:
    with pty_emulator() as emu:
        async with Gimbal.connect("slcan", emu.pty_path, timeout=2.0) as g:
            sub = g.subscribe(AutoTuneStatus)
            emu.stop()
            with pytest.raises(TransportError):
                await sub.get(timeout=2.0)


async def test_failing_callbacks_are_counted_not_propagated(channel: str) -> None:
    with virtual_emulator(channel):
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g:

            def bad(push: ParameterPush) -> None:
                raise RuntimeError("callback bug")

            async def bad_async(push: ParameterPush) -> None:
                raise RuntimeError("async callback bug")

            g.on_push(bad, ParameterPush)
            g.on_push(bad_async, ParameterPush)
            await g.set_push(True)
            async with g.subscribe(ParameterPush) as sub:
                for _ in range(3):
                    await sub.get(timeout=1.0)
            await asyncio.sleep(0.02)
            assert g.stats["client"]["callback_errors"] >= 6
            assert (await g.get_attitude()) is not None  # the receive path is unharmed
            with pytest.raises(ValueError):
                g.on_push("not callable", ParameterPush)  # type: ignore[call-overload]
