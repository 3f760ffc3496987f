"""Each example in examples/ run against the emulator on the virtual bus (in this process).
(test_cross_process.py runs two of them in their own processes over slcan.)"""

from __future__ import annotations

import importlib.util
import io
import sys
from pathlib import Path
from types import ModuleType

import pytest
from emu import virtual_emulator

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def load(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


def test_basic_move(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel) as emu:
        load("basic_move").main(["--interface", "virtual", "--channel", channel, "--duration", "0.1"])
        out = capsys.readouterr().out
        assert "gimbal firmware 01.04.08.00, reply layout latest" in out
        assert "attitude: yaw 30.0 roll 0.0 pitch -10.0" in out
        assert "Angles(yaw=45.0" in out  # joint angles after the relative move
        assert emu.state.target is not None and emu.state.target.yaw == 0.0  # recentering


def test_speed_joystick(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel) as emu:
        load("speed_joystick").main(["--interface", "virtual", "--channel", channel, "--seconds", "0.6"])
        out = capsys.readouterr().out
        sent, acked = (int(w) for w in out.split()[1:5:3])
        assert sent >= 25 and acked == sent
        assert not emu.state.speed_control and emu.state.velocity.as_tuple() == (0.0, 0.0, 0.0)
        assert emu.state.joint.yaw > 5.0  # the sine's first half turned it positive


def test_push_logger(channel: str) -> None:
    mod = load("push_logger")
    out = io.StringIO()
    with virtual_emulator(channel) as emu:
        emu.set_handle(yaw=10.0)
        import asyncio

        asyncio.run(mod.run("virtual", channel, count=5, out=out))
        assert not emu.state.push_enabled
    lines = out.getvalue().splitlines()
    assert lines[0].startswith("time,yaw")
    rows = [line.split(",") for line in lines[1:6]]
    assert len(rows) == 5 and all(float(r[1]) == 10.0 and float(r[4]) == 0.0 for r in rows)
    assert lines[-1].startswith("# ") and "from push" in lines[-1]


def test_timelapse_pan(channel: str, capsys: pytest.CaptureFixture[str]) -> None:
    with virtual_emulator(channel) as emu:
        frames = load("timelapse_pan").run("virtual", channel, start=-30, end=30, steps=3, interval=0.1)
        assert frames == 4 and emu.state.photos == 4
    out = capsys.readouterr().out
    assert "frame 4: yaw 30.0 (gimbal reports 30.0)" in out
