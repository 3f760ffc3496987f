"""docs/emulator.md: the emulator in-process with a virtual clock (run by test_doc_examples.py)."""

import can

from djir.emulator import Emulator, EmulatorConfig, HostLink, VirtualClock
from djir.protocol.commands import gimbal as g

bus = can.Bus(interface="virtual", channel="docs-emulator")  # the gimbal's side
host_bus = can.Bus(interface="virtual", channel="docs-emulator")  # your side
clock = VirtualClock()
with Emulator(bus, EmulatorConfig(layout="latest", push_rate_hz=10.0), clock) as emu:
    host = HostLink(host_bus)  # or djir.client.SyncGimbal(host_bus)
    host.request(g.PositionControl(yaw=30.0, time_for_action=2.0))
    clock.advance(1.0)  # half way: nothing moves until the clock is advanced
    assert emu.state.attitude.yaw == 15.0
    host.request(g.SpeedControl(yaw_speed=10.0))
    clock.advance(0.6)  # no second speed command: the 0.5 s fail-safe lets go
    assert emu.state.motion == "idle" and emu.state.attitude.yaw == 20.0
    print(emu.stats.replies_sent, "replies")
bus.shutdown()
host_bus.shutdown()
