"""The gimbal core: one object owns a :class:`~djir.Gimbal`; every control surface plugs into it.

``djir serve`` (HTTP, WebSocket, the web dashboard), the bridges (VISCA, OSC, FreeD,
gamepad) and the ROS 2 node are *surfaces*: each client or connection attaches a
:class:`Surface` and sends commands through it. Surfaces never touch the gimbal or the bus;
the core serialises their commands, arbitrates who controls the gimbal, applies the speed
deadman, validates against the gimbal's limits and fans out telemetry. It depends only on
the base package (no web stack)::

    from djir.core import GimbalCore, CoreConfig

    async with GimbalCore.open(sim=True) as core:          # opens (and owns) bus and gimbal
        s = core.attach(name="script", kind="python")
        await s.move(yaw=30, time=2.0)
        await s.speed(yaw=10)       # expires by itself after CoreConfig.deadman_s (0.25 s)
        async for t in core.subscribe(10):                 # Telemetry at up to 50 Hz
            print(t.attitude)
        await s.close()

See :mod:`djir.core.core` for the arbitration policy and the safety rules.
"""

from .core import (
    CameraAction,
    ControlDeniedError,
    CoreConfig,
    GimbalCore,
    Owner,
    Surface,
    TelemetrySubscription,
)
from .presets import MemoryPresetStore, Pose, PresetStoreLike
from .telemetry import Telemetry

__all__ = [
    "GimbalCore",
    "CoreConfig",
    "Surface",
    "Telemetry",
    "TelemetrySubscription",
    "ControlDeniedError",
    "Owner",
    "CameraAction",
    "Pose",
    "PresetStoreLike",
    "MemoryPresetStore",
]
