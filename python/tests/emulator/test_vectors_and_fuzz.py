"""Every command of the shared vectors gets the answer the protocol promises; random bytes
on 0x223 never break the emulator."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import can
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from djir.emulator import Emulator, EmulatorConfig, HostLink, HostTimeout, VirtualClock
from djir.protocol import decode_packet
from djir.protocol.commands import gimbal as g
from djir.protocol.message import ReplyLayout, command_packet, decode
from djir.protocol.registry import REGISTRY

VECTORS = Path(__file__).resolve().parents[3] / "vectors" / "packets.json"


def command_vectors() -> list[dict[str, object]]:
    out = []
    for v in json.loads(VECTORS.read_text()):
        d = v["decoded"]
        if d["is_reply"] or d.get("cmd_set") is None:
            continue
        spec = REGISTRY.get((d["cmd_set"], d["cmd_id"]))
        if spec is None or spec.is_push:
            continue
        out.append(v)
    return out


@pytest.mark.parametrize("layout", ["latest", "legacy"])
def test_every_command_vector_is_answered_as_promised(can_channel: str, layout: str) -> None:
    vectors = command_vectors()
    assert len(vectors) > 30
    emu_bus = can.Bus(interface="virtual", channel=can_channel)
    host_bus = can.Bus(interface="virtual", channel=can_channel)
    try:
        with Emulator(emu_bus, EmulatorConfig(layout=layout), VirtualClock()) as emu:
            host = HostLink(host_bus)
            for v in vectors:
                raw = bytes.fromhex(str(v["hex"]))
                pkt = decode_packet(raw)
                d = decode(pkt)
                assert d.message is not None, v["name"]
                spec = REGISTRY[(pkt.data[0], pkt.data[1])]
                wants = pkt.reply_type != 0 and spec.decode_reply_body is not None and d.message.expects_reply()  # type: ignore[union-attr]
                host.send_raw(raw)
                if wants:
                    got = host.wait_reply(pkt.seq, timeout=1.0)
                    assert got.layout == ReplyLayout(layout), v["name"]
                    if layout == "latest":
                        assert got.packet.data[:2] == pkt.data[:2], v["name"]
                    reply = decode(got.packet, request=(pkt.data[0], pkt.data[1]))
                    assert reply.error is None and reply.message is not None, (v["name"], reply.detail)
                    assert reply.message.return_code in (0, 1, 2), v["name"]  # type: ignore[union-attr]
                else:
                    with pytest.raises(HostTimeout):
                        host.wait_reply(pkt.seq, timeout=0.02)
                host.inbox.clear()
            assert emu.error is None
            assert emu.stats.bad_crc == 0 and emu.stats.unknown_commands == 0
    finally:
        emu_bus.shutdown()
        host_bus.shutdown()


@pytest.fixture(scope="module")
def fuzz_target() -> Iterator[tuple[Emulator, HostLink]]:
    channel = "djir-fuzz-emulator"
    emu_bus = can.Bus(interface="virtual", channel=channel)
    host_bus = can.Bus(interface="virtual", channel=channel)
    emu = Emulator(emu_bus, clock=VirtualClock())  # not started: fed directly, in this thread
    try:
        yield emu, HostLink(host_bus)
    finally:
        emu.stop()
        emu_bus.shutdown()
        host_bus.shutdown()


@settings(
    max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(frames=st.lists(st.binary(min_size=0, max_size=8), max_size=20), sof=st.booleans())
def test_random_frames_never_break_the_emulator(
    fuzz_target: tuple[Emulator, HostLink], frames: list[bytes], sof: bool
) -> None:
    emu, host = fuzz_target
    for data in frames:
        if sof and data:
            data = b"\xaa" + data[1:]
        emu.feed(can.Message(arbitration_id=0x223, is_extended_id=False, data=data))
    assert emu.error is None
    # Whatever came before, the next good packet is found (resynchronisation) and answered.
    seq = host.next_seq()
    raw = command_packet(g.GetAngles(), seq).encode()
    for i in range(0, len(raw), 8):
        emu.feed(can.Message(arbitration_id=0x223, is_extended_id=False, data=raw[i : i + 8]))
    assert host.wait_reply(seq, timeout=1.0).message is not None
    host.inbox.clear()
    host.raw_replies.clear()
