"""What the core knows about the gimbal at one instant, and its JSON shape.

:meth:`Telemetry.as_dict` is the shape of ``GET /api/state`` and of every WebSocket
telemetry message (``docs/serve.md``)::

    {"attitude": {"yaw": .., "roll": .., "pitch": ..}, "joint": {...},   # degrees
     "timestamps": {"attitude": <unix s>, "joint": .., "limits": .., ...},
     "mode": {"control": "idle" | "speed" | "position" | "sequence", "speed": {"yaw": .., ...} | null},
     "limits": {...}, "stiffness": {...}, "camera": {"recording": bool} | null,
     "focus": {"position": 0..4095} | null, "owner": {"name": .., "kind": ..} | null,
     "sequence": {"state": "running" | "done" | "stopped" | "failed", "t": .., "duration": ..} | null,
     "connected": bool, "error": str | null, "seq": n, "time": <unix s>}

The JSON text is computed once per snapshot (:attr:`Telemetry.json`), however many
clients receive it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cached_property
from time import monotonic as _monotonic
from typing import Any

from ..client.results import AngleLimits, Angles, Stiffness

__all__ = ["Telemetry", "Owner"]


@dataclass(frozen=True)
class Owner:
    """Who controls the gimbal: the surface's ``name`` and ``kind`` (``http``, ``ws``, ``osc``...)."""

    name: str
    kind: str

    def as_dict(self) -> dict[str, str]:
        return {"name": self.name, "kind": self.kind}


@dataclass(frozen=True)
class Telemetry:
    """A snapshot. Angles in degrees; ``*_time`` are ``time.time()`` seconds when the value
    was learnt (None: never). ``connected`` is False (with ``error``) once the gimbal
    stopped answering or the adapter failed. ``control`` is ``idle``, ``speed`` (a speed
    input is being held, ``speed`` = (yaw, roll, pitch) °/s) or ``position`` (the last
    motion command was a move that may still be running)."""

    seq: int
    time: float
    connected: bool
    error: str | None = None
    attitude: Angles | None = None
    attitude_time: float | None = None
    joint: Angles | None = None
    joint_time: float | None = None
    limits: AngleLimits | None = None
    limits_time: float | None = None
    stiffness: Stiffness | None = None
    stiffness_time: float | None = None
    recording: bool | None = None
    camera_time: float | None = None
    focus: int | None = None
    focus_time: float | None = None
    control: str = "idle"
    speed: tuple[float, float, float] | None = None
    owner: Owner | None = None
    #: The running (or last) keyframe sequence: state, t, duration, by, error, result.
    sequence: dict[str, Any] | None = None
    #: ``time.monotonic()`` when the snapshot was made (for latency measurements).
    monotonic: float = field(default_factory=_monotonic)

    def as_dict(self) -> dict[str, Any]:
        def angles(a: Angles | None) -> dict[str, float] | None:
            return None if a is None else {"yaw": a.yaw, "roll": a.roll, "pitch": a.pitch}

        lim = self.limits
        st = self.stiffness
        sp = self.speed
        return {
            "seq": self.seq,
            "time": self.time,
            "connected": self.connected,
            "error": self.error,
            "attitude": angles(self.attitude),
            "joint": angles(self.joint),
            "limits": None
            if lim is None
            else {
                "yaw_min": lim.yaw_min,
                "yaw_max": lim.yaw_max,
                "roll_min": lim.roll_min,
                "roll_max": lim.roll_max,
                "pitch_min": lim.pitch_min,
                "pitch_max": lim.pitch_max,
            },
            "stiffness": None if st is None else {"yaw": st.yaw, "roll": st.roll, "pitch": st.pitch},
            "camera": None if self.recording is None else {"recording": self.recording},
            "focus": None if self.focus is None else {"position": self.focus},
            "mode": {
                "control": self.control,
                "speed": None if sp is None else {"yaw": sp[0], "roll": sp[1], "pitch": sp[2]},
            },
            "owner": None if self.owner is None else self.owner.as_dict(),
            "sequence": self.sequence,
            "timestamps": {
                "attitude": self.attitude_time,
                "joint": self.joint_time,
                "limits": self.limits_time,
                "stiffness": self.stiffness_time,
                "camera": self.camera_time,
                "focus": self.focus_time,
            },
        }

    @cached_property
    def json(self) -> str:
        """``as_dict()`` as compact JSON text, made once per snapshot."""
        return json.dumps(self.as_dict(), separators=(",", ":"))
