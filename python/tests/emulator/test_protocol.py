"""Protocol behaviour: IDs, CmdType, SEQ echo, both reply layouts, CRC failures, noise on
the bus, commands that are never answered."""

from __future__ import annotations

from collections.abc import Iterator

import can
import pytest

from djir.emulator import Emulator, EmulatorConfig, HostLink, HostTimeout, VirtualClock
from djir.protocol import decode_packet, encode_packet
from djir.protocol.commands import ReturnCode
from djir.protocol.commands import gimbal as g
from djir.protocol.message import ReplyLayout, command_packet, reply_layout
from djir.protocol.packet import Packet


def frames_on(bus: can.BusABC, timeout: float = 0.1) -> list[can.Message]:
    out = []
    while (msg := bus.recv(timeout=timeout)) is not None:
        out.append(msg)
    return out


def test_reply_is_cmdtype_0x20_on_0x222_echoing_seq_latest_layout(emulator: Emulator, host_bus: can.BusABC) -> None:
    raw = command_packet(g.GetAngles(), seq=0xBEEF).encode()
    for i in range(0, len(raw), 8):
        host_bus.send(can.Message(arbitration_id=0x223, is_extended_id=False, data=raw[i : i + 8]))
    frames = frames_on(host_bus)
    assert {f.arbitration_id for f in frames} == {0x222}
    assert [len(f.data) for f in frames] == [8, 8, 8, 2]  # 26 bytes: no padding in the last frame
    pkt = decode_packet(b"".join(bytes(f.data) for f in frames))
    assert pkt.cmd_type == 0x20 and pkt.seq == 0xBEEF
    assert pkt.data[:2] == b"\x0e\x02" and len(pkt.data) == 10  # CmdSet, CmdID, 8-byte body
    assert reply_layout(pkt.data) == ReplyLayout.LATEST


@pytest.fixture
def legacy(can_channel: str) -> Iterator[Emulator]:
    bus = can.Bus(interface="virtual", channel=can_channel)
    with Emulator(bus, EmulatorConfig(layout="legacy"), VirtualClock()) as emu:
        yield emu
    bus.shutdown()


def test_legacy_layout_has_body_only(legacy: Emulator, host: HostLink) -> None:
    seq = host.send(g.GetAngles())
    d = host.wait_reply(seq)
    assert d.layout == ReplyLayout.LEGACY
    assert len(d.packet.encode()) == 24 and d.packet.data[0] == 0x00  # ArduPilot: 24 legacy, 26 latest
    assert isinstance(d.message, g.AnglesReply)
    seq = host.send(g.PositionControl(yaw=1.0))
    assert len(host.wait_reply(seq).packet.encode()) == 17  # 17 legacy vs 19 latest


def test_layout_can_change_while_running(emulator: Emulator, host: HostLink) -> None:
    assert host.wait_reply(host.send(g.GetAngles())).layout == ReplyLayout.LATEST
    emulator.configure(layout="legacy")
    assert host.wait_reply(host.send(g.GetAngles())).layout == ReplyLayout.LEGACY


@pytest.mark.parametrize("cmd_type", [0x01, 0x02, 0x03, 0x1F])
def test_reply_types_1_to_31_are_answered(emulator: Emulator, host: HostLink, cmd_type: int) -> None:
    assert host.wait_reply(host.send(g.GetAngles(), cmd_type=cmd_type)).message is not None


def test_cmdtype_0_is_executed_but_not_answered(
    emulator: Emulator, host: HostLink, virtual_clock: VirtualClock
) -> None:
    seq = host.send(g.PositionControl(yaw=12.0, time_for_action=0.0), cmd_type=0x00)
    with pytest.raises(HostTimeout):
        host.wait_reply(seq, timeout=0.1)
    virtual_clock.advance(0)
    assert emulator.state.attitude.yaw == 12.0
    stats = emulator.stats
    assert stats.commands_handled == 1 and stats.no_reply == 1 and stats.replies_sent == 0


def test_bad_crc_is_dropped_silently_and_counted(emulator: Emulator, host: HostLink) -> None:
    raw = bytearray(command_packet(g.GetAngles(), seq=5).encode())
    raw[-1] ^= 0xFF  # CRC32
    host.send_raw(bytes(raw))
    raw = bytearray(command_packet(g.GetAngles(), seq=6).encode())
    raw[10] ^= 0x01  # CRC16
    host.send_raw(bytes(raw))
    with pytest.raises(HostTimeout):
        host.wait_reply(5, timeout=0.1)
    assert not host.raw_replies
    stats = emulator.stats
    assert stats.bad_crc == 2 and stats.packets_received == 0 and stats.replies_sent == 0
    assert host.request(g.GetAngles()).ok  # and the next good packet is answered


def test_only_0x223_is_listened_to(emulator: Emulator, host: HostLink, host_bus: can.BusABC) -> None:
    raw = command_packet(g.GetAngles(), seq=9).encode()
    for can_id, ext in ((0x222, False), (0x224, False), (0x223, True)):
        for i in range(0, len(raw), 8):
            host_bus.send(can.Message(arbitration_id=can_id, is_extended_id=ext, data=raw[i : i + 8]))
    with pytest.raises(HostTimeout):
        host.wait_reply(9, timeout=0.1)
    assert emulator.stats.foreign_frames == 3 * len(range(0, len(raw), 8)) and emulator.stats.frames_received == 0


def test_garbage_before_a_packet_is_skipped(emulator: Emulator, host: HostLink) -> None:
    seq = host.next_seq()
    host.send_raw(b"\x00\xaa\x01\x02\xaa" + command_packet(g.GetAngles(), seq=seq).encode())
    assert host.wait_reply(seq).message is not None
    assert emulator.stats.skipped_bytes >= 1


def test_reply_frames_sent_to_the_gimbal_are_ignored(emulator: Emulator, host: HostLink) -> None:
    host.send_raw(encode_packet(Packet(data=b"\x0e\x02\x00", seq=3, cmd_type=0x20)))
    with pytest.raises(HostTimeout):
        host.wait_reply(3, timeout=0.1)
    assert emulator.stats.replies_ignored == 1


def test_encrypted_packets_are_dropped(emulator: Emulator, host: HostLink) -> None:
    host.send_raw(encode_packet(Packet(data=b"\x0e\x02\x01", seq=4, enc=0x20)))
    with pytest.raises(HostTimeout):
        host.wait_reply(4, timeout=0.1)
    assert emulator.stats.encrypted_dropped == 1


def test_unknown_command_gets_parse_error(emulator: Emulator, host: HostLink) -> None:
    host.send_raw(encode_packet(Packet(data=b"\x0e\x7f\x01", seq=8)))
    d = host.wait_reply(8)
    assert d.packet.data == b"\x0e\x7f\x01"  # CmdSet, CmdID, return code 0x01
    assert emulator.stats.unknown_commands == 1


def test_wrong_payload_length_gets_parse_error(emulator: Emulator, host: HostLink) -> None:
    host.send_raw(encode_packet(Packet(data=b"\x0e\x00\x01\x02\x03", seq=10)))
    d = host.wait_reply(10)
    assert d.message is not None and d.message.return_code == ReturnCode.PARSE_ERROR


def test_malformed_joystick_is_not_answered(emulator: Emulator, host: HostLink) -> None:
    host.send_raw(encode_packet(Packet(data=b"\x0e\x0a\x01\x00", seq=11)))
    with pytest.raises(HostTimeout):
        host.wait_reply(11, timeout=0.1)
    assert emulator.stats.parse_errors == 1


def test_many_requests_keep_their_seq(emulator: Emulator, host: HostLink) -> None:
    seqs = [host.send(g.GetAngles()) for _ in range(20)]
    got = [host.wait_reply(s).packet.seq for s in seqs]
    assert got == seqs
    assert emulator.stats.replies_sent == 20


def test_stats_count_frames_and_packets(emulator: Emulator, host: HostLink) -> None:
    host.request(g.GetAngles())  # 19-byte command: 3 frames; 26-byte reply: 4 frames
    s = emulator.stats
    assert (s.frames_received, s.packets_received, s.replies_sent, s.frames_sent) == (3, 1, 1, 4)
    assert set(s.as_dict()) >= {"bad_crc", "replies_sent", "packets_received"}
