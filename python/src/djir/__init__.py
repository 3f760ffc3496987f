"""djir: the DJI R SDK protocol for RS-series gimbals, in pure Python.

Not affiliated with or endorsed by DJI.
"""

from typing import TYPE_CHECKING, Any

from .errors import (
    AutoTuneFailedError,
    ClientClosedError,
    ClientError,
    CommandTimeoutError,
    DecodeError,
    DjirError,
    EncryptedPacketError,
    FieldRangeError,
    FramingError,
    GimbalRejectedError,
    NotReadyError,
    ProtocolError,
    TransportError,
    UnknownCommandError,
)

__version__ = "0.1.0"

if TYPE_CHECKING:
    from .client import AngleLimits, Angles, Gimbal, RetryPolicy, Stiffness, SyncGimbal

#: Imported on first use (``djir.Gimbal``), so ``import djir.protocol`` and ``djir --help``
#: do not pay for python-can, asyncio and the client.
_CLIENT = ("AngleLimits", "Angles", "Gimbal", "RetryPolicy", "Stiffness", "SyncGimbal")


def __getattr__(name: str) -> Any:
    if name in _CLIENT:
        from . import client

        value = getattr(client, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'djir' has no attribute {name!r}")


__all__ = [
    "__version__",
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
    "Gimbal",
    "SyncGimbal",
    "RetryPolicy",
    "Angles",
    "AngleLimits",
    "Stiffness",
]
