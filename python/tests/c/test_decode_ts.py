"""The candump timestamp (``ts``) is byte-identical in ``c/build/djir-decode`` and
``djir decode`` on the edges of what counts as a candump line."""

from __future__ import annotations

import subprocess

from djir.decode import decode_lines

from .conftest import CBuild

EDGES = [
    "(1700000000.000000) can0 223#AA1A000300000000",
    "(1700000000.000100) can0 223#2211A2420E002000",
    "\t (00017.250) \v vcan0\f223#3000400001147B40",
    "(1700000000.000300) can0 223#97BE \r",
    "(1) can0 426#00",
    "(1.) can0 426#00",
    "(.5) can0 426#00",
    "(1700000000.5) 426#00",
    "(1700000000.5) can0 426#00 extra",
    "(1700000000.5)can0 426#00",
    "(1) can0 223#ABC",
    "(1) can0 12345678#00",
    "(1) can0 AA1A00",
    "(١٢) can0 426#00",
    "# (1) can0 426#00",
    "",
    "426#00",
]


def test_ts_edges_byte_identical(c_build: CBuild) -> None:
    text = "\n".join(EDGES) + "\n"
    res = subprocess.run([str(c_build.decode), "--stats"], input=text.encode(), capture_output=True, timeout=30)
    assert res.returncode == 0, res.stderr
    c_lines = res.stdout.decode("ascii").splitlines()
    py_lines = list(decode_lines(EDGES, stats=True))
    assert c_lines == py_lines
    with_ts = [line for line in py_lines if line.startswith('{"ts":')]
    assert [line.split('"')[3] for line in with_ts] == ["1700000000.000300", "1", "1", "1", "1"], with_ts
