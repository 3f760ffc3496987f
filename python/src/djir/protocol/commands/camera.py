"""CmdSet 0x0D: the camera command set (document section 2.3.5).

Declared in :mod:`djir.protocol.spec`; :class:`GetCameraStatus` and :class:`CameraStatusReply`
are generated (:mod:`._generated`). :class:`CameraControl` stays hand-written: it decodes
two payload lengths (one byte from DJI's demo, two bytes LE from everyone else).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import ClassVar

from ._base import Command, enum_field, need_len

# <codegen:imports> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
from ._generated import (
    CameraCommand,
    CameraStatusQuery,
    CameraStatusReply,
    GetCameraStatus,
    RecordingState,
)

# </codegen:imports>

__all__ = [
    # <codegen:all> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
    "CameraCommand",
    "CameraStatusQuery",
    "CameraStatusReply",
    "GetCameraStatus",
    "RecordingState",
    # </codegen:all>
    "CAMERA",
    "CameraControl",
]

CAMERA = 0x0D


@dataclass(frozen=True)
class CameraControl(Command):
    """0D/00. ``command: uint16 LE``.

    DJI's demo sends a single byte; working peers and the table send two. Both decode; we
    always send two.
    """

    CMD_SET: ClassVar[int] = CAMERA
    CMD_ID: ClassVar[int] = 0x00
    NAME: ClassVar[str] = "camera_control"

    command: CameraCommand = CameraCommand.SHUTTER

    def __post_init__(self) -> None:
        enum_field(self, "command", CameraCommand)

    def encode(self) -> bytes:
        return struct.pack("<H", self.command)

    @classmethod
    def decode(cls, data: bytes) -> CameraControl:
        need_len(cls.NAME, data, 1, 2)
        return cls._build(command=data[0] if len(data) == 1 else struct.unpack("<H", data)[0])
