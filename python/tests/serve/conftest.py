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
def own_emu(pty_emulator: Emulator) -> Emulator:
    """This test's own emulator (the one ``serve_factory`` servers drive), also in modules
    that share one server."""
    return pty_emulator


def _stop_all(started: list[Server]) -> None:
    for srv in started:
        srv.stop()
        for pipe in (srv.proc.stdout, srv.proc.stderr):
            if pipe is not None:
                pipe.close()


@pytest.fixture
def serve_factory(own_emu: Emulator, tmp_path: Path) -> Iterator[Callable[..., Server]]:
    started: list[Server] = []
    presets = str(tmp_path / "presets.json")  # never the user's own preset file

    def make(*args: str, token: str | None = None, env_token: str | None = None) -> Server:
        srv = start_server(
            ["-i", "slcan", "-c", str(own_emu.pty_path), *args], token=token, env_token=env_token, presets=presets
        )
        started.append(srv)
        return srv

    try:
        yield make
    finally:
        _stop_all(started)


@pytest.fixture(scope="module")
def shared_emu() -> Iterator[Emulator]:
    """One emulator for a whole module (modules whose tests leave no lasting state)."""
    emu = Emulator.on_pty(EmulatorConfig())
    emu.start()
    try:
        yield emu
    finally:
        emu.stop()


@pytest.fixture(scope="module")
def shared_server(shared_emu: Emulator, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    """One ``djir serve`` for a whole module, on ``shared_emu``."""
    presets = str(tmp_path_factory.mktemp("presets") / "presets.json")
    srv = start_server(["-i", "slcan", "-c", str(shared_emu.pty_path)], presets=presets)
    try:
        yield srv
    finally:
        _stop_all([srv])


@pytest.fixture
def server(serve_factory: Callable[..., Server]) -> Server:
    return serve_factory()


@pytest.fixture
def emu_log(emu: Emulator) -> EmuLog:
    return EmuLog(emu)


@pytest.fixture
def own_emu_log(own_emu: Emulator) -> EmuLog:
    return EmuLog(own_emu)
