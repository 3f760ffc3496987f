"""Every code block in README.md and docs/*.md is taken from a file that a test runs.

The convention (docs/README.md explains it to writers):

* ``<!-- snippet: PATH -->`` on the line before a fenced block: the block's lines appear,
  contiguous and verbatim (trailing spaces ignored), in ``PATH`` (relative to the repo
  root). ``PATH`` must be run by a test: either it lives in ``docs/snippets/`` (this module
  runs every ``.sh`` and ``.py`` there against the emulator), or its path appears in a
  file under ``python/tests/`` or ``c/`` (the test or build file that runs it).
* ``<!-- illustration -->`` before a block marks text that is not code to run: output
  samples, wiring diagrams, commands that need real hardware (``ip link ...``). Python and C
  blocks can never be illustrations.

A document must follow the convention once it uses it (one snippet marker) or when this
project's CLI/docs engineer owns it; other documents are reported (skipped), not failed.

Snippets run against the emulator with no change: a ``sitecustomize`` module on
``PYTHONPATH`` starts an emulator on a private virtual bus and points every non-virtual
``can.Bus(...)`` at it, so ``--interface socketcan --channel can0`` in a doc reaches the
emulator exactly as it would reach a gimbal.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
SNIPPETS = ROOT / "docs" / "snippets"
OWNED = {"README.md", "docs/hardware.md", "docs/troubleshooting.md", "docs/protocol.md", "docs/cli.md"}
DOCS = sorted({ROOT / "README.md", *(ROOT / "docs").glob("*.md")})

_FENCE = re.compile(r"^(\s*)(```+|~~~+)\s*([\w+-]*)")
_MARK = re.compile(r"^<!--\s*(snippet:\s*(?P<path>\S+)|(?P<ill>illustration))\s*-->\s*$")


@dataclass
class Block:
    doc: str
    line: int
    lang: str
    text: list[str]
    marker: str | None  # "snippet" / "illustration" / None
    path: str | None


def blocks(doc: Path) -> list[Block]:
    lines = doc.read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, lang, start = m.group(2), m.group(3), i
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        prev = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        mark = _MARK.match(prev.strip())
        marker = None if mark is None else ("illustration" if mark.group("ill") else "snippet")
        path = mark.group("path") if mark is not None else None
        indent = len(m.group(1))
        body = [ln[indent:] if ln[:indent].strip() == "" else ln for ln in lines[start + 1 : j]]
        out.append(Block(str(doc.relative_to(ROOT)), start + 1, lang.lower(), body, marker, path))
        i = j + 1
    return out


def _run_by_a_test(rel: str) -> bool:
    if rel.startswith("docs/snippets/"):
        return True
    for base in (ROOT / "python" / "tests", ROOT / "c"):
        for f in base.rglob("*"):
            if any(part.startswith("build") for part in f.relative_to(ROOT).parts):
                continue  # build output names sources, it does not test them
            if (
                f.is_file()
                and f.suffix in (".py", ".txt", ".cmake", ".c", ".sh", ".mk", "")
                and f.stat().st_size < 500_000
            ):
                try:
                    text = f.read_text(encoding="utf-8", errors="ignore")
                except OSError:
                    continue
                if rel in text or (rel.startswith("c/") and rel[2:] in text):
                    return True
    return False


def _contains(haystack: list[str], needle: list[str]) -> bool:
    hay = [ln.rstrip() for ln in haystack]
    ned = [ln.rstrip() for ln in needle]
    while ned and not ned[-1]:
        ned.pop()
    if not ned:
        return False
    n = len(ned)
    return any(hay[k : k + n] == ned for k in range(len(hay) - n + 1))


def problems(doc: Path) -> tuple[list[str], bool]:
    """What is wrong with a document's blocks, and whether it uses the convention."""
    found: list[str] = []
    bs = blocks(doc)
    adopted = any(b.marker == "snippet" for b in bs)
    for b in bs:
        where = f"{b.doc}:{b.line}"
        if b.marker is None:
            found.append(f"{where}: ```{b.lang} block has no <!-- snippet: PATH --> or <!-- illustration --> marker")
        elif b.marker == "illustration":
            if b.lang in ("python", "py", "c", "h", "cpp"):
                found.append(f"{where}: a {b.lang} block cannot be an illustration; take it from a tested file")
        else:
            assert b.path is not None
            src = ROOT / b.path
            if not src.is_file():
                found.append(f"{where}: snippet source {b.path} does not exist")
                continue
            if not _contains(src.read_text(encoding="utf-8").splitlines(), b.text):
                found.append(f"{where}: block is not verbatim in {b.path}")
            if not _run_by_a_test(b.path):
                found.append(f"{where}: {b.path} is not run by any test (not in docs/snippets/, not named by a test)")
    return found, adopted


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_code_blocks_come_from_tested_files(doc: Path) -> None:
    found, adopted = problems(doc)
    rel = str(doc.relative_to(ROOT))
    if found and not adopted and rel not in OWNED:
        pytest.skip(f"{rel} does not use the snippet convention yet: {len(found)} unmarked block(s)")
    assert not found, "\n".join(found)


def test_the_checker_catches_what_it_should(tmp_path: Path) -> None:
    """A checker that cannot fail is a defect: feed it a bad document."""
    doc = ROOT / "docs" / "snippets" / "_checker_selftest.md"
    doc.write_text(
        "```sh\ndjir version\n```\n\n<!-- snippet: docs/snippets/readme_cli.sh -->\n```sh\nnot in there\n```\n"
        "\n<!-- illustration -->\n```python\nprint(1)\n```\n\n<!-- snippet: nowhere/missing.sh -->\n```sh\nx\n```\n",
        encoding="utf-8",
    )
    try:
        found, adopted = problems(doc)
    finally:
        doc.unlink()
    assert adopted
    assert len(found) == 4
    assert "no <!-- snippet" in found[0] and "not verbatim" in found[1]
    assert "cannot be an illustration" in found[2] and "does not exist" in found[3]


# --- running the snippets ----------------------------------------------------------------

SITECUSTOMIZE = """
import uuid
import can
from djir.emulator import Emulator

_channel = "docs-snippet-" + uuid.uuid4().hex
_real_bus = can.Bus


# The adapters the documents name; any other channel (a deliberately missing one) stays real.
_DOC_CHANNELS = {"can0", "/dev/ttyACM0", "PCAN_USBBUS1"}


def _to_emulator(*args, **kwargs):
    if kwargs.get("interface") == "virtual" or str(kwargs.get("channel")) not in _DOC_CHANNELS:
        return _real_bus(*args, **kwargs)
    return _real_bus(interface="virtual", channel=_channel)


_emulator = Emulator(_real_bus(interface="virtual", channel=_channel)).start()
can.Bus = _to_emulator
"""


@pytest.fixture(scope="module")
def snippet_env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    site = tmp_path_factory.mktemp("site")
    (site / "sitecustomize.py").write_text(SITECUSTOMIZE, encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("DJIR_", "CAN_"))}
    env["PYTHONPATH"] = os.pathsep.join([str(site), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    env["HOME"] = str(site)
    env["COLUMNS"] = "120"
    return env


SCRIPTS = sorted(p for p in SNIPPETS.glob("*") if p.suffix in (".sh", ".py")) if SNIPPETS.is_dir() else []


def _run(script: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    cmd = ["bash", "-euo", "pipefail", str(script)] if script.suffix == ".sh" else [sys.executable, str(script)]
    return subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=90)


def test_snippets_run(snippet_env: dict[str, str]) -> None:
    """All at once (they mostly wait for the emulated gimbal to move), failures listed together."""
    assert SCRIPTS, "docs/snippets/ has no scripts"
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(zip(SCRIPTS, pool.map(lambda s: _run(s, snippet_env), SCRIPTS), strict=True))
    failed = [f"{s.name} exit {p.returncode}:\n{p.stdout}\n{p.stderr}" for s, p in results if p.returncode != 0]
    assert not failed, "\n\n".join(failed)
    outputs = {s.name: p.stdout for s, p in results}
    # The documented outputs hold: the sample packet, and each error's exit code.
    if "cli_tools.sh" in outputs:
        assert "aa 1a 00 03 00 00 00 00 22 11 a2 42" in outputs["cli_tools.sh"]
    if "cli_errors.sh" in outputs:
        assert [ln for ln in outputs["cli_errors.sh"].splitlines() if ln.startswith("exit")] == [
            "exit 2",
            "exit 3",
            "exit 4",
        ]


def test_readme_c_example_builds_and_prints_what_djir_frame_prints(tmp_path: Path) -> None:
    """docs/snippets/readme_example.c against libdjir's sources, strict warnings, and its
    output compared with the Python implementation's."""
    import shutil

    cc = shutil.which("cc") or shutil.which("gcc")
    sources = sorted((ROOT / "c" / "src").glob("*.c"))
    if cc is None or not sources or not (ROOT / "c" / "include" / "djir.h").is_file():
        pytest.skip("no C compiler or no libdjir sources in c/")
    exe = tmp_path / "readme_example"
    flags = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Wconversion", "-Werror"]
    cmd = [cc, *flags, "-I", str(ROOT / "c" / "include"), str(SNIPPETS / "readme_example.c"), *map(str, sources)]
    build = subprocess.run(
        [*cmd, "-o", str(exe)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert build.returncode == 0, build.stderr
    got = subprocess.run([str(exe)], capture_output=True, text=True, timeout=10)
    assert got.returncode == 0, got.stderr
    djir = Path(sys.executable).with_name("djir")
    args = ["frame", "position_control", "--yaw", "3.2", "--roll", "4.8", "--pitch", "6.4"]
    want = subprocess.run(
        [str(djir), *args, "--time-for-action", "2", "--seq", "0x1122", "--can"],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert got.stdout == want.stdout and got.stdout.startswith("223#AA1A0003")
