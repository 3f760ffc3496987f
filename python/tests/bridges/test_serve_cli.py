"""Each bridge end to end against ``djir serve --sim`` in a subprocess, through real UDP
sockets on 127.0.0.1: the third-party VISCA client, python-osc, and an independent FreeD
decoder; the drive and speed deadmans; malformed input; SIGTERM releases and exits 0."""

from __future__ import annotations

import asyncio
import json
import re
import signal
import subprocess
import sys
import threading
import time
import urllib.request
from collections.abc import AsyncIterator, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
from pythonosc.osc_message import OscMessage
from pythonosc.udp_client import SimpleUDPClient
from visca_over_ip import Camera

from djir.bridges import visca_protocol as vp

from .conftest import UdpSink, wait_for
from .test_freed import decode
from .test_visca import _SocketModule

pytest.importorskip("fastapi")  # djir serve always runs its HTTP surface


@dataclass
class Serve:
    proc: subprocess.Popen[str]
    url: str
    where: dict[str, tuple[str, int]] = field(default_factory=dict)
    err: list[str] = field(default_factory=list)

    def state(self) -> dict[str, Any]:
        with urllib.request.urlopen(self.url + "api/state", timeout=5) as r:
            data: dict[str, Any] = json.loads(r.read())
            return data

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise


def start_serve(*args: str) -> Serve:
    proc = subprocess.Popen(
        [sys.executable, "-m", "djir.cli.main", "serve", "--sim", "--http", "127.0.0.1:0", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None and proc.stderr is not None
    url = proc.stdout.readline().strip()
    if not url.startswith("http://"):
        proc.kill()
        _, err = proc.communicate(timeout=10)
        raise RuntimeError(f"djir serve did not start: {url!r}; stderr: {err}")
    s = Serve(proc, url)
    want = {a[2:] for a in args if a in ("--visca", "--osc", "--freed")}
    pat = re.compile(r"djir serve: (visca|osc|freed): .* udp ([0-9.]+):(\d+)")
    deadline = time.monotonic() + 20
    while want - set(s.where) and time.monotonic() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        s.err.append(line)
        m = pat.search(line)
        if m:
            s.where[m.group(1)] = (m.group(2), int(m.group(3)))
    stderr = proc.stderr

    def drain() -> None:
        for line in stderr:
            s.err.append(line)

    threading.Thread(target=drain, daemon=True).start()
    assert not want - set(s.where), s.err
    return s


@pytest.fixture
def serve_factory() -> Iterator[Any]:
    made: list[Serve] = []

    def make(*args: str) -> Serve:
        s = start_serve(*args)
        made.append(s)
        return s

    yield make
    for s in made:
        if s.proc.poll() is None:
            s.stop()


@pytest.fixture
async def sink2() -> AsyncIterator[UdpSink]:
    loop = asyncio.get_running_loop()
    transport, proto = await loop.create_datagram_endpoint(UdpSink, local_addr=("127.0.0.1", 0))
    try:
        yield proto
    finally:
        transport.close()


async def test_visca_against_djir_serve(
    serve_factory: Any, udp_sink: UdpSink, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import visca_over_ip.camera

    from djir.motion import PresetStore

    monkeypatch.setattr(visca_over_ip.camera, "socket", _SocketModule())
    presets = tmp_path / "presets.json"
    srv = serve_factory("--visca", "127.0.0.1:0", "--visca-drive-timeout", "0.4", "--presets", str(presets))
    host, port = srv.where["visca"]
    cam: Camera = await asyncio.to_thread(Camera, host, port)
    try:
        await asyncio.to_thread(cam.pantilt, 24, 24, pan_position=-250, tilt_position=150)
        await wait_for(lambda: (a := srv.state()["attitude"]) and abs(a["yaw"] + 25.0) < 0.05, 5.0, "moved")
        assert await asyncio.to_thread(cam.get_pantilt_position) == (-250, 150)
        assert srv.state()["owner"]["kind"] == "visca"

        # memory set/reset: the presets of the motion layer (the file `djir preset` uses)
        await asyncio.to_thread(cam.save_preset, 5)
        got = PresetStore(presets).get("5")
        assert (got.yaw, got.pitch) == pytest.approx((-25.0, 15.0), abs=0.05)
        await asyncio.to_thread(cam._send_command, "04 3F 00 05")  # memory reset
        assert "5" not in PresetStore(presets).list()

        # drive once, never refreshed: moves, then stops by itself after the drive timeout
        await asyncio.to_thread(cam.pantilt, 10, 0)  # right
        t0 = time.monotonic()
        await wait_for(lambda: srv.state()["mode"]["control"] == "speed", 2.0, "driving")
        await wait_for(lambda: srv.state()["mode"]["control"] == "idle", 2.0, "drive expired")
        took = time.monotonic() - t0
        assert 0.3 < took < 0.4 + 0.5
        yaw = srv.state()["attitude"]["yaw"]
        assert yaw > -25.0 + 1.0  # it moved right
        await asyncio.sleep(0.3)
        assert srv.state()["attitude"]["yaw"] == pytest.approx(yaw, abs=0.15)  # and stays stopped
    finally:
        await asyncio.to_thread(cam.close_connection)

    # malformed input over the same socket kind: documented replies, the server survives
    addr = (host, port)
    udp_sink.send(bytes.fromhex("01 00 00"), addr)  # short header: dropped
    udp_sink.send(bytes.fromhex("01 00 00 09 00 00 00 05 81 01 06 04 ff"), addr)
    assert await udp_sink.next() == vp.encode_packet(0x0111, 5, bytes.fromhex("90 60 01 ff"))
    udp_sink.send(vp.encode_packet(0x0777, 6, b"\x01"), addr)
    assert await udp_sink.next() == vp.encode_packet(0x0201, 6, bytes.fromhex("0f 02"))
    udp_sink.send(bytes(range(256))[:24], addr)  # garbage
    udp_sink.send(vp.encode_packet(0x0110, 7, bytes.fromhex("81 09 04 00 ff")), addr)
    replies = [await udp_sink.next(), await udp_sink.next()]
    assert replies[-1] == vp.encode_packet(0x0111, 7, bytes.fromhex("90 50 02 ff"))
    assert srv.proc.poll() is None
    assert srv.stop() == 0
    assert any("control released" in line for line in srv.err)


async def test_osc_against_djir_serve(serve_factory: Any, udp_sink: UdpSink) -> None:
    srv = serve_factory("--osc", "127.0.0.1:0", "--osc-reply", f"127.0.0.1:{udp_sink.port}", "--osc-rate", "20")
    host, port = srv.where["osc"]
    c = SimpleUDPClient(host, port)
    c.send_message("/djir/move", [15.0, 5.0, 0.0, 0.5])

    def attitude() -> list[float] | None:
        while udp_sink.packets:
            m = OscMessage(udp_sink.packets.pop(0)[1])
            if m.address == "/djir/attitude":
                attitude.last = list(m.params)  # type: ignore[attr-defined]
        return getattr(attitude, "last", None)

    await wait_for(lambda: (a := attitude()) is not None and abs(a[0] - 15.0) < 0.05, 5.0, "telemetry")
    assert attitude() == pytest.approx([15.0, 0.0, 5.0], abs=0.05)  # yaw roll pitch
    c.send_message("/djir/speed", [30.0, 0.0, 0.0])  # once: the deadman stops it
    await wait_for(lambda: srv.state()["mode"]["control"] == "speed", 2.0)
    t0 = time.monotonic()
    await wait_for(lambda: srv.state()["mode"]["control"] == "idle", 2.0, "deadman")
    assert time.monotonic() - t0 < 0.6
    c.send_message("/djir/move", ["x", 0, 0, 1])  # wrong type: ignored, still serving
    c.send_message("/djir/focus", 321)
    await wait_for(lambda: (srv.state().get("focus") or {}).get("position") == 321, 3.0, "focus")
    assert srv.stop() == 0
    assert sum("OSC: /djir/move: yaw must be" in line for line in srv.err) == 1


async def test_freed_against_djir_serve(serve_factory: Any, udp_sink: UdpSink) -> None:
    srv = serve_factory("--freed", f"127.0.0.1:{udp_sink.port}", "--freed-camera-id", "9", "--freed-rate", "50")
    req = urllib.request.Request(
        srv.url + "api/move",
        data=json.dumps({"yaw": 33.3, "pitch": -12.1, "roll": 2.2, "time": 0.5}).encode(),
        headers={"Content-Type": "application/json"},
        method="POST",
    )
    with urllib.request.urlopen(req, timeout=5) as r:
        assert r.status < 300
    await wait_for(lambda: (a := srv.state()["attitude"]) and abs(a["yaw"] - 33.3) < 0.01, 5.0, "moved")
    await asyncio.sleep(0.2)
    udp_sink.packets.clear()
    await asyncio.sleep(1.0)
    pkts = list(udp_sink.packets)
    assert 40 <= len(pkts) <= 55
    att = srv.state()["attitude"]
    for _, data, _ in pkts:
        d = decode(data)  # checks size, type and checksum
        assert d.camera == 9
        assert abs(d.pan - att["yaw"]) <= 1 / 32768
        assert abs(d.tilt - att["pitch"]) <= 1 / 32768
        assert abs(d.roll - att["roll"]) <= 1 / 32768
    assert srv.stop() == 0


def test_bad_bridge_options_are_usage_errors() -> None:
    for args, msg in [
        (["--visca", "localhost:52381"], "--visca"),
        (["--osc-reply", "127.0.0.1:9000"], "--osc-reply needs --osc"),
        (["--freed", "127.0.0.1:0"], "cannot be 0"),
        (["--freed", "127.0.0.1:40000", "--freed-rate", "100"], "--freed-rate"),
    ]:
        p = subprocess.run(
            [sys.executable, "-m", "djir.cli.main", "serve", "--sim", "--http", "127.0.0.1:0", *args],
            capture_output=True,
            text=True,
            timeout=30,
        )
        assert p.returncode == 2, (args, p.stderr)
        assert msg in p.stderr
