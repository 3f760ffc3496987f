"""Axis order of the legacy 0E/02 reply, a field question the document does not settle.

The document gives the 0E/02 reply (both layouts) as yaw, roll, pitch. ArduPilot's DJI RS
driver reads the *legacy* (body-only, 24-byte packet) reply as yaw, pitch, roll; its author
tested an RS 2 on old firmware, and other peers read the document's order in both layouts.
djir keeps the document's order by default; the client (``Gimbal(...,
legacy_angle_order=...)``, ``djir --legacy-angle-order``) and the emulator (the quirk that
produces the other order) take this setting. See docs/protocol.md, "Open field questions".
"""

from __future__ import annotations

from enum import Enum

from .errors import FieldRangeError

__all__ = ["LegacyAngleOrder"]


class LegacyAngleOrder(str, Enum):
    """Order of the three angles in a legacy-layout 0E/02 reply (latest layout: always
    the document's yaw, roll, pitch)."""

    #: The document's order (the default).
    YAW_ROLL_PITCH = "yaw_roll_pitch"
    #: ArduPilot's reading of the legacy reply.
    YAW_PITCH_ROLL = "yaw_pitch_roll"

    @classmethod
    def coerce(cls, field: str, value: object) -> LegacyAngleOrder:
        if isinstance(value, cls):
            return value
        if isinstance(value, str):
            try:
                return cls(value.lower().replace("-", "_").replace(",", "_"))
            except ValueError:
                pass
        raise FieldRangeError(field, value, " or ".join(m.value for m in cls))
