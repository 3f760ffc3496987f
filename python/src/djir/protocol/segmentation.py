"""CAN segmentation: packets to classic-CAN frames and back.

A packet is cut into 8-byte frames in order; the last frame carries the remainder (no
padding). The host transmits on 0x223 and listens on 0x222; the emulator the other way
round. Receiving treats the chosen ID as a byte stream (see :mod:`.stream`); every other
frame is someone else's traffic (RS 5 broadcasts on 0x426, a Focus Wheel on 0x530) and is
only counted.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..errors import FieldRangeError
from .packet import MAX_PACKET_LEN, Packet
from .stream import Reassembler, StreamError

__all__ = [
    "HOST_TX_ID",
    "GIMBAL_TX_ID",
    "CAN_MAX_DLC",
    "segment",
    "FrameReceiver",
]

#: CAN ID the host (SDK user) transmits on and the gimbal listens to.
HOST_TX_ID = 0x223
#: CAN ID the gimbal transmits on and the host listens to.
GIMBAL_TX_ID = 0x222
CAN_MAX_DLC = 8


def segment(packet: bytes | bytearray | memoryview) -> list[bytes]:
    """Split packet bytes into CAN frame payloads of at most 8 bytes."""
    raw = bytes(packet)
    if not raw:
        raise FieldRangeError("packet", b"", "at least one byte")
    return [raw[i : i + CAN_MAX_DLC] for i in range(0, len(raw), CAN_MAX_DLC)]


class FrameReceiver:
    """Keeps the frames of one CAN ID and reassembles them into packets.

    ``foreign_frames`` counts frames on other IDs, extended-ID, remote and error frames:
    none of them can belong to this protocol.
    """

    __slots__ = ("foreign_frames", "reassembler", "rx_id")

    def __init__(self, rx_id: int = GIMBAL_TX_ID, max_len: int = MAX_PACKET_LEN) -> None:
        if not 0 <= rx_id <= 0x7FF:
            raise FieldRangeError("rx_id", rx_id, "standard 11-bit ID 0x000..0x7FF")
        self.rx_id = rx_id
        self.reassembler = Reassembler(max_len)
        self.foreign_frames = 0

    def accepts(self, can_id: int, *, is_extended: bool = False, is_remote: bool = False) -> bool:
        return can_id == self.rx_id and not is_extended and not is_remote

    def feed_frame(
        self,
        can_id: int,
        data: bytes | bytearray | memoryview,
        *,
        is_extended: bool = False,
        is_remote: bool = False,
    ) -> list[Packet | StreamError]:
        """Feed one received frame; return the packets and errors it completed."""
        if not self.accepts(can_id, is_extended=is_extended, is_remote=is_remote):
            self.foreign_frames += 1
            return []
        return self.reassembler.feed(data)

    def feed_frames(self, frames: Iterable[tuple[int, bytes | bytearray | memoryview]]) -> list[Packet | StreamError]:
        """Feed many received frames at once; return the packets and errors they completed.

        Each frame is ``(can_id, data)`` with ``can_id`` as SocketCAN gives it: the 11-bit
        ID, or with ``CAN_EFF_FLAG`` (0x80000000), ``CAN_RTR_FLAG`` (0x40000000) or
        ``CAN_ERR_FLAG`` (0x20000000) set for extended, remote and error frames, which never
        equal ``rx_id`` and are counted in ``foreign_frames`` like other IDs. The result is
        exactly what feeding the frames one by one with :meth:`feed_frame` gives (the
        reassembler does not depend on how its input is split), at a fraction of the cost:
        the accepted data are joined and reassembled in one call.
        """
        if not isinstance(frames, (list, tuple)):
            frames = list(frames)
        rx = self.rx_id
        mine = [data for can_id, data in frames if can_id == rx]
        self.foreign_frames += len(frames) - len(mine)
        if not mine:
            return []
        return self.reassembler.feed(b"".join(mine))
