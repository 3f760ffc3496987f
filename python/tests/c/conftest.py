"""Fixtures for the C library's cross-language tests: the C build (made once per session
with ``make -C c build``, incremental) and paths to its programs."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
C_DIR = REPO / "c"


@dataclass(frozen=True)
class CBuild:
    """Programs built by the C library's default build (paths named in c/README.md)."""

    decode: Path
    slcan: Path
    socketcan: Path
    quickstart: Path


@pytest.fixture(scope="session")
def c_build() -> CBuild:
    """Build c/ (library, djir-decode, examples) and return the programs.

    A missing compiler or cmake fails the tests rather than skipping them: CI installs both
    (.ci/run), and a cross-language test that silently does not run proves nothing.
    """
    env = dict(os.environ, PYTHON=sys.executable)
    res = subprocess.run(
        ["make", "-C", str(C_DIR), "build", f"PYTHON={sys.executable}"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    if res.returncode != 0:
        pytest.fail(f"make -C c build failed:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}")
    build = C_DIR / "build"
    return CBuild(build / "djir-decode", build / "djir-slcan", build / "djir-socketcan", build / "djir-quickstart")
