"""djir's angles and ROS 2's: degrees and DJI axis order <-> radians and REP 103.

djir (like the DJI R SDK) reports yaw, roll, pitch in degrees with yaw positive to the
right (clockwise seen from above), pitch positive up and roll positive when the right side
goes down; this is the convention ArduPilot's DJI RS driver relies on (the vendor document
states no signs). ROS's REP 103 uses a right-handed body frame x forward, y left, z up,
with roll about x, pitch about y and yaw about z, all positive by the right-hand rule: yaw
positive to the *left*, pitch positive *down*, roll positive right side down. Hence:

========  =========================  ==========================
ROS axis  ROS value (rad)            djir value (deg)
========  =========================  ==========================
x (roll)  ``radians(roll)``          ``degrees(x)``
y (pitch) ``-radians(pitch)``        ``-degrees(y)``
z (yaw)   ``-radians(yaw)``          ``-degrees(z)``
========  =========================  ==========================

The same signs apply to rates (rad/s <-> deg/s) and to the ``yaw``, ``roll``, ``pitch``
joint positions in ``joint_states``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["Rep103", "to_rep103", "from_rep103", "JOINT_NAMES"]

#: Joint names in ``joint_states``, in this order.
JOINT_NAMES: tuple[str, str, str] = ("yaw", "roll", "pitch")


class Rep103(NamedTuple):
    """A REP 103 vector: x roll, y pitch, z yaw (radians or rad/s)."""

    x: float
    y: float
    z: float


def finite_number(v: object) -> bool:
    """A real number (not a bool), finite: what every angle, rate and setting here must be."""
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)


def to_rep103(yaw: float, roll: float, pitch: float) -> Rep103:
    """djir degrees (or deg/s) -> REP 103 radians (or rad/s)."""
    return Rep103(math.radians(roll), -math.radians(pitch), -math.radians(yaw))


def from_rep103(x: float, y: float, z: float) -> tuple[float, float, float]:
    """REP 103 radians -> djir ``(yaw, roll, pitch)`` in degrees. NaN stays NaN."""
    return (-math.degrees(z), math.degrees(x), -math.degrees(y))


def joint_positions(yaw: float, roll: float, pitch: float) -> list[float]:
    """djir degrees -> ``joint_states`` positions (radians, REP 103 signs), in JOINT_NAMES order."""
    v = to_rep103(yaw, roll, pitch)
    return [v.z, v.x, v.y]
