"""Outside the keyframe sampler (djir_motion.c, floating point by nature, and a separate
object the linker only pulls when it is called), the double unit-conversion helpers are the
only floating point in libdjir: a Cortex-M0+ build pulls the soft-float routines
(__aeabi_d*) through them, and DJIR_NO_DOUBLE leaves them out so the rest links without any."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from .conftest import C_DIR

#: Floating point by design (spline sampling of keyframes); not part of the protocol core.
FLOAT_MODULES = {"djir_motion"}


def _undefined(tmp_path: Path, *defines: str) -> set[str]:
    if shutil.which("arm-none-eabi-gcc") is None:
        pytest.fail("arm-none-eabi-gcc is missing (tools/install-system-deps.sh installs it)")
    syms: set[str] = set()
    for src in sorted((C_DIR / "src").glob("*.c")):
        if src.stem in FLOAT_MODULES:
            continue
        obj = tmp_path / (src.stem + ".o")
        subprocess.run(
            ["arm-none-eabi-gcc", "-std=c99", "-Os", "-mthumb", "-mcpu=cortex-m0plus", "-Wall", "-Werror",
             *defines, f"-I{C_DIR / 'include'}", "-c", str(src), "-o", str(obj)],
            check=True,
            timeout=120,
        )  # fmt: skip
        out = subprocess.run(["arm-none-eabi-nm", "-u", str(obj)], check=True, capture_output=True, text=True)
        syms |= {line.split()[-1] for line in out.stdout.splitlines() if line.strip()}
    return syms


def test_soft_float_only_through_the_double_helpers(tmp_path: Path) -> None:
    default = {s for s in _undefined(tmp_path) if s.startswith("__aeabi_d")}
    assert default, "the double helpers should need soft-float on Cortex-M0+ (else the docs are wrong)"
    without = _undefined(tmp_path, "-DDJIR_NO_DOUBLE")
    assert not [s for s in without if s.startswith(("__aeabi_d", "__aeabi_f"))], without
    header = (C_DIR / "include" / "djir_commands.h").read_text()
    assert "#ifndef DJIR_NO_DOUBLE" in header
