"""djir: the DJI R SDK protocol for RS-series gimbals, in pure Python.

Not affiliated with or endorsed by DJI.
"""

from .errors import (
    DecodeError,
    DjirError,
    EncryptedPacketError,
    FieldRangeError,
    FramingError,
    ProtocolError,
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
]
