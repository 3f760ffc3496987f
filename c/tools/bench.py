#!/usr/bin/env python3
"""`make -C c bench`: the C library's figures, each with the command that produced it.

- reassembler instructions per byte on a stream of valid packets, x86-64 -O2,
  valgrind --tool=callgrind (deterministic), fed in 4 KiB chunks and in 8-byte CAN frames;
  target <= 20 instructions/byte (aim 10);
- flash at -Os on Cortex-M0+ and RAM of one client (tools/size_report.py).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
BUILD = HERE / "build" / "bench"
TARGET_IPB = 20.0


def main() -> int:
    if shutil.which("valgrind") is None:
        print("valgrind not found (apt-get install valgrind)", file=sys.stderr)
        return 1
    BUILD.mkdir(parents=True, exist_ok=True)
    exe = BUILD / "bench_stream"
    srcs = [str(p) for p in sorted((HERE / "src").glob("*.c"))]
    ok = True
    for tables, defs in (
        ("default 256-entry CRC tables", []),
        ("-DDJIR_CRC_FAST=1 (slicing-by-4)", ["-DDJIR_CRC_FAST=1"]),
    ):
        cmd = [
            "gcc",
            "-std=c99",
            "-O2",
            "-g",
            *defs,
            "-I",
            str(HERE / "include"),
            str(HERE / "tools" / "bench_stream.c"),
            *srcs,
            "-o",
            str(exe),
        ]
        subprocess.run(cmd, check=True)
        print(f"reassembler, valid packets, x86-64 gcc -O2, {tables}:")
        ok = measure(exe) and ok
    print(
        "  command: make -C c bench (valgrind --tool=callgrind --toggle-collect=djir_stream_feed "
        "build/bench/bench_stream {whole|frames} 20000)"
    )
    print()
    size = subprocess.run([sys.executable, str(HERE / "tools" / "size_report.py")], capture_output=True, text=True)
    lines = size.stdout.splitlines()
    for line in lines:
        if line.startswith(("cortex", "  flash", "budgets")) or "RAM of one" in line:
            print(line)
    print("  command: python3 c/tools/size_report.py (per-object text/data/bss: make -C c cross)")
    return 0 if ok else 1


def measure(exe: Path) -> bool:
    ok = True
    for mode in ("whole", "frames"):
        run = [
            "valgrind",
            "--tool=callgrind",
            "--toggle-collect=djir_stream_feed",
            f"--callgrind-out-file={BUILD}/cg.{mode}",
            str(exe),
            mode,
            "20000",
        ]
        res = subprocess.run(run, capture_output=True, text=True)
        if res.returncode != 0:
            print(res.stdout, res.stderr, file=sys.stderr)
            return 1
        collected = int(re.search(r"Collected : (\d+)", res.stderr).group(1))
        nbytes = int(re.search(r"bytes=(\d+)", res.stdout).group(1))
        ipb = collected / nbytes
        label = "4 KiB chunks" if mode == "whole" else "8-byte CAN frames"
        verdict = "meets" if ipb <= TARGET_IPB else "ABOVE"
        print(
            f"  {label:<18} {collected:>10} instructions / {nbytes} bytes = {ipb:5.2f} instructions/byte "
            f"({verdict} the target <= {TARGET_IPB:.0f}; aim 10)"
        )
        if mode == "whole":
            ok = ok and ipb <= TARGET_IPB
    return ok


if __name__ == "__main__":
    sys.exit(main())
