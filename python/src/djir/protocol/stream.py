"""Stream reassembly: turn arbitrary byte chunks into packets.

The rules (shared with the C library, written down in ``vectors/README.md``):

1. discard bytes until SOF (0xAA), counting them;
2. with 3 bytes, check the 10-bit length against ``17..max_len``;
3. with 12 bytes, check the header CRC16;
4. with ``length`` bytes, check the CRC32;
5. emit the packet and go on after it.

Any failure drops only the SOF byte and resumes the hunt from the next byte, so a real
packet that starts inside a false one is never lost. Decisions are taken only once enough
bytes are present, so the output does not depend on how the input was split. Memory is
bounded by ``max_len``: at most one candidate packet is ever buffered.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, fields

from ..errors import FieldRangeError
from .crc import crc16_header, crc32
from .packet import HEADER_LEN, MAX_PACKET_LEN, MIN_PACKET_LEN, SOF, Packet, packet_from_wire

__all__ = ["StreamError", "StreamStats", "Reassembler"]

_SOF_BYTES = bytes([SOF])
_HEADER = struct.Struct("<BHBB3sH")
_U32 = struct.Struct("<I")
#: Largest piece of input appended to the buffer at once (see Reassembler.feed).
_SLICE = 4096


@dataclass(frozen=True, slots=True)
class StreamError:
    """Something the reassembler had to skip.

    ``kind`` is one of ``skipped`` (a run of non-SOF bytes; ``nbytes`` says how many),
    ``bad_length``, ``bad_crc16``, ``bad_crc32`` (a false SOF, dropped) and ``truncated``
    (at flush: an SOF whose packet never completed; ``nbytes`` were buffered).
    """

    kind: str
    nbytes: int = 0


@dataclass(slots=True)
class StreamStats:
    """Counters of everything the reassembler saw; they only ever grow."""

    packets: int = 0
    bad_crc16: int = 0
    bad_crc32: int = 0
    bad_length: int = 0
    skipped_bytes: int = 0
    truncated: int = 0

    def as_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


class Reassembler:
    """Feed it bytes; it returns packets and :class:`StreamError` events in stream order."""

    __slots__ = ("_buf", "_header_ok", "_need", "_skip_run", "max_len", "stats")

    def __init__(self, max_len: int = MAX_PACKET_LEN) -> None:
        if not MIN_PACKET_LEN <= max_len <= MAX_PACKET_LEN:
            raise FieldRangeError("max_len", max_len, f"{MIN_PACKET_LEN}..{MAX_PACKET_LEN}")
        self.max_len = max_len
        self.stats = StreamStats()
        self._buf = bytearray()
        self._skip_run = 0
        # The candidate at the start of _buf already passed its CRC16 (saves redoing it
        # while the rest of a long packet trickles in, 8 bytes per CAN frame).
        self._header_ok = False
        # Bytes the buffered candidate needs before the next decision (0 while hunting):
        # feeds that cannot reach it only append, which is most CAN frames of a packet.
        self._need = 0

    @property
    def buffered(self) -> int:
        """Bytes held for an incomplete candidate packet (never more than ``max_len``)."""
        return len(self._buf)

    def feed(self, data: bytes | bytearray | memoryview) -> list[Packet | StreamError]:
        """Consume ``data``; return what it completed.

        Large inputs are taken in slices, so the internal buffer never holds more than
        ``max_len`` plus one slice, however big ``data`` is.
        """
        if len(data) <= _SLICE:
            return self._feed(data)
        view = memoryview(data).cast("B")
        out: list[Packet | StreamError] = []
        for start in range(0, len(view), _SLICE):
            out += self._feed(view[start : start + _SLICE])
        return out

    def _feed(self, data: bytes | bytearray | memoryview) -> list[Packet | StreamError]:
        buf = self._buf
        buf += data
        if len(buf) < self._need:
            return []
        out: list[Packet | StreamError] = []
        n = len(buf)
        i = 0
        stats = self.stats
        max_len = self.max_len
        need = 0
        while i < n:
            if buf[i] != SOF:
                j = buf.find(_SOF_BYTES, i)
                if j < 0:
                    self._skip_run += n - i
                    i = n
                    break
                self._skip_run += j - i
                i = j
            if self._skip_run:
                out.append(StreamError("skipped", self._skip_run))
                stats.skipped_bytes += self._skip_run
                self._skip_run = 0
            if n - i < 3:
                need = 3
                break
            length = (buf[i + 1] | (buf[i + 2] << 8)) & 0x3FF
            if length < MIN_PACKET_LEN or length > max_len:
                stats.bad_length += 1
                out.append(StreamError("bad_length"))
                i += 1
                continue
            if not self._header_ok:
                if n - i < HEADER_LEN:
                    need = HEADER_LEN
                    break
                if crc16_header(buf, i) != buf[i + 10] | (buf[i + 11] << 8):
                    stats.bad_crc16 += 1
                    out.append(StreamError("bad_crc16"))
                    i += 1
                    continue
            if n - i < length:
                self._header_ok = True
                need = length
                break
            self._header_ok = False
            end = i + length
            if crc32(buf[i : end - 4]) != _U32.unpack_from(buf, end - 4)[0]:
                stats.bad_crc32 += 1
                out.append(StreamError("bad_crc32"))
                i += 1
                continue
            _sof, verlen, cmd_type, enc, reserved, seq = _HEADER.unpack_from(buf, i)
            out.append(
                packet_from_wire(bytes(buf[i + HEADER_LEN : end - 4]), seq, cmd_type, enc, verlen >> 10, reserved)
            )
            stats.packets += 1
            i = end
        if i:
            del buf[:i]
        self._need = need
        return out

    def flush(self) -> list[Packet | StreamError]:
        """End of input: report what is left over and re-scan it after each false SOF."""
        out: list[Packet | StreamError] = []
        while self._buf:
            self.stats.truncated += 1
            out.append(StreamError("truncated", len(self._buf)))
            del self._buf[0]
            self._header_ok = False
            self._need = 0
            out += self.feed(b"")
        if self._skip_run:
            out.append(StreamError("skipped", self._skip_run))
            self.stats.skipped_bytes += self._skip_run
            self._skip_run = 0
        return out

    def reset(self) -> None:
        """Forget any partial packet (counters are kept)."""
        self._buf.clear()
        self._skip_run = 0
        self._header_ok = False
        self._need = 0
