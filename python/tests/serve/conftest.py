"""Fixtures of the ``djir serve`` tests: the real server in a subprocess, in front of the
emulator behind an slcan pseudo-terminal in *this* process (so a test can read the
emulator's state and log directly), and a real HTTP client.

``serve_factory(*args, token=None)`` starts ``djir serve -i slcan -c <pty> --http
127.0.0.1:0 ...`` and reads the URL from the first stdout line; every server started is
stopped (SIGTERM) after the test.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

pytest.importorskip("fastapi", reason="djir serve needs the serve extra (pip install 'djir[serve]')")
sys.path.insert(0, str(Path(__file__).parent))

from serve_support import EmuLog, Server, start_server

from djir.emulator import Emulator, EmulatorConfig


@pytest.fixture
def emulator_config() -> EmulatorConfig:
    return EmulatorConfig()


@pytest.fixture
def emu(pty_emulator: Emulator) -> Emulator:
    """The emulator the server drives (real time, behind an slcan pseudo-terminal)."""
    return pty_emulator


@pytest.fixture
def serve_factory(emu: Emulator, tmp_path: Path) -> Iterator[Callable[..., Server]]:
    started: list[Server] = []
    presets = str(tmp_path / "presets.json")  # never the user's own preset file

    def make(*args: str, token: str | None = None, env_token: str | None = None) -> Server:
        srv = start_server(
            ["-i", "slcan", "-c", str(emu.pty_path), *args], token=token, env_token=env_token, presets=presets
        )
        started.append(srv)
        return srv

    try:
        yield make
    finally:
        for srv in started:
            srv.stop()
            for pipe in (srv.proc.stdout, srv.proc.stderr):
                if pipe is not None:
                    pipe.close()


@pytest.fixture
def server(serve_factory: Callable[..., Server]) -> Server:
    return serve_factory()


@pytest.fixture
def emu_log(emu: Emulator) -> EmuLog:
    return EmuLog(emu)
