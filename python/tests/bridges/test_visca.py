"""VISCA over IP end to end: a third-party client (the ``visca-over-ip`` package, used as a
controller would) and hand-built packets against the bridge, the core and the emulator."""

from __future__ import annotations

import asyncio
import logging
import socket
import time
from collections.abc import AsyncIterator, Iterator
from typing import Any

import pytest
import visca_over_ip.camera
from visca_over_ip import Camera
from visca_over_ip.exceptions import ViscaException

from djir.bridges import visca_protocol as vp
from djir.bridges.visca import ViscaBridge, ViscaConfig
from djir.core import GimbalCore
from djir.emulator import Emulator

from .conftest import UdpSink, wait_for


class _LoopbackSocket(socket.socket):
    def bind(self, address: Any) -> None:
        super().bind(("127.0.0.1", 0))


class _SocketModule:
    """visca-over-ip binds its command socket to ('', 0) and its inquiry socket to ('', the
    camera's port) on every interface. Here the camera's port belongs to the bridge under
    test on the same host and the machine may bind loopback only, so both binds go to
    ephemeral 127.0.0.1 ports (a Sony head replies to the sender's port either way).
    Everything else (framing, sequence numbers, retries, reply parsing) is the package's."""

    socket = _LoopbackSocket

    def __getattr__(self, name: str) -> Any:
        return getattr(socket, name)


@pytest.fixture
def loopback_visca(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.setattr(visca_over_ip.camera, "socket", _SocketModule())
    yield


@pytest.fixture
async def bridge(core: GimbalCore) -> AsyncIterator[ViscaBridge]:
    async with ViscaBridge(core, ViscaConfig(port=0, drive_timeout_s=0.5)) as b:
        yield b


async def call(fn: Any, *args: Any, **kwargs: Any) -> Any:
    return await asyncio.to_thread(fn, *args, **kwargs)


async def test_third_party_client_drives_positions_inquires_and_recalls(
    bridge: ViscaBridge, core: GimbalCore, realtime_emulator: Emulator, loopback_visca: None
) -> None:
    emu = realtime_emulator
    cam: Camera = await call(Camera, "127.0.0.1", bridge.address[1])
    try:
        # drive: visca-over-ip sends a negative pan speed as direction 01 (Sony: left)
        await call(cam.pantilt, -24, 0)
        await wait_for(lambda: emu.state.speed_control, what="speed control taken")
        assert emu.state.velocity.yaw == pytest.approx(-120.0)
        assert core.owner is not None and core.owner.kind == "visca"
        await call(cam.pantilt, 0, 0)  # 03 03: stop
        await wait_for(lambda: not emu.state.speed_control, what="released after stop")
        assert emu.state.velocity.yaw == 0.0

        # absolute position: VISCA units are 0.1 degree
        await call(cam.pantilt, 24, 24, pan_position=300, tilt_position=-100)
        await wait_for(lambda: emu.state.motion == "idle" and abs(emu.state.attitude.yaw - 30.0) < 0.05, 5.0)
        assert emu.state.attitude.pitch == pytest.approx(-10.0, abs=0.05)
        await wait_for(lambda: (a := core.snapshot().attitude) is not None and abs(a.yaw - 30.0) < 0.05)
        assert await call(cam.get_pantilt_position) == (300, -100)

        # memory set -> home -> memory recall (presets of the core, named by number)
        await call(cam.save_preset, 3)
        assert "3" in core.presets()
        await call(cam.pantilt_home)
        await wait_for(lambda: emu.state.motion == "idle" and abs(emu.state.attitude.yaw) < 0.05, 5.0)
        await call(cam.recall_preset, 3)
        await wait_for(lambda: abs(emu.state.attitude.yaw - 30.0) < 0.05, 5.0)

        # relative position: +5 degrees pan
        await call(cam.pantilt, 24, 24, pan_position=50, tilt_position=0, relative=True)
        await wait_for(lambda: abs(emu.state.attitude.yaw - 35.0) < 0.05, 5.0)

        # not executable: unknown preset, zoom (the motor is a focus motor by default)
        with pytest.raises(ViscaException) as info:
            await call(cam.recall_preset, 9)
        assert info.value.status_code == 0x41
        with pytest.raises(ViscaException) as info:
            await call(cam.zoom, 3)
        assert info.value.status_code == 0x41

        # focus drive (far = towards 4095), then stop; focus direct via a raw command
        before = emu.state.focus.position
        await call(cam.manual_focus, -7)  # visca-over-ip: negative = far (04 08 27)
        await wait_for(lambda: emu.state.focus.position > before + 200, what="focus moved far")
        await call(cam.manual_focus, 0)
        await asyncio.sleep(0.1)
        stopped = emu.state.focus.position
        await asyncio.sleep(0.2)
        assert emu.state.focus.position == stopped
        await call(cam._send_command, "04 48 00 04 00 00")  # focus direct 0x0400
        await wait_for(lambda: emu.state.focus.position == 0x400, what="focus direct")
        # a syntax error from a command djir does not implement
        with pytest.raises(ViscaException) as info:
            await call(cam.set_focus_mode, "auto")
        assert info.value.status_code == 0x02
    finally:
        await call(cam.close_connection)
    # visca-over-ip retries a refused command 5 times; each refusal is counted
    assert bridge.stats["faults"] == {"not_executable:FieldRangeError": 5, "lens_zoom": 5, "unsupported": 5}


def packet(ptype: int, seq: int, payload_hex: str) -> bytes:
    return vp.encode_packet(ptype, seq, bytes.fromhex(payload_hex))


async def test_drive_without_refresh_stops_by_itself(
    bridge: ViscaBridge, realtime_emulator: Emulator, udp_sink: UdpSink
) -> None:
    emu = realtime_emulator
    addr = bridge.address
    udp_sink.send(packet(0x0100, 1, "81 01 06 01 0c 0c 02 01 ff"), addr)  # right + up, once
    assert await udp_sink.next() == packet(0x0111, 1, "90 41 ff")
    assert await udp_sink.next() == packet(0x0111, 1, "90 51 ff")
    t0 = time.monotonic()
    await wait_for(lambda: emu.state.speed_control)
    v = vp.speed_byte_to_dps(12, 120.0)
    assert emu.state.velocity.yaw == pytest.approx(v) and emu.state.velocity.pitch == pytest.approx(v)
    # held past the core's own 0.25 s deadman: the bridge refreshes it (drive_timeout_s 0.5)
    await asyncio.sleep(0.35 - (time.monotonic() - t0))
    assert emu.state.speed_control and emu.state.velocity.yaw == pytest.approx(v)
    await wait_for(lambda: not emu.state.speed_control, 1.0, "drive expired")
    took = time.monotonic() - t0
    assert 0.45 <= took < 0.5 + 0.3
    assert emu.state.velocity.yaw == 0.0
    assert bridge.stats["drive_expiries"] == 1

    # a refreshed drive keeps going past drive_timeout_s
    t0 = time.monotonic()
    seq = 2
    while time.monotonic() - t0 < 0.8:
        udp_sink.send(packet(0x0100, seq, "81 01 06 01 05 05 01 03 ff"), addr)
        seq += 1
        await asyncio.sleep(0.1)
        assert emu.state.speed_control
    udp_sink.send(packet(0x0100, seq, "81 01 06 01 05 05 03 03 ff"), addr)
    await wait_for(lambda: not emu.state.speed_control, 0.5, "stopped by 03 03")
    assert bridge.stats["drive_expiries"] == 1


@pytest.mark.parametrize(
    ("data", "reply"),
    [
        (bytes.fromhex("01 00 00 05 00 00"), None),  # short header: nothing to answer
        (b"", None),
        (bytes.fromhex("01 00 00 09 00 00 00 05 81 01 06 04 ff"), packet(0x0111, 5, "90 60 01 ff")),  # length
        (bytes.fromhex("01 00 00 00 00 00 00 06"), packet(0x0111, 6, "90 60 01 ff")),  # zero length
        (packet(0x0300, 7, "81 01 06 04 ff"), packet(0x0201, 7, "0f 02")),  # unknown payload type
        (packet(0x0200, 8, "05"), packet(0x0201, 8, "0f 02")),  # unknown control payload
        (packet(0x0100, 9, "de ad be ef"), packet(0x0111, 9, "90 60 02 ff")),  # garbage payload
        (packet(0x0100, 10, "81 01 06 01 00 05 01 03 ff"), packet(0x0111, 10, "90 60 02 ff")),  # speed 0
        (packet(0x0120, 12, "81 01 04 00 02 ff"), packet(0x0111, 12, "90 60 02 ff")),  # device setting
        (packet(0x0111, 13, "90 41 ff"), None),  # a reply sent to us: never answered
    ],
)
async def test_malformed_input_gets_the_documented_reply_or_is_counted(
    bridge: ViscaBridge, udp_sink: UdpSink, data: bytes, reply: bytes | None, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING, "djir.bridges.visca")
    raw = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # asyncio will not send b""
    raw.bind(("127.0.0.1", 0))
    for _ in range(3):
        if data:
            udp_sink.send(data, bridge.address)
        else:
            raw.sendto(data, bridge.address)
        if reply is not None:
            assert await udp_sink.next() == reply
    # still serving: an inquiry is answered
    udp_sink.send(packet(0x0110, 99, "81 09 04 00 ff"), bridge.address)
    assert await udp_sink.next() == packet(0x0111, 99, "90 50 02 ff")
    raw.close()
    faults = bridge.stats["faults"]
    assert sum(faults.values()) == 3, faults
    assert len(caplog.records) == 1  # logged once per kind, counted every time


async def test_sequence_reset_and_if_clear(bridge: ViscaBridge, udp_sink: UdpSink) -> None:
    udp_sink.send(packet(0x0200, 1, "01"), bridge.address)
    assert await udp_sink.next() == packet(0x0201, 1, "01")
    udp_sink.send(packet(0x0100, 1, "81 01 00 01 ff"), bridge.address)
    assert await udp_sink.next() == packet(0x0111, 1, "90 50 ff")  # IF_Clear: completion only
    udp_sink.send(packet(0x0100, 2, "81 21 ff"), bridge.address)  # cancel, nothing running
    assert await udp_sink.next() == packet(0x0111, 2, "90 61 05 ff")
    udp_sink.send(packet(0x0100, 7, "81 01 06 04 ff"), bridge.address)  # a gap in the numbers
    assert await udp_sink.next() == packet(0x0111, 7, "90 41 ff")
    assert bridge.stats["sequence_gaps"] == 1


async def test_cancel_of_a_move_in_progress(
    bridge: ViscaBridge, realtime_emulator: Emulator, udp_sink: UdpSink
) -> None:
    # pan to 90 degrees at speed byte 1 (0.5 deg/s): would take the longest move (25.5 s)
    udp_sink.send(packet(0x0100, 1, "81 01 06 02 01 01 00 03 08 04 00 00 00 00 ff"), bridge.address)
    assert await udp_sink.next() == packet(0x0111, 1, "90 41 ff")
    await wait_for(lambda: realtime_emulator.state.motion == "position")
    udp_sink.send(packet(0x0100, 2, "81 21 ff"), bridge.address)
    assert await udp_sink.next() == packet(0x0111, 2, "90 61 04 ff")
    await asyncio.sleep(0.2)
    assert not udp_sink.packets  # no completion for the cancelled move


async def test_closing_the_bridge_releases_a_held_drive(core: GimbalCore, realtime_emulator: Emulator) -> None:
    emu = realtime_emulator
    b = await ViscaBridge(core, ViscaConfig(port=0)).start()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        s.sendto(packet(0x0100, 1, "81 01 06 01 10 10 01 03 ff"), b.address)
        await wait_for(lambda: emu.state.speed_control)
        t0 = time.monotonic()
        await b.close()
        await wait_for(lambda: not emu.state.speed_control, 0.5)
        assert time.monotonic() - t0 < 0.15
        assert core.owner is None or core.owner.closed


async def test_another_surface_takes_over_and_the_drive_does_not_fight(
    bridge: ViscaBridge, core: GimbalCore, realtime_emulator: Emulator, udp_sink: UdpSink
) -> None:
    emu = realtime_emulator
    udp_sink.send(packet(0x0100, 1, "81 01 06 01 10 10 01 03 ff"), bridge.address)
    await wait_for(lambda: emu.state.speed_control and emu.state.velocity.yaw < 0)
    other = core.attach("web", "http")
    await other.speed(yaw=5.0)
    for _ in range(6):  # the VISCA drive (still within drive_timeout_s) must not take it back
        await asyncio.sleep(0.05)
        await other.speed(yaw=5.0)
        assert emu.state.velocity.yaw == pytest.approx(5.0)
    assert core.owner is other
    await other.close()


async def test_invert_pan_and_tilt(core: GimbalCore, realtime_emulator: Emulator, udp_sink: UdpSink) -> None:
    emu = realtime_emulator
    async with ViscaBridge(core, ViscaConfig(port=0, invert_pan=True, invert_tilt=True)) as b:
        udp_sink.send(packet(0x0100, 1, "81 01 06 01 08 08 02 01 ff"), b.address)  # right + up
        await wait_for(lambda: emu.state.speed_control and emu.state.velocity.yaw != 0)
        assert emu.state.velocity.yaw < 0 and emu.state.velocity.pitch < 0
        udp_sink.send(packet(0x0100, 2, "81 01 06 01 08 08 03 03 ff"), b.address)
        await wait_for(lambda: not emu.state.speed_control)
        # absolute pan +10 deg with invert -> yaw -10; the inquiry reports +10 back
        udp_sink.send(packet(0x0100, 3, "81 01 06 02 18 18 00 00 06 04 00 00 00 00 ff"), b.address)
        await wait_for(lambda: abs(emu.state.attitude.yaw + 10.0) < 0.05 and emu.state.motion == "idle", 3.0)
        await wait_for(lambda: (a := core.snapshot().attitude) is not None and abs(a.yaw + 10.0) < 0.05)
        udp_sink.packets.clear()
        udp_sink.send(packet(0x0110, 4, "81 09 06 12 ff"), b.address)
        while True:
            reply = await udp_sink.next()
            if reply[4:8] == (4).to_bytes(4, "big"):
                break
        assert reply == packet(0x0111, 4, "90 50 00 00 06 04 00 00 00 00 ff")


async def test_a_flood_of_garbage_is_counted_and_the_server_keeps_answering(
    bridge: ViscaBridge, udp_sink: UdpSink
) -> None:
    def flood() -> None:  # from a thread, as another host would: the loop keeps reading
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(("127.0.0.1", 0))
            for i in range(3000):
                s.sendto(bytes((i * 7 + k) & 0xFF for k in range(i % 40)), bridge.address)
                if i % 100 == 99:
                    # bursts of 100 back to back; the pause lets the loop thread take the GIL,
                    # so how much the kernel drops depends less on the scheduler than on us
                    time.sleep(0.005)

    await asyncio.to_thread(flood)
    # a controller retries an unanswered inquiry (the flood may have filled the queue)
    t0 = time.monotonic()
    while True:
        udp_sink.packets.clear()
        udp_sink.send(packet(0x0110, 1, "81 09 04 00 ff"), bridge.address)
        await asyncio.sleep(0.2)
        if any(d == packet(0x0111, 1, "90 50 02 ff") for _, d, _ in udp_sink.packets):
            break
        assert time.monotonic() - t0 < 5.0, bridge.stats
    st = bridge.stats
    # every datagram the kernel delivered is either a counted fault, a counted overflow,
    # or (the few that happen to parse) answered; none is lost silently
    handled = sum(st["faults"].values()) + st["queue_overflow"] + st["commands"] + st["inquiries"]
    assert handled >= st["datagrams"] - 1 - 20, st  # allow the odd reply-type datagram
    assert st["datagrams"] > 300  # what the kernel did not drop before the loop read it
