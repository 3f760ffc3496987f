"""Reassembler behaviour the shared vectors cannot show (they run with the default maximum)."""

from __future__ import annotations

from djir.decode import decode_lines
from djir.protocol import ParameterPush, PositionControl, Reassembler, StreamError, command_packet, decode_packet


def test_length_above_the_configured_maximum_is_bad_length() -> None:
    push = command_packet(ParameterPush(), 1, 0x00).encode()  # 40 bytes
    pos = command_packet(PositionControl(), 2).encode()  # 26 bytes
    r = Reassembler(max_len=30)
    events = r.feed(push + pos) + r.flush()
    assert events[0] == StreamError("bad_length")
    assert events[-1] == decode_packet(pos)
    assert r.stats.bad_length == 1 and r.stats.packets == 1
    assert r.stats.skipped_bytes == len(push) - 1


def test_driver_max_len_applies_to_every_stream() -> None:
    push = command_packet(ParameterPush(), 1, 0x00).encode()
    frames = [f"222#{push[i : i + 8].hex()}" for i in range(0, len(push), 8)]
    out = list(decode_lines([push.hex(), *frames], stats=True, max_len=39))
    assert out[0] == '{"error":"bad_length","can_id":null}'
    assert '{"error":"bad_length","can_id":546}' in out
    assert out[-1].startswith('{"stats":{"packets":0,') and '"bad_length":2' in out[-1]


def test_counters_only_grow_and_reset_keeps_them() -> None:
    pos = command_packet(PositionControl(), 2).encode()
    r = Reassembler()
    r.feed(b"\x00\x01" + pos[:20])
    assert r.buffered == 20
    r.reset()
    assert r.buffered == 0
    assert r.stats.skipped_bytes == 2
    assert r.feed(pos) == [decode_packet(pos)]
    assert r.stats.packets == 1
