"""OSC end to end: python-osc's UDP client against the bridge, the core and the emulator;
telemetry to a reply address; wrong messages ignored, counted and logged once."""

from __future__ import annotations

import asyncio
import logging
import time
from collections.abc import AsyncIterator

import pytest
from pythonosc.osc_message import OscMessage
from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.udp_client import SimpleUDPClient

from djir.bridges.osc import OscBridge, OscConfig
from djir.core import GimbalCore
from djir.emulator import Emulator

from .conftest import UdpSink, wait_for


@pytest.fixture
async def bridge(core: GimbalCore, udp_sink: UdpSink) -> AsyncIterator[OscBridge]:
    cfg = OscConfig(port=0, reply=("127.0.0.1", udp_sink.port), rate_hz=20.0)
    async with OscBridge(core, cfg) as b:
        yield b


@pytest.fixture
def client(bridge: OscBridge) -> SimpleUDPClient:
    return SimpleUDPClient("127.0.0.1", bridge.address[1])


def settled(emu: Emulator, yaw: float, pitch: float, roll: float) -> bool:
    a = emu.state.attitude
    return (
        emu.state.motion == "idle"
        and abs(a.yaw - yaw) < 0.05
        and abs(a.pitch - pitch) < 0.05
        and abs(a.roll - roll) < 0.05
    )


async def test_every_address(
    bridge: OscBridge, client: SimpleUDPClient, core: GimbalCore, realtime_emulator: Emulator
) -> None:
    emu = realtime_emulator
    client.send_message("/djir/move", [20.0, -10.0, 5.0, 0.5])
    await wait_for(lambda: settled(emu, 20.0, -10.0, 5.0), what="moved")
    assert core.owner is not None and core.owner.kind == "osc"
    client.send_message("/djir/move_by", [5, 0, 0, 0.3])  # ints are numbers too
    await wait_for(lambda: settled(emu, 25.0, -10.0, 5.0), what="moved by")
    await wait_for(lambda: (a := core.snapshot().attitude) is not None and abs(a.yaw - 25.0) < 0.05, what="polled")
    client.send_message("/djir/preset/save", "here")
    await wait_for(lambda: "here" in core.presets())
    client.send_message("/djir/recenter", [])
    await wait_for(lambda: settled(emu, 0.0, 0.0, 0.0), what="recentered")
    client.send_message("/djir/preset/goto", ["here", 0.5])
    await wait_for(lambda: settled(emu, 25.0, -10.0, 5.0), what="preset recalled")
    client.send_message("/djir/speed", [-15.0, 0.0, 0.0])
    await wait_for(lambda: emu.state.speed_control and emu.state.velocity.yaw == pytest.approx(-15.0))
    client.send_message("/djir/stop", [])
    await wait_for(lambda: not emu.state.speed_control, what="stopped")
    photos = emu.state.photos
    client.send_message("/djir/shutter", [])
    await wait_for(lambda: emu.state.photos == photos + 1, what="shutter")
    client.send_message("/djir/record", "start")
    await wait_for(lambda: emu.state.recording, what="recording")
    client.send_message("/djir/record", "stop")
    await wait_for(lambda: not emu.state.recording, what="not recording")
    client.send_message("/djir/focus", 1234)
    await wait_for(lambda: emu.state.focus.position == 1234, what="focus")
    await asyncio.sleep(0.05)
    assert bridge.stats["faults"] == {}
    assert bridge.stats["handled"] == 11  # one per message above; every address in ADDRESSES


async def test_speed_without_refresh_expires(
    bridge: OscBridge, client: SimpleUDPClient, realtime_emulator: Emulator
) -> None:
    emu = realtime_emulator
    client.send_message("/djir/speed", [0.0, 12.0, 0.0])
    await wait_for(lambda: emu.state.speed_control)
    t0 = time.monotonic()
    await wait_for(lambda: not emu.state.speed_control, 1.0, "deadman")
    assert time.monotonic() - t0 < 0.25 + 0.15
    assert emu.state.velocity.pitch == 0.0


async def test_wrong_messages_are_ignored_counted_and_logged_once(
    bridge: OscBridge, client: SimpleUDPClient, realtime_emulator: Emulator, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING, "djir.bridges.osc")
    bad: list[tuple[str, object]] = [
        ("/djir/move", [1.0, 2.0, 3.0]),  # count
        ("/djir/speed", ["fast", 0.0, 0.0]),  # type
        ("/djir/focus", 1.5),  # not an integer
        ("/djir/record", "pause"),  # not a choice
        ("/djir/nope", []),  # unknown address
        ("/djir/move", [500.0, 0.0, 0.0, 1.0]),  # well-formed, refused by the core (range)
    ]
    for _ in range(3):
        for address, args in bad:
            client.send_message(address, args)
    # garbage that is not OSC at all
    client._sock.sendto(b"\x00garbage", ("127.0.0.1", bridge.address[1]))
    client.send_message("/djir/focus", 100)  # still serving
    await wait_for(lambda: realtime_emulator.state.focus.position == 100)
    faults = bridge.stats["faults"]
    assert faults == {
        "bad_arguments:/djir/move": 3,
        "bad_arguments:/djir/speed": 3,
        "bad_arguments:/djir/focus": 3,
        "bad_arguments:/djir/record": 3,
        "unknown_address:/djir/nope": 3,
        "refused:/djir/move": 3,
        "unparsable": 1,
    }
    assert len(caplog.records) == 7  # once per address and kind
    assert not realtime_emulator.state.speed_control and realtime_emulator.state.motion == "idle"


async def test_telemetry_to_the_reply_address(
    bridge: OscBridge, client: SimpleUDPClient, udp_sink: UdpSink, realtime_emulator: Emulator
) -> None:
    client.send_message("/djir/move", [12.3, 4.5, -6.7, 0.3])
    await wait_for(lambda: settled(realtime_emulator, 12.3, 4.5, -6.7))
    await asyncio.sleep(0.2)
    udp_sink.packets.clear()
    await asyncio.sleep(1.0)
    msgs = [(t, OscMessage(d)) for t, d, _ in udp_sink.packets]
    att = [(t, m.params) for t, m in msgs if m.address == "/djir/attitude"]
    assert 14 <= len(att) <= 22  # 20 Hz
    yaw, roll, pitch = att[-1][1]
    assert (yaw, roll, pitch) == pytest.approx((12.3, -6.7, 4.5), abs=1e-4)  # float32
    owners = [m.params for _, m in msgs if m.address == "/djir/owner"]
    assert owners == []  # sent on change only (it was sent before the clear)


async def test_owner_and_connected_are_sent(core: GimbalCore, udp_sink: UdpSink) -> None:
    cfg = OscConfig(port=0, reply=("127.0.0.1", udp_sink.port), rate_hz=20.0)
    async with OscBridge(core, cfg) as b:
        c = SimpleUDPClient("127.0.0.1", b.address[1])
        c.send_message("/djir/recenter", [])
        seen: dict[str, list[list[object]]] = {}
        t0 = time.monotonic()
        while time.monotonic() - t0 < 1.5:
            m = OscMessage(await udp_sink.next())
            seen.setdefault(m.address, []).append(list(m.params))
            if any(str(p[0]).startswith("osc 127.0.0.1:") for p in seen.get("/djir/owner", [])):
                break
        assert seen["/djir/connected"][0] == [1]
        assert seen["/djir/owner"][0] == [""]  # nobody, at start
        assert str(seen["/djir/owner"][-1][0]).startswith("osc 127.0.0.1:")


async def test_bundles_and_closing_releases(core: GimbalCore, udp_sink: UdpSink, realtime_emulator: Emulator) -> None:
    from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder

    b = await OscBridge(core, OscConfig(port=0)).start()
    c = SimpleUDPClient("127.0.0.1", b.address[1])
    bb = OscBundleBuilder(IMMEDIATELY)
    m = OscMessageBuilder("/djir/speed")
    for v in (10.0, 0.0, 0.0):
        m.add_arg(v)
    bb.add_content(m.build())  # type: ignore[arg-type]
    c.send(bb.build())
    await wait_for(lambda: realtime_emulator.state.speed_control)
    t0 = time.monotonic()
    await b.close()
    await wait_for(lambda: not realtime_emulator.state.speed_control, 0.5)
    assert time.monotonic() - t0 < 0.15
