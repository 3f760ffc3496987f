"""The djir exception hierarchy.

Everything djir raises on purpose derives from :class:`DjirError`. Invalid *arguments*
(an angle out of range, an unknown enum value) raise the built-in :class:`ValueError`
subclass :class:`FieldRangeError` before any byte is produced, so ordinary
``except ValueError`` code keeps working.
"""

from __future__ import annotations

__all__ = [
    "DjirError",
    "FieldRangeError",
    "ProtocolError",
    "FramingError",
    "DecodeError",
    "EncryptedPacketError",
    "UnknownCommandError",
]


class DjirError(Exception):
    """Base class of every error djir raises on purpose."""


class FieldRangeError(DjirError, ValueError):
    """A field value is outside what the protocol (or the model) allows.

    ``field`` names the field, ``value`` is what was given and ``allowed`` describes the
    permitted range or set.
    """

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field}={value!r} is out of range (allowed: {allowed})")


class ProtocolError(DjirError):
    """Bytes received from the bus do not form what the protocol says they should."""


class FramingError(ProtocolError):
    """A packet's framing is wrong: SOF, length, CRC16 or CRC32."""


class DecodeError(ProtocolError):
    """A well-framed packet's payload cannot be decoded (wrong length, bad value)."""


class EncryptedPacketError(DecodeError):
    """The packet's ENC field says it is encrypted; djir does not guess at such data."""


class UnknownCommandError(DecodeError):
    """CmdSet/CmdID are not in the registry."""
