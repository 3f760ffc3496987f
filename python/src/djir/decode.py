"""The decode driver behind ``djir decode``: log lines in, one JSON object per packet out.

The input forms, the output format and the counters are specified in
``vectors/README.md``; the C library's ``djir-decode`` prints the same bytes for the same
input, and the cross-language tests hold both to it.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Iterator, Mapping
from typing import Any

from .protocol.message import decode
from .protocol.packet import MAX_PACKET_LEN, Packet
from .protocol.registry import command_from_fields, reply_from_fields
from .protocol.segmentation import GIMBAL_TX_ID, HOST_TX_ID
from .protocol.stream import Reassembler, StreamError

__all__ = [
    "DecodeDriver",
    "decode_lines",
    "dumps",
    "line_timestamp",
    "with_timestamp",
    "packet_from_object",
    "STATS_KEYS",
]

STATS_KEYS = (
    "packets",
    "bad_crc16",
    "bad_crc32",
    "bad_length",
    "skipped_bytes",
    "truncated",
    "foreign_frames",
    "bad_lines",
)

# Whitespace is ASCII space, TAB, LF, VT, FF and CR; digits are 0-9: exactly the C
# driver's is_space/is_digit, so a Unicode digit or space is a bad_line in both.
_WS = " \t\n\v\f\r"
_S = r"[ \t\n\v\f\r]"
_NS = r"[^ \t\n\v\f\r]"
_CANDUMP = re.compile(rf"\([0-9]+(?:\.[0-9]+)?\){_S}+{_NS}+{_S}+({_NS}+)\Z")
_FRAME = re.compile(r"([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#([0-9A-Fa-f]*)\Z")
_HEX = re.compile(rf"(?:[0-9A-Fa-f]|{_S})+\Z")
_NOT_HEX_DIGIT = re.compile(r"[^0-9A-Fa-f]")
_OUR_IDS = (GIMBAL_TX_ID, HOST_TX_ID)


def dumps(obj: dict[str, Any]) -> str:
    """Compact, ASCII, insertion-ordered: the exact text both drivers print."""
    return _ENCODER.encode(obj)


# One encoder for every line (json.dumps with arguments builds a new one per call).
_ENCODER = json.JSONEncoder(separators=(",", ":"), ensure_ascii=True)


class DecodeDriver:
    """Stateful: one reassembler per CAN ID (and one for bare hex), and the SEQ → command
    table that pairs legacy replies with the commands they answer."""

    def __init__(self, max_len: int = MAX_PACKET_LEN) -> None:
        self.max_len = max_len
        self._streams: dict[int | None, Reassembler] = {}
        self._requests: dict[int, tuple[int, int]] = {}
        self.foreign_frames = 0
        self.bad_lines = 0
        self._lineno = 0

    def feed_line(self, line: str) -> list[dict[str, Any]]:
        self._lineno += 1
        text = line.strip(_WS)
        if not text or text.startswith("#"):
            return []
        m = _CANDUMP.match(text)
        frame = _FRAME.match(m.group(1) if m else text)
        if frame:
            data_hex = frame.group(2)
            if len(data_hex) % 2 or len(data_hex) > 16:
                return self._bad_line()
            can_id = int(frame.group(1), 16)
            if len(frame.group(1)) == 8 or can_id not in _OUR_IDS:
                self.foreign_frames += 1
                return [{"error": "foreign_id", "can_id": can_id}]
            return self._feed(can_id, bytes.fromhex(data_hex))
        if m is None and _HEX.match(text):
            digits = _NOT_HEX_DIGIT.sub("", text)
            if len(digits) % 2 == 0:
                return self._feed(None, bytes.fromhex(digits))
        return self._bad_line()

    def finish(self) -> list[dict[str, Any]]:
        """End of input: flush every reassembler in order of first use."""
        out: list[dict[str, Any]] = []
        for can_id, reasm in self._streams.items():
            out += self._render(can_id, reasm.flush())
        return out

    def stats(self) -> dict[str, int]:
        totals = dict.fromkeys(STATS_KEYS, 0)
        for reasm in self._streams.values():
            for key, value in reasm.stats.as_dict().items():
                totals[key] += value
        totals["foreign_frames"] = self.foreign_frames
        totals["bad_lines"] = self.bad_lines
        return totals

    def _bad_line(self) -> list[dict[str, Any]]:
        self.bad_lines += 1
        return [{"error": "bad_line", "line": self._lineno}]

    def _feed(self, can_id: int | None, data: bytes) -> list[dict[str, Any]]:
        reasm = self._streams.get(can_id)
        if reasm is None:
            reasm = self._streams[can_id] = Reassembler(self.max_len)
        return self._render(can_id, reasm.feed(data))

    def _render(self, can_id: int | None, events: Iterable[Packet | StreamError]) -> list[dict[str, Any]]:
        out: list[dict[str, Any]] = []
        for ev in events:
            if isinstance(ev, StreamError):
                obj: dict[str, Any] = {"error": ev.kind, "can_id": can_id}
                if ev.kind in ("skipped", "truncated"):
                    obj["bytes"] = ev.nbytes
                out.append(obj)
            else:
                out.append(self.packet_object(can_id, ev))
        return out

    def packet_object(self, can_id: int | None, packet: Packet) -> dict[str, Any]:
        request = self._requests.get(packet.seq) if packet.is_reply else None
        d = decode(packet, request)
        if not packet.is_reply and d.cmd_set is not None and d.cmd_id is not None:
            self._requests[packet.seq] = (d.cmd_set, d.cmd_id)
        obj: dict[str, Any] = {
            "can_id": can_id,
            "seq": packet.seq,
            "cmd_type": packet.cmd_type,
            "is_reply": packet.is_reply,
            "enc": packet.enc,
            "cmd_set": d.cmd_set,
            "cmd_id": d.cmd_id,
            "name": d.name,
            "layout": d.layout.value if d.layout is not None else None,
            "payload": d.payload.hex(),
            "fields": d.message.to_fields() if d.message is not None else None,
        }
        if d.error is not None:
            obj["error"] = d.error
        return obj


def decode_lines(lines: Iterable[str], *, stats: bool = False, max_len: int = MAX_PACKET_LEN) -> Iterator[str]:
    """Run the driver over ``lines``; yield output lines (without newlines).

    Lines end at LF only (a CR is whitespace): an item holding an LF is split there, as
    reading a file would, so a list of strings and a file with the same text give the same
    output.
    """
    driver = DecodeDriver(max_len)
    for item in lines:
        if "\n" in item:
            parts = item.split("\n")
            if parts[-1] == "":
                parts.pop()
        else:
            parts = [item]
        for line in parts:
            objs = driver.feed_line(line)
            if objs:
                ts = line_timestamp(line)
                for obj in objs:
                    yield dumps(obj) if ts is None else with_timestamp(ts, dumps(obj))
    for obj in driver.finish():
        yield dumps(obj)
    if stats:
        yield dumps({"stats": driver.stats()})


def line_timestamp(line: str) -> str | None:
    """The timestamp of a candump log line, as written (``"1700000000.000100"``), or None
    for every other input form. Every object a candump line produces carries it as ``ts``."""
    text = line.strip(_WS)
    if _CANDUMP.match(text) is None:
        return None
    return text[1 : text.index(")")]


def with_timestamp(ts: str, line: str) -> str:
    """``{"ts":"<ts>",...}``: the timestamp first, as a string so no digit is lost."""
    return '{"ts":"' + ts + '",' + line[1:]


def packet_from_object(obj: Mapping[str, Any]) -> Packet:
    """Inverse of :meth:`DecodeDriver.packet_object`: the packet a decoded object describes.

    When ``fields`` is set the data is re-encoded from ``name`` and ``fields`` (so this
    checks the encoders); otherwise it is rebuilt from ``cmd_set``, ``cmd_id``, ``layout``
    and the raw ``payload``.
    """
    is_reply = bool(obj["is_reply"])
    fields = obj.get("fields")
    if fields is not None:
        name = obj["name"]
        body = (reply_from_fields(name, fields) if is_reply else command_from_fields(name, fields)).encode()
    else:
        body = bytes.fromhex(obj["payload"])
    cmd_set, cmd_id = obj.get("cmd_set"), obj.get("cmd_id")
    if obj.get("enc") or (is_reply and obj.get("layout") != "latest") or cmd_set is None or cmd_id is None:
        data = body
    else:
        data = bytes([cmd_set, cmd_id]) + body
    return Packet(data=data, seq=obj["seq"], cmd_type=obj["cmd_type"], enc=obj.get("enc", 0))
