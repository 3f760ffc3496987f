"""Fault injection on replies, and background traffic on 0x426 / 0x530."""

from __future__ import annotations

import time

import can
import pytest

from djir.emulator import Emulator, EmulatorConfig, Faults, HostLink, HostTimeout, VirtualClock
from djir.errors import FieldRangeError
from djir.protocol.commands import gimbal as g


def test_drop(emulator: Emulator, host: HostLink) -> None:
    emulator.configure(faults=Faults(drop=1.0))
    seq = host.send(g.GetAngles())
    with pytest.raises(HostTimeout):
        host.wait_reply(seq, timeout=0.1)
    s = emulator.stats
    assert (s.replies_dropped, s.replies_sent, s.commands_handled) == (1, 0, 1)


def test_corrupt_gives_the_host_a_crc_failure(emulator: Emulator, host: HostLink) -> None:
    emulator.configure(faults=Faults(corrupt=1.0))
    for _ in range(5):
        seq = host.send(g.GetAngles())
        with pytest.raises(HostTimeout):
            host.wait_reply(seq, timeout=0.05)
    assert emulator.stats.replies_corrupted == 5
    assert sum(e.kind == "bad_crc32" for e in host.errors) == 5  # the header still frames it


def test_duplicate(emulator: Emulator, host: HostLink) -> None:
    emulator.configure(faults=Faults(duplicate=1.0))
    seq = host.send(g.GetAngles())
    host.wait_reply(seq)
    host.poll(0.05)
    assert [d.packet.seq for d in host.raw_replies] == [seq, seq]
    assert emulator.stats.replies_duplicated == 1 and emulator.stats.replies_sent == 2


def test_delay_is_on_the_emulator_clock(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    emulator.configure(faults=Faults(delay=1.0, delay_s=0.5))
    seq = host.send(g.GetAngles())
    with pytest.raises(HostTimeout):
        host.wait_reply(seq, timeout=0.05)
    virtual_clock.advance(0.49)
    with pytest.raises(HostTimeout):
        host.wait_reply(seq, timeout=0.05)
    virtual_clock.advance(0.01)
    assert host.wait_reply(seq).packet.seq == seq


def test_reorder_sends_a_reply_after_the_next_one(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    emulator.configure(faults=Faults(reorder=1.0))
    first = host.send(g.GetAngles())
    second = host.send(g.GetAngleLimits())
    host.wait_reply(first)
    host.poll(0.05)
    assert [d.packet.seq for d in host.raw_replies] == [second, first]
    third = host.send(g.GetAngles())  # held again, nothing follows: released after reorder_hold_s
    with pytest.raises(HostTimeout):
        host.wait_reply(third, timeout=0.05)
    virtual_clock.advance(0.2)
    assert host.wait_reply(third).packet.seq == third
    assert emulator.stats.replies_reordered == 2


def dropped_seqs(channel: str, seed: int) -> list[int]:
    emu_bus = can.Bus(interface="virtual", channel=channel)
    host_bus = can.Bus(interface="virtual", channel=channel)
    try:
        with Emulator(emu_bus, EmulatorConfig(faults=Faults(drop=0.5, seed=seed)), VirtualClock()) as emu:
            host = HostLink(host_bus)
            seqs = [host.send(g.GetAngles()) for _ in range(40)]
            deadline = time.monotonic() + 10.0
            while time.monotonic() < deadline:  # every command handled, every reply read
                host.poll(0.01)
                s = emu.stats
                if s.commands_handled == 40 and len(host.raw_replies) == s.replies_sent:
                    break
            answered = {d.packet.seq for d in host.raw_replies}
            return [s for s in seqs if s not in answered]
    finally:
        emu_bus.shutdown()
        host_bus.shutdown()


def test_faults_are_reproducible_with_a_seed(can_channel: str) -> None:
    a = dropped_seqs(can_channel + "a", seed=7)
    b = dropped_seqs(can_channel + "b", seed=7)
    c = dropped_seqs(can_channel + "c", seed=8)
    assert a == b
    assert a != c
    assert 8 <= len(a) <= 32  # about half


@pytest.mark.parametrize(
    "kwargs", [{"drop": 1.5}, {"corrupt": -0.1}, {"delay_s": float("nan")}, {"seed": -1}, {"reorder": True}]
)
def test_invalid_fault_settings_are_refused(kwargs: dict[str, object]) -> None:
    with pytest.raises(FieldRangeError):
        Faults(**kwargs)  # type: ignore[arg-type]


def test_background_traffic_rates_and_ids(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    emulator.configure(heartbeat_hz=1000.0, focus_wheel_hz=400.0)
    ids: dict[int, int] = {}
    bus = host.bus
    virtual_clock.advance(1.0)
    while (msg := bus.recv(timeout=0.05)) is not None:
        ids[msg.arbitration_id] = ids.get(msg.arbitration_id, 0) + 1
    assert ids == {0x426: 1000, 0x530: 400}
    assert emulator.stats.background_frames == 1400


def test_commands_still_work_in_heavy_background_traffic(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    emulator.configure(heartbeat_hz=7000.0)
    virtual_clock.advance(0.2)  # 1400 foreign frames queued ahead of the reply
    assert host.request(g.GetAngles()).ok
    virtual_clock.advance(0.1)
    assert host.request(g.GetAngleLimits()).ok
    assert host.foreign_frames >= 1400
    emulator.configure(heartbeat_hz=0.0)
    before = emulator.stats.background_frames
    virtual_clock.advance(1.0)
    assert emulator.stats.background_frames == before


def test_faults_never_touch_pushes(emulator: Emulator, host: HostLink, virtual_clock: VirtualClock) -> None:
    assert host.request(g.SetPush(action=g.PushAction.ENABLE)).ok
    emulator.configure(push_rate_hz=10.0, faults=Faults(drop=1.0, corrupt=1.0))
    virtual_clock.advance(1.0)
    host.poll(0.05)
    assert len(host.pushes(g.ParameterPush)) == 10
