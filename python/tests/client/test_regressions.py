"""Regression tests of the client library, one per bug (issue 9, hardening; issue 14, the
client/stream boundary). Each failed before its fix."""

from __future__ import annotations

import asyncio
import inspect
import logging
import subprocess
import sys
import textwrap
import time
from collections.abc import Awaitable, Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import can
import pytest
from emu import pty_emulator, virtual_emulator

from djir import AngleLimits, Gimbal, Stiffness, SyncGimbal
from djir.client import RetryPolicy, SpeedStream
from djir.emulator import Emulator, Faults
from djir.errors import FieldRangeError, TransportError
from djir.protocol import ParameterPush
from djir.protocol.commands import AutoTuneState
from djir.protocol.commands._base import Command, Reply

if TYPE_CHECKING:
    from djir.client import StreamHost
    from djir.client.streams import _Stream

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from conftest import SimProcess, start_sim

SLACK = 2.0


@pytest.fixture
def sim() -> Iterator[SimProcess]:
    """``djir sim --pty`` in its own process, to be killed by the test."""
    s = start_sim("-q")
    try:
        yield s
    finally:
        s.stop()
        for pipe in (s.proc.stdout, s.proc.stderr):
            if pipe is not None:
                pipe.close()


async def _until(pred: Callable[[], bool], timeout: float = 3.0) -> None:
    end = time.monotonic() + timeout
    while not pred():
        assert time.monotonic() < end, "condition not reached"
        await asyncio.sleep(0.01)


# -- issue 9 item 1: the adapter vanishes mid-stream ----------------------------------------


async def test_a_vanished_adapter_ends_the_stream_at_once_and_closing_raises_only_the_first_error(
    sim: SimProcess, caplog: pytest.LogCaptureFixture
) -> None:
    """Killing ``djir sim --pty`` under a speed stream: ``wait_failed`` raises the transport
    error within a period, the ``async with`` exits with that same error, and closing the
    dead slcan bus (whose shutdown raises) is logged and counted, with its port closed."""
    g = await Gimbal.connect("slcan", sim.path, timeout=SLACK)
    bus = g._transport.bus
    with pytest.raises(TransportError) as exit_error:
        async with g:
            async with g.speed_stream(rate_hz=20) as s:
                s.set(yaw=10.0)
                assert await s.wait_failed(0.2) is False  # still running
                sim.proc.kill()
                killed = time.monotonic()
                with pytest.raises(TransportError, match="slcan"):
                    await s.wait_failed()
                noticed = time.monotonic() - killed
                assert s.error is not None and not s.running
    assert noticed < 1.0
    assert "receive failed" in str(exit_error.value)
    assert g.stats["transport"]["close_errors"] >= 1
    port = getattr(bus, "serialPortOrig", None)
    assert port is not None and not port.is_open
    assert not any("not properly shut down" in r.getMessage() for r in caplog.records)


def test_sync_speed_stream_exposes_error_and_wait_failed(sim: SimProcess) -> None:
    with pytest.raises(TransportError):
        with SyncGimbal.connect("slcan", sim.path, timeout=SLACK) as g:
            with g.speed_stream(rate_hz=20) as s:
                s.set(yaw=5.0)
                assert s.error is None
                assert s.wait_failed(0.1) is False
                sim.proc.kill()
                killed = time.monotonic()
                with pytest.raises(TransportError):
                    while not s.wait_failed(0.05):
                        pass
                assert time.monotonic() - killed < 1.0
                assert isinstance(s.error, TransportError)


async def test_wait_failed_returns_true_when_the_stream_is_closed_normally(channel: str) -> None:
    with virtual_emulator(channel):
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
            s = g.speed_stream()
            await s.start()
            waiter = asyncio.ensure_future(s.wait_failed())
            await asyncio.sleep(0.05)
            assert not waiter.done()
            await s.stop()
            assert await asyncio.wait_for(waiter, 2.0) is True
            f = g.focus_stream(position=10)
            async with f:
                pass
            assert await f.wait_failed() is True


# -- issue 9 item 2: sessions and process lifetime -------------------------------------------


async def test_a_late_reply_to_a_closed_session_is_never_taken_by_the_next(channel: str) -> None:
    """Two sessions back to back on one bus, every reply delayed 0.4 s: the first session's
    request times out and it closes; its reply then arrives while the second session waits
    for its own request. With both sessions starting at the same SEQ, the second took the
    first's (stale, legacy-layout: matched on SEQ alone) attitude as its answer."""
    with virtual_emulator(channel, layout="legacy", faults=Faults(delay=1.0, delay_s=0.4)) as emu:
        for round_ in range(3):
            emu.set_handle(yaw=0.0)
            first = can.Bus(interface="virtual", channel=channel)
            g1 = Gimbal(first, timeout=0.1, read_retry=RetryPolicy(1))
            try:
                await g1.start(check=False)
                with pytest.raises(TimeoutError):
                    await g1.get_attitude()  # answered (yaw 0) 0.4 s after it was sent
            finally:
                await g1.close()
                first.shutdown()
            emu.set_handle(yaw=30.0 + round_)
            second = can.Bus(interface="virtual", channel=channel)
            g2 = Gimbal(second, timeout=SLACK)
            try:
                await g2.start(check=False)
                a = await g2.get_attitude()  # its own answer comes 0.4 s later
                assert a.yaw == pytest.approx(30.0 + round_)
                await asyncio.sleep(0.15)
                assert g2.transaction_stats.unmatched_replies >= 1  # the stale reply, dropped
            finally:
                await g2.close()
                second.shutdown()


EXIT_SCRIPTS = {
    "async": """
        import asyncio, sys
        from djir import Gimbal
        async def main():
            g = await Gimbal.connect("slcan", sys.argv[1])
            s = g.speed_stream(rate_hz=20)
            await s.start()
            s.set(yaw=15.0)
            print("streaming", flush=True)
            await asyncio.sleep(0.3)
        asyncio.run(main())   # returns with the stream running and the session open
    """,
    "sync": """
        import sys, time
        from djir import SyncGimbal
        g = SyncGimbal.connect("slcan", sys.argv[1])
        s = g.speed_stream(rate_hz=20)
        s.start()
        s.set(yaw=15.0)
        print("streaming", flush=True)
        time.sleep(0.3)
    """,
}


@pytest.mark.parametrize("kind", sorted(EXIT_SCRIPTS))
def test_a_stream_left_open_at_interpreter_exit_is_released(kind: str) -> None:
    """The emulator's fail-safe is set to 60 s here, so only a release stops it."""
    with pty_emulator(speed_timeout_s=60.0) as emu:
        r = subprocess.run(
            [sys.executable, "-c", textwrap.dedent(EXIT_SCRIPTS[kind]), emu.pty_path],
            capture_output=True,
            text=True,
            timeout=30,
            check=False,
        )
        assert r.returncode == 0, r.stderr
        assert r.stdout.strip() == "streaming"
        end = time.monotonic() + 2.0
        while emu.state.speed_control and time.monotonic() < end:
            time.sleep(0.01)
        assert not emu.state.speed_control
        assert emu.state.velocity.as_tuple() == (0.0, 0.0, 0.0)
        assert "not properly shut down" not in r.stderr
        assert "Traceback" not in r.stderr


async def test_a_slow_async_push_callback_costs_bounded_tasks(channel: str) -> None:
    """200 Hz pushes into a callback that takes 0.2 s each: one task, a bounded backlog
    (16 by default), the rest dropped and counted (before: one task per push, unbounded)."""
    with virtual_emulator(channel, push_rate_hz=200.0):
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
            seen: list[ParameterPush] = []

            async def slow(p: ParameterPush) -> None:
                await asyncio.sleep(0.2)
                seen.append(p)

            g.on_push(slow, ParameterPush)
            await g.set_push(True)
            peak = 0
            for _ in range(40):
                await asyncio.sleep(0.025)
                peak = max(peak, len(asyncio.all_tasks()))
            await g.set_push(False)
            assert g.pushes_received >= 50
            assert peak <= 3  # this test, the one callback worker, perhaps a release
            assert g.stats["client"]["callback_pushes_dropped"] >= g.pushes_received - 16 - 10
            assert 1 <= len(seen) <= 10


# -- issue 9 item 3: commands the document answers with no reply frame -----------------------


@pytest.fixture(params=[False, True], ids=["answering", "silent"])
def silent(request: pytest.FixtureRequest) -> bool:
    return bool(request.param)


async def test_auto_tune_is_judged_by_its_progress_pushes(channel: str, silent: bool) -> None:
    with virtual_emulator(channel, silent_autotune_track=silent) as emu:
        async with Gimbal.connect("virtual", channel, timeout=0.3) as g:
            seen = []
            final = await g.auto_tune(on_progress=seen.append, timeout=5.0)
            assert final.state == AutoTuneState.DONE and final.progress == 100
            assert seen and seen[-1] == final
            assert g.transaction_stats.timeouts == (1 if silent else 0)
            assert g.unanswered == (1 if silent else 0)
            assert emu.stats.no_reply == (1 if silent else 0)


async def test_auto_tune_stop_and_cancel_under_both_behaviours(channel: str, silent: bool) -> None:
    with virtual_emulator(channel, silent_autotune_track=silent, autotune_duration_s=30.0) as emu:
        async with Gimbal.connect("virtual", channel, timeout=0.3) as g:
            task = asyncio.ensure_future(g.auto_tune(timeout=60.0))
            await _until(lambda: emu.state.autotune.status == AutoTuneState.RUNNING)
            task.cancel()
            with pytest.raises(asyncio.CancelledError):
                await task
            assert emu.state.autotune.status == AutoTuneState.NONE  # the stop was sent once
            assert await g.stop_auto_tune() is (not silent)
            handled = emu.stats.commands_handled
            assert handled >= 3


async def test_auto_tune_on_a_silent_gimbal_that_never_pushes_times_out_and_stops(channel: str) -> None:
    with virtual_emulator(channel, silent_autotune_track=True, autotune_push_hz=0.001, autotune_duration_s=30) as emu:
        async with Gimbal.connect("virtual", channel, timeout=0.2) as g:
            # The emulator pushes once at start; drop that one to play a gimbal that never does.
            with emu_pushes_suppressed(emu):
                with pytest.raises(TimeoutError, match="auto_tune"):
                    await g.auto_tune(start_timeout=0.3)
            assert emu.state.autotune.status == AutoTuneState.NONE


class emu_pushes_suppressed:
    """Make the emulator drop its auto-tune pushes (a gimbal that never pushes 0E/10)."""

    def __init__(self, emu: Emulator) -> None:
        self.emu = emu

    def __enter__(self) -> None:
        self.saved = self.emu._send_autotune_push
        self.emu._send_autotune_push = lambda: None  # type: ignore[method-assign]

    def __exit__(self, *exc: object) -> None:
        self.emu._send_autotune_push = self.saved  # type: ignore[method-assign]


async def test_active_track_toggle_under_both_behaviours(channel: str, silent: bool) -> None:
    with virtual_emulator(channel, silent_autotune_track=silent) as emu:
        async with Gimbal.connect("virtual", channel, timeout=0.2) as g:
            assert await g.toggle_active_track() is (not silent)
            assert emu.state.active_track
            assert await g.toggle_active_track() is (not silent)
            assert not emu.state.active_track
            assert g.transaction_stats.retries == 0  # a toggle is never resent


def test_sync_active_track_and_auto_tune_on_a_silent_gimbal(channel: str) -> None:
    with virtual_emulator(channel, silent_autotune_track=True) as emu:
        with SyncGimbal.connect("virtual", channel, timeout=0.2) as g:
            assert g.toggle_active_track() is False and emu.state.active_track
            assert g.auto_tune(timeout=5.0).progress == 100


@pytest.mark.parametrize("layout", ["legacy", "latest"])
async def test_legacy_angle_order_option_reads_the_quirk(channel: str, layout: str) -> None:
    """An emulator producing yaw, pitch, roll in legacy 0E/02 replies: the default client
    sees roll and pitch swapped there; ``legacy_angle_order="yaw_pitch_roll"`` reads them
    right. The latest layout always has the document's order."""
    with virtual_emulator(channel, layout=layout, legacy_angle_order="yaw_pitch_roll"):
        bus = can.Bus(interface="virtual", channel=channel)
        try:
            async with Gimbal(bus, timeout=SLACK) as g:
                await g.move_to(yaw=10.0, roll=5.0, pitch=-20.0, duration=0.0)
                default = await g.get_attitude()
        finally:
            bus.shutdown()
        async with Gimbal.connect("virtual", channel, timeout=SLACK, legacy_angle_order="yaw_pitch_roll") as g:
            fixed = await g.get_attitude()
            joint = await g.get_joint_angles()
    assert (fixed.yaw, fixed.roll, fixed.pitch) == pytest.approx((10.0, 5.0, -20.0))
    assert (joint.roll, joint.pitch) == pytest.approx((5.0, -20.0))
    if layout == "legacy":
        assert (default.roll, default.pitch) == pytest.approx((-20.0, 5.0))
    else:
        assert default == fixed


def test_legacy_angle_order_is_validated() -> None:
    bus = can.Bus(interface="virtual", channel="djir-order-check")
    try:
        with pytest.raises(FieldRangeError, match="legacy_angle_order"):
            Gimbal(bus, legacy_angle_order="pitch_yaw_roll")
    finally:
        bus.shutdown()


# -- issue 9 item 5: API and docs details -----------------------------------------------------


def test_angle_limits_and_stiffness_validate_on_construction() -> None:
    with pytest.raises(FieldRangeError, match="pitch_max"):
        AngleLimits(180, 0, 0, 0, 0, 0)
    with pytest.raises(FieldRangeError, match="pitch"):
        Stiffness(pitch=101, roll=0, yaw=0)
    assert AngleLimits(179, 0, 179, 179, 30, 30).pitch_max == 179
    assert Stiffness(100, 0, 50).pitch == 100


def _public(cls: type) -> dict[str, Any]:
    return {n: inspect.getattr_static(cls, n) for n in dir(cls) if not n.startswith("_")}


def test_every_public_gimbal_method_has_a_documented_sync_twin() -> None:
    """``help(SyncGimbal.move_to)`` showed only a signature; now every SyncGimbal twin
    carries the Gimbal docstring (copied at import, with a note on blocking)."""
    not_applicable = {"start"}  # a SyncGimbal is started by its constructor
    missing, undocumented = [], []
    for name, member in _public(Gimbal).items():
        if name in not_applicable or not (callable(member) or isinstance(member, (property, classmethod))):
            continue
        twin = inspect.getattr_static(SyncGimbal, name, None)
        if twin is None:
            missing.append(name)
            continue
        gdoc = inspect.getdoc(getattr(Gimbal, name)) if not isinstance(member, property) else member.__doc__
        sdoc = inspect.getdoc(getattr(SyncGimbal, name)) if not isinstance(twin, property) else twin.__doc__
        if gdoc and (not sdoc or inspect.cleandoc(gdoc) not in inspect.cleandoc(sdoc)):
            undocumented.append(name)
    assert not missing, f"Gimbal methods without a SyncGimbal twin: {missing}"
    assert not undocumented, f"SyncGimbal twins without the Gimbal docstring: {undocumented}"
    assert "Blocking" in (SyncGimbal.move_to.__doc__ or "")


async def test_the_no_reply_methods_can_be_awaited_like_every_other(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
            await g.dial(-0.25)
            await _until(lambda: emu.state.dial == -512)
            await g.dial(0.0)
            await g.set_focus_position(1234)
            await g.joystick(yaw=0.5)
            await _until(lambda: emu.state.motion == "joystick")
            await g.announce_version("01.02.03.04")
            g.joystick()  # not awaiting stays fine: it was sent when the call returned
            await _until(lambda: emu.state.focus.position == 1234 and emu.state.host_version is not None)
            for name in ("set_focus_position", "joystick", "dial", "announce_version", "send"):
                assert not inspect.iscoroutinefunction(getattr(Gimbal, name))
                assert "await" in (getattr(Gimbal, name).__doc__ or "")


# -- issue 14: the stream/client boundary ----------------------------------------------------


class RecordingHost:
    """A StreamHost built on the public Gimbal API only, recording what is asked of it."""

    def __init__(self, g: Gimbal) -> None:
        self.g = g
        self.calls: list[str] = []
        self.kept: list[asyncio.Future[None]] = []

    def check_usable(self) -> None:
        self.calls.append("check_usable")

    def attach(self, stream: _Stream) -> None:
        self.calls.append("attach")

    def detach(self, stream: _Stream) -> None:
        self.calls.append("detach")

    def start_request(self, cmd: Command) -> asyncio.Future[Reply]:
        self.calls.append("start_request")
        return asyncio.ensure_future(self.g.request(cmd))

    def release_request(self, cmd: Command) -> Awaitable[Reply]:
        self.calls.append("release_request")
        return self.g.request(cmd, retry=RetryPolicy(3))

    def send_no_reply(self, cmd: Command) -> None:
        self.calls.append("send_no_reply")
        self.g.send(cmd)

    def keep(self, task: asyncio.Future[None]) -> None:
        self.kept.append(task)


async def test_a_stream_needs_only_the_stream_host_interface(channel: str) -> None:
    """Streams used nine private attributes of Gimbal; now any StreamHost drives them."""
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
            host = RecordingHost(g)
            h: StreamHost = host
            async with SpeedStream(h, rate_hz=50) as s:
                s.set(yaw=12.0)
                await _until(lambda: emu.state.velocity.yaw == 12.0)
            assert not emu.state.speed_control
            assert s.stats.acknowledged >= 1
            assert host.calls[:3] == ["check_usable", "attach", "start_request"]
            assert host.calls.count("release_request") == 2 and host.calls[-3] == "detach"
            assert host.kept and all(t.done() for t in host.kept)


def test_distinct_things_have_distinct_public_names() -> None:
    """StreamStats (the client's streams and the protocol's reassembler), the emulator's
    state classes and the timeout constants shared names with different things in other
    modules."""
    import djir.client as client
    import djir.emulator as emulator
    import djir.protocol as protocol
    import djir.transaction as transaction
    import djir.transport as transport

    seen: dict[str, tuple[str, object]] = {}
    clashes = []
    for mod in (client, emulator, transport, transaction, protocol):
        for name in mod.__all__:
            obj = getattr(mod, name)
            if name in seen and seen[name][1] is not obj:
                clashes.append(f"{name}: {seen[name][0]} and {mod.__name__}")
            seen.setdefault(name, (mod.__name__, obj))
    assert not clashes
    assert "DEFAULT_TIMEOUT" not in client.__all__  # DEFAULT_REPLY_TIMEOUT says what it is
    logging.getLogger(__name__).debug("public names checked: %d", len(seen))


def test_the_cli_reads_the_legacy_angle_order_setting(sim_factory: Callable[..., SimProcess]) -> None:
    """``--legacy-angle-order`` (and ``DJIR_LEGACY_ANGLE_ORDER``) reach the client."""
    import json
    import os

    sim = sim_factory("-q", "--layout", "legacy", "--legacy-angle-order", "yaw_pitch_roll", "--handle", "0,5,-20")
    djir = [sys.executable, "-m", "djir.cli.main", "-i", "slcan", "-c", sim.path, "--json"]

    def joint(*args: str, env: dict[str, str] | None = None) -> tuple[float, float]:
        r = subprocess.run([*djir, *args, "angles"], capture_output=True, text=True, timeout=30, env=env, check=False)
        assert r.returncode == 0, r.stderr
        j = json.loads(r.stdout)["joint"]
        return (j["roll"], j["pitch"])

    assert joint() == (20.0, -5.0)  # the symptom: roll and pitch swapped
    assert joint("--legacy-angle-order", "yaw_pitch_roll") == (-5.0, 20.0)
    assert joint(env={**os.environ, "DJIR_LEGACY_ANGLE_ORDER": "yaw_pitch_roll"}) == (-5.0, 20.0)


async def test_a_vanished_adapter_ends_a_focus_stream_at_once(sim: SimProcess) -> None:
    with pytest.raises(TransportError):
        async with Gimbal.connect("slcan", sim.path, timeout=SLACK) as g:
            async with g.focus_stream(rate_hz=50, position=100) as f:
                assert await f.wait_failed(0.1) is False
                sim.proc.kill()
                killed = time.monotonic()
                with pytest.raises(TransportError):
                    await f.wait_failed()
                assert time.monotonic() - killed < 1.0
                assert f.error is not None and not f.running
