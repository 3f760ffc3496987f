"""One source of truth for limits: every numeric option of every command, walked from the
click tree, has the API's range, and a value just outside it is exit 2 before the adapter is
opened (so before any frame could be sent)."""

from __future__ import annotations

import importlib
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click
import pytest
from click.testing import CliRunner

from djir.cli._limits import CODEC_OPTIONS, ApiRange
from djir.cli.main import COMMANDS, cli, load

MISSING = ["--interface", "slcan", "--channel", "/dev/ttyDJIR-missing"]

#: Numeric options that are neither an API range nor a codec field, and why.
NOT_API: dict[str, str] = {
    "--bitrate": "the CAN bit rate python-can sets; the gimbal's is 1000000",
    "--verbose": "a count of -v flags",
    "decode --max-len": "an offline decoder setting (no gimbal involved)",
    "timelapse --from": "a shot index: checked against the number of shots (exit 2)",
    "pano --from": "a shot index: checked against the number of shots (exit 2)",
}
#: Commands whose numeric options are all checked by what they fill, not by an API call.
OWN_CHECK: dict[str, str] = {
    "frame": "offline packet builder: each option is a codec field by the same name, built by the codec",
    "sim": "the emulator's settings: EmulatorConfig validates them (exit 2)",
}
#: Commands that open no CAN adapter: out-of-range values still exit 2, but the bound
#: itself does not lead to the missing adapter's exit 3.
NO_ADAPTER: dict[str, str] = {
    "ros2 list": "lists gimbals found on DDS; opens no bus",
}
#: Arguments a command needs besides the option being probed.
BASE: dict[str, list[str]] = {
    "dial": ["0.5"],
    "focus set": ["100"],
    "move": ["--yaw", "1"],
    "follow": ["lock"],
    "orientation": ["landscape"],
    "push": ["listen"],
    "param get": ["0x00"],
    "param set": ["parameter_table=0"],
    "limits set": ["--yaw-max", "10"],
    "stiffness set": ["--pitch", "50"],
    "run": [str(Path(__file__).resolve().parents[3] / "examples" / "motion" / "pan.json")],
    "replay": [str(Path(__file__).resolve().parents[3] / "examples" / "motion" / "pan.json")],
    "record": ["take.json", "--for", "1"],
    "preset goto": ["door", "--presets", str(Path(__file__).resolve().parent / "data" / "presets.json")],
    "timelapse": ["--start", "yaw=0", "--end", "yaw=1", "--shots", "2", "--interval", "0"],
    "pano": ["--rows", "1", "--cols", "1", "--fov", "1x1"],
}
#: The global options are the same objects on every command: probe them on one.
GLOBAL = {"--timeout", "--slcan-wait", "--bitrate", "--verbose"}


def _walk(cmd: click.Command, path: list[str]) -> Iterator[tuple[str, click.Parameter]]:
    if isinstance(cmd, click.Group):
        for name, sub in cmd.commands.items():
            yield from _walk(sub, [*path, name])
        return
    for p in cmd.params:
        if isinstance(p.type, (click.types._NumberParamTypeBase, ApiRange)):
            yield " ".join(path), p


def _numeric() -> list[tuple[str, click.Parameter]]:
    return [item for name in sorted(COMMANDS) for item in _walk(load(name), [name])]


def _label(path: str, p: click.Parameter) -> str:
    return f"{path} {p.opts[0] if isinstance(p, click.Option) else (p.name or '').upper()}"


def _resolve(source: str) -> tuple[float, float]:
    module, _, names = source.partition(":")
    mod = importlib.import_module(module)
    lo_name, hi_name = names.split(",")
    sign = -1 if lo_name.startswith("-") else 1
    return sign * getattr(mod, lo_name.lstrip("-")), getattr(mod, hi_name)


def _codec_bounds(target: str, field: str) -> tuple[float, float]:
    """The codec's own range, from its FieldRangeError for an absurd value."""
    module, _, cls_name = target.partition(":")
    cls = getattr(importlib.import_module(module), cls_name)
    with pytest.raises(ValueError) as info:
        cls(**{field: 10**7}) if cls_name != "SetAngleLimits" and cls_name != "SetMotorStiffness" else cls(
            True, **{field: 10**7}
        )
    m = re.search(r"(-?\d+(?:\.\d+)?)\.\.(-?\d+(?:\.\d+)?)", str(info.value))
    assert m, str(info.value)
    return float(m.group(1)), float(m.group(2))


def _invoke(path: str, p: click.Parameter, value: str) -> Any:
    args = [*MISSING, *path.split(), *BASE.get(path, [])]
    if isinstance(p, click.Option):
        args += [p.opts[0], value]
    else:  # the probed value is the argument itself
        args = [*MISSING, *path.split(), value]
    return CliRunner().invoke(cli, args)


def test_every_numeric_option_has_the_apis_range() -> None:
    unaccounted = []
    for path, p in _numeric():
        label = _label(path, p)
        opt = p.opts[0]
        if path.split()[0] in OWN_CHECK or opt in NOT_API or label in NOT_API:
            continue
        if isinstance(p.type, ApiRange):
            if p.type.source.startswith("cli: "):
                continue  # the CLI's own limit (how long, how many), said so in its source
            assert (p.type.lo, p.type.hi) == _resolve(p.type.source), label
            continue
        if label in CODEC_OPTIONS:
            continue
        unaccounted.append(label)
    assert not unaccounted, f"numeric options with no API source (use _limits): {unaccounted}"
    # The codec options listed all exist.
    labels = {_label(path, p) for path, p in _numeric()}
    assert set(CODEC_OPTIONS) <= labels, set(CODEC_OPTIONS) - labels


def test_out_of_range_values_exit_2_before_the_adapter_is_opened() -> None:
    problems = []
    for path, p in _numeric():
        label = _label(path, p)
        if path.split()[0] in OWN_CHECK or p.opts[0] in NOT_API or label in NOT_API:
            continue
        if p.opts[0] in GLOBAL and path != "angles":
            continue
        if isinstance(p.type, ApiRange):
            hi = p.type.hi
        elif label in CODEC_OPTIONS:
            _lo, hi = _codec_bounds(*CODEC_OPTIONS[label])
        else:
            continue
        integer = isinstance(p.type, click.types.IntParamType) or getattr(p.type, "integer", False)
        step = 1 if integer else max(abs(hi) * 0.01, 0.1)
        name = p.opts[0] if isinstance(p, click.Option) else (p.name or "").upper()
        for bad in (hi + step, "nan") if not integer else (int(hi + step),):
            r = _invoke(path, p, str(bad))
            if r.exit_code != 2 or name not in r.output:
                problems.append(f"{label} {bad}: exit {r.exit_code}: {r.output}")
        # The bound itself passes the check: the command goes on to open the (missing) adapter.
        if path in NO_ADAPTER:
            continue
        edge = int(hi) if integer else hi
        r = _invoke(path, p, str(edge))
        if r.exit_code != 3:
            problems.append(f"{label} {edge}: exit {r.exit_code} (expected 3, the missing adapter): {r.output}")
    assert not problems, "\n".join(problems)


def test_help_lists_every_command_with_its_own_summary() -> None:
    """djir --help imports no subcommand: the table it prints from must match them."""
    for name, (_target, summary) in COMMANDS.items():
        assert load(name).get_short_help_str(limit=1000) == summary, name
    r = CliRunner().invoke(cli, ["--help"])
    assert r.exit_code == 0
    for name in COMMANDS:
        assert f"  {name} " in r.output
