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
import zlib
from dataclasses import dataclass, fields

from ..errors import FieldRangeError
from .crc import _CRC16_TABLE2, CRC16_INIT, CRC32_INIT
from .packet import HEADER_LEN, MAX_PACKET_LEN, MIN_PACKET_LEN, SOF, Packet

__all__ = ["StreamError", "StreamStats", "Reassembler"]

_SOF_BYTES = bytes([SOF])
#: After SOF: ver/len, CmdType, ENC, RES, SEQ.
_HEADER = struct.Struct("<xHBB3sH")
#: The 10 header bytes as five CRC16 words, then the CRC16.
_HEADER_WORDS = struct.Struct("<5HH")
#: zlib's CRC-32 start value that yields this protocol's CRC32 (see :func:`.crc.crc32`).
_CRC32_PRE = CRC32_INIT ^ 0xFFFFFFFF
_zcrc32 = zlib.crc32
_RES0 = b"\x00\x00\x00"
#: zlib.crc32(packet including its CRC32, _CRC32_PRE) when the CRC32 is right: feeding a
#: CRC's own little-endian bytes into a reflected CRC register (no final xor) clears it,
#: and zlib's final inversion turns that 0 into 0xFFFFFFFF. One pass, no unpack.
_CRC32_RESIDUE = 0xFFFFFFFF
_new = object.__new__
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
        held = self._buf
        if len(held) + len(data) < self._need:
            held += data
            return []
        # Work on one immutable bytes object: each packet's data is then a plain slice (one
        # copy), so is what the CRC32 runs over, and nothing is moved in a buffer. What is
        # left over at the end goes back into ``held`` (at most one candidate packet).
        if held:
            buf = bytes(held) + data
            held.clear()
        else:
            buf = data if type(data) is bytes else bytes(data)
        out: list[Packet | StreamError] = []
        n = len(buf)
        i = 0
        stats = self.stats
        max_len = self.max_len
        need = 0
        packets = 0
        # The hot path (a whole, valid packet at i: almost every packet of a healthy bus)
        # is inlined: one unpack gives the five header words for the CRC16, the CRC16
        # itself and, by shifts, every header field; the CRC32 covers the stored CRC too;
        # each Packet is built with one dict. Anything else takes the general path below,
        # which decides only once enough bytes are present.
        t2 = _CRC16_TABLE2
        words = _HEADER_WORDS.unpack_from
        header_ok = self._header_ok
        skip_run = self._skip_run
        add = out.append
        while i < n:
            if n - i >= HEADER_LEN and not header_ok:
                w0, w1, w2, w3, seq, crc16 = words(buf, i)
                length = ((w0 >> 8) | (w1 << 8)) & 0x3FF
                end = i + length
                if (
                    w0 & 0xFF == SOF
                    and MIN_PACKET_LEN <= length <= max_len
                    and end <= n
                    and t2[t2[t2[t2[t2[CRC16_INIT ^ w0] ^ w1] ^ w2] ^ w3] ^ seq] == crc16
                    and _zcrc32(buf[i:end], _CRC32_PRE) == _CRC32_RESIDUE
                ):
                    if skip_run:
                        add(StreamError("skipped", skip_run))
                        stats.skipped_bytes += skip_run
                        skip_run = 0
                    p = _new(Packet)
                    d = p.__dict__  # item stores: the cheapest way to fill a new object
                    d["data"] = buf[i + HEADER_LEN : end - 4]
                    d["seq"] = seq
                    d["cmd_type"] = w1 >> 8
                    d["enc"] = w2 & 0xFF
                    d["version"] = w1 >> 2 & 0x3F
                    d["reserved"] = _RES0 if not (w2 >> 8 | w3) else buf[i + 5 : i + 8]
                    add(p)
                    packets += 1
                    i = end
                    continue
            if buf[i] != SOF:
                j = buf.find(_SOF_BYTES, i)
                if j < 0:
                    skip_run += n - i
                    i = n
                    break
                skip_run += j - i
                i = j
            if skip_run:
                out.append(StreamError("skipped", skip_run))
                stats.skipped_bytes += skip_run
                skip_run = 0
            if n - i < 3:
                need = 3
                break
            length = (buf[i + 1] | (buf[i + 2] << 8)) & 0x3FF
            if length < MIN_PACKET_LEN or length > max_len:
                stats.bad_length += 1
                out.append(StreamError("bad_length"))
                i += 1
                continue
            if not header_ok:
                if n - i < HEADER_LEN:
                    need = HEADER_LEN
                    break
                w0, w1, w2, w3, seq, crc16 = words(buf, i)
                if t2[t2[t2[t2[t2[CRC16_INIT ^ w0] ^ w1] ^ w2] ^ w3] ^ seq] != crc16:
                    stats.bad_crc16 += 1
                    out.append(StreamError("bad_crc16"))
                    i += 1
                    continue
            if n - i < length:
                header_ok = True
                need = length
                break
            header_ok = False
            end = i + length
            if _zcrc32(buf[i:end], _CRC32_PRE) != _CRC32_RESIDUE:
                stats.bad_crc32 += 1
                out.append(StreamError("bad_crc32"))
                i += 1
                continue
            verlen, cmd_type, enc, reserved, seq = _HEADER.unpack_from(buf, i)
            p = _new(Packet)
            d = p.__dict__
            d["data"] = buf[i + HEADER_LEN : end - 4]
            d["seq"] = seq
            d["cmd_type"] = cmd_type
            d["enc"] = enc
            d["version"] = verlen >> 10
            d["reserved"] = reserved
            out.append(p)
            packets += 1
            i = end
        self._header_ok = header_ok
        self._skip_run = skip_run
        if packets:
            stats.packets += packets
        if i < n:
            held += buf[i:] if i else buf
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
