"""The leak fixture must itself be able to fail: run tiny tests that leak under it."""

from __future__ import annotations

import builtins
from pathlib import Path

import pytest

pytest_plugins = ["pytester"]

CONFTEST = (Path(__file__).parent / "conftest.py").read_text()


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            "import builtins, threading\n"
            "def test_leak():\n"
            "    builtins._djir_leak_event = threading.Event()\n"
            "    threading.Thread(target=builtins._djir_leak_event.wait, name='leaky', daemon=True).start()\n",
            "test leaked threads: ['leaky']",
        ),
        (
            "import asyncio\nasync def test_leak():\n    asyncio.get_running_loop().create_task(asyncio.sleep(5))\n",
            "test leaked asyncio tasks",
        ),
        (
            "import can\ndef test_leak():\n    can.Bus(interface='virtual', channel='leak-test')\n",
            "test leaked python-can buses",
        ),
    ],
    ids=["thread", "task", "bus"],
)
def test_fixture_catches_leaks(pytester: pytest.Pytester, body: str, message: str) -> None:
    pytester.makeconftest(CONFTEST)
    pytester.makepyfile(test_inner=body)
    pytester.makeini("[pytest]\nasyncio_mode = auto\nasyncio_default_fixture_loop_scope = function\n")
    try:
        result = pytester.runpytest_inprocess("-p", "no:cacheprovider")
    finally:
        event = builtins.__dict__.pop("_djir_leak_event", None)
        if event is not None:
            event.set()  # let the leaked thread end before *our* leak check
    result.assert_outcomes(passed=1, errors=1)
    assert message in result.stdout.str()
