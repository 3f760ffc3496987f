"""libdjir installs and is usable the three ways c/README.md shows: find_package(djir),
pkg-config, and copying the sources (c/tests/install_test.sh, which docs/c.md quotes, building
the consumer project c/tests/consumer/CMakeLists.txt and c/tests/consumer/main.c)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from .conftest import C_DIR


def test_install_find_package_pkg_config_and_copied_sources(tmp_path: Path) -> None:
    for tool in ("cmake", "cc", "pkg-config"):
        if shutil.which(tool) is None:
            pytest.fail(f"{tool} is missing (.ci/run installs it)")
    res = subprocess.run(
        ["sh", str(C_DIR / "tests" / "install_test.sh"), str(tmp_path)], capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert "find_package, pkg-config and copied sources all print the sample packet" in res.stdout
    assert "<djir/djir.h>, the installed LICENSE and the shared library (libdjir.so.0." in res.stdout
    prefix = tmp_path / "prefix"
    assert (prefix / "include" / "djir" / "djir.h").exists()
    assert list(prefix.glob("lib*/**/cmake/djir/djirConfig.cmake")), "no CMake package config installed"
    assert list(prefix.glob("lib*/**/pkgconfig/djir.pc")), "no pkg-config file installed"
    assert (prefix / "bin" / "djir-decode").exists()
