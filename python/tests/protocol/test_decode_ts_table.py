"""``djir decode`` keeps each candump line's timestamp (``ts``, the text as written) in every
object that line produces, and prints a table for people with ``--table``. The C driver's
byte-identical ``ts`` is held by vectors/streams.json (tests/c)."""

from __future__ import annotations

import json

from click.testing import CliRunner

from djir.cli.decode_cmd import decode_cmd
from djir.decode import decode_lines, line_timestamp

SAMPLE = [
    "(1700000000.000000) can0 223#AA1A000300000000",
    "(1700000000.000100) can0 223#2211A2420E002000",
    "(1700000000.000200) can0 223#3000400001147B40",
    "  (0001700000000.000300)\tvcan1   223#97BE  ",
    "(17.5) can0 426#00",
    "223#AA",
    "(1) can0 223#ABC",
]


def test_ts_is_the_completing_lines_timestamp_verbatim() -> None:
    out = [json.loads(x) for x in decode_lines(SAMPLE)]
    assert out[0]["ts"] == "0001700000000.000300" and out[0]["name"] == "position_control"
    assert next(iter(out[0])) == "ts"
    assert out[1] == {"ts": "17.5", "error": "foreign_id", "can_id": 0x426}
    assert out[2] == {"ts": "1", "error": "bad_line", "line": 7}  # a candump line with a bad frame
    assert all("ts" not in o for o in out[3:])  # flushed at end of input: no line of its own


def test_only_candump_lines_have_a_timestamp() -> None:
    assert line_timestamp("(1700000000.5) can0 223#AA") == "1700000000.5"
    assert line_timestamp("223#AA") is None
    assert line_timestamp("(1700000000.5) 223#AA") is None  # no interface: not a candump line
    assert line_timestamp("(1.) can0 223#AA") is None
    assert line_timestamp("AA 1A 00") is None


def test_table_mode() -> None:
    r = CliRunner().invoke(decode_cmd, ["--table", "--stats", "-"], input="\n".join(SAMPLE) + "\n")
    assert r.exit_code == 0, r.output
    rows = r.output.splitlines()
    assert rows[0].split() == ["ts", "id", "kind", "seq", "name", "fields"]
    assert rows[1].split()[:5] == ["0001700000000.000300", "223", "command", "4386", "position_control"]
    assert "yaw=3.2" in rows[1] and "absolute=true" in rows[1]
    assert rows[2].split() == ["17.5", "426", "error", "foreign_id"]
    assert rows[3].split()[:4] == ["1", "-", "error", "bad_line"]
    assert rows[-1].startswith("stats: packets=1 ")
