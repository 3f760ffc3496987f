"""Hand-written conveniences of generated codecs (the generator names a mixin per class)."""

from __future__ import annotations

from typing import TYPE_CHECKING

__all__ = ["CameraStatusReplyMixin"]

#: RecordingState.RECORDING (the enum itself is generated, after this module).
_RECORDING = 0x02


class CameraStatusReplyMixin:
    """Of :class:`~djir.protocol.commands.camera.CameraStatusReply`."""

    __slots__ = ()

    if TYPE_CHECKING:
        status: int

    @property
    def recording(self) -> bool:
        return self.status == _RECORDING
