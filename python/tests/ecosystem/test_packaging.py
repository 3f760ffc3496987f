"""The Python package as PyPI users get it: the wheel and the sdist are built (offline, with
the setuptools of this environment), pass ``twine check --strict``, carry the metadata a PyPI
page shows (licence in SPDX form with the LICENSE file, URLs, classifiers, the real README
as long description, the extras), and the wheel installed into a fresh venv runs
``djir --sim version``."""

from __future__ import annotations

import email.parser
import os
import re
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
PYDIR = REPO / "python"


@pytest.fixture(scope="module")
def dist(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, str]:
    out = tmp_path_factory.mktemp("dist")
    r = subprocess.run(
        [sys.executable, "-m", "build", "--no-isolation", "--sdist", "--wheel", "--outdir", str(out), str(PYDIR)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    (wheel,) = out.glob("djir-*.whl")
    (sdist,) = out.glob("djir-*.tar.gz")
    return wheel, sdist, r.stdout + r.stderr


def test_build_has_no_setuptools_warnings(dist: tuple[Path, Path, str]) -> None:
    log = dist[2]
    assert "Warning" not in log and "!!" not in log, log[-3000:]


def test_twine_check_strict(dist: tuple[Path, Path, str]) -> None:
    wheel, sdist, _ = dist
    r = subprocess.run(
        [sys.executable, "-m", "twine", "check", "--strict", str(wheel), str(sdist)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.count("PASSED") == 2, r.stdout


def test_wheel_metadata(dist: tuple[Path, Path, str]) -> None:
    wheel = dist[0]
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        meta_name = next(n for n in names if n.endswith(".dist-info/METADATA"))
        meta = email.parser.Parser().parsestr(z.read(meta_name).decode())
        license_files = [n for n in names if re.search(r"\.dist-info/licenses/LICENSE$", n)]
        assert license_files, names
        assert z.read(license_files[0]) == (REPO / "LICENSE").read_bytes()
        assert "djir/py.typed" in names
        assert not [n for n in names if "/tests/" in n or n.startswith("tests/")]
    assert meta["Metadata-Version"] >= "2.4"
    assert meta["License-Expression"] == "MIT"
    assert meta.get_all("License-File") == ["LICENSE"]
    assert meta["Author"] or meta["Author-email"]
    assert meta["Maintainer"] or meta["Maintainer-email"]
    urls = dict(u.split(", ", 1) for u in meta.get_all("Project-URL"))
    assert {"Homepage", "Documentation", "Source", "Issues"} <= set(urls)
    classifiers = meta.get_all("Classifier")
    assert "Typing :: Typed" in classifiers and "Programming Language :: Python :: 3.10" in classifiers
    assert not [c for c in classifiers if c.startswith("License ::")], "SPDX expression replaces licence classifiers"
    assert meta["Description-Content-Type"] == "text/markdown"
    body = meta.get_payload()
    assert body.strip() == (PYDIR / "README.md").read_text().strip()
    assert len(body.splitlines()) > 40, "the long description is the real README"
    extras = set(meta.get_all("Provides-Extra"))
    assert {"test", "dev", "gs-usb", "pcan"} <= extras
    requires = meta.get_all("Requires-Dist")
    assert any(r.startswith("python-can[gs-usb]") and "gs-usb" in r for r in requires)
    test_reqs = [r for r in requires if 'extra == "test"' in r]
    assert not [r for r in test_reqs if r.startswith(("ruff", "mypy"))], "linters belong in dev, not test"
    dev_reqs = [r for r in requires if 'extra == "dev"' in r]
    assert any(r.startswith("ruff") for r in dev_reqs) and any(r.startswith("mypy") for r in dev_reqs)


def test_python_license_copy_matches_the_repository_license() -> None:
    assert (PYDIR / "LICENSE").read_bytes() == (REPO / "LICENSE").read_bytes()


def test_sdist_contents(dist: tuple[Path, Path, str]) -> None:
    with tarfile.open(dist[1]) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    assert {"LICENSE", "README.md", "pyproject.toml", "src/djir/__init__.py", "src/djir/py.typed"} <= names


def test_wheel_in_a_fresh_venv_runs_djir_sim_version(dist: tuple[Path, Path, str], tmp_path: Path) -> None:
    """Offline: the fresh venv gets the wheel without its dependencies, and sees this
    environment's python-can, click and rich through a .pth line (which does not run this
    environment's editable-install hook, so djir itself can only come from the wheel)."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    py = venv / "bin" / "python"
    r = subprocess.run(
        [str(py), "-m", "pip", "install", "--quiet", "--no-index", "--no-deps", str(dist[0])],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    site = subprocess.run(
        [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    Path(site, "deps-from-test-env.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("DJIR_", "CAN_", "PYTHON"))}
    env["HOME"] = str(tmp_path)
    r = subprocess.run(
        [str(py), "-c", "import djir, sys; print(djir.__file__); print('click' in sys.modules)"],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    where, click_loaded = r.stdout.split()
    assert Path(where).is_relative_to(venv), where
    assert click_loaded == "False", "import djir must not load the CLI's click"
    r = subprocess.run(
        [str(venv / "bin" / "djir"), "--sim", "version"], capture_output=True, text=True, env=env, timeout=60
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(r"\d+\.\d+\.\d+\.\d+", r.stdout), r.stdout


def test_python_readme_code_blocks_are_the_tested_snippets() -> None:
    """python/README.md (the PyPI page) follows the docs convention: its code blocks are
    copies of docs/snippets files that the docs tests run, or marked illustrations."""
    text = (PYDIR / "README.md").read_text()
    blocks = re.findall(r"(<!-- (?:snippet: (\S+)|illustration) -->\n)?```\w*\n(.*?)```", text, re.S)
    assert len(blocks) >= 3
    for marker, path, body in blocks:
        assert marker, f"unmarked code block in python/README.md:\n{body}"
        if path:
            assert body in (REPO / path).read_text(), f"python/README.md block differs from {path}"
