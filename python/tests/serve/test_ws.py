"""The WebSocket ``/api/ws`` of ``djir serve``: telemetry at the client's rate, speed under
the deadman, a client killed mid-drag, floods, bad messages, the token."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable, Iterator
from typing import Any

import httpx
import pytest
from serve_support import EmuLog, Server, wait_until
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import ClientConnection
from websockets.sync.client import connect as _connect

from djir.emulator import Emulator


# One server and emulator for the module (each test leaves the gimbal released and idle).
@pytest.fixture
def emu(shared_emu: Emulator) -> Iterator[Emulator]:
    yield shared_emu
    wait_until(lambda: not shared_emu.state.speed_control and shared_emu.state.motion == "idle", 3.0)
    shared_emu.set_handle(0.0, 0.0, 0.0)


@pytest.fixture
def server(shared_server: Server, emu: Emulator) -> Server:
    return shared_server


def connect(url: str, **kw: Any) -> ClientConnection:
    """A client that buffers what it has not read yet, so closing never waits on a full queue."""
    return _connect(url, max_queue=None, close_timeout=2, **kw)


def recv_json(ws: ClientConnection, timeout: float = 5.0) -> dict[str, object]:
    msg = json.loads(ws.recv(timeout=timeout))
    assert isinstance(msg, dict)
    return msg


def next_of(ws: ClientConnection, kind: str, timeout: float = 5.0) -> dict[str, object]:
    deadline = time.monotonic() + timeout
    while True:
        m = recv_json(ws, max(0.01, deadline - time.monotonic()))
        if m["type"] == kind:
            return m


def telemetry_until(ws: ClientConnection, pred: Callable[[Any], bool], timeout: float = 3.0) -> dict[str, Any]:
    """Read telemetry until a message satisfies ``pred`` (AssertionError after ``timeout``)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        m = next_of(ws, "telemetry", max(0.01, deadline - time.monotonic()))
        if pred(m):
            return m
    raise AssertionError("no such telemetry message")


def count_telemetry(ws: ClientConnection, seconds: float) -> int:
    n = 0
    end = time.monotonic() + seconds
    while (left := end - time.monotonic()) > 0:
        try:
            m = recv_json(ws, left)
        except TimeoutError:
            break
        n += m["type"] == "telemetry"
    return n


def test_hello_then_telemetry_at_the_chosen_rate(server: Server, emu: Emulator) -> None:
    emu.set_handle(yaw=-33.0)
    with connect(server.ws_url + "?rate=50") as ws:
        hello = recv_json(ws)
        assert hello["type"] == "hello" and hello["deadman_s"] == 0.25 and hello["max_rate"] == 50
        t = next_of(ws, "telemetry")
        assert set(t) >= {"attitude", "joint", "owner", "connected", "mode", "timestamps", "seq"}
        wait_until(lambda: next_of(ws, "telemetry")["attitude"]["yaw"] == -33.0)  # type: ignore[index]
        fast = count_telemetry(ws, 1.0)
        ws.send(json.dumps({"type": "telemetry", "rate": 5}))
        count_telemetry(ws, 0.3)
        slow = count_telemetry(ws, 1.0)
        ws.send(json.dumps({"type": "telemetry", "rate": 0}))
        count_telemetry(ws, 0.2)
        off = count_telemetry(ws, 0.5)
    assert 25 <= fast <= 55, fast  # 50 Hz asked for (the machine may be loaded)
    assert 3 <= slow <= 7, slow
    assert off == 0


def test_rate_above_50_hz_is_refused(server: Server) -> None:
    with connect(server.ws_url) as ws:
        recv_json(ws)
        ws.send(json.dumps({"type": "telemetry", "rate": 51}))
        err = next_of(ws, "error")
        assert err["field"] == "rate" and "0..50" in str(err["allowed"])
    with connect(server.ws_url + "?rate=100") as ws, pytest.raises(ConnectionClosed) as e:
        ws.recv(timeout=5)
    assert e.value.rcvd is not None and e.value.rcvd.code == 1008 and "0..50" in e.value.rcvd.reason


def test_speed_is_held_while_refreshed_and_expires_without_refresh(server: Server, emu: Emulator) -> None:
    with connect(server.ws_url + "?rate=20&client=pad") as ws:
        recv_json(ws)
        end = time.monotonic() + 0.7
        while time.monotonic() < end:
            ws.send(json.dumps({"type": "speed", "yaw": 25, "pitch": -5}))
            time.sleep(0.05)
        assert emu.state.speed_control and emu.state.velocity.yaw == 25.0 and emu.state.velocity.pitch == -5.0
        t = telemetry_until(ws, lambda m: m["mode"]["control"] == "speed")
        assert t["owner"]["kind"] == "ws" and t["owner"]["name"].startswith("pad ")  # type: ignore[index]
        # the socket stays open but goes quiet: the server's deadman (0.25 s) stops it
        took = wait_until(lambda: not emu.state.speed_control, 1.0)
        assert took <= 0.25 + 0.2
        ws.send(json.dumps({"type": "speed", "roll": 3}))
        wait_until(lambda: emu.state.speed_control)
        ws.send(json.dumps({"type": "stop"}))
        wait_until(lambda: not emu.state.speed_control, 0.3)


def test_closing_the_socket_mid_drag_releases_at_once(server: Server, emu: Emulator) -> None:
    with connect(server.ws_url + "?rate=0") as ws:
        recv_json(ws)
        ws.send(json.dumps({"type": "speed", "yaw": -40}))
        wait_until(lambda: emu.state.speed_control)
        t0 = time.monotonic()
        ws.close()
        wait_until(lambda: not emu.state.speed_control, 1.0)
        assert time.monotonic() - t0 < 0.3


DRAGGER = textwrap.dedent(
    """
    import json, sys, time
    from websockets.sync.client import connect
    ws = connect(sys.argv[1])
    ws.recv(timeout=5)
    print("driving", flush=True)
    while True:
        ws.send(json.dumps({"type": "speed", "yaw": 45}))
        time.sleep(0.05)
    """
)


def test_client_killed_with_sigkill_mid_drag_stops_within_300_ms(server: Server, emu: Emulator) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-c", DRAGGER, server.ws_url + "?rate=10"], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "driving"
        wait_until(lambda: emu.state.speed_control and emu.state.velocity.yaw == 45.0)
        time.sleep(0.3)  # mid-drag
        t0 = time.monotonic()
        os.kill(proc.pid, signal.SIGKILL)
        wait_until(lambda: not emu.state.speed_control, 1.0)
        took = time.monotonic() - t0
    finally:
        proc.kill()
        proc.wait()
        if proc.stdout is not None:
            proc.stdout.close()
    assert took <= 0.3, f"gimbal still under speed control {took * 1000:.0f} ms after the client died"
    assert emu.state.velocity.yaw == 0.0


def test_a_flood_of_speed_messages_is_limited_counted_and_the_server_stays_responsive(
    server: Server, emu: Emulator
) -> None:
    with connect(server.ws_url + "?rate=0") as ws:
        recv_json(ws)
        msg = json.dumps({"type": "speed", "yaw": 10})
        for _ in range(3000):
            ws.send(msg)
        t0 = time.monotonic()
        with server.client() as c:
            assert c.get("/api/state").status_code == 200
            assert time.monotonic() - t0 < 2.0
            err = next_of(ws, "error")
            assert "too many messages" in str(err["error"])
            wait_until(lambda: c.get("/api/stats").json()["server"]["ws_messages"] >= 3000, 10)
            stats = c.get("/api/stats").json()
        assert stats["server"]["ws_rate_limited"] > 0
        assert stats["server"]["ws_rate_limited"] + stats["core"]["speed_messages"] >= 3000
        assert emu.state.velocity.yaw in (0.0, 10.0)
        # and the flood ends the way every speed input ends: the deadman stops it
        wait_until(lambda: not emu.state.speed_control, 1.0)


def test_bad_messages_get_errors_naming_the_field_and_send_nothing(
    server: Server, emu: Emulator, emu_log: EmuLog
) -> None:
    with connect(server.ws_url + "?rate=0") as ws:
        recv_json(ws)
        cases: list[tuple[str, str]] = [
            ("{not json", "body"),
            ("[1, 2]", "body"),
            (json.dumps({"type": "speed", "yaw": 400}), "yaw"),
            (json.dumps({"type": "speed", "pitch": "fast"}), "pitch"),
            (json.dumps({"type": "speed", "yaw": 1, "zoom": 2}), "zoom"),
            (json.dumps({"type": "warp"}), "type"),
        ]
        for text, field in cases:
            ws.send(text)
            err = next_of(ws, "error")
            assert err["field"] == field, (text, err)
        ws.send(b"\xff\xfe")
        assert "UTF-8" in str(next_of(ws, "error")["error"])
        ws.send(json.dumps({"type": "ping", "echo": 7}))
        assert next_of(ws, "pong")["echo"] == 7
    assert emu_log.count("speed_control") == 0 and not emu.state.speed_control
    # a message over the size limit closes the socket (1009)
    with connect(server.ws_url + "?rate=0") as ws:
        recv_json(ws)
        ws.send(json.dumps({"type": "ping", "echo": "x" * 5000}))
        with pytest.raises(ConnectionClosed) as e:
            while True:
                ws.recv(timeout=5)
        assert e.value.rcvd is not None and e.value.rcvd.code == 1009


def test_websocket_needs_the_token_in_the_header_or_query(
    serve_factory: Callable[..., Server], own_emu: Emulator
) -> None:
    emu = own_emu
    srv = serve_factory(token="tok-123")
    for url, headers in (
        (srv.ws_url, {}),
        (srv.ws_url + "?token=bad", {}),
        (srv.ws_url, {"Authorization": "Bearer x"}),
    ):
        with pytest.raises(InvalidStatus) as e:
            connect(url, additional_headers=headers)
        assert e.value.response.status_code == 401
    with pytest.raises(InvalidStatus) as e2:
        connect(srv.ws_url + "?token=tok-123", origin="http://evil.example")  # type: ignore[arg-type]
    assert e2.value.response.status_code == 403
    with connect(srv.ws_url + "?token=tok-123&rate=0") as ws:
        assert recv_json(ws)["type"] == "hello"
    with connect(srv.ws_url + "?rate=0", additional_headers={"Authorization": "Bearer tok-123"}) as ws:
        assert recv_json(ws)["type"] == "hello"
        ws.send(json.dumps({"type": "speed", "yaw": 5}))
        wait_until(lambda: emu.state.speed_control)
    wait_until(lambda: not emu.state.speed_control, 1.0)
    assert httpx.get(srv.url + "api/state", timeout=5).status_code == 401


def test_owner_is_visible_and_last_writer_wins(server: Server, emu: Emulator) -> None:
    with connect(server.ws_url + "?rate=20&client=alice") as a, connect(server.ws_url + "?rate=20&client=bob") as b:
        recv_json(a)
        recv_json(b)
        a.send(json.dumps({"type": "speed", "yaw": 20}))
        wait_until(lambda: emu.state.velocity.yaw == 20.0)
        b.send(json.dumps({"type": "speed", "pitch": 7}))
        wait_until(lambda: emu.state.velocity.pitch == 7.0)
        assert emu.state.velocity.yaw == 0.0
        t = telemetry_until(a, lambda m: m["owner"] is not None and m["owner"]["name"].startswith("bob "))
        assert t["owner"]["kind"] == "ws"  # type: ignore[index]
        b.send(json.dumps({"type": "stop"}))
        wait_until(lambda: not emu.state.speed_control)
