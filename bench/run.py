#!/usr/bin/env python3
"""``make bench``: run every ``bench/*_bench.py`` in turn, then the C benchmarks.

Each script prints its own figures. This runner uses the interpreter it was started with
(``make bench`` passes the project's venv), runs the scripts in name order, and then, if
``c/Makefile`` exists, ``make -C c bench``. It exits non-zero if any of them failed, after
running the rest.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


#: A benchmark that runs longer than this is stopped and reported as failed, so one hung
#: script cannot hang ``make bench`` (override with DJIR_BENCH_TIMEOUT, in seconds).
TIMEOUT = float(os.environ.get("DJIR_BENCH_TIMEOUT", "900"))


def run(cmd: list[str], label: str) -> bool:
    print(f"== {label}", flush=True)
    t0 = time.perf_counter()
    # Own process group, so a timeout stops the whole tree (make -C c bench spawns more).
    proc = subprocess.Popen(cmd, cwd=ROOT, start_new_session=True)
    try:
        rc = proc.wait(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        rc = -1
    except KeyboardInterrupt:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait()
        raise
    status = "ok" if rc == 0 else ("TIMED OUT" if rc == -1 else f"FAILED (exit {rc})")
    print(f"== {label}: {status} in {time.perf_counter() - t0:.1f} s\n", flush=True)
    return rc == 0


def main() -> int:
    failed: list[str] = []
    scripts = sorted(HERE.glob("*_bench.py"))
    if not scripts:
        print("bench/: no *_bench.py scripts found", file=sys.stderr)
        return 1
    for script in scripts:
        if not run([sys.executable, str(script)], script.name):
            failed.append(script.name)
    if (ROOT / "c" / "Makefile").exists():
        make = shutil.which("make") or "make"
        env_python = os.environ.get("PYTHON", sys.executable)
        if not run([make, "-C", "c", "bench", f"PYTHON={env_python}"], "make -C c bench"):
            failed.append("c bench")
    if failed:
        print(f"bench: failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
