"""The commands the C documentation shows (c/tests/doc_commands.sh) work: each make line
names real targets (checked with ``make -n``), and djir-decode on the sample capture
prints what ``djir decode`` prints."""

from __future__ import annotations

import shlex
import subprocess
import sys

import pytest

from .conftest import REPO, CBuild

COMMANDS = [
    line
    for line in (REPO / "c" / "tests" / "doc_commands.sh").read_text().splitlines()
    if line.strip() and not line.startswith("#")
]


@pytest.mark.parametrize("command", COMMANDS)
def test_documented_command(c_build: CBuild, command: str) -> None:
    argv = shlex.split(command)
    if argv[0] == "make":
        res = subprocess.run(
            ["make", "-n", *argv[1:], f"PYTHON={sys.executable}"], cwd=REPO, capture_output=True, text=True, timeout=60
        )
        assert res.returncode == 0, res.stderr
        return
    res = subprocess.run(argv, cwd=REPO, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    py = subprocess.run(
        [str(REPO / ".venv" / "bin" / "djir"), "decode", *argv[1:]],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.stdout == py.stdout
    assert '"name":"position_control"' in res.stdout and '"error":"foreign_id"' in res.stdout
