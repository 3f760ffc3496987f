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
    "ClientError",
    "CommandTimeoutError",
    "GimbalRejectedError",
    "TransportError",
    "ClientClosedError",
    "NotReadyError",
    "AutoTuneFailedError",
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


# --- client errors (djir.client, djir.transport, djir.transaction) -------------------------


class ClientError(DjirError):
    """Base of the errors a live session with a gimbal raises."""


class CommandTimeoutError(ClientError, TimeoutError):
    """No reply came in time. ``command`` names the command (registry name), ``timeout`` is
    the wait per attempt in seconds and ``attempts`` how many times it was sent.

    Also a built-in :class:`TimeoutError`, so ``except TimeoutError`` catches it.
    """

    def __init__(self, command: str, timeout: float, attempts: int = 1) -> None:
        self.command = command
        self.timeout = timeout
        self.attempts = attempts
        tries = "" if attempts == 1 else f" (each of {attempts} attempts)"
        super().__init__(f"{command}: no reply from the gimbal within {timeout * 1000:.0f} ms{tries}")


class GimbalRejectedError(ClientError):
    """The gimbal answered with a return code other than success.

    ``return_code`` is the :class:`~djir.protocol.ReturnCode` (an int), ``meaning`` what the
    document says it means.
    """

    def __init__(self, command: str, return_code: int, meaning: str) -> None:
        self.command = command
        self.return_code = return_code
        self.meaning = meaning
        super().__init__(f"{command}: the gimbal refused it with return code 0x{return_code:02x} ({meaning})")


class TransportError(ClientError):
    """The CAN adapter cannot be opened, or failed or vanished mid-session.

    ``interface`` and ``channel`` name the adapter (None when the caller passed a bus of
    their own and did not say), ``detail`` says what went wrong.
    """

    def __init__(self, interface: str | None, channel: object, detail: str) -> None:
        self.interface = interface
        self.channel = channel
        self.detail = detail
        where = f"interface={interface!r} channel={channel!r}"
        super().__init__(f"CAN adapter {where}: {detail}")


class ClientClosedError(ClientError):
    """The client was closed (or its transport failed) before or while a call ran."""


class NotReadyError(ClientError):
    """The gimbal answered, but the value is not available yet (angles ``data_type`` 0)."""


class AutoTuneFailedError(ClientError):
    """Auto-tune ended in the error state; ``error_code`` is the gimbal's 32-bit code."""

    def __init__(self, error_code: int) -> None:
        self.error_code = error_code
        super().__init__(f"auto-tune failed with error code 0x{error_code:08x}")
