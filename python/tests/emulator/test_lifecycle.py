"""Lifetime: threads joined, timers cancelled, buses left alone or closed as promised, a dead
bus survived; the two clocks."""

from __future__ import annotations

import threading
import time

import can
import pytest

from djir.emulator import Emulator, EmulatorConfig, HostLink, RealClock, VirtualClock
from djir.errors import FieldRangeError
from djir.protocol.commands import gimbal as g


def emulator_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("djir-emulator")]


def test_start_stop_joins_every_thread_and_keeps_the_bus(can_channel: str) -> None:
    bus = can.Bus(interface="virtual", channel=can_channel)
    host_bus = can.Bus(interface="virtual", channel=can_channel)
    try:
        before = emulator_threads()
        emu = Emulator(bus)  # real time: a receive thread and a clock thread
        with emu:
            assert len(emulator_threads()) == len(before) + 2
            assert HostLink(host_bus).request(g.GetAngles()).ok
        assert emulator_threads() == before
        emu.stop()  # idempotent
        bus.send(can.Message(arbitration_id=0x1, data=b""))  # the bus it was given is still open
        with emu:  # and it can be started again
            assert HostLink(host_bus).request(g.GetAngles()).ok
        assert emulator_threads() == before
    finally:
        bus.shutdown()
        host_bus.shutdown()


def test_stop_cancels_every_timer_on_a_shared_clock(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    emulator.configure(heartbeat_hz=100.0)
    assert host.request(g.SetPush(action=g.PushAction.ENABLE)).ok
    assert host.request(g.AutoTune()).ok
    assert host.request(g.SpeedControl(yaw_speed=1.0)).ok
    assert virtual_clock.pending() >= 4
    emulator.stop()
    assert virtual_clock.pending() == 0
    virtual_clock.advance(10.0)  # no hook, no timer: nothing happens, nothing fails


def test_on_pty_owns_and_closes_its_pseudo_terminal() -> None:
    emu = Emulator.on_pty()
    path = emu.pty_path
    assert path is not None and path.startswith("/dev/")
    with emu:
        pass
    bus = emu.bus
    with pytest.raises(can.CanError):
        bus.send(can.Message(arbitration_id=0x222, data=b"\x00"))
    with pytest.raises(RuntimeError, match="create a new one"):
        emu.start()


def test_a_bus_that_dies_is_survived(can_channel: str) -> None:
    before = emulator_threads()
    bus = can.Bus(interface="virtual", channel=can_channel)
    emu = Emulator(bus, clock=VirtualClock())
    emu.start()
    bus.shutdown()  # the adapter goes away under a running emulator
    time.sleep(0.1)
    assert emu.error is not None
    assert emu.running
    emu.clock.advance(1.0)  # type: ignore[attr-defined]  # time still passes, no exception
    emu.stop()
    assert emulator_threads() == before


def test_send_errors_are_counted_not_raised(can_channel: str) -> None:
    class Refusing(can.BusABC):  # type: ignore[misc]
        def __init__(self) -> None:
            self.inner = can.Bus(interface="virtual", channel=can_channel)
            super().__init__(channel=can_channel)

        def send(self, msg: can.Message, timeout: float | None = None) -> None:
            raise can.CanOperationError("TX buffer full")

        def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
            return self.inner.recv(timeout), False

        def shutdown(self) -> None:
            self.inner.shutdown()
            super().shutdown()

    bus = Refusing()
    host_bus = can.Bus(interface="virtual", channel=can_channel)
    try:
        with Emulator(bus, clock=VirtualClock()) as emu:
            HostLink(host_bus).send(g.GetAngles())
            emu.drain()
            time.sleep(0.05)
            assert emu.stats.send_errors >= 1 and emu.stats.replies_sent == 0
    finally:
        bus.shutdown()
        host_bus.shutdown()


def test_real_time_fail_safe(realtime_emulator: Emulator, host: HostLink) -> None:
    assert host.request(g.SpeedControl(yaw_speed=100.0)).ok
    time.sleep(0.7)
    state = realtime_emulator.state
    assert not state.speed_control
    assert state.attitude.yaw == pytest.approx(50.0, abs=3.0)  # 0.5 s at 100 deg/s


def test_real_time_pushes(realtime_emulator: Emulator, host: HostLink) -> None:
    realtime_emulator.configure(push_rate_hz=50.0)
    assert host.request(g.SetPush()).ok
    host.poll(0.5)
    assert 15 <= len(host.pushes(g.ParameterPush)) <= 30  # 25 nominal; a loaded machine may skip some


def test_virtual_clock_order_and_rules() -> None:
    clock = VirtualClock()
    seen: list[tuple[str, float]] = []
    clock.call_at(2.0, lambda: seen.append(("b", clock.now())))
    clock.call_at(1.0, lambda: seen.append(("a", clock.now())))
    clock.call_at(2.0, lambda: seen.append(("c", clock.now())))
    cancelled = clock.call_at(1.5, lambda: seen.append(("x", clock.now())))
    cancelled.cancel()
    clock.advance(1.9)
    assert seen == [("a", 1.0)] and clock.now() == 1.9
    clock.advance(0.1)
    assert seen == [("a", 1.0), ("b", 2.0), ("c", 2.0)]
    with pytest.raises(FieldRangeError):
        clock.advance(-1.0)
    with pytest.raises(FieldRangeError):
        clock.advance_to(1.0)

    def reenter() -> None:
        clock.advance(1.0)

    errors: list[BaseException] = []
    clock.call_later(0.5, lambda: errors.append(_raises(reenter)))
    clock.advance(1.0)
    assert isinstance(errors[0], RuntimeError)


def _raises(fn: object) -> BaseException:
    try:
        fn()  # type: ignore[operator]
    except BaseException as exc:
        return exc
    raise AssertionError("did not raise")


def test_real_clock_fires_and_stops() -> None:
    clock = RealClock()
    fired = threading.Event()
    clock.start()
    try:
        clock.call_later(0.02, fired.set)
        assert fired.wait(1.0)
    finally:
        clock.stop()
    assert not [t for t in threading.enumerate() if t.name == "djir-emulator-clock"]


@pytest.mark.parametrize(
    "kwargs",
    [
        {"layout": "newest"},
        {"push_rate_hz": 0},
        {"speed_timeout_s": 0},
        {"noise_deg": -1},
        {"sdk_version": "1.2.3"},
        {"heartbeat_hz": float("inf")},
        {"camera_connected": 1},
        {"faults": {"drop": 1}},
    ],
)
def test_invalid_settings_are_refused(kwargs: dict[str, object]) -> None:
    with pytest.raises(FieldRangeError) as info:
        EmulatorConfig(**kwargs)  # type: ignore[arg-type]
    assert info.value.field in kwargs
