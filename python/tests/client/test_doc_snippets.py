"""The code shown in docs/python.md that is not an example: each block there is copied
from this file (or from examples/), and test_docs.py checks that it still is."""

from __future__ import annotations

import asyncio
import dataclasses

import can
import pytest
from emu import virtual_emulator

from djir import (
    CommandTimeoutError,
    DjirError,
    Gimbal,
    GimbalRejectedError,
    RetryPolicy,
    SyncGimbal,
    TransportError,
)
from djir.client import AutoTuneProgress
from djir.emulator import Emulator, EmulatorConfig, Faults
from djir.protocol import AutoTuneStatus, ParameterPush


async def test_own_bus(channel: str) -> None:
    with virtual_emulator(channel):
        interface = "virtual"
        # doc: own-bus
        bus = can.Bus(interface=interface, channel=channel)  # any python-can bus you opened
        try:
            async with Gimbal(bus, timeout=0.2) as g:  # checks a gimbal answers (0E/09)
                print(g.version, g.reply_layout)
                await g.move_to(pitch=20.0, duration=0.5)
        finally:
            bus.shutdown()  # yours to close: Gimbal(bus) never shuts a bus it did not open
        # end-doc


async def test_settings_and_state(channel: str) -> None:
    with virtual_emulator(channel):
        interface = "virtual"
        # doc: settings
        g = await Gimbal.connect(
            interface,
            channel,
            timeout=0.1,  # seconds per reply
            read_retry=RetryPolicy(attempts=5),  # reads are idempotent: resend on timeout
            write_retry=RetryPolicy.none(),  # writes: once (the default)
        )
        try:
            limits = await g.get_limits()
            await g.set_limits(dataclasses.replace(limits, yaw_max=90, yaw_min=90))
            await g.get_limits()  # a write does not update g.state; a read (or a push) does
            sample = g.state.limits  # the latest value, when and how it was learnt
            assert sample is not None
            print(sample.value.yaw_max, sample.source, f"{sample.age:.3f} s ago")
            print(g.stats["transactions"])  # replies, timeouts, retries, late_replies, ...
        finally:
            await g.close()
        # end-doc
        assert sample.value.yaw_max == 90 and sample.source == "poll"


async def test_errors(channel: str) -> None:
    with virtual_emulator(channel, camera_connected=False) as emu:
        interface = "virtual"
        async with Gimbal.connect(interface, channel) as g:
            emu.configure(faults=Faults(drop=1.0))
            caught: list[str] = []
            # doc: errors
            try:
                await g.recenter()
            except CommandTimeoutError as exc:  # also a built-in TimeoutError
                print(f"no reply to {exc.command} within {exc.timeout} s ({exc.attempts} attempts)")
                caught.append("timeout")
            except GimbalRejectedError as exc:
                print(f"refused: return code {exc.return_code:#04x}: {exc.meaning}")
            except TransportError as exc:
                print(f"adapter {exc.interface} {exc.channel}: {exc.detail}")
            except DjirError as exc:  # everything djir raises on purpose
                print(exc)
            # end-doc
            emu.configure(faults=Faults())
            with pytest.raises(GimbalRejectedError):
                await g.shutter()
            assert caught == ["timeout"]


async def test_subscriptions(channel: str) -> None:
    with virtual_emulator(channel):
        interface = "virtual"
        async with Gimbal.connect(interface, channel) as g:
            # doc: callbacks
            def log_push(push: ParameterPush) -> None:  # plain function: called inline
                print("attitude", push.yaw, push.roll, push.pitch)

            async def store(push: ParameterPush) -> None:  # coroutine: one task per push
                await asyncio.sleep(0)

            unsubscribe = g.on_push(log_push, ParameterPush)
            g.on_push(store, ParameterPush)
            await g.set_push(True)
            async with g.subscribe() as everything:  # all pushes, including 0E/10
                push = await everything.get(timeout=2.0)
            unsubscribe()
            # end-doc
            assert isinstance(push, ParameterPush)


async def test_auto_tune(channel: str) -> None:
    with virtual_emulator(channel):
        interface = "virtual"
        async with Gimbal.connect(interface, channel) as g:
            # doc: auto-tune
            def show(p: AutoTuneProgress) -> None:
                print(f"auto-tune {p.state.name.lower()} {p.progress} %")

            final = await g.auto_tune(on_progress=show, timeout=120.0)  # AutoTuneFailedError on error
            # end-doc
            assert final.progress == 100
            async with g.subscribe(AutoTuneStatus) as sub:
                assert sub.kind is AutoTuneStatus


def test_sync_focus(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        interface = "virtual"
        # doc: sync
        with SyncGimbal.connect(interface, channel) as g:  # its own event loop, in its own thread
            print(g.get_attitude())
            g.calibrate_focus("auto")
            with g.focus_stream(rate_hz=50) as focus:  # re-sends 0E/12 position, no reply
                for position in range(0, 4096, 512):
                    focus.set(position)
            g.set_follow_mode("yaw_follow")
        # end-doc
        assert emu.state.follow_mode.name == "YAW_FOLLOW"


def test_emulator_for_your_tests() -> None:
    # doc: emulator
    bus = can.Bus(interface="virtual", channel="my-test")
    with Emulator(bus, EmulatorConfig(layout="legacy", faults=Faults(drop=0.1, seed=1))):
        with SyncGimbal.connect("virtual", "my-test", read_retry=RetryPolicy(attempts=5)) as g:
            assert g.reply_layout.value == "legacy"  # type: ignore[union-attr]
            g.move_to(yaw=45.0, duration=0.1, wait=True)
    bus.shutdown()
    # end-doc
