"""tools/install-system-deps.sh, which `make test` and .ci/run run first: with a way to
install (root or password-less sudo) it installs what is missing; without one it stops at
once with one line naming the missing packages and the command that installs them."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
SCRIPT = REPO / "tools" / "install-system-deps.sh"


@pytest.fixture
def tmp_path() -> Iterator[Path]:
    """A directory the unprivileged user can read (pytest's own is private to root)."""
    with tempfile.TemporaryDirectory(prefix="djir-sysdeps-") as d:
        os.chmod(d, 0o755)
        yield Path(d)


def _readable_copy(tmp_path: Path, *names: str) -> Path:
    """Copies of the repository files an unprivileged user must read (the checkout may sit
    under a private home such as /root)."""
    for name in names:
        dest = tmp_path / name
        dest.parent.mkdir(parents=True, exist_ok=True)
        os.chmod(dest.parent, 0o755)
        shutil.copy(REPO / name, dest)
        dest.chmod(0o755)
    return tmp_path


def _run(tmp_path: Path, packages: str, *args: str, as_nobody: bool = False) -> subprocess.CompletedProcess[str]:
    listing = tmp_path / "packages.txt"
    listing.write_text(packages)
    listing.chmod(0o644)
    env = dict(os.environ, DJIR_PACKAGES=str(listing), PATH="/usr/bin:/bin")
    script = _readable_copy(tmp_path, "tools/install-system-deps.sh") / "tools" / "install-system-deps.sh"
    cmd = ["sh", str(script), *args]
    if as_nobody:
        if os.geteuid() != 0 or shutil.which("setpriv") is None:
            pytest.skip("needs root and setpriv to run the script as an unprivileged user")
        cmd = ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", *cmd]
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=60)


def test_everything_present_is_silent(tmp_path: Path) -> None:
    r = _run(tmp_path, "# comment\n\nsh-pkg sh\nroot-file /bin/s*\npython py:json\n")
    assert (r.returncode, r.stdout, r.stderr) == (0, "", "")


def test_missing_without_a_way_to_install_is_one_line_naming_packages_and_command(tmp_path: Path) -> None:
    t0 = time.monotonic()
    r = _run(
        tmp_path,
        "present sh  # a comment\nfoo-tools djir-no-such-command\n"
        "libbar-dev /no/such/dir/*.a\nbaz py:djir_no_such_module\n",
        as_nobody=True,
    )
    assert time.monotonic() - t0 < 5
    assert r.returncode == 1
    assert r.stdout == ""
    lines = r.stderr.splitlines()
    assert len(lines) == 1, r.stderr
    assert "missing system packages: foo-tools libbar-dev baz" in lines[0]
    assert "apt-get install -y --no-install-recommends foo-tools libbar-dev baz" in lines[0]
    assert "present" not in lines[0].replace("missing", "")


def test_check_only_never_installs(tmp_path: Path) -> None:
    r = _run(tmp_path, "foo-tools djir-no-such-command\n", "--check")
    assert r.returncode == 1
    assert "missing system packages: foo-tools;" in r.stderr
    assert "installing" not in r.stderr


def test_make_test_stops_in_its_first_second_when_packages_are_missing(tmp_path: Path) -> None:
    """The sysdeps step comes before setup, lint and every suite."""
    if os.geteuid() != 0 or shutil.which("setpriv") is None:
        pytest.skip("needs root and setpriv to run make as an unprivileged user")
    listing = tmp_path / "packages.txt"
    listing.write_text("foo-tools djir-no-such-command\n")
    listing.chmod(0o644)
    env = dict(os.environ, DJIR_PACKAGES=str(listing), PATH="/usr/bin:/bin")
    tree = _readable_copy(tmp_path, "Makefile", "tools/install-system-deps.sh")
    t0 = time.monotonic()
    r = subprocess.run(
        ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", "make", "-s", "-C", str(tree), "test"],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert time.monotonic() - t0 < 3
    assert r.returncode != 0
    assert "missing system packages: foo-tools;" in r.stderr
    assert r.stdout == ""


def test_the_shipped_list_parses_and_names_the_shared_packages() -> None:
    names = []
    for line in (REPO / "tools" / "system-packages.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            pkg, probe = line.split()[:2]
            assert probe.startswith(("/", "py:")) or "/" not in probe, line
            names.append(pkg)
    for pkg in ("clang", "cmake", "gcc-arm-none-eabi", "tshark", "chromium", "clang-format"):
        assert pkg in names
    ci = (REPO / ".ci" / "run").read_text()
    assert "tools/install-system-deps.sh" in ci
