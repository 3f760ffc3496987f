"""CmdSet 0x0D: the camera command set (document section 2.3.5)."""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import ClassVar

from ...errors import DecodeError
from ._base import Command, DjirEnum, Reply, ReturnCode, enum_field, need_len

CAMERA = 0x0D


class CameraCommand(DjirEnum):
    SHUTTER = 0x0001
    STOP_SHUTTER = 0x0002
    START_RECORDING = 0x0003
    STOP_RECORDING = 0x0004
    CENTER_FOCUS = 0x0005
    END_CENTER_FOCUS = 0x000B

    @classmethod
    def max_value(cls) -> int:
        return 0xFFFF  # uint16 LE on the wire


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


class CameraStatusQuery(DjirEnum):
    RECORDING_STATE = 0x01


class RecordingState(DjirEnum):
    NOT_RECORDING = 0x00
    RECORDING = 0x02


@dataclass(frozen=True)
class GetCameraStatus(Command):
    """0D/01. ``01`` asks for the recording state."""

    CMD_SET: ClassVar[int] = CAMERA
    CMD_ID: ClassVar[int] = 0x01
    NAME: ClassVar[str] = "camera_status"

    query: CameraStatusQuery = CameraStatusQuery.RECORDING_STATE

    def __post_init__(self) -> None:
        enum_field(self, "query", CameraStatusQuery)

    def encode(self) -> bytes:
        return bytes([self.query])

    @classmethod
    def decode(cls, data: bytes) -> GetCameraStatus:
        need_len(cls.NAME, data, 1)
        return cls._build(query=data[0])


@dataclass(frozen=True)
class CameraStatusReply(Reply):
    """Reply to 0D/01. ``return_code | status`` (0x00 not recording, 0x02 recording)."""

    NAME: ClassVar[str] = "camera_status"

    return_code: ReturnCode = ReturnCode.SUCCESS
    status: RecordingState = RecordingState.NOT_RECORDING

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        enum_field(self, "status", RecordingState)

    @property
    def recording(self) -> bool:
        return self.status == RecordingState.RECORDING

    def encode(self) -> bytes:
        return bytes([self.return_code, self.status])

    @classmethod
    def decode(cls, data: bytes) -> CameraStatusReply:
        if len(data) != 2:
            raise DecodeError(f"{cls.NAME}: payload is {len(data)} bytes, expected 2")
        return cls._build(return_code=data[0], status=data[1])
