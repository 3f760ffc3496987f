"""The bridge examples run against the bridges in process (the core on the emulator):
examples/bridges/visca_control.py, examples/bridges/freed_monitor.py, examples/bridges/osc_sweep.py and the mapping
file examples/bridges/gamepad_mapping.json."""

from __future__ import annotations

import asyncio
import importlib.util
import socket
import sys
from pathlib import Path
from types import ModuleType

import pytest

from djir.bridges.freed import FreedConfig, FreedSender
from djir.bridges.gamepad_mapping import load_mapping
from djir.bridges.osc import OscBridge, OscConfig
from djir.bridges.visca import ViscaBridge, ViscaConfig
from djir.core import GimbalCore
from djir.emulator import Emulator

from .conftest import wait_for

EXAMPLES = Path(__file__).resolve().parents[3] / "examples" / "bridges"


def load(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"bridge_example_{name}", EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


async def test_visca_control(core: GimbalCore, realtime_emulator: Emulator, capsys: pytest.CaptureFixture[str]) -> None:
    mod = load("visca_control")
    async with ViscaBridge(core, ViscaConfig(port=0)) as b:
        addr = f"127.0.0.1:{b.address[1]}"
        await asyncio.to_thread(mod.main, [addr, "position", "30", "-10"])
        # ACK, then completion when the move's time (0.3 s at speed 0x18) has run
        assert capsys.readouterr().out.strip() == "90 41 ff | 90 51 ff"
        await wait_for(lambda: realtime_emulator.state.motion == "idle", 5.0)
        await wait_for(lambda: (a := core.snapshot().attitude) is not None and abs(a.yaw - 30) < 0.05)
        await asyncio.to_thread(mod.main, [addr, "inquiry"])
        assert capsys.readouterr().out.strip() == "pan 30.0 tilt -10.0"
        await asyncio.to_thread(mod.main, [addr, "drive", "left", "12", "0.6"])
        assert capsys.readouterr().out.strip() == "90 41 ff | 90 51 ff"
        assert realtime_emulator.state.attitude.yaw < 29.0
        assert b.stats["drive_expiries"] == 0  # refreshed, then stopped by the script
        await asyncio.to_thread(mod.main, [addr, "home"])
        assert capsys.readouterr().out.strip() == "90 41 ff | 90 51 ff"


async def test_freed_monitor(core: GimbalCore, capsys: pytest.CaptureFixture[str]) -> None:
    mod = load("freed_monitor")
    s = core.attach("t", "test")
    await s.move(yaw=12.5, pitch=-3.0, time=0.2)
    await asyncio.sleep(0.5)
    port = free_port()
    task = asyncio.ensure_future(asyncio.to_thread(mod.main, [f"127.0.0.1:{port}", "--count", "3"]))
    await asyncio.sleep(0.2)
    async with FreedSender(core, FreedConfig(port=port, camera_id=2)):
        await asyncio.wait_for(task, 5.0)
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3
    assert lines[-1].split() == [
        "camera", "2", "pan", "12.500", "tilt", "-3.000", "roll", "0.000", "focus", "0", "checksum", "ok"
    ]  # fmt: skip
    await s.close()


async def test_osc_sweep(core: GimbalCore, realtime_emulator: Emulator, capsys: pytest.CaptureFixture[str]) -> None:
    mod = load("osc_sweep")
    reply = free_port()
    async with OscBridge(core, OscConfig(port=0, reply=("127.0.0.1", reply), rate_hz=20)) as b:
        addr = f"127.0.0.1:{b.address[1]}"
        await asyncio.to_thread(mod.main, [addr, "--listen", f"127.0.0.1:{reply}", "--seconds", "1.0"])
        out = capsys.readouterr().out
        yaw = float(out.split()[2])
        assert yaw > 3.0  # the sweep turned it (about 12.7 degrees at 20 deg/s peak over 1 s)
        assert b.stats["faults"] == {}
        await wait_for(
            lambda: realtime_emulator.state.motion == "idle" and abs(realtime_emulator.state.attitude.yaw) < 0.1, 5.0
        )


def test_gamepad_mapping_file() -> None:
    m = load_mapping(EXAMPLES / "gamepad_mapping.json")
    assert m.axes["roll"] is not None and m.max_speed["yaw"] == 60.0 and m.deadzone == 0.12
    assert "save:1" in m.buttons.values()
