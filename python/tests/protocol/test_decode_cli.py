"""``djir decode`` as a user runs it: the installed console script, in a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from djir.decode import dumps

ROOT = Path(__file__).resolve().parents[3]
DJIR = Path(sys.executable).parent / "djir"
STREAMS: list[dict[str, Any]] = json.loads((ROOT / "vectors" / "streams.json").read_text(encoding="ascii"))

pytestmark = pytest.mark.skipif(not DJIR.exists(), reason=f"console script not installed at {DJIR}")


def expected(vec: dict[str, Any], stats: bool) -> str:
    """What the driver must print for one streams.json vector."""
    lines = [dumps(o) for o in vec["output"]]
    if stats:
        lines.append(dumps({"stats": vec["stats"]}))
    return "".join(line + "\n" for line in lines)


def run(args: list[str], stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(DJIR), "decode", *args], input=stdin, capture_output=True, text=True, timeout=60, check=False
    )


MIXED = next(v for v in STREAMS if v["name"] == "everything mixed")
LEGACY = next(v for v in STREAMS if v["name"].startswith("legacy reply paired by SEQ"))


def test_decode_a_file_with_stats(tmp_path: Path) -> None:
    log = tmp_path / "session.log"
    log.write_text("\n".join(MIXED["input"]) + "\n", encoding="ascii")
    proc = run([str(log), "--stats"])
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == expected(MIXED, stats=True)
    assert proc.stderr == ""


def test_decode_stdin_without_stats() -> None:
    proc = run([], stdin="\n".join(LEGACY["input"]) + "\n")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == expected(LEGACY, stats=False)
    # The legacy reply was paired by SEQ and decoded to real units.
    reply = json.loads(proc.stdout.splitlines()[-1])
    assert reply["layout"] == "legacy" and reply["fields"]["yaw"] == 1.0


def test_decode_dash_is_stdin() -> None:
    proc = run(["-", "--stats"], stdin="\n".join(LEGACY["input"]) + "\n")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == expected(LEGACY, stats=True)


def test_binary_garbage_is_bad_lines_not_a_crash(tmp_path: Path) -> None:
    log = tmp_path / "binary.log"
    log.write_bytes(b"\xff\xfe\x00garbage\n223#AA1A\n")
    proc = run([str(log), "--stats"])
    assert proc.returncode == 0, proc.stderr
    out = [json.loads(line) for line in proc.stdout.splitlines()]
    assert out[0] == {"error": "bad_line", "line": 1}
    assert out[-1]["stats"]["bad_lines"] == 1 and out[-1]["stats"]["truncated"] == 1


def test_missing_file_is_a_usage_error(tmp_path: Path) -> None:
    proc = run([str(tmp_path / "nope.log")])
    assert proc.returncode == 2
    assert "nope.log" in proc.stderr


def test_max_len_option_is_range_checked() -> None:
    proc = run(["--max-len", "2000"], stdin="")
    assert proc.returncode == 2
    assert "--max-len" in proc.stderr


def test_lines_end_at_lf_only(tmp_path: Path) -> None:
    # Text mode split "aa1a\rxx" into two lines (universal newlines); the C driver reads
    # one line (a CR is whitespace), which is not valid hex.
    log = tmp_path / "cr.log"
    log.write_bytes(b"aa1a\rxx\r\n\n")
    proc = run([str(log), "--stats"])
    out = [json.loads(line) for line in proc.stdout.splitlines()]
    assert out[0] == {"error": "bad_line", "line": 1}
    assert out[-1]["stats"]["bad_lines"] == 1 and out[-1]["stats"]["truncated"] == 0
