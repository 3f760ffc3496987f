"""`djir-decode` and `djir decode` agree on input they cannot read, not only on what they decode.

Regression (issue 9, item 4): `djir-decode DIRECTORY` printed nothing and exited 0, while
`djir decode DIRECTORY` exits 2 naming the problem; a script checking the exit status took
an unreadable input for an empty capture.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from .conftest import CBuild

DJIR = Path(sys.executable).parent / "djir"  # the console script installed next to the interpreter


def djir_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(DJIR), *args], capture_output=True, text=True, timeout=60, check=False)


def test_a_directory_is_refused_with_exit_2_by_both(c_build: CBuild, tmp_path: Path) -> None:
    c = subprocess.run([str(c_build.decode), str(tmp_path)], capture_output=True, text=True, timeout=30)
    py = djir_cli("decode", str(tmp_path))
    assert py.returncode == 2, py.stderr
    assert c.returncode == 2, (c.stdout, c.stderr)
    assert c.stdout == ""
    assert str(tmp_path) in c.stderr and "Is a directory" in c.stderr


def test_a_missing_file_is_refused_with_exit_2_by_both(c_build: CBuild, tmp_path: Path) -> None:
    missing = tmp_path / "nope.log"
    c = subprocess.run([str(c_build.decode), str(missing)], capture_output=True, text=True, timeout=30)
    py = djir_cli("decode", str(missing))
    assert (c.returncode, py.returncode) == (2, 2)
    assert str(missing) in c.stderr


def test_a_readable_file_still_decodes_with_exit_0(c_build: CBuild, tmp_path: Path) -> None:
    log = tmp_path / "empty.log"
    log.write_text("")
    c = subprocess.run([str(c_build.decode), "--stats", str(log)], capture_output=True, text=True, timeout=30)
    assert c.returncode == 0, c.stderr
    assert c.stdout.startswith('{"stats":')
