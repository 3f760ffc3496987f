"""djir: the DJI R SDK protocol for RS-series gimbals, in pure Python.

Not affiliated with or endorsed by DJI.

The package is lazy (as python-can is): ``import djir`` or ``import djir.protocol`` loads
neither python-can nor asyncio nor the client; the client names below (:class:`Gimbal`,
:class:`SyncGimbal`, ...) are imported on first use.
"""

from __future__ import annotations

import importlib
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

if TYPE_CHECKING:
    from .client import AngleLimits, Angles, Gimbal, RetryPolicy, Stiffness, SyncGimbal

__version__ = "0.1.0"

#: Names imported from a submodule on first access (module ``__getattr__``, PEP 562).
_LAZY = {
    "Gimbal": ".client",
    "SyncGimbal": ".client",
    "RetryPolicy": ".client",
    "Angles": ".client",
    "AngleLimits": ".client",
    "Stiffness": ".client",
}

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


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
