"""The slcan pseudo-terminal: python-can's own slcan interface against it, in this process
and across processes (``djir sim --pty``), and the Lawicel command set byte for byte."""

from __future__ import annotations

import signal
import time
from collections.abc import Callable, Iterator
from typing import Any

import can
import pytest
import serial

from djir.emulator import Emulator, HostLink
from djir.protocol.commands import gimbal as g
from djir.protocol.message import ReplyLayout, command_packet
from djir.protocol.packet import encode_packet


def slcan_bus(path: str, **kwargs: Any) -> can.BusABC:
    return can.Bus(interface="slcan", channel=path, sleep_after_open=0, **kwargs)


@pytest.fixture
def port(pty_emulator: Emulator) -> Iterator[serial.Serial]:
    assert pty_emulator.pty_path is not None
    ser = serial.serial_for_url(pty_emulator.pty_path, timeout=0.5)
    try:
        yield ser
    finally:
        ser.close()


def ask(ser: serial.Serial, line: str) -> bytes:
    ser.write(line.encode() + b"\r")
    out = b""
    while not out.endswith((b"\r", b"\a")):
        chunk = ser.read(1)
        if not chunk:
            break
        out += chunk
    return out


def test_python_can_slcan_in_process(pty_emulator: Emulator) -> None:
    assert pty_emulator.pty_path is not None
    bus = slcan_bus(pty_emulator.pty_path, bitrate=1_000_000)
    try:
        assert bus.get_version(1.0) == (10, 13)
        assert bus.get_serial_number(1.0) == "DJIR"
        host = HostLink(bus)
        reply = host.request(g.ModuleVersion())
        assert isinstance(reply, g.ModuleVersionReply) and reply.version_string == "01.04.08.00"
        d = host.wait_reply(host.send(g.GetAngles()))
        assert d.layout == ReplyLayout.LATEST and isinstance(d.message, g.AnglesReply)
    finally:
        bus.shutdown()
    assert pty_emulator.stats.replies_sent == 2


def test_hosts_can_reconnect(pty_emulator: Emulator) -> None:
    assert pty_emulator.pty_path is not None
    for _ in range(3):
        bus = slcan_bus(pty_emulator.pty_path)
        try:
            assert HostLink(bus).request(g.GetAngles()).ok
        finally:
            bus.shutdown()


def test_lawicel_commands(port: serial.Serial) -> None:
    assert ask(port, "V") == b"V1013\r"
    assert ask(port, "v") == b"v1013\r"
    assert ask(port, "N") == b"NDJIR\r"
    assert ask(port, "F") == b"F00\r"
    assert ask(port, "t22310") == b"\a"  # channel closed: cannot transmit
    assert ask(port, "S9") == b"\r"
    assert ask(port, "S8") == b"\r"
    assert ask(port, "SX") == b"\a"
    assert ask(port, "") == b"\r"
    assert ask(port, "O") == b"\r"
    assert ask(port, "O") == b"\a"  # already open
    assert ask(port, "S6") == b"\a"  # no bit-rate change while open
    assert ask(port, "t2230") == b"z\r"
    assert ask(port, "T000002231AA") == b"Z\r"
    assert ask(port, "r2230") == b"z\r"
    assert ask(port, "t2232AA") == b"\a"  # DLC 2, one byte of data
    assert ask(port, "t22391122334455667788") == b"\a"  # DLC 9
    assert ask(port, "t8001AA") == b"\a"  # 11-bit ID out of range
    assert ask(port, "d2231AA") == b"\a"  # CAN FD: not a classic adapter's business
    assert ask(port, "Z1") == b"\r"
    assert ask(port, "M00000000") == b"\r"
    assert ask(port, "Q") == b"\a"
    assert ask(port, "C") == b"\r"
    assert ask(port, "C") == b"\r"  # closing twice is harmless (hosts close defensively)
    assert ask(port, "L") == b"\r"
    assert ask(port, "t2230") == b"\a"  # listen only
    assert ask(port, "C") == b"\r"
    port.write(b"\xff\xfe\r")  # not ASCII
    assert port.read(1) == b"\a"
    assert ask(port, "t" + "A" * 100) == b"\a"  # an overlong line
    assert ask(port, "V") == b"V1013\r"  # and the adapter still answers


def test_frames_pass_only_at_1_mbit(pty_emulator: Emulator, port: serial.Serial) -> None:
    raw = command_packet(g.GetAngles(), seq=0x42).encode()
    lines = [f"t223{len(raw[i : i + 8])}{raw[i : i + 8].hex().upper()}" for i in range(0, len(raw), 8)]
    assert ask(port, "S6") == b"\r" and ask(port, "O") == b"\r"
    for line in lines:
        assert ask(port, line) == b"z\r"  # the adapter takes them ...
    time.sleep(0.1)
    assert pty_emulator.stats.frames_received == 0  # ... but at 500 kbit/s the gimbal hears nothing
    assert ask(port, "C") == b"\r" and ask(port, "S8") == b"\r" and ask(port, "O") == b"\r"
    for line in lines:
        assert ask(port, line) == b"z\r"
    reply = b""
    deadline = time.monotonic() + 2.0
    while reply.count(b"\r") < 4 and time.monotonic() < deadline:
        reply += port.read(64)
    frames = reply.split(b"\r")[:4]
    assert all(f.startswith(b"t222") for f in frames), frames
    data = b"".join(bytes.fromhex(f[5:].decode()) for f in frames)
    assert data[8:10] == b"\x42\x00" and data[12:14] == b"\x0e\x02"


def test_timestamps_when_asked(pty_emulator: Emulator, port: serial.Serial) -> None:
    assert ask(port, "Z1") == b"\r" and ask(port, "O") == b"\r"
    raw = encode_packet(command_packet(g.SetPush(), seq=1))
    for i in range(0, len(raw), 8):
        chunk = raw[i : i + 8]
        assert ask(port, f"t223{len(chunk)}{chunk.hex()}") == b"z\r"  # lower-case hex is fine
    line = b""
    while not line.endswith(b"\r"):
        line += port.read(1)
    # t 222 DLC data timestamp: 1 + 3 + 1 + 2*DLC + 4 characters
    dlc = int(line[4:5])
    assert len(line) == 1 + 3 + 1 + 2 * dlc + 4 + 1


# --- across processes: djir sim --pty ------------------------------------------------------


def test_python_can_slcan_against_djir_sim(sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory("--push-rate", "20")
    bus = slcan_bus(sim.path, bitrate=1_000_000)
    try:
        host = HostLink(bus)
        version = host.request(g.ModuleVersion(device_id=g.DEVICE_ID_REMOTE_CONTROLLER))
        assert isinstance(version, g.ModuleVersionReply) and version.device_id == 2
        assert host.request(g.PositionControl(yaw=20.0, time_for_action=0.2)).ok
        time.sleep(0.3)
        att = host.request(g.GetAngles())
        assert isinstance(att, g.AnglesReply) and att.yaw == 20.0
        assert host.request(g.SetPush(action=g.PushAction.ENABLE)).ok
        host.poll(0.5)
        pushes = host.pushes(g.ParameterPush)
        assert 3 <= len(pushes) <= 12  # 20 Hz for 0.5 s: 10 nominal, fewer on a loaded machine
        assert all(isinstance(p, g.ParameterPush) and p.yaw == 20.0 for p in pushes)
    finally:
        bus.shutdown()
    assert sim.stop() == 0  # SIGTERM: clean exit
    log = "\n".join(sim.lines)
    assert "module_version" in log and "position_control" in log and "absolute move to yaw 20.0°" in log
    assert "slcan: channel opened" in log and log.splitlines()[-1].lstrip("[ 0123456789.]").startswith("stopped")


def test_djir_sim_legacy_layout(sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory("--layout", "legacy", "--quiet")
    bus = slcan_bus(sim.path)
    try:
        host = HostLink(bus)
        d = host.wait_reply(host.send(g.GetAngles()))
        assert d.layout == ReplyLayout.LEGACY and isinstance(d.message, g.AnglesReply)
    finally:
        bus.shutdown()
    assert sim.stop() == 0
    assert sim.lines == []  # --quiet: the path line only (read by the fixture)


def test_djir_sim_stops_on_ctrl_c(sim_factory: Callable[..., Any]) -> None:
    sim = sim_factory()
    sim.proc.send_signal(signal.SIGINT)
    assert sim.proc.wait(timeout=10) == 0


def test_a_host_that_stops_reading_gets_whole_lines_only() -> None:
    import re

    from djir.emulator import SlcanPtyBus

    bus = SlcanPtyBus(max_pending=4096)
    with Emulator(bus, own_bus=True) as emu:
        ser = serial.serial_for_url(bus.pty_path, timeout=0.2)
        try:
            assert ask(ser, "O") == b"\r"
            emu.configure(heartbeat_hz=5000.0)
            time.sleep(0.6)  # nobody reads: the pseudo-terminal fills, then frames are dropped
            emu.configure(heartbeat_hz=0.0)
            assert bus.counters["overruns"] > 0
            ser.write(b"C\r")
            data = b""
            while chunk := ser.read(65536):
                data += chunk
        finally:
            ser.close()
    lines = data.split(b"\r")
    assert lines[-1] == b""
    frame = re.compile(rb"^t426[0-8]([0-9A-F]{2})*$")
    torn = [ln for ln in lines[:-1] if ln and not frame.match(ln)]
    assert torn == []
    assert b"" in lines[:-1]  # the ack of C arrived too


def test_an_overlong_line_in_pieces_gets_one_bel(port: serial.Serial) -> None:
    for _ in range(3):
        port.write(b"t" + b"A" * 50)
        port.flush()
        time.sleep(0.05)
    port.write(b"\rV\r")
    got = b""
    while not got.endswith(b"V1013\r") and len(got) < 64:
        chunk = port.read(1)
        assert chunk, got
        got += chunk
    assert got == b"\aV1013\r"  # one BEL for the whole line, then the answer to V
