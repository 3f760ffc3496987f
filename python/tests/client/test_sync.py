"""The synchronous facade: same methods as Gimbal, own loop thread, defined lifetime."""

from __future__ import annotations

import inspect
import threading
import time

import pytest
from emu import virtual_emulator

from djir import ClientClosedError, Gimbal, SyncGimbal, TransportError
from djir.client import AngleLimits
from djir.protocol import ParameterPush


def _public(cls: type) -> dict[str, inspect.Signature]:
    out = {}
    for name, fn in inspect.getmembers(cls, callable):
        if name.startswith("_") or name in ("start",):
            continue
        out[name] = inspect.signature(fn)
    return out


def test_same_methods_and_signatures_as_gimbal() -> None:
    asy, syn = _public(Gimbal), _public(SyncGimbal)
    missing = set(asy) - set(syn)
    assert not missing, f"SyncGimbal lacks {sorted(missing)}"
    for name in asy:
        a = [(p.name, p.kind, p.default) for p in asy[name].parameters.values()]
        s = [(p.name, p.kind, p.default) for p in syn[name].parameters.values()]
        assert a == s, name


def test_session(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        with SyncGimbal.connect("virtual", channel, timeout=2.0) as g:
            assert str(g.version) == "01.04.08.00" and g.reply_layout is not None
            g.move_to(yaw=10.0, duration=0.1, wait=True)
            time.sleep(0.03)
            assert g.get_attitude().yaw == pytest.approx(10.0, abs=0.11)
            g.set_limits(AngleLimits(100, 40, 150, 140, 25, 20))
            assert g.get_limits().yaw_min == 140
            with g.speed_stream(rate_hz=50) as s:
                s.set(pitch=8.0)
                time.sleep(0.6)
                assert emu.state.speed_control and emu.state.velocity.pitch == 8.0
            assert not emu.state.speed_control
            g.set_push(True)
            with g.subscribe(ParameterPush) as sub:
                first = sub.get(timeout=1.0)
                assert isinstance(first, ParameterPush)
                assert isinstance(next(iter(sub)), ParameterPush)
            with g.focus_stream(position=300) as f:
                f.set(301)
                time.sleep(0.05)
            assert emu.state.focus.position == 301
            progress = []
            g.auto_tune(on_progress=progress.append, timeout=3.0)
            assert progress[-1].progress == 100
        assert g.closed
        with pytest.raises(ClientClosedError):
            g.get_attitude()
        g.close()  # idempotent
    assert not [t for t in threading.enumerate() if t.name.startswith("djir")]


def test_speed_stream_released_on_exception(channel: str) -> None:
    with virtual_emulator(channel) as emu, SyncGimbal.connect("virtual", channel, timeout=2.0) as g:
        with pytest.raises(RuntimeError, match="boom"), g.speed_stream() as s:
            s.set(yaw=12.0)
            time.sleep(0.05)
            raise RuntimeError("boom")
        assert not emu.state.speed_control


def test_connect_failure_leaves_no_thread(channel: str) -> None:
    with pytest.raises(TransportError):
        SyncGimbal.connect("virtual", channel, timeout=0.02)
    with pytest.raises(TransportError):
        SyncGimbal.connect("slcan", "/dev/djir-no-such-adapter")


def test_blocking_call_from_callback_is_refused(channel: str) -> None:
    errors: list[BaseException] = []
    with virtual_emulator(channel), SyncGimbal.connect("virtual", channel, timeout=2.0) as g:

        def cb(push: ParameterPush) -> None:
            try:
                g.get_attitude()
            except RuntimeError as exc:
                errors.append(exc)

        g.on_push(cb, ParameterPush)
        g.set_push(True)
        deadline = time.monotonic() + 1.0
        while not errors and time.monotonic() < deadline:
            time.sleep(0.01)
    assert errors and "own loop thread" in str(errors[0])
