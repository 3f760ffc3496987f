"""Fixtures for the CLI tests: the installed ``djir`` console script run in subprocesses,
and an emulator behind an slcan pseudo-terminal that those subprocesses reach with
python-can's own ``slcan`` interface (the kernel here has no SocketCAN)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

DJIR = Path(sys.executable).with_name("djir")


@dataclass
class Result:
    code: int
    out: str
    err: str

    def json(self) -> Any:
        return json.loads(self.out)

    def json_lines(self) -> list[Any]:
        return [json.loads(line) for line in self.out.splitlines() if line.strip()]


def clean_env(home: Path, **extra: str) -> dict[str, str]:
    """No DJIR_*/CAN_* variables and a HOME without a python-can config, unless asked."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("DJIR_", "CAN_"))}
    env["HOME"] = str(home)
    env["COLUMNS"] = "200"
    env.update(extra)
    return env


@pytest.fixture
def djir(tmp_path: Path):  # type: ignore[no-untyped-def]
    """``djir(*args, env=..., input=..., timeout=...)`` runs the console script."""
    if not DJIR.exists():
        pytest.skip(f"console script {DJIR} is not installed (run make setup)")

    def run(*args: str, input: str | None = None, timeout: float = 20.0, **env: str) -> Result:
        p = subprocess.run(
            [str(DJIR), *args],
            input=input,
            capture_output=True,
            text=True,
            timeout=timeout,
            env=clean_env(tmp_path, **env),
        )
        return Result(p.returncode, p.stdout, p.stderr)

    return run


@pytest.fixture(scope="module")
def emulator() -> Iterator[Any]:
    """A real-time emulator behind a fresh slcan pseudo-terminal, shared by a module."""
    from djir.emulator.emulator import Emulator

    emu = Emulator.on_pty()
    emu.start()
    try:
        yield emu
    finally:
        emu.stop()


@pytest.fixture
def pty_args(emulator: Any) -> list[str]:
    return ["--interface", "slcan", "--channel", emulator.pty_path]
