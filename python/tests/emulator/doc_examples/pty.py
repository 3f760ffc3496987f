"""docs/emulator.md: python-can's slcan interface against the emulator's pseudo-terminal."""

import can

from djir.emulator import Emulator, HostLink
from djir.protocol.commands import gimbal as g

with Emulator.on_pty() as emu:  # or, from a shell: djir sim --pty
    bus = can.Bus(interface="slcan", channel=emu.pty_path, bitrate=1_000_000, sleep_after_open=0)
    reply = HostLink(bus).request(g.ModuleVersion())
    print(emu.pty_path, "version", reply)
    bus.shutdown()
