"""Numeric option types checked against the API's own limits, at parse time.

One source of truth: a CLI option whose value ends up in an API call takes its range from
the constant that call checks (:data:`djir.client.streams.MIN_RATE_HZ`, ...), so the CLI
and the API cannot disagree. The check runs while click parses the command line, before
any adapter is opened, and its error names the option as typed (``--rate``). NaN and
infinities are refused everywhere.

Values that go into a codec field (angles, speeds, limits, stiffness, focus position) are
checked by building the codec object (:func:`~djir.cli._session.validate`), which is the
codec's own check; their options are listed with the field they fill in
:data:`CODEC_OPTIONS`. Options whose limits are the CLI's own (how long to run, how many to
print) use :func:`cli_range`, which says so. ``tests/cli/test_limits.py`` walks every
command and fails on a numeric option that is none of these.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import click

__all__ = ["ApiRange", "cli_range", "stream_rate", "CODEC_OPTIONS"]


class ApiRange(click.ParamType):  # type: ignore[type-arg]
    """A finite number in ``lo..hi`` (``lo`` excluded with ``min_open``).

    ``source`` names the API constants the bounds come from (``"module:LO,HI"``, or a
    description for the CLI's own limits), for the help text's readers and the tests.
    """

    def __init__(
        self,
        lo: float | Callable[[], tuple[float, float]],
        hi: float = 0.0,
        unit: str = "",
        *,
        source: str,
        integer: bool = False,
        min_open: bool = False,
        text: str | None = None,
    ) -> None:
        self.text = text
        #: ``lo`` may be a function returning (lo, hi), called when first needed: the option
        #: then costs no import until it is used (``djir --help`` stays fast).
        self._bounds: tuple[float, float] | None = None
        self._load = lo if callable(lo) else None
        if not callable(lo):
            self._bounds = (lo, hi)
        self.unit = unit
        self.source = source
        self.integer = integer
        self.min_open = min_open
        self.name = "integer" if integer else "number"

    @property
    def lo(self) -> float:
        return self.bounds[0]

    @property
    def hi(self) -> float:
        return self.bounds[1]

    @property
    def bounds(self) -> tuple[float, float]:
        if self._bounds is None:
            assert self._load is not None
            self._bounds = self._load()
        return self._bounds

    @property
    def allowed(self) -> str:
        if self.text is not None:
            return self.text
        lo = f"{self.lo:g}" if not self.min_open else f"> {self.lo:g}"
        sep = ".." if not self.min_open else " and <= "
        unit = f" {self.unit}" if self.unit else ""
        return f"{lo}{sep}{self.hi:g}{unit}"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            number: float = value
        else:
            try:
                number = int(str(value), 0) if self.integer else float(str(value))
            except ValueError:
                kind = "an integer" if self.integer else "a number"
                self.fail(f"{value!r} is not {kind} (allowed: {self.allowed})", param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number (allowed: {self.allowed})", param, ctx)
        below = number <= self.lo if self.min_open else number < self.lo
        if below or number > self.hi:
            self.fail(f"{value} is out of range (allowed: {self.allowed})", param, ctx)
        return int(number) if self.integer else float(number)

    def __repr__(self) -> str:
        return f"ApiRange({self.allowed}, source={self.source!r})"


def cli_range(
    lo: float, hi: float, unit: str = "", *, why: str, integer: bool = False, min_open: bool = False
) -> ApiRange:
    """A range that is the CLI's own (no API call checks it); ``why`` says so."""
    return ApiRange(lo, hi, unit, source=f"cli: {why}", integer=integer, min_open=min_open)


def stream_rate() -> ApiRange:
    """Refresh rates of anything repeated inside the gimbal's 0.5 s fail-safe: speed
    streams, held joystick/dial input. The bounds are the speed stream's own."""
    from ..client.streams import MAX_RATE_HZ, MIN_RATE_HZ

    return ApiRange(MIN_RATE_HZ, MAX_RATE_HZ, "Hz", source="djir.client.streams:MIN_RATE_HZ,MAX_RATE_HZ")


def timeout_range() -> ApiRange:
    def bounds() -> tuple[float, float]:
        from ..client.gimbal import MAX_TIMEOUT_S, MIN_TIMEOUT_S

        return (MIN_TIMEOUT_S, MAX_TIMEOUT_S)

    return ApiRange(bounds, unit="s", source="djir.client.gimbal:MIN_TIMEOUT_S,MAX_TIMEOUT_S")


def deflection() -> ApiRange:
    from ..client.gimbal import MAX_DEFLECTION

    return ApiRange(
        -MAX_DEFLECTION,
        MAX_DEFLECTION,
        source="djir.client.gimbal:-MAX_DEFLECTION,MAX_DEFLECTION",
        text=f"-{MAX_DEFLECTION:.1f}..{MAX_DEFLECTION:.1f}, full deflection",
    )


#: Options whose value fills a codec field and is checked by building the codec:
#: "command path option" -> (codec class path, field). The codec's FieldRangeError is
#: reported under the option's name.
CODEC_OPTIONS: dict[str, tuple[str, str]] = {
    "move --yaw": ("djir.protocol.commands:PositionControl", "yaw"),
    "move --roll": ("djir.protocol.commands:PositionControl", "roll"),
    "move --pitch": ("djir.protocol.commands:PositionControl", "pitch"),
    "move --time": ("djir.protocol.commands:PositionControl", "time_for_action"),
    "speed --yaw": ("djir.protocol.commands:SpeedControl", "yaw_speed"),
    "speed --roll": ("djir.protocol.commands:SpeedControl", "roll_speed"),
    "speed --pitch": ("djir.protocol.commands:SpeedControl", "pitch_speed"),
    **{
        f"limits set --{f.replace('_', '-')}": ("djir.protocol.commands:SetAngleLimits", f)
        for f in ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")
    },
    "stiffness set --pitch": ("djir.protocol.commands:SetMotorStiffness", "pitch"),
    "stiffness set --roll": ("djir.protocol.commands:SetMotorStiffness", "roll"),
    "stiffness set --yaw": ("djir.protocol.commands:SetMotorStiffness", "yaw"),
    "focus set POSITION": ("djir.protocol.commands:FocusSetPosition", "position"),
    "preset goto --time": ("djir.protocol.commands:PositionControl", "time_for_action"),
}
