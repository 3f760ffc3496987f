"""The REST API of ``djir serve`` through a real HTTP client (httpx) against the server in a
subprocess, which drives the emulator over an slcan pseudo-terminal."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx
import pytest
from serve_support import EmuLog, Server, wait_until

from djir.emulator import Emulator


# One server and emulator for the module's tests that need no server of their own (each
# leaves the gimbal released and idle); the others use serve_factory and own_emu.
@pytest.fixture
def emu(shared_emu: Emulator) -> Iterator[Emulator]:
    yield shared_emu
    wait_until(lambda: not shared_emu.state.speed_control and shared_emu.state.motion == "idle", 5.0)
    shared_emu.set_handle(0.0, 0.0, 0.0)


@pytest.fixture
def server(shared_server: Server, emu: Emulator) -> Server:
    return shared_server


def test_first_line_is_the_url_and_state_has_the_documented_shape(server: Server, emu: Emulator) -> None:
    assert server.url.startswith("http://127.0.0.1:") and server.url.endswith("/")
    emu.set_handle(yaw=17.5, pitch=-4.0)
    with server.client() as c:
        wait_until(lambda: c.get("/api/state").json()["attitude"]["yaw"] == 17.5)
        st = c.get("/api/state").json()
    a = emu.state.attitude
    assert st["attitude"] == {"yaw": a.yaw, "roll": a.roll, "pitch": a.pitch}
    j = emu.state.joint
    assert st["joint"] == {"yaw": j.yaw, "roll": j.roll, "pitch": j.pitch}
    assert st["connected"] is True and st["error"] is None and "owner" in st
    assert st["mode"] == {"control": "idle", "speed": None}
    assert st["limits"]["pitch_max"] == emu.state.limits.pitch_max
    assert st["stiffness"]["yaw"] == emu.state.stiffness.yaw
    assert st["camera"] == {"recording": False}
    assert abs(st["timestamps"]["attitude"] - time.time()) < 2.0
    assert set(st["timestamps"]) >= {"attitude", "joint", "limits", "stiffness", "camera"}


def test_move_any_subset_of_axes_and_relative(server: Server, emu: Emulator) -> None:
    with server.client() as c:
        r = c.post("/api/move", json={"yaw": 40.0, "time": 0.2})
        assert r.status_code == 200 and r.json()["ok"] is True
        assert r.json()["owner"]["kind"] == "http"
        wait_until(lambda: abs(emu.state.attitude.yaw - 40.0) < 0.1)
        assert emu.state.attitude.pitch == 0.0
        assert c.post("/api/move", json={"pitch": -20, "time": 0.2}).status_code == 200
        wait_until(lambda: abs(emu.state.attitude.pitch + 20.0) < 0.1)
        assert abs(emu.state.attitude.yaw - 40.0) < 0.1  # yaw was left alone
        assert c.post("/api/move", json={"yaw": -10, "relative": True, "time": 0.1}).status_code == 200
        wait_until(lambda: abs(emu.state.attitude.yaw - 30.0) < 0.1)
        assert c.post("/api/recenter", json={}).status_code == 200
        wait_until(lambda: abs(emu.state.attitude.yaw) < 0.1 and abs(emu.state.attitude.pitch) < 0.1)
        assert c.get("/api/state").json()["owner"]["name"] == "http 127.0.0.1"


def test_camera_focus_stop(server: Server, emu: Emulator) -> None:
    with server.client() as c:
        assert c.post("/api/camera", json={"action": "record_start"}).status_code == 200
        assert emu.state.recording
        assert c.get("/api/state").json()["camera"] == {"recording": True}
        assert c.post("/api/camera", json={"action": "record_stop"}).status_code == 200
        photos = emu.state.photos
        assert c.post("/api/camera", json={"action": "shutter"}).status_code == 200
        assert not emu.state.recording and emu.state.photos == photos + 1
        assert c.post("/api/focus", json={"position": 3000}).status_code == 200
        wait_until(lambda: emu.state.focus.position == 3000)
        assert c.post("/api/stop", json={}).status_code == 200
        assert not emu.state.speed_control


def test_presets_save_list_goto_delete(server: Server, emu: Emulator) -> None:
    with server.client() as c:
        c.post("/api/move", json={"yaw": -60, "pitch": 10, "time": 0.1})
        wait_until(lambda: c.get("/api/state").json()["attitude"]["yaw"] == -60.0)
        r = c.post("/api/presets", json={"name": "stage-left"})
        assert r.status_code == 200 and r.json()["pose"] == {"yaw": -60.0, "roll": 0.0, "pitch": 10.0}
        assert c.get("/api/presets").json() == {"stage-left": {"yaw": -60.0, "roll": 0.0, "pitch": 10.0}}
        c.post("/api/recenter", json={})
        wait_until(lambda: abs(emu.state.attitude.yaw) < 0.1)
        assert c.post("/api/presets/stage-left/goto", json={"time": 0.2}).status_code == 200
        wait_until(lambda: abs(emu.state.attitude.yaw + 60) < 0.1 and abs(emu.state.attitude.pitch - 10) < 0.1)
        r = c.post("/api/presets/nope/goto", json={})
        assert r.status_code == 422 and r.json()["field"] == "name" and "stage-left" in r.json()["allowed"]
        assert c.delete("/api/presets/stage-left").status_code == 200
        assert c.delete("/api/presets/stage-left").status_code == 404
        assert c.get("/api/presets").json() == {}


def test_openapi_documents_the_api(server: Server) -> None:
    with server.client() as c:
        doc = c.get("/api/openapi.json").json()
    for path in ("/api/state", "/api/move", "/api/recenter", "/api/camera", "/api/focus", "/api/presets"):
        assert path in doc["paths"], path
    move = doc["components"]["schemas"]["MoveRequest"]["properties"]
    assert set(move) >= {"yaw", "pitch", "roll", "time"}
    assert move["time"]["maximum"] == 25.5


@pytest.mark.parametrize(
    ("body", "field", "allowed"),
    [
        ({"yaw": 200}, "yaw", "-180..180"),
        ({"yaw": 400}, "yaw", "-180..180"),
        ({"pitch": 150}, "pitch", "-55..145"),
        ({"roll": 31}, "roll", "-30..30"),
        ({"yaw": 10, "time": 30}, "time", "0..25.5"),
        ({"yaw": "10"}, "yaw", "degrees"),
        ({"yaw": True}, "yaw", "degrees"),
        ({"yaw": 1, "speed": 3}, "speed", ""),
        ({}, "axes", "at least one"),
    ],
)
def test_out_of_range_move_is_422_naming_the_field_and_nothing_is_sent(
    server: Server, emu_log: EmuLog, body: dict[str, object], field: str, allowed: str
) -> None:
    with server.client(headers={"X-Djir-Client": "fuzzer"}) as c:
        r = c.post("/api/move", json=body)
        assert r.status_code == 422, r.text
        err = r.json()
        assert err["field"] == field
        assert allowed in err["allowed"] and field in err["error"]
        owner = c.get("/api/state").json()["owner"]
        assert owner is None or not owner["name"].startswith("fuzzer")  # refused input claims nothing
    assert emu_log.count("position_control") == 0


def test_nan_malformed_json_wrong_type_and_oversized_bodies(server: Server, emu_log: EmuLog) -> None:
    with server.client() as c:
        r = c.post("/api/move", content=b'{"yaw": NaN}', headers={"content-type": "application/json"})
        assert r.status_code == 422 and r.json()["field"] == "yaw"
        r = c.post("/api/move", content=b'{"yaw": 1', headers={"content-type": "application/json"})
        assert r.status_code == 400 and "malformed JSON" in r.json()["error"]
        r = c.post("/api/move", content=b"[1, 2]", headers={"content-type": "application/json"})
        assert r.status_code == 422
        r = c.post("/api/move", content=b"yaw=10", headers={"content-type": "application/x-www-form-urlencoded"})
        assert r.status_code == 415 and "application/json" in r.json()["error"]
        big = b'{"yaw": 1, "pad": "' + b"x" * 20000 + b'"}'
        r = c.post("/api/move", content=big, headers={"content-type": "application/json"})
        assert r.status_code == 413 and "limit" in r.json()["error"]

        def chunks() -> object:
            yield b'{"yaw": 1, "pad": "'
            for _ in range(40):
                yield b"x" * 1000
            yield b'"}'

        r = c.post("/api/move", content=chunks(), headers={"content-type": "application/json"})  # type: ignore[arg-type]
        assert r.status_code == 413
        r = c.post("/api/focus", json={"position": 4096})
        assert r.status_code == 422 and r.json()["field"] == "position" and "4095" in r.json()["allowed"]
        r = c.post("/api/camera", json={"action": "explode"})
        assert r.status_code == 422 and r.json()["field"] == "action"
        stats = c.get("/api/stats").json()
    assert stats["guard"]["too_large"] == 2 and stats["guard"]["bad_content_type"] == 1
    assert emu_log.count("position_control") == 0 and emu_log.count("camera_control") == 0


def test_no_cors_and_host_and_origin_checks(server: Server, emu_log: EmuLog) -> None:
    with server.client() as c:
        r = c.options("/api/move", headers={"Origin": "http://evil.example", "Access-Control-Request-Method": "POST"})
        assert r.status_code == 403 and "access-control-allow-origin" not in r.headers
        r = c.post("/api/move", json={"yaw": 10}, headers={"Origin": "http://evil.example"})
        assert r.status_code == 403
        r = c.get("/api/state", headers={"Host": "evil.example:8042"})
        assert r.status_code == 400 and "Host" in r.json()["error"]
        r = c.get("/api/state")
        assert "access-control-allow-origin" not in r.headers
        assert (
            r.headers["x-content-type-options"] == "nosniff"
            and "default-src 'self'" in r.headers["content-security-policy"]
        )
        same = server.url.rstrip("/")
        assert c.get("/api/state", headers={"Origin": same}).status_code == 200
    assert emu_log.count("position_control") == 0


def test_token_required_on_every_api_call_and_page_load(
    serve_factory: Callable[..., Server], own_emu_log: EmuLog
) -> None:
    emu_log = own_emu_log
    srv = serve_factory(token="s3cret-token")
    with httpx.Client(base_url=srv.url, timeout=5) as anon:
        for path in ("/api/state", "/", "/static/app.js", "/api/openapi.json", "/api/presets"):
            r = anon.get(path)
            assert r.status_code == 401, path
            assert "Bearer" in r.json()["error"] and r.headers["www-authenticate"].startswith("Bearer")
        assert anon.post("/api/move", json={"yaw": 30}).status_code == 401
        wrong = {"Authorization": "Bearer nope"}
        assert anon.get("/api/state", headers=wrong).status_code == 401
        assert anon.post("/api/move", json={"yaw": 30}, headers=wrong).status_code == 401
        assert anon.get("/api/state?token=s3cret-token").status_code == 401  # the API takes the header only
        # a page load with ?token= sets an HttpOnly cookie that covers the page's static files
        r = anon.get("/?token=s3cret-token")
        assert r.status_code == 200 and "djir_token" in r.headers["set-cookie"]
        assert "HttpOnly" in r.headers["set-cookie"] and "SameSite=Strict" in r.headers["set-cookie"]
        assert anon.get("/static/app.js").status_code == 200
        assert anon.get("/api/state").status_code == 401  # ...but never the API
    assert emu_log.count("position_control") == 0
    with srv.client() as c:
        assert c.get("/api/state").status_code == 200
        assert c.post("/api/move", json={"yaw": 5, "time": 0.1}).status_code == 200
        assert c.get("/api/stats").json()["guard"]["unauthorized"] >= 9
    assert emu_log.count("position_control") == 1


def test_token_from_the_environment(serve_factory: Callable[..., Server]) -> None:
    srv = serve_factory(env_token="from-env")
    with httpx.Client(base_url=srv.url, timeout=5) as c:
        assert c.get("/api/state").status_code == 401
        assert c.get("/api/state", headers={"Authorization": "Bearer from-env"}).status_code == 200


def test_non_loopback_without_token_is_refused_at_start() -> None:
    for listen in ("0.0.0.0:8042", "[::]:8042"):
        p = subprocess.run(
            [sys.executable, "-m", "djir.cli.main", "serve", "--sim", "--http", listen],
            capture_output=True,
            text=True,
            timeout=30,
            env={"PATH": "/usr/bin:/bin"},
        )
        assert p.returncode == 2, p.stderr
        assert "--token" in p.stderr and "DJIR_SERVE_TOKEN" in p.stderr and p.stdout == ""
    p = subprocess.run(
        [sys.executable, "-m", "djir.cli.main", "serve", "--sim", "--http", "127.0.0.1:99999"],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert p.returncode == 2 and "0..65535" in p.stderr


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_releases_speed_control_and_exits_0(
    serve_factory: Callable[..., Server], own_emu: Emulator, own_emu_log: EmuLog, sig: int
) -> None:
    emu, emu_log = own_emu, own_emu_log
    from websockets.sync.client import connect

    srv = serve_factory()
    with connect(srv.ws_url + "?rate=0") as ws:
        ws.recv(timeout=5)  # hello
        ws.send('{"type": "speed", "yaw": 30}')
        wait_until(lambda: emu.state.speed_control)
        t0 = time.monotonic()
        srv.proc.send_signal(sig)
        # keep the speed alive from the client side: only the server's release can stop it
        while srv.proc.poll() is None and time.monotonic() - t0 < 10:
            try:
                ws.send('{"type": "speed", "yaw": 30}')
            except Exception:
                break
            time.sleep(0.05)
        rc = srv.stop()
    assert rc == 0
    assert not emu.state.speed_control
    assert not any("fail-safe" in line for line in emu_log.lines), "released by the gimbal's fail-safe, not the server"
    assert any("released" in line for line in srv.stderr) or "stopped; control released" in "\n".join(srv.stderr)


def test_sequences_run_status_stop_and_bad_sequences(server: Server, emu: Emulator, emu_log: EmuLog) -> None:
    with server.client() as c:
        r = c.post("/api/sequences/run", json={"keyframes": [{"t": 0, "yaw": 0}, {"t": "soon", "yaw": 10}]})
        assert r.status_code == 422 and r.json()["keyframe"] == 1 and r.json()["field"] == "t"
        r = c.post("/api/sequences/run", json={"keyframes": [{"t": 0, "yaw": 0}, {"t": 0.1, "yaw": 170}]})
        assert r.status_code == 422 and r.json()["field"] == "yaw" and r.json()["quantity"] in ("speed", "accel")
        assert emu_log.count("speed_control") == 0 and emu_log.count("position_control") == 0
        r = c.post("/api/sequences/run", json={"keyframes": [{"t": 0, "yaw": 0}, {"t": 3, "yaw": 45}]})
        assert r.status_code == 200 and r.json()["duration"] >= 3
        wait_until(lambda: emu.state.attitude.yaw > 5, 4.0)
        st = c.get("/api/sequences/status").json()["sequence"]
        assert st["state"] == "running" and st["t"] > 0
        assert c.get("/api/state").json()["mode"]["control"] == "sequence"
        r = c.post("/api/sequences/stop", json={})
        assert r.status_code == 200 and r.json()["was_running"] is True
        wait_until(lambda: not emu.state.speed_control, 0.5)
        assert c.get("/api/sequences/status").json()["sequence"]["state"] == "stopped"


def test_presets_are_kept_in_the_preset_file(serve_factory: Callable[..., Server], tmp_path: Path) -> None:
    srv = serve_factory()
    with srv.client() as c:
        wait_until(lambda: c.get("/api/state").json()["attitude"] is not None)  # saving needs an attitude
        assert c.post("/api/presets", json={"name": "kept"}).status_code == 200
        r = c.post("/api/presets", json={"name": "no spaces"})
        assert r.status_code == 422 and r.json()["field"] == "name"
    assert "kept" in (tmp_path / "presets.json").read_text()


def test_without_the_serve_extra_it_says_how_to_install_it(tmp_path: Path) -> None:
    shadow = tmp_path / "fastapi"
    shadow.mkdir()
    (shadow / "__init__.py").write_text("raise ImportError(\"No module named 'fastapi'\")\n")
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(tmp_path)}
    p = subprocess.run(
        [sys.executable, "-m", "djir.cli.main", "serve", "--sim"], capture_output=True, text=True, timeout=30, env=env
    )
    assert p.returncode == 1 and "pip install 'djir[serve]'" in p.stderr and "fastapi" in p.stderr
    assert "Traceback" not in p.stderr and p.stdout == ""
