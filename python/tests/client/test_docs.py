"""docs/python.md shows only code that runs: every ```python block must be copied from
examples/*.py or tests/client/test_doc_snippets.py (files the test suite runs)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
DOC = ROOT / "docs" / "python.md"
SOURCES = [*sorted((ROOT / "examples").glob("*.py")), Path(__file__).with_name("test_doc_snippets.py")]


def blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def _lines(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if line.strip()]


def found_in(block: str, source: str) -> bool:
    """The block's lines appear in order in the source (imports may be picked from the top
    of the file, the rest must follow)."""
    want, have = _lines(block), _lines(source)
    i = 0
    for line in have:
        if i < len(want) and line == want[i]:
            i += 1
    return i == len(want)


def test_doc_has_code() -> None:
    assert len(blocks()) >= 8


@pytest.mark.parametrize("index", range(len(blocks())))
def test_block_comes_from_a_tested_file(index: int) -> None:
    block = blocks()[index]
    sources = {p.name: p.read_text() for p in SOURCES}
    assert any(found_in(block, text) for text in sources.values()), f"not copied from {list(sources)}:\n{block}"


def test_every_example_is_documented_and_tested() -> None:
    doc = DOC.read_text()
    tests = (Path(__file__).parent / "test_examples.py").read_text()
    for example in (ROOT / "examples").glob("*.py"):
        assert f"examples/{example.name}" in doc, example.name
        assert f'load("{example.stem}")' in tests, example.name
