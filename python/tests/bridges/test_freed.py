"""FreeD end to end: the sender's datagrams decoded here by a decoder written from the
FreeD D1 description (not djir's), compared with the emulator's attitude, rate, checksum."""

from __future__ import annotations

import asyncio
import itertools
import statistics
from collections.abc import AsyncIterator
from dataclasses import dataclass

import pytest

from djir.bridges.freed import FreedConfig, FreedSender
from djir.core import GimbalCore
from djir.emulator import Emulator
from djir.errors import FieldRangeError

from .conftest import UdpSink, wait_for


@dataclass
class D1:
    camera: int
    pan: float
    tilt: float
    roll: float
    x: int
    y: int
    z: int
    zoom: int
    focus: int


def decode(p: bytes) -> D1:
    """29 bytes: D1, camera, pan/tilt/roll (signed 24-bit big-endian, 1/32768 degree),
    X/Y/Z (signed 24-bit, 1/64 mm), zoom/focus (24-bit), 2 spare, checksum such that
    0x40 minus the sum of the first 28 bytes, modulo 256, is the last byte."""
    assert len(p) == 29, len(p)
    assert p[0] == 0xD1
    assert (0x40 - sum(p[:28])) % 256 == p[28], "checksum"

    def s24(i: int) -> int:
        v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2]
        return v - (1 << 24) if v & 0x800000 else v

    def u24(i: int) -> int:
        return (p[i] << 16) | (p[i + 1] << 8) | p[i + 2]

    return D1(p[1], s24(2) / 32768, s24(5) / 32768, s24(8) / 32768, s24(11), s24(14), s24(17), u24(20), u24(23))


@pytest.fixture
async def sender(core: GimbalCore, udp_sink: UdpSink) -> AsyncIterator[FreedSender]:
    async with FreedSender(core, FreedConfig(port=udp_sink.port, camera_id=7, rate_hz=50.0)) as s:
        yield s


async def test_attitude_within_one_lsb_rate_and_checksum(
    sender: FreedSender, core: GimbalCore, udp_sink: UdpSink, realtime_emulator: Emulator
) -> None:
    emu = realtime_emulator
    s = core.attach("test", "test")
    await s.move(yaw=-123.4, pitch=21.7, roll=-12.9, time=0.5)
    await s.focus(3000)
    await wait_for(lambda: emu.state.motion == "idle" and abs(emu.state.attitude.yaw + 123.4) < 0.01, 3.0)
    await asyncio.sleep(0.2)  # the core's next polls
    udp_sink.packets.clear()
    await asyncio.sleep(1.0)
    pkts = list(udp_sink.packets)
    assert 45 <= len(pkts) <= 52, len(pkts)  # 50 Hz
    times = [t for t, _, _ in pkts]
    periods = [b - a for a, b in itertools.pairwise(times)]
    assert statistics.median(periods) == pytest.approx(0.020, abs=0.002)
    att = emu.state.attitude
    lsb = 1 / 32768
    for _, data, _ in pkts:
        d = decode(data)
        assert d.camera == 7
        assert abs(d.pan - att.yaw) <= lsb
        assert abs(d.tilt - att.pitch) <= lsb
        assert abs(d.roll - att.roll) <= lsb
        assert (d.x, d.y, d.z, d.zoom) == (0, 0, 0, 0)
        assert d.focus == 3000
    await s.close()


async def test_follows_motion(sender: FreedSender, core: GimbalCore, udp_sink: UdpSink) -> None:
    s = core.attach("test", "test")
    await s.speed(yaw=40.0)
    udp_sink.packets.clear()
    await asyncio.sleep(0.2)
    pans = [decode(d).pan for _, d, _ in udp_sink.packets]
    await s.stop()
    assert len(pans) >= 5
    assert pans[-1] > pans[0] + 2.0  # ~40 deg/s for 0.2 s, as the pan field


def test_config_is_checked() -> None:
    with pytest.raises(FieldRangeError, match="rate_hz"):
        FreedConfig(rate_hz=100.0)
    with pytest.raises(FieldRangeError, match="camera_id"):
        FreedConfig(camera_id=300)
    with pytest.raises(FieldRangeError, match="port"):
        FreedConfig(port=0)


async def test_inverted_axes(core: GimbalCore, udp_sink: UdpSink) -> None:
    s = core.attach("t", "test")
    await s.move(yaw=20.0, pitch=10.0, time=0.2)
    await asyncio.sleep(0.5)
    cfg = FreedConfig(port=udp_sink.port, invert_pan=True, invert_tilt=True)
    async with FreedSender(core, cfg):
        d = decode(await udp_sink.next())
    assert d.pan == pytest.approx(-20.0, abs=1e-4) and d.tilt == pytest.approx(-10.0, abs=1e-4)
    await s.close()
