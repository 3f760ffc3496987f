#!/usr/bin/env python3
"""`make -C c bench`: the C library's figures, each with the command that produced it.

- reassembler instructions per byte on a stream of valid packets, x86-64 gcc -O2,
  valgrind --tool=callgrind (deterministic), fed in 4 KiB chunks and one 8-byte CAN frame
  per call; targets (issue 14): <= 12 instructions/byte in chunks and <= 16 per byte frame
  by frame, for the default host build (slicing CRC tables on 64-bit hosts); the 256-entry
  tables (the default on 32-bit targets) and the -Os build are printed for reference;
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
TARGETS = {"whole": 12.0, "frames": 16.0}


def main() -> int:
    if shutil.which("valgrind") is None:
        print("valgrind not found (apt-get install valgrind)", file=sys.stderr)
        return 1
    BUILD.mkdir(parents=True, exist_ok=True)
    exe = BUILD / "bench_stream"
    srcs = [str(p) for p in sorted((HERE / "src").glob("*.c"))]
    ok = True
    for tables, defs, judged in (
        ("the default host build (slicing-by-4 CRC32 tables on 64-bit)", [], True),
        ("-DDJIR_CRC_FAST=0 (256-entry tables, the default on 32-bit targets)", ["-DDJIR_CRC_FAST=0"], False),
        ("-Os (no reassembler fast paths, as on microcontrollers)", ["-Os"], False),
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
        print(f"reassembler, valid packets, x86-64 gcc, {tables}:")
        ok = measure(exe, judged) and ok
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
    print()
    print(f"verdict: {'all targets met' if ok else 'a target is NOT met'}")
    return 0 if ok else 1


def measure(exe: Path, judged: bool) -> bool:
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
            return False
        collected = int(re.search(r"Collected : (\d+)", res.stderr).group(1))
        nbytes = int(re.search(r"bytes=(\d+)", res.stdout).group(1))
        ipb = collected / nbytes
        target = TARGETS[mode]
        label = "4 KiB chunks" if mode == "whole" else "8-byte CAN frames"
        if judged:
            verdict = f"{'meets' if ipb <= target else 'ABOVE'} the target <= {target:.0f}"
            ok = ok and ipb <= target
        else:
            verdict = f"reference; the target <= {target:.0f} applies to the default host build"
        print(f"  {label:<18} {collected:>10} instructions / {nbytes} bytes = {ipb:5.2f} instructions/byte ({verdict})")
    return ok


if __name__ == "__main__":
    sys.exit(main())
