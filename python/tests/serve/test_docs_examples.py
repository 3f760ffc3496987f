"""The examples of docs/serve.md, run as users would: the shell scripts with curl and the
Python WebSocket client against a real server, the core example in-process."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from serve_support import EmuLog, Server, wait_until

from djir.emulator import Emulator

ROOT = Path(__file__).resolve().parents[3]
SNIPPETS = ROOT / "docs" / "snippets" / "serve"
pytestmark = pytest.mark.skipif(shutil.which("curl") is None, reason="the examples use curl (apt package curl)")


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


def run(script: str, env: dict[str, str] | None = None, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    path = SNIPPETS / script
    cmd = ["bash", str(path)] if path.suffix == ".sh" else [sys.executable, str(path)]
    full = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    full.pop("DJIR_SERVE_TOKEN", None)
    full.update(env or {})
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=full)
    assert p.returncode == 0, f"{script} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    return p


def test_start_example(tmp_path: Path) -> None:
    p = run("start.sh", {"DJIR_PRESETS": str(tmp_path / "p.json")})
    first, state = p.stdout.splitlines()[:2]
    assert first.startswith("serving at http://127.0.0.1:")
    assert json.loads(state)["connected"] is True
    assert "control released" in p.stderr


def test_curl_examples(server: Server, emu: Emulator, emu_log: EmuLog) -> None:
    photos = emu.state.photos
    p = run("curl.sh", {"DJIR_URL": server.url})
    out = p.stdout
    assert '"attitude"' in out and '"ok":true' in out and '"door"' in out
    last = json.loads(out[out.rfind("{") :])
    assert last["field"] == "pitch" and "-55..145" in last["allowed"]
    assert emu.state.photos == photos + 1
    wait_until(lambda: emu.state.focus.position == 2048)
    assert emu_log.count("position_control") == 3  # two moves and the preset goto, not the bad one
    wait_until(lambda: abs(emu.state.attitude.yaw - 45.0) < 0.2, 5.0)  # the preset: 30 + 15


def test_token_example(serve_factory: Callable[..., Server]) -> None:
    srv = serve_factory(token="doc-token")
    p = run("curl_token.sh", {"DJIR_URL": srv.url, "DJIR_SERVE_TOKEN": "doc-token"})
    lines = p.stdout.strip().splitlines()
    assert json.loads(lines[0][: lines[0].rfind("}") + 1])["connected"] is True
    assert lines[-1].endswith("401")


def test_sequence_example(server: Server, emu: Emulator) -> None:
    p = run("sequence.sh", {"DJIR_URL": server.url})
    assert '"state":"running"' in p.stdout and '"was_running":true' in p.stdout
    wait_until(lambda: not emu.state.speed_control, 1.0)


def test_websocket_example(server: Server, emu: Emulator, emu_log: EmuLog) -> None:
    p = run("ws_client.py", {"DJIR_URL": server.url})
    assert p.stdout.startswith("connected as example 127.0.0.1:")
    assert p.stdout.count("yaw ") == 3
    assert emu_log.count("speed_control") >= 10
    assert emu.state.attitude.yaw > 10  # about 20 degrees turned
    wait_until(lambda: not emu.state.speed_control, 1.0)


def test_core_example() -> None:
    p = run("core_surface.py")
    assert "owner: Owner(name='gamepad 1', kind='gamepad')" in p.stdout
    assert "attitude: Angles(" in p.stdout and "deadman expiries: 0" in p.stdout
