"""The OSC address space of the djir bridge and its argument checking. Pure: no sockets.

Incoming (to ``djir serve --osc HOST:PORT``); a "number" is an OSC int32/float32/double
(``i``, ``f``, ``d``, ``h``), never a boolean::

    /djir/move       yaw pitch roll time     numbers; degrees, seconds (absolute)
    /djir/move_by    yaw pitch roll time     numbers; relative
    /djir/speed      yaw pitch roll          numbers; deg/s, deadman: repeat faster than 4 Hz
    /djir/stop                               zero speed and release
    /djir/recenter
    /djir/preset/goto  name [time]           string, optional number
    /djir/preset/save  name                  string
    /djir/shutter
    /djir/record     start|stop              string
    /djir/focus      position                int 0..4095

Outgoing (to ``--osc-reply HOST:PORT``, at the telemetry rate)::

    /djir/attitude   yaw roll pitch          float32 degrees
    /djir/connected  1|0                     int32, when it changes (and once at start)
    /djir/owner      name                    string ("" when nobody holds control), on change

A message whose address is not listed, or whose arguments have the wrong types or count, is
ignored, counted per address, and logged once per address.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["ADDRESSES", "ArgSpec", "OscArgError", "check_args"]


class OscArgError(ValueError):
    """Wrong argument types or count for an address (or an unknown address)."""


@dataclass(frozen=True)
class ArgSpec:
    """``types``: one letter per argument, ``n`` number, ``s`` string, ``i`` integer;
    the arguments after ``required`` are optional."""

    types: str
    required: int
    names: tuple[str, ...]
    choices: tuple[str, ...] = ()


ADDRESSES: dict[str, ArgSpec] = {
    "/djir/move": ArgSpec("nnnn", 4, ("yaw", "pitch", "roll", "time")),
    "/djir/move_by": ArgSpec("nnnn", 4, ("yaw", "pitch", "roll", "time")),
    "/djir/speed": ArgSpec("nnn", 3, ("yaw", "pitch", "roll")),
    "/djir/stop": ArgSpec("", 0, ()),
    "/djir/recenter": ArgSpec("", 0, ()),
    "/djir/preset/goto": ArgSpec("sn", 1, ("name", "time")),
    "/djir/preset/save": ArgSpec("s", 1, ("name",)),
    "/djir/shutter": ArgSpec("", 0, ()),
    "/djir/record": ArgSpec("s", 1, ("action",), choices=("start", "stop")),
    "/djir/focus": ArgSpec("i", 1, ("position",)),
}


def _number(v: object) -> float | None:
    if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
        return float(v)
    return None


def check_args(address: str, args: Sequence[object]) -> tuple[object, ...]:
    """Validate ``args`` for ``address``; returns them (numbers as float, ints as int).

    Raises :class:`OscArgError` naming what is wrong. Value ranges (degrees, focus 0..4095)
    are the core's to check; this only checks the shape.
    """
    spec = ADDRESSES.get(address)
    if spec is None:
        raise OscArgError(f"unknown address {address}")
    if not spec.required <= len(args) <= len(spec.types):
        want = str(spec.required) if spec.required == len(spec.types) else f"{spec.required}..{len(spec.types)}"
        raise OscArgError(f"{address} takes {want} argument(s) ({' '.join(spec.names)}), got {len(args)}")
    out: list[object] = []
    for kind, name, v in zip(spec.types, spec.names, args, strict=False):
        num = _number(v)
        if kind == "n":
            if num is None:
                raise OscArgError(f"{address}: {name} must be a finite number, got {type(v).__name__} {v!r}")
            out.append(num)
        elif kind == "i":
            if num is None or num != int(num):
                raise OscArgError(f"{address}: {name} must be an integer, got {type(v).__name__} {v!r}")
            out.append(int(num))
        else:
            if not isinstance(v, str):
                raise OscArgError(f"{address}: {name} must be a string, got {type(v).__name__} {v!r}")
            if spec.choices and v not in spec.choices:
                raise OscArgError(f"{address}: {name} must be one of {'|'.join(spec.choices)}, got {v!r}")
            out.append(v)
    return tuple(out)
