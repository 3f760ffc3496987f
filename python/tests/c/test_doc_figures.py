"""The flash and RAM sizes quoted in c/README.md and docs/c.md are what
c/tools/size_report.py measures now (issue 9, item 5: they had drifted).

The documented figures come from arm-none-eabi-gcc 12 (Debian bookworm, what CI installs):
with that major version they must match exactly; another compiler emits different code,
so there they must agree within 5%, the only tolerance (docs/c.md, "Figures").
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import C_DIR, REPO

DOCUMENTED_GCC_MAJOR = 12
TOLERANCE = 0.05
ARM_GCC = "arm-none-eabi-gcc"


@pytest.fixture(scope="module")
def figures(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    if shutil.which(ARM_GCC) is None:
        pytest.fail(f"{ARM_GCC} not found: CI installs gcc-arm-none-eabi (.ci/run)")
    out = tmp_path_factory.mktemp("sizes") / "sizes.json"
    subprocess.run(
        [sys.executable, str(C_DIR / "tools" / "size_report.py"), "--json", str(out)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    data: dict[str, object] = json.loads(out.read_text())
    return data


def gcc_major() -> int:
    out = subprocess.run([ARM_GCC, "-dumpversion"], capture_output=True, text=True, check=True).stdout
    return int(out.strip().split(".")[0])


def measured(figures: dict[str, object], config: str, key: str | None = None) -> int:
    value = figures[config]
    if key is not None:
        assert isinstance(value, dict)
        value = value[key]
    assert isinstance(value, int)
    return value


def quoted(path: Path, pattern: str) -> list[tuple[str, ...]]:
    text = " ".join(path.read_text().split())  # prose wraps anywhere
    found = re.findall(pattern, text)
    assert found, f"{path.relative_to(REPO)}: no text matches {pattern!r} (reworded? update this test)"
    return [f if isinstance(f, tuple) else (f,) for f in found]


def claims(figures: dict[str, object]) -> list[tuple[str, int, int]]:
    """(where, quoted, measured) for every size the two documents quote."""
    c_md = REPO / "docs" / "c.md"
    readme = C_DIR / "README.md"
    out: list[tuple[str, int, int]] = []
    for cpu, tables, core, lib in quoted(
        c_md,
        r"(cortex-m0plus|cortex-m4), -Os, (small|full) CRC tables[^:]*?"
        r" flash: CRC\+framing\+reassembler (\d+) B, whole library (\d+) B",
    ):
        config = f"{cpu}/{tables}"
        out.append((f"docs/c.md {config} core", int(core), measured(figures, config, "core_flash")))
        out.append((f"docs/c.md {config} library", int(lib), measured(figures, config, "lib_flash")))
    ram_line = r"(cortex-m0plus|cortex-m4): RAM of one djir_client_t \(default pending table\): (\d+) B"
    for cpu, ram in quoted(c_md, ram_line):
        out.append((f"docs/c.md {cpu} client RAM", int(ram), measured(figures, f"{cpu}/client_ram")))
    ((core, lib),) = quoted(c_md, r"CRC \+ framing \+ reassembler take (\d+) B and the whole library (\d+) B")
    out.append(("docs/c.md prose core", int(core), measured(figures, "cortex-m0plus/small", "core_flash")))
    out.append(("docs/c.md prose library", int(lib), measured(figures, "cortex-m0plus/small", "lib_flash")))
    ((full,),) = quoted(c_md, r"\((\d+) B in all, above 12 KiB\)")
    out.append(("docs/c.md full tables", int(full), measured(figures, "cortex-m0plus/full", "lib_flash")))
    for where, pattern in (
        ("docs/c.md prose RAM", r"receive buffer is (\d+) B of RAM"),
        ("docs/c.md layers table", r"`djir_client_t` \((\d+) B on Cortex-M0\+\)"),
        ("c/README.md RAM", r"RAM, one `djir_client_t`, default pending table \(Cortex-M0\+\) \| (\d+) B"),
    ):
        for (ram,) in quoted(c_md if where.startswith("docs") else readme, pattern):
            out.append((where, int(ram), measured(figures, "cortex-m0plus/client_ram")))
    ((core,),) = quoted(readme, r"CRC \+ framing \+ reassembler \(small tables, the default there\) \| (\d+) B")
    out.append(("c/README.md core", int(core), measured(figures, "cortex-m0plus/small", "core_flash")))
    ((lib,),) = quoted(readme, r"whole library \(small tables\) \| (\d+) B")
    out.append(("c/README.md library", int(lib), measured(figures, "cortex-m0plus/small", "lib_flash")))
    return out


def test_documented_sizes_are_the_size_report(figures: dict[str, object]) -> None:
    exact = gcc_major() == DOCUMENTED_GCC_MAJOR
    found = claims(figures)
    assert len(found) == 18  # every quoted size: a reworded sentence must be matched again
    wrong = [
        f"{where}: quoted {q} B, size_report.py says {m} B"
        for where, q, m in found
        if (q != m if exact else abs(q - m) > TOLERANCE * m)
    ]
    assert not wrong, ("exactly" if exact else f"within {TOLERANCE:.0%}") + ":\n" + "\n".join(wrong)
