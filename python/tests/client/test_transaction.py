"""The transaction layer and transport against a scripted peer on python-can's virtual bus:
SEQ allocation, matching, both layouts, timeouts, late/duplicate/mismatched replies,
retries, refusals, one sender at a time, adapter failure."""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Iterator

import can
import pytest
from peer import ScriptedPeer

from djir import (
    ClientClosedError,
    CommandTimeoutError,
    FieldRangeError,
    Gimbal,
    GimbalRejectedError,
    RetryPolicy,
    TransportError,
)
from djir.protocol import (
    AngleLimitsReply,
    FrameReceiver,
    GetAngles,
    Packet,
    ReplyLayout,
    StatusReply,
    command_packet,
    encode_packet,
)
from djir.protocol.commands import Command, GetAngleLimits, ReturnCode, SetPush
from djir.transaction import SEQ_FIRST, SEQ_LAST, SeqAllocator
from djir.transport import CanTransport

FAST = 0.05  # seconds: reply timeout in fault tests


@pytest.fixture(params=[ReplyLayout.LATEST, ReplyLayout.LEGACY], ids=["latest", "legacy"])
def peer(request: pytest.FixtureRequest, channel: str) -> Iterator[ScriptedPeer]:
    with ScriptedPeer(channel, request.param) as p:
        yield p


def client(peer: ScriptedPeer, **kw: object) -> Gimbal:
    """A client on its own bus instance of the peer's virtual channel (djir owns the bus)."""
    return Gimbal(can.Bus(interface="virtual", channel=peer.channel), owns_bus=True, **kw)  # type: ignore[arg-type]


def _chan(peer: ScriptedPeer) -> str:
    return peer.channel


# -- SEQ -----------------------------------------------------------------------------------


def test_seq_wraps_around_and_skips_in_use() -> None:
    alloc = SeqAllocator(start=SEQ_LAST - 1)
    busy = {SEQ_FIRST}
    got = [alloc.allocate(busy.__contains__) for _ in range(4)]
    assert got == [SEQ_LAST - 1, SEQ_LAST, SEQ_FIRST + 1, SEQ_FIRST + 2]


# -- connecting ----------------------------------------------------------------------------


async def test_connect_records_version_and_layout(peer: ScriptedPeer) -> None:
    async with Gimbal.connect("virtual", _chan(peer), bitrate=None) as g:
        assert str(g.version) == "01.02.03.04"
        assert g.reply_layout is peer.layout
        assert g.interface == "virtual" and g.channel == _chan(peer)
    assert g.closed


async def test_connect_without_gimbal_names_adapter(channel: str) -> None:
    t0 = time.monotonic()
    with pytest.raises(TransportError) as ei:
        await Gimbal.connect("virtual", channel, bitrate=None, timeout=FAST)
    assert ei.value.interface == "virtual" and ei.value.channel == channel
    assert "no gimbal answered" in str(ei.value)
    assert time.monotonic() - t0 < 1.0  # 3 attempts of 50 ms, not a hang


@pytest.mark.parametrize(
    ("interface", "channel"),
    [("slcan", "/dev/djir-no-such-adapter"), ("no_such_interface", "can0"), ("socketcan", "djirnope0")],
)
async def test_missing_adapter_is_a_transport_error(interface: str, channel: str) -> None:
    with pytest.raises(TransportError) as ei:
        await Gimbal.connect(interface, channel)
    assert ei.value.interface == interface and ei.value.channel == channel
    assert interface in str(ei.value) and channel in str(ei.value)


# -- matching --------------------------------------------------------------------------------


async def test_many_in_flight_replies_in_reverse_order(peer: ScriptedPeer) -> None:
    held: list[Packet] = []
    n = 12

    def respond(cmd: Command, pkt: Packet) -> list[Packet]:
        if cmd.NAME == "module_version":
            return [peer.reply_for(cmd, pkt)]
        held.append(peer.reply_for(cmd, pkt))
        return list(reversed(held)) if len(held) == n else []

    peer.respond = respond
    async with client(peer) as g:
        calls = [g.get_attitude, g.get_joint_angles, g.get_limits, g.get_stiffness] * (n // 4)
        results = await asyncio.gather(*(c() for c in calls))
        for call, res in zip(calls, results, strict=True):
            assert (
                type(res).__name__
                == {
                    "get_attitude": "Angles",
                    "get_joint_angles": "Angles",
                    "get_limits": "AngleLimits",
                    "get_stiffness": "Stiffness",
                }[call.__name__]
            )
        assert results[2].yaw_max == 170 and results[3].yaw == 50
        st = g.transaction_stats
        assert st.replies == n + 1 and st.timeouts == 0 and st.retries == 0


async def test_late_reply_is_counted_and_never_delivered(peer: ScriptedPeer) -> None:
    held: list[Packet] = []

    def respond(cmd: Command, pkt: Packet) -> list[Packet]:
        if cmd.NAME == "get_angle_limits" and not held:
            held.append(peer.reply_for(cmd, pkt))  # answer the first one too late
            return []
        out = [*held, peer.reply_for(cmd, pkt)] if cmd.NAME == "get_angles" else [peer.reply_for(cmd, pkt)]
        held.clear()
        return out

    peer.respond = respond
    async with client(peer, timeout=FAST, read_retry=RetryPolicy.none()) as g:
        with pytest.raises(CommandTimeoutError) as ei:
            await g.get_limits()
        assert ei.value.command == "get_angle_limits" and ei.value.timeout == FAST
        assert "get_angle_limits" in str(ei.value) and "50 ms" in str(ei.value)
        # The late limits reply goes out just before the angles reply: only the latter counts.
        g.timeout = 2.0  # no more timeouts wanted, however loaded the machine
        angles = await g.get_attitude()
        assert angles.yaw == 10.5
        await asyncio.sleep(0.02)
        assert g.transaction_stats.late_replies == 1


async def test_duplicate_reply_is_dropped(peer: ScriptedPeer) -> None:
    peer.respond = lambda cmd, pkt: [peer.reply_for(cmd, pkt)] * 2
    async with client(peer) as g:
        a = await g.get_attitude()
        b = await g.get_limits()
        await asyncio.sleep(0.02)
        assert a.pitch == 3.3 and b.pitch_max == 100
        assert g.transaction_stats.duplicate_replies == 3  # version, angles, limits


async def test_reply_for_other_command_on_same_seq_is_not_delivered(channel: str) -> None:
    with ScriptedPeer(channel, ReplyLayout.LATEST) as peer:

        def respond(cmd: Command, pkt: Packet) -> list[Packet]:
            if isinstance(cmd, GetAngles):  # right SEQ, wrong CmdSet/CmdID
                return [peer.reply_for(GetAngleLimits(), pkt, AngleLimitsReply())]
            return [peer.reply_for(cmd, pkt)]

        peer.respond = respond
        async with client(peer, timeout=FAST, read_retry=RetryPolicy.none()) as g:
            with pytest.raises(CommandTimeoutError):
                await g.get_attitude()
            assert g.transaction_stats.mismatched_replies == 1


async def test_unsolicited_reply_is_counted(peer: ScriptedPeer) -> None:
    async with client(peer) as g:
        peer.send_packet(peer.reply_for(SetPush(), Packet(b"\x00", seq=0x7777), StatusReply()))
        await asyncio.sleep(0.02)
        await g.get_attitude()
        assert g.transaction_stats.unmatched_replies == 1


# -- retries and refusals ------------------------------------------------------------------------


async def test_reads_retry_on_timeout_writes_do_not(peer: ScriptedPeer) -> None:
    seen: dict[str, int] = {}

    def respond(cmd: Command, pkt: Packet) -> list[Packet]:
        seen[cmd.NAME] = seen.get(cmd.NAME, 0) + 1
        if cmd.NAME in ("get_angles", "set_push") and seen[cmd.NAME] == 1:
            return []  # drop the first reply
        return [peer.reply_for(cmd, pkt)]

    peer.respond = respond
    async with client(peer, timeout=FAST) as g:
        assert (await g.get_attitude()).roll == -2.0
        assert seen["get_angles"] == 2 and g.transaction_stats.retries == 1
        with pytest.raises(CommandTimeoutError) as ei:
            await g.set_push(True)
        assert ei.value.attempts == 1 and seen["set_push"] == 1


async def test_write_retries_when_asked(peer: ScriptedPeer) -> None:
    seen: list[str] = []

    def respond(cmd: Command, pkt: Packet) -> list[Packet]:
        seen.append(cmd.NAME)
        return [] if seen.count("set_push") == 1 and cmd.NAME == "set_push" else [peer.reply_for(cmd, pkt)]

    peer.respond = respond
    async with client(peer, timeout=FAST, write_retry=RetryPolicy(attempts=2)) as g:
        await g.set_push(True)
        assert seen.count("set_push") == 2


async def test_refusal_names_return_code_and_meaning(peer: ScriptedPeer) -> None:
    def respond(cmd: Command, pkt: Packet) -> list[Packet]:
        if cmd.NAME == "recenter_selfie_follow":
            return [peer.reply_for(cmd, pkt, StatusReply(ReturnCode.EXECUTION_FAILED))]
        return [peer.reply_for(cmd, pkt)]

    peer.respond = respond
    async with client(peer) as g:
        with pytest.raises(GimbalRejectedError) as ei:
            await g.recenter()
        assert ei.value.return_code == 0x02 and ei.value.command == "recenter_selfie_follow"
        assert "could not execute" in ei.value.meaning and "0x02" in str(ei.value)


async def test_invalid_argument_sends_nothing(peer: ScriptedPeer) -> None:
    async with client(peer) as g:
        before = len(peer.received)
        with pytest.raises(FieldRangeError) as ei:
            await g.move_to(yaw=10, pitch=500)
        assert ei.value.field == "pitch"
        with pytest.raises(FieldRangeError):
            await g.move_to()
        with pytest.raises(ValueError):
            g.joystick(yaw=1.5)
        await asyncio.sleep(0.02)
        assert len(peer.received) == before


async def test_cancelled_request_leaves_nothing_pending(peer: ScriptedPeer) -> None:
    peer.respond = lambda cmd, pkt: [peer.reply_for(cmd, pkt)] if cmd.NAME == "module_version" else []
    async with client(peer, timeout=5.0) as g:
        task = asyncio.ensure_future(g.get_attitude())
        await asyncio.sleep(0.02)
        task.cancel()
        with pytest.raises(asyncio.CancelledError):
            await task
        assert g._transactions.in_flight == 0 and g.transaction_stats.cancelled == 1


# -- the bus ---------------------------------------------------------------------------------------


async def test_foreign_traffic_is_filtered_and_requests_still_work(peer: ScriptedPeer) -> None:
    stop = threading.Event()

    def flood() -> None:
        bus = can.Bus(interface="virtual", channel=_chan(peer))
        try:
            while not stop.is_set():
                for can_id in (0x426, 0x530, 0x222 | 0x1000):
                    bus.send(can.Message(arbitration_id=can_id, data=b"\xaa" * 8, is_extended_id=can_id > 0x7FF))
                time.sleep(0.0002)
        finally:
            bus.shutdown()

    t = threading.Thread(target=flood)
    t.start()
    try:
        async with client(peer) as g:
            for _ in range(20):
                assert (await g.get_attitude()).yaw == 10.5
            assert g.stats["transport"]["stream_errors"] == 0
    finally:
        stop.set()
        t.join()


def test_frames_of_two_packets_never_interleave(channel: str) -> None:
    """Many threads send long packets through one transport at once; the receiver must see
    each packet whole (an interleaved frame would break a CRC)."""
    listen = can.Bus(interface="virtual", channel=channel)
    tx = CanTransport(can.Bus(interface="virtual", channel=channel), owns_bus=True, set_filters=False)
    raw = [command_packet(GetAngles(), seq=i, cmd_type=0x03).encode() for i in range(8)]
    long_raw = [encode_packet(Packet(data=bytes([0x0E, 0x0C]) + bytes(range(60)), seq=100 + i)) for i in range(8)]
    try:

        def worker(k: int) -> None:
            for _ in range(25):
                tx.send_packet(raw[k])
                tx.send_packet(long_raw[k])

        threads = [threading.Thread(target=worker, args=(k,)) for k in range(8)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        rx = FrameReceiver(0x223)
        packets = 0
        while (msg := listen.recv(timeout=0.05)) is not None:
            for item in rx.feed_frame(msg.arbitration_id, msg.data):
                assert isinstance(item, Packet), item
                packets += 1
        assert packets == 8 * 25 * 2
    finally:
        tx.close()
        listen.shutdown()


async def test_adapter_vanishing_mid_session_fails_fast(peer: ScriptedPeer) -> None:
    peer.respond = lambda cmd, pkt: [peer.reply_for(cmd, pkt)] if cmd.NAME == "module_version" else []
    g = client(peer, timeout=5.0)
    await g.start()
    try:
        pending = asyncio.ensure_future(g.get_attitude())
        await asyncio.sleep(0.02)
        g._transport.bus.shutdown()  # the USB adapter is pulled
        t0 = time.monotonic()
        with pytest.raises(TransportError) as ei:
            await pending
        assert time.monotonic() - t0 < 1.0
        assert ei.value.interface == "virtual"
        with pytest.raises(TransportError):
            await g.get_limits()
        with pytest.raises(TransportError):
            g.speed_stream()
    finally:
        await g.close()
    with pytest.raises(TransportError):
        await g.get_attitude()


async def test_closed_client_refuses_calls(peer: ScriptedPeer) -> None:
    g = client(peer)
    async with g:
        pass
    with pytest.raises(ClientClosedError):
        await g.get_attitude()
    await g.close()  # idempotent


async def test_seq_wraps_around_end_to_end(channel: str) -> None:
    with ScriptedPeer(channel) as peer:
        async with client(peer) as g:
            g._transactions._seq = SeqAllocator(start=SEQ_LAST - 2)
            for _ in range(6):
                assert (await g.get_attitude()).yaw == 10.5
        seqs = [pkt.seq for cmd, pkt in peer.received if cmd.NAME == "get_angles"]
        assert seqs == [SEQ_LAST - 2, SEQ_LAST - 1, SEQ_LAST, SEQ_FIRST, SEQ_FIRST + 1, SEQ_FIRST + 2]


async def test_calls_from_another_thread_are_refused(peer: ScriptedPeer) -> None:
    async with client(peer) as g:
        errors: list[BaseException] = []

        def other_thread() -> None:
            try:
                g.joystick(yaw=0.1)
            except RuntimeError as exc:
                errors.append(exc)

        t = threading.Thread(target=other_thread)
        t.start()
        t.join()
        assert errors and "event loop the client was started on" in str(errors[0])


async def test_foreign_frames_reaching_the_reader_are_counted(channel: str) -> None:
    """With the bus filter off (a bus shared with other software), other IDs, extended and
    remote frames reach the reader and are ignored."""
    with ScriptedPeer(channel) as peer:
        g = Gimbal(can.Bus(interface="virtual", channel=channel), owns_bus=True, set_filters=False)
        async with g:
            for msg in (
                can.Message(arbitration_id=0x426, data=b"\xaa" * 8, is_extended_id=False),
                can.Message(arbitration_id=0x222, data=b"\xaa" * 8, is_extended_id=True),
                can.Message(arbitration_id=0x222, is_remote_frame=True, is_extended_id=False, dlc=8),
                can.Message(arbitration_id=0x222, is_error_frame=True, is_extended_id=False),
                can.Message(arbitration_id=0x222, is_fd=True, data=b"\xaa" * 12, is_extended_id=False),
            ):
                peer.bus.send(msg)
            assert (await g.get_attitude()).yaw == 10.5
            await asyncio.sleep(0.02)
            assert g.stats["transport"]["foreign_frames"] == 5
            assert g.stats["transport"]["stream_errors"] == 0


async def test_one_session_per_bus_object(peer: ScriptedPeer) -> None:
    bus = can.Bus(interface="virtual", channel=peer.channel)
    try:
        async with Gimbal(bus) as g:
            with pytest.raises(TransportError, match="already carries a djir session"):
                Gimbal(bus)
            assert (await g.get_attitude()).yaw == 10.5
        async with Gimbal(bus) as g2:  # free again once the first one closed
            assert (await g2.get_attitude()).yaw == 10.5
    finally:
        bus.shutdown()
