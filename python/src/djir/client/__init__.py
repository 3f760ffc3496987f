"""The python-can client: :class:`Gimbal` (asyncio) and :class:`SyncGimbal` (blocking).

See ``docs/python.md`` for the guide. Layers underneath: :mod:`djir.transport` (frames and
packets on a python-can bus) and :mod:`djir.transaction` (SEQ, pending table, timeouts).
"""

from ..transaction import RetryPolicy, TransactionStats
from .gimbal import (
    DEFAULT_READ_RETRY,
    DEFAULT_REPLY_TIMEOUT,
    DEFAULT_START_TIMEOUT,
    USER_PARAM_IDS,
    Gimbal,
    LegacyAngleOrder,
    Sent,
)
from .results import (
    AngleLimits,
    Angles,
    AutoTuneProgress,
    CameraStatus,
    FocusCalibrationResult,
    FocusPosition,
    Sample,
    Source,
    Stiffness,
    Version,
)
from .state import GimbalState
from .streams import FAILSAFE_S, CommandStreamStats, FocusStream, SpeedStream, StreamHost
from .subscriptions import PushSubscription
from .sync import SyncFocusStream, SyncGimbal, SyncSpeedStream, SyncSubscription

__all__ = [
    "Gimbal",
    "SyncGimbal",
    "RetryPolicy",
    "TransactionStats",
    "DEFAULT_REPLY_TIMEOUT",
    "DEFAULT_START_TIMEOUT",
    "LegacyAngleOrder",
    "Sent",
    "StreamHost",
    "DEFAULT_READ_RETRY",
    "USER_PARAM_IDS",
    "Angles",
    "AngleLimits",
    "Stiffness",
    "Version",
    "CameraStatus",
    "FocusPosition",
    "FocusCalibrationResult",
    "AutoTuneProgress",
    "Sample",
    "Source",
    "GimbalState",
    "SpeedStream",
    "FocusStream",
    "CommandStreamStats",
    "FAILSAFE_S",
    "PushSubscription",
    "SyncSpeedStream",
    "SyncFocusStream",
    "SyncSubscription",
]
