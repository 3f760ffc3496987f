"""Motion tests: the emulator with its speed dynamics on (finite acceleration, response
lag), on the virtual clock, and a started client on the same bus."""

from __future__ import annotations

from collections.abc import AsyncIterator

import can
import pytest

from djir import Gimbal
from djir.emulator import EmulatorConfig

ACCEL = 720.0
LAG = 0.04


@pytest.fixture
def emulator_config() -> EmulatorConfig:
    return EmulatorConfig(accel_limit_dps2=ACCEL, response_lag_s=LAG)


@pytest.fixture
async def gimbal(emulator: object, host_bus: can.BusABC) -> AsyncIterator[Gimbal]:
    g = Gimbal(host_bus)
    await g.start()
    try:
        yield g
    finally:
        await g.close()
