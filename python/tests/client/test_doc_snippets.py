"""The code of docs/python.md that is not an example. Each function here is shown whole in
the guide (``<!-- snippet: python/tests/client/test_doc_snippets.py -->``) and run by the
test below it against the emulator; tests/client/test_docs.py and tests/docs/test_docs.py
check the copies."""

from __future__ import annotations

import asyncio
import dataclasses
import time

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
from djir.client import AngleLimits, AutoTuneProgress, Sample
from djir.emulator import Emulator, EmulatorConfig, Faults
from djir.protocol import AutoTuneStatus, ParameterPush


async def session_on_my_bus(interface: str, channel: str) -> None:
    bus = can.Bus(interface=interface, channel=channel)  # any python-can bus you opened
    try:
        async with Gimbal(bus, timeout=0.2) as g:  # checks that a gimbal answers (0E/09)
            print(g.version, g.reply_layout)
            await g.move_to(pitch=20.0, duration=0.5)
    finally:
        bus.shutdown()  # yours to close: Gimbal(bus) never shuts a bus it did not open


async def test_session_on_my_bus(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel) as emu:
        await session_on_my_bus("virtual", channel)
        assert emu.state.target is not None and emu.state.target.pitch == 20.0
    assert "01.04.08.00 ReplyLayout.LATEST" in capsys.readouterr().out


async def pan_for(g: Gimbal, seconds: float) -> bool:
    async with g.speed_stream(rate_hz=20) as stream:
        stream.set(yaw=15.0)
        # Instead of asyncio.sleep(seconds): returns False after `seconds` with the stream
        # still running, and raises TransportError within one period if the adapter dies.
        ended = await stream.wait_failed(seconds)
    return ended  # leaving the block sent zero speed and the release


async def test_pan_for(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=2.0) as g:
            assert await pan_for(g, 0.2) is False
        assert not emu.state.speed_control and emu.state.joint.yaw > 1.0


async def tuned_session(interface: str, channel: str) -> Sample[AngleLimits]:
    g = await Gimbal.connect(
        interface,
        channel,
        timeout=0.1,  # seconds per reply
        read_retry=RetryPolicy(attempts=5),  # reads are idempotent: resent on timeout
        write_retry=RetryPolicy.none(),  # writes: sent once (the default)
    )
    try:
        limits = await g.get_limits()
        await g.set_limits(dataclasses.replace(limits, yaw_max=90, yaw_min=90))
        await g.get_limits()  # a write does not update g.state; a read (or a push) does
        sample = g.state.limits  # the latest value, when and how it was learnt
        assert sample is not None
        print(sample.value.yaw_max, sample.source, f"{sample.age:.3f} s ago")
        print(g.stats["transactions"])  # replies, timeouts, retries, late_replies, ...
        return sample
    finally:
        await g.close()


async def test_tuned_session(channel: str) -> None:
    with virtual_emulator(channel):
        sample = await tuned_session("virtual", channel)
    assert sample.value.yaw_max == 90 and sample.source == "poll"


async def recenter_and_explain(g: Gimbal) -> None:
    try:
        await g.recenter()
    except CommandTimeoutError as exc:  # also a built-in TimeoutError
        print(f"no reply to {exc.command} within {exc.timeout} s ({exc.attempts} attempt(s))")
    except GimbalRejectedError as exc:
        print(f"refused: return code {exc.return_code:#04x}: {exc.meaning}")
    except TransportError as exc:
        print(f"adapter {exc.interface} {exc.channel}: {exc.detail}")
    except DjirError as exc:  # everything djir raises on purpose
        print(exc)


async def test_recenter_and_explain(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=0.05) as g:
            emu.configure(faults=Faults(drop=1.0))
            await recenter_and_explain(g)
            assert "no reply to recenter_selfie_follow within 0.05 s (1 attempt(s))" in capsys.readouterr().out
            emu.configure(faults=Faults())
            await recenter_and_explain(g)
            assert capsys.readouterr().out == ""


async def watch_pushes(g: Gimbal) -> ParameterPush:
    def log_push(push: ParameterPush) -> None:  # a plain function: called inline
        print("attitude", push.yaw, push.roll, push.pitch)

    async def store(push: ParameterPush) -> None:  # a coroutine function: one task, in order
        await asyncio.sleep(0)

    unsubscribe = g.on_push(log_push, ParameterPush)
    g.on_push(store, ParameterPush)
    await g.set_push(True)
    async with g.subscribe() as everything:  # all pushes, including 0E/10 auto-tune
        push = await everything.get(timeout=2.0)
    unsubscribe()
    assert isinstance(push, ParameterPush)
    return push


async def test_watch_pushes(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel):
        async with Gimbal.connect("virtual", channel) as g:
            push = await watch_pushes(g)
    assert push.angles_valid and "attitude 0.0 0.0 0.0" in capsys.readouterr().out


async def tune(g: Gimbal) -> AutoTuneProgress:
    def show(p: AutoTuneProgress) -> None:
        print(f"auto-tune {p.state.name.lower()} {p.progress} %")

    return await g.auto_tune(on_progress=show, timeout=120.0)  # AutoTuneFailedError on error


async def test_tune(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel):
        async with Gimbal.connect("virtual", channel) as g:
            final = await tune(g)
            async with g.subscribe(AutoTuneStatus) as sub:
                assert sub.kind is AutoTuneStatus
    assert final.progress == 100 and "auto-tune done 100 %" in capsys.readouterr().out


def focus_sweep(interface: str, channel: str) -> None:
    with SyncGimbal.connect(interface, channel) as g:  # its own event loop, in its own thread
        print(g.get_attitude())
        g.calibrate_focus("auto")
        with g.focus_stream(rate_hz=50) as focus:  # re-sends 0E/12 set-position, no reply
            for position in range(0, 4096, 512):
                focus.set(position)  # taken up by the next refresh, 20 ms later at most
                time.sleep(0.05)
        g.set_follow_mode("yaw_follow")


def test_focus_sweep(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        focus_sweep("virtual", channel)
        assert emu.state.follow_mode.name == "YAW_FOLLOW"
        assert emu.state.focus.position == 3584  # the last position of the sweep


def test_my_code_against_the_emulator() -> None:
    bus = can.Bus(interface="virtual", channel="my-test")
    with Emulator(bus, EmulatorConfig(layout="legacy", faults=Faults(drop=0.1, seed=1))) as emu:
        with SyncGimbal.connect("virtual", "my-test", read_retry=RetryPolicy(attempts=5)) as g:
            assert g.reply_layout is not None and g.reply_layout.value == "legacy"
            g.move_to(yaw=45.0, duration=0.1, wait=True)
            assert emu.state.joint.yaw == pytest.approx(45.0, abs=0.5)
    bus.shutdown()
