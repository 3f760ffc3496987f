#!/usr/bin/env python3
"""``djir --help`` start-up time against a bare interpreter (target: <= 150 ms above
``python -c pass``, issue 14).

Runs each command ``RUNS`` times, alternating, and compares the fastest runs (the least
disturbed by other load on the machine), wall clock and CPU time (user + sys of the child).
Also prints what ``djir --help`` imports that it should not (python-can, asyncio, rich, the
client, the emulator). Run: ``.venv/bin/python bench/cli_startup_bench.py``.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from pathlib import Path

TARGET_MS = 150.0
RUNS = int(os.environ.get("DJIR_BENCH_RUNS", "20"))
DJIR = Path(sys.executable).with_name("djir")
HEAVY = ("can", "asyncio", "rich", "djir.client", "djir.emulator", "djir.transport")


def timed(cmd: list[str]) -> tuple[float, float]:
    """(wall seconds, child CPU seconds) of one run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> int:
    if not DJIR.exists():
        print(f"cli_startup: {DJIR} not found (run make setup)", file=sys.stderr)
        return 1
    bare = [sys.executable, "-c", "pass"]
    helpcmd = [str(DJIR), "--help"]
    base_wall, base_cpu, help_wall, help_cpu = [], [], [], []
    for _ in range(RUNS):
        w, c = timed(bare)
        base_wall.append(w)
        base_cpu.append(c)
        w, c = timed(helpcmd)
        help_wall.append(w)
        help_cpu.append(c)
    over_wall = (min(help_wall) - min(base_wall)) * 1000
    over_cpu = (min(help_cpu) - min(base_cpu)) * 1000
    print(f"python -c pass: fastest {min(base_wall) * 1000:.1f} ms wall, {min(base_cpu) * 1000:.1f} ms CPU")
    print(f"({RUNS} runs of each, alternating)")
    print(f"djir --help:    fastest {min(help_wall) * 1000:.1f} ms wall, {min(help_cpu) * 1000:.1f} ms CPU")
    print(f"djir --help costs {over_wall:.1f} ms wall, {over_cpu:.1f} ms CPU above a bare interpreter")
    probe = (
        "import sys\nsys.argv = ['djir', '--help']\nfrom djir.cli.main import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules), file=sys.stderr)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    heavy = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else ""
    print(f"heavy modules imported by djir --help: {heavy or 'none'}")
    ok = over_wall <= TARGET_MS and not heavy
    print(f"verdict: {'PASS' if ok else 'FAIL'} (target <= {TARGET_MS:.0f} ms above python -c pass, no heavy imports)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
