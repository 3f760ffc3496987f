"""Fixtures of the client tests. ``no_leaks`` (autouse) fails any test that leaves an
asyncio task pending, a thread running or a python-can bus open behind it."""

from __future__ import annotations

import asyncio
import itertools
import sys
import threading
import time
from collections.abc import AsyncIterator, Iterator
from pathlib import Path

import can
import pytest

sys.path.insert(0, str(Path(__file__).parent))

# Strong references: a bus a test forgot (even one it never kept a reference to) stays
# alive until the test's teardown, where the check below finds it still open.
_buses: list[can.BusABC] = []
_orig_init = can.BusABC.__init__


def _tracking_init(self: can.BusABC, *args: object, **kwargs: object) -> None:
    _orig_init(self, *args, **kwargs)  # type: ignore[arg-type]
    _buses.append(self)


can.BusABC.__init__ = _tracking_init  # type: ignore[method-assign]

_channel_ids = itertools.count()


@pytest.fixture
def channel() -> str:
    """A virtual CAN channel name no other test uses."""
    return f"djir-client-test-{next(_channel_ids)}"


@pytest.fixture(autouse=True)
def no_leaked_threads_or_buses() -> Iterator[None]:
    threads_before = set(threading.enumerate())
    _buses.clear()
    yield
    deadline = time.monotonic() + 1.0
    while True:
        extra = [t for t in threading.enumerate() if t not in threads_before and t.is_alive()]
        if not extra or time.monotonic() > deadline:
            break
        time.sleep(0.01)
    open_buses = [b for b in _buses if not getattr(b, "_is_shutdown", True)]
    for b in open_buses:  # do not let one leak cascade into the next test
        b.shutdown()
    _buses.clear()
    assert not extra, f"test leaked threads: {[t.name for t in extra]}"
    assert not open_buses, f"test leaked python-can buses: {open_buses}"


@pytest.fixture(autouse=True)
async def no_leaked_tasks() -> AsyncIterator[None]:
    before = asyncio.all_tasks()
    yield
    for _ in range(3):
        await asyncio.sleep(0)
    me = asyncio.current_task()
    leaked = [t for t in asyncio.all_tasks() if t not in before and t is not me and not t.done()]
    for t in leaked:
        t.cancel()
    assert not leaked, f"test leaked asyncio tasks: {leaked}"
