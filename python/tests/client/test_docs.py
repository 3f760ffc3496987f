"""docs/python.md shows only code that runs: every ```python block is marked
``<!-- snippet: PATH -->`` (the project's convention, docs/README.md) and is copied,
contiguous and verbatim, from PATH, which must be one of the files below, all run by the
client tests against the emulator."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
DOC = ROOT / "docs" / "python.md"
#: The files the guide may quote; test_examples.py and test_doc_snippets.py run them.
TESTED = {
    "examples/basic_move.py",
    "examples/speed_joystick.py",
    "examples/push_logger.py",
    "examples/timelapse_pan.py",
    "python/tests/client/test_doc_snippets.py",
    # run by python/tests/docs/test_docs.py, like every docs/snippets/*.py
    "docs/snippets/python_protocol.py",
}
_BLOCK = re.compile(r"(?:<!--\s*snippet:\s*(\S+)\s*-->\n)?```python\n(.*?)```", re.S)


def blocks() -> list[tuple[str | None, str]]:
    return [(m.group(1), m.group(2)) for m in _BLOCK.finditer(DOC.read_text())]


def contiguous_in(block: str, source: str) -> bool:
    want = [line.rstrip() for line in block.rstrip("\n").splitlines()]
    have = [line.rstrip() for line in source.splitlines()]
    n = len(want)
    return n > 0 and any(have[k : k + n] == want for k in range(len(have) - n + 1))


def test_doc_has_code() -> None:
    assert len(blocks()) >= 10


@pytest.mark.parametrize("index", range(len(blocks())))
def test_block_is_copied_from_a_tested_file(index: int) -> None:
    path, block = blocks()[index]
    assert path is not None, f"block {index} has no <!-- snippet: PATH --> marker:\n{block}"
    assert path in TESTED, f"{path} is not among the files the client tests run"
    assert contiguous_in(block, (ROOT / path).read_text()), f"block {index} is not verbatim in {path}:\n{block}"


def test_every_example_is_shown_and_run() -> None:
    shown = {path for path, _ in blocks()}
    runs = (Path(__file__).parent / "test_examples.py").read_text()
    for example in sorted((ROOT / "examples").glob("*.py")):
        rel = f"examples/{example.name}"
        assert rel in TESTED and rel in shown, rel
        assert f'load("{example.stem}")' in runs, rel


def test_checker_rejects_a_changed_copy() -> None:
    path, block = blocks()[0]
    assert path is not None
    source = (ROOT / path).read_text()
    assert contiguous_in(block, source)
    assert not contiguous_in(block.replace("(", "[", 1), source)
    assert not contiguous_in("\n".join(reversed(block.splitlines())), source)
