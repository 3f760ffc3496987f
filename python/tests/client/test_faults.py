"""The client against a misbehaving emulator: dropped, delayed, duplicated, corrupted and
reordered replies; heavy background traffic; the adapter disappearing mid-session."""

from __future__ import annotations

import asyncio
import os
import time

import pytest
from emu import pty_emulator, virtual_emulator

from djir import CommandTimeoutError, Gimbal, RetryPolicy, TransportError
from djir.client import AngleLimits, Angles, Stiffness
from djir.emulator import Faults

FAST = 0.03  # reply timeout in fault tests (the emulator answers in well under 1 ms)


async def test_dropped_replies_are_retried_for_reads(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=FAST, read_retry=RetryPolicy(attempts=8)) as g:
            emu.configure(faults=Faults(drop=0.3, seed=7))
            for _ in range(30):
                assert isinstance(await g.get_attitude(), Angles)
            st = g.transaction_stats
            assert emu.stats.replies_dropped > 0
            assert st.retries == st.timeouts > 0


async def test_dropped_reply_to_a_write_is_not_resent(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=FAST) as g:
            emu.configure(faults=Faults(drop=1.0))
            before = emu.stats.commands_handled
            with pytest.raises(CommandTimeoutError) as ei:
                await g.recenter()
            assert ei.value.attempts == 1 and ei.value.command == "recenter_selfie_follow"
            assert emu.stats.commands_handled == before + 1


async def test_duplicated_replies_are_dropped(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g:
            emu.configure(faults=Faults(duplicate=1.0))
            limits = await g.get_limits()
            stiff = await g.get_stiffness()
            await asyncio.sleep(0.02)
            assert isinstance(limits, AngleLimits) and isinstance(stiff, Stiffness)
            assert g.transaction_stats.duplicate_replies == 2
            assert g.transaction_stats.replies == 3  # version + the two reads


async def test_corrupted_replies_never_decode(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=FAST, read_retry=RetryPolicy(attempts=10)) as g:
            emu.configure(faults=Faults(corrupt=0.5, seed=3))
            for _ in range(20):
                a = await g.get_joint_angles()
                assert isinstance(a, Angles)
            assert emu.stats.replies_corrupted > 0
            assert g.stats["transport"]["stream_errors"] > 0
            assert g.transaction_stats.bad_replies == 0


async def test_delayed_reply_times_out_then_is_counted_late(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=FAST, read_retry=RetryPolicy.none()) as g:
            emu.configure(faults=Faults(delay=1.0, delay_s=0.25))
            t0 = time.monotonic()
            with pytest.raises(CommandTimeoutError):
                await g.get_limits()
            assert time.monotonic() - t0 < 0.2  # the 30 ms timeout, not the 250 ms reply
            emu.configure(faults=Faults())
            await asyncio.sleep(0.3)
            assert g.transaction_stats.late_replies == 1
            a = await g.get_attitude()  # the late limits reply went nowhere
            assert isinstance(a, Angles)


async def test_reordered_replies_reach_the_right_callers(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g:
            await g.set_limits(AngleLimits(100, 40, 150, 140, 25, 20))
            emu.configure(faults=Faults(reorder=1.0, reorder_hold_s=0.01))
            for _ in range(3):
                limits, stiff, att, version = await asyncio.gather(
                    g.get_limits(), g.get_stiffness(), g.get_attitude(), g.get_version()
                )
                assert limits == AngleLimits(100, 40, 150, 140, 25, 20)
                assert isinstance(stiff, Stiffness) and isinstance(att, Angles)
                assert str(version) == "01.04.08.00"
            assert emu.stats.replies_reordered > 0
            assert g.transaction_stats.mismatched_replies == 0


async def test_background_traffic_at_high_rate(channel: str) -> None:
    with virtual_emulator(channel, heartbeat_hz=7000.0, focus_wheel_hz=400.0) as emu:
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g:
            end = time.monotonic() + 0.4
            n = 0
            while time.monotonic() < end:
                await g.get_attitude()
                n += 1
            await g.set_push(True)
            async with g.subscribe() as sub:
                await sub.get(timeout=1.0)
            assert emu.stats.background_frames > 1000 and n > 50
            assert g.stats["transport"]["stream_errors"] == 0
            assert g.transaction_stats.timeouts == 0


async def test_slcan_adapter_disappearing_mid_session(channel: str) -> None:
    """Cross-adapter: the client on python-can's slcan interface, the emulator behind a
    pseudo-terminal; the terminal closes (cable pulled) while a request is pending."""
    with pty_emulator() as emu:
        async with Gimbal.connect("slcan", emu.pty_path, timeout=5.0) as g:
            assert (await g.get_attitude()) is not None
            emu.configure(faults=Faults(drop=1.0))
            pending = asyncio.ensure_future(g.get_limits())
            await asyncio.sleep(0.02)
            t0 = time.monotonic()
            emu.stop()  # closes the pseudo-terminal
            with pytest.raises(TransportError) as ei:
                await pending
            assert time.monotonic() - t0 < 1.0
            assert ei.value.interface == "slcan" and ei.value.channel == emu.pty_path
            with pytest.raises(TransportError):
                await g.get_attitude()


async def test_garbled_slcan_lines_are_counted_and_survived() -> None:
    """Serial noise between a USB-serial adapter and the host: python-can cannot parse the
    line; that frame is lost, the session is not."""
    with pty_emulator() as emu:
        async with Gimbal.connect("slcan", emu.pty_path, timeout=2.0) as g:
            await g.get_attitude()
            os.write(emu.bus.fileno(), b"tZZZ80011223344556677\rt2228QQ\r")
            await asyncio.sleep(0.05)
            assert g.stats["transport"]["rx_errors"] == 2
            assert isinstance(await g.get_attitude(), Angles)


async def test_adapter_vanishing_under_an_open_speed_stream() -> None:
    with pty_emulator() as emu:
        g = await Gimbal.connect("slcan", emu.pty_path, timeout=2.0)
        try:
            t0 = time.monotonic()
            with pytest.raises(TransportError):
                async with g.speed_stream(rate_hz=50) as s:
                    s.set(yaw=10.0)
                    await asyncio.sleep(0.1)
                    emu.stop()  # cable pulled mid-stream
                    await asyncio.sleep(0.1)
                    assert not s.running and isinstance(s.error, TransportError)
                    s.set(yaw=5.0)  # raises: the stream is dead, and says why
            assert time.monotonic() - t0 < 1.5
        finally:
            await g.close()
        assert g.closed
