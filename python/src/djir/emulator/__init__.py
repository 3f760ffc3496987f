"""A virtual DJI RS gimbal: answers the DJI R SDK protocol on any python-can bus.

Every test, the demo and every user without hardware runs against it. It answers the way
current firmware does (``docs/protocol.md``); ``docs/emulator.md`` lists what is modelled,
what is simplified and where each behaviour comes from.

Public API::

    import can
    from djir.emulator import Emulator, EmulatorConfig, VirtualClock, Faults

    bus = can.Bus(interface="virtual", channel="djir-test-1")   # any python-can bus
    emu = Emulator(bus, config=EmulatorConfig(layout="latest", push_rate_hz=1.0), clock=None)
    with emu:            # start(): a receive thread; stop(): joins it, cancels every timer
        ...              # a host on the same channel talks to it (transmit 0x223, receive 0x222)

    clock = VirtualClock()
    emu = Emulator(bus, clock=clock)       # time-based behaviour runs only when advanced
    clock.advance(0.5)                     # motion, fail-safe, pushes, auto-tune, background
                                           # traffic and delayed replies, deterministically

    emu.state    # EmulatorState snapshot: attitude, joint, handle, limits, stiffness, push,
                 # modes, user parameters, recording, focus, auto-tune, ...
    emu.stats    # EmulatorStats snapshot: packets received, bad CRC dropped, replies sent, ...
    emu.configure(layout="legacy", faults=Faults(drop=0.2, seed=1))   # change while running
    emu.set_handle(yaw=30.0)               # turn the handle: joint and attitude differ
    emu.drain()                            # handle already-received frames in this thread

    emu = Emulator.on_pty()                # behind a slcan pseudo-terminal (a CANable):
    emu.pty_path                           # can.Bus(interface="slcan", channel=emu.pty_path)

Behaviour in one paragraph: the emulator listens on 0x223 only and answers on 0x222, with
CmdType 0x20 and the command's SEQ, in the configured reply layout, immediately from its
receive thread (fault injection may drop, corrupt, duplicate, delay or reorder replies).
Nothing is answered for CmdType 0, nor for commands that have no reply (joystick/dial
0E/0A, focus set-position, the host's version announcement), nor, with
``silent_autotune_track``, for 0E/0F and 0E/11 (the document shows no reply for them). Malformed payloads get return
code 0x01, commands it cannot carry out 0x02. Packets with a bad CRC are dropped silently
and counted. Pushes (0E/08 at ``push_rate_hz`` after 0E/07 enable, 0E/10 during auto-tune)
are command frames with CmdType 0x00 and the gimbal's own SEQ counter.

Threads: the receive thread, plus the clock thread of a real-time emulator. Both are
joined by :meth:`Emulator.stop`. A :class:`VirtualClock` fires timers in the thread that
calls ``advance()``.
"""

from .clock import Clock, RealClock, TimerHandle, VirtualClock
from .config import EmulatorConfig, Faults
from .emulator import FOCUS_WHEEL_ID, HEARTBEAT_ID, Emulator
from .host import HostLink, HostTimeout
from .model import GimbalModel, Rejected
from .slcan import SlcanPtyBus
from .state import AutoTuneInfo, EmuAngles, EmulatorState, EmulatorStats, EmuStiffness, FocusInfo, Limits

__all__ = [
    "Emulator",
    "EmulatorConfig",
    "Faults",
    "Clock",
    "RealClock",
    "VirtualClock",
    "TimerHandle",
    "EmulatorState",
    "EmulatorStats",
    "EmuAngles",
    "Limits",
    "EmuStiffness",
    "AutoTuneInfo",
    "FocusInfo",
    "GimbalModel",
    "Rejected",
    "SlcanPtyBus",
    "HostLink",
    "HostTimeout",
    "HEARTBEAT_ID",
    "FOCUS_WHEEL_ID",
]
