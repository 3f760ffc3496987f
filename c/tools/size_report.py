#!/usr/bin/env python3
"""Cross-compile libdjir with arm-none-eabi-gcc for Cortex-M0+ and Cortex-M4 at -Os and
print text/data/bss per object, then check the budgets:

  - CRC + framing + reassembler (djir_crc.o, djir_packet.o, djir_stream.o) with the small
    CRC tables: at most 3 KiB of flash on Cortex-M0+;
  - the whole library: at most 12 KiB of flash on Cortex-M0+;
  - one djir_client_t with the default pending table: at most 1 KiB of RAM.

    size_report.py [--check] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
SOURCES = sorted((HERE / "src").glob("*.c"))
CC = "arm-none-eabi-gcc"
FLAGS = [
    "-std=c99",
    "-Os",
    "-mthumb",
    "-ffunction-sections",
    "-fdata-sections",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wconversion",
    "-Wsign-conversion",
    "-Wshadow",
    "-Wcast-align",
]
TARGETS = {
    "cortex-m0plus": ["-mcpu=cortex-m0plus"],
    "cortex-m4": ["-mcpu=cortex-m4", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"],
}
CORE = ("djir_crc", "djir_packet", "djir_stream")
BUDGET_CORE = 3 * 1024
BUDGET_LIB = 12 * 1024
BUDGET_CLIENT_RAM = 1024
#: Optional modules: not part of the protocol library's budget (a firmware that does not
#: call them does not link them), each with a budget of its own.
OPTIONAL = {"djir_motion": 2 * 1024}


def size_of(objs: list[Path]) -> dict[str, tuple[int, int, int]]:
    out = subprocess.run(
        ["arm-none-eabi-size", "-B", *map(str, objs)], check=True, capture_output=True, text=True
    ).stdout
    res = {}
    for line in out.splitlines()[1:]:
        text, data, bss, _dec, _hex, name = line.split()
        res[Path(name).stem] = (int(text), int(data), int(bss))
    return res


def build(tmp: Path, cpu: str, small: bool) -> dict[str, tuple[int, int, int]]:
    objs = []
    defs = ["-DDJIR_CRC_SMALL_TABLES=1"] if small else ["-DDJIR_CRC_SMALL_TABLES=0"]
    out_dir = tmp / f"{cpu}-{'small' if small else 'full'}"
    out_dir.mkdir()
    for src in SOURCES:
        obj = out_dir / f"{src.stem}.o"
        subprocess.run(
            [CC, *FLAGS, *TARGETS[cpu], *defs, "-I", str(HERE / "include"), "-c", str(src), "-o", str(obj)], check=True
        )
        objs.append(obj)
    return size_of(objs)


def client_ram(tmp: Path, cpu: str) -> int:
    probe = tmp / "probe.c"
    probe.write_text('#include "djir_client.h"\ndjir_client_t probe_client;\n')
    obj = tmp / "probe.o"
    subprocess.run(
        [CC, *FLAGS, *TARGETS[cpu], "-I", str(HERE / "include"), "-c", str(probe), "-o", str(obj)], check=True
    )
    return size_of([obj])["probe"][2]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="fail when a budget is exceeded")
    ap.add_argument("--json", type=Path, help="write the figures as JSON")
    args = ap.parse_args()
    if shutil.which(CC) is None:
        print(f"{CC} not found: install gcc-arm-none-eabi and libnewlib-arm-none-eabi", file=sys.stderr)
        return 1
    figures: dict[str, object] = {}
    failures = []
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        for cpu in TARGETS:
            for small in (True, False):
                sizes = build(tmp, cpu, small)
                default = small == (cpu == "cortex-m0plus")
                label = (
                    f"{cpu}, -Os, {'small' if small else 'full'} CRC tables{' (the default here)' if default else ''}"
                )
                print(f"\n{label}")
                print(f"  {'object':<16}{'text':>7}{'data':>7}{'bss':>7}")
                tot = [0, 0, 0]
                for name, (text, data, bss) in sorted(sizes.items()):
                    print(f"  {name + '.o':<16}{text:>7}{data:>7}{bss:>7}")
                    tot = [tot[0] + text, tot[1] + data, tot[2] + bss]
                core = sum(sizes[n][0] + sizes[n][1] for n in CORE)
                lib = tot[0] + tot[1] - sum(sizes[n][0] + sizes[n][1] for n in OPTIONAL if n in sizes)
                print(f"  {'total':<16}{tot[0]:>7}{tot[1]:>7}{tot[2]:>7}")
                print(f"  flash: CRC+framing+reassembler {core} B, whole library {lib} B (without optional modules)")
                for name, budget in OPTIONAL.items():
                    if name in sizes:
                        opt = sizes[name][0] + sizes[name][1]
                        print(f"  optional {name}: {opt} B (budget {budget} B)")
                        if opt > budget:
                            failures.append(f"{cpu} {name} flash {opt} B > {budget} B")
                figures[f"{cpu}/{'small' if small else 'full'}"] = {
                    "objects": sizes,
                    "core_flash": core,
                    "lib_flash": lib,
                }
                if cpu == "cortex-m0plus" and small:  # the default configuration on Cortex-M0+
                    if core > BUDGET_CORE:
                        failures.append(f"core flash {core} B > {BUDGET_CORE} B")
                    if lib > BUDGET_LIB:
                        failures.append(f"library flash {lib} B > {BUDGET_LIB} B")
            ram = client_ram(tmp, cpu)
            figures[f"{cpu}/client_ram"] = ram
            print(f"\n{cpu}: RAM of one djir_client_t (default pending table): {ram} B")
            if ram > BUDGET_CLIENT_RAM:
                failures.append(f"{cpu} client RAM {ram} B > {BUDGET_CLIENT_RAM} B")
    print()
    print(
        f"budgets (Cortex-M0+): core <= {BUDGET_CORE} B with small tables, library <= {BUDGET_LIB} B, "
        f"client RAM <= {BUDGET_CLIENT_RAM} B: {'FAILED: ' + '; '.join(failures) if failures else 'all met'}"
    )
    if args.json:
        args.json.write_text(json.dumps(figures, indent=1))
    return 1 if failures and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
