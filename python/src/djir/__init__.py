"""djir: the DJI R SDK protocol for RS-series gimbals, in pure Python.

Not affiliated with or endorsed by DJI.
"""

from .client import (
    AngleLimits,
    Angles,
    Gimbal,
    RetryPolicy,
    Stiffness,
    SyncGimbal,
)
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
