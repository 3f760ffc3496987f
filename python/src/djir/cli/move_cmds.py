"""Motion: ``move`` (0E/00), ``speed`` (0E/01 stream), ``joystick`` and ``dial`` (0E/0A).

Arguments become commands through the client's own builders (``position_command``,
``joystick_command``, ``dial_command``), built once before the adapter is opened: a bad
value is exit 2 with nothing sent, and what is echoed is what is sent.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import click

from ._command import Action, angles_obj, gimbal_command
from ._exit import usage_error
from ._limits import cli_range, deflection, stream_rate
from ._session import validate
from ._settings import Settings

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["move_cmd", "speed_cmd", "joystick_cmd", "dial_cmd"]

#: How long a held input may be held (the CLI's own limit: an hour).
HOLD = cli_range(0.0, 3600.0, "s", why="how long to hold an input", min_open=True)


@gimbal_command("move")
@click.option("--yaw", type=float, metavar="DEG", help="Yaw angle in degrees (-180..180).")
@click.option("--roll", type=float, metavar="DEG", help="Roll angle in degrees (codec -180..180; firmware ±30).")
@click.option("--pitch", type=float, metavar="DEG", help="Pitch angle in degrees (codec -180..180; firmware -56..146).")
@click.option("--relative", "-r", is_flag=True, help="Move by the angles instead of to them.")
@click.option(
    "--time",
    "duration",
    type=float,
    default=1.0,
    show_default=True,
    metavar="SECONDS",
    help="Time for the move, 0..25.5 s in 0.1 s steps (0: as fast as the gimbal goes).",
)
@click.option("--wait", "-w", is_flag=True, help="Return when the move should be over, and print where it is.")
def move_cmd(
    settings: Settings,
    yaw: float | None,
    roll: float | None,
    pitch: float | None,
    relative: bool,
    duration: float,
    wait: bool,
) -> Action:
    """Move to angles (or by them with --relative); axes not given do not move."""
    from ..client.gimbal import position_command

    if yaw is None and roll is None and pitch is None:
        raise usage_error("move: give at least one of --yaw, --roll, --pitch")
    cmd = validate(
        lambda: position_command(yaw, roll, pitch, duration=duration, relative=relative),
        {"time_for_action": "--time"},
    )
    sent_time = cmd.time_for_action  # what goes on the wire: tenths of a second

    async def body(g: Gimbal) -> dict[str, Any]:
        await g.move_to(yaw, roll, pitch, duration=duration, relative=relative, wait=wait)
        out: dict[str, Any] = {
            "target": {"yaw": yaw, "roll": roll, "pitch": pitch},
            "relative": relative,
            "time": sent_time,
        }
        if sent_time != duration:
            out["time_requested"] = duration
        if wait:
            out["attitude"] = angles_obj(await g.get_attitude())
        return out

    def human(obj: dict[str, Any]) -> str:
        verb = "moving by" if relative else "moving to"
        axes = ", ".join(f"{k} {v:+.1f}°" for k, v in obj["target"].items() if v is not None)
        text = f"{verb} {axes} over {sent_time:.1f} s"
        if sent_time != duration:
            note = "an instant move" if sent_time == 0 else "the protocol counts tenths of a second"
            text += f" (--time {duration:g} sent as {sent_time:.1f} s: {note})"
        if wait:
            a = obj["attitude"]
            text += f"\nnow at yaw {a['yaw']:.1f}°, roll {a['roll']:.1f}°, pitch {a['pitch']:.1f}°"
        return text

    return Action(body, human)


@gimbal_command("speed")
@click.option("--yaw", type=float, default=0.0, metavar="DEG/S", help="Yaw speed, degrees/s (-360..360).")
@click.option("--roll", type=float, default=0.0, metavar="DEG/S", help="Roll speed, degrees/s (-360..360).")
@click.option("--pitch", type=float, default=0.0, metavar="DEG/S", help="Pitch speed, degrees/s (-360..360).")
@click.option(
    "--for",
    "duration",
    type=HOLD,
    default=1.0,
    show_default=True,
    metavar="SECONDS",
    help="How long to hold the speed (0 < s <= 3600).",
)
@click.option(
    "--rate",
    type=stream_rate(),
    default=20.0,
    show_default=True,
    metavar="HZ",
    help="Command refresh rate (the speed stream's 8..200 Hz).",
)
def speed_cmd(settings: Settings, yaw: float, roll: float, pitch: float, duration: float, rate: float) -> Action:
    """Rotate at speeds for a time, then stop and release control (also on Ctrl-C and SIGTERM).

    The gimbal drops speed control 0.5 s after the last command, so the command is
    re-sent at --rate; if this process dies, that fail-safe stops the gimbal. If the adapter
    goes away, the command ends at once (exit 3).
    """
    from ..protocol.commands import SpeedControl

    validate(
        lambda: SpeedControl(yaw, roll, pitch),
        {"yaw_speed": "--yaw", "roll_speed": "--roll", "pitch_speed": "--pitch"},
    )
    if not settings.json:
        click.echo(
            f"yaw {yaw:+.1f}°/s, roll {roll:+.1f}°/s, pitch {pitch:+.1f}°/s for {duration:g} s (Ctrl-C stops)", err=True
        )

    async def body(g: Gimbal) -> dict[str, Any]:
        start = time.monotonic()
        async with g.speed_stream(rate) as stream:
            stream.set(yaw=yaw, roll=roll, pitch=pitch)
            await stream.wait_failed(duration)  # raises at once if the stream fails
        elapsed = time.monotonic() - start
        return {
            "speed": {"yaw": yaw, "roll": roll, "pitch": pitch},
            "duration": round(elapsed, 3),
            "rate": rate,
            "released": True,
            "attitude": angles_obj(await g.get_attitude()),
        }

    def human(obj: dict[str, Any]) -> str:
        a = obj["attitude"]
        return (
            f"released after {obj['duration']:.2f} s; now at yaw {a['yaw']:.1f}°, roll {a['roll']:.1f}°, "
            f"pitch {a['pitch']:.1f}°"
        )

    return Action(body, human)


async def _repeat(send: Callable[[], object], stop: Callable[[], object], duration: float, rate: float) -> int:
    """Send at ``rate`` for ``duration`` (external input must be repeated, like a held stick),
    then send the neutral position, also when cancelled (Ctrl-C, SIGTERM)."""
    sent = 0
    end = time.monotonic() + duration
    try:
        while time.monotonic() < end:
            send()
            sent += 1
            await asyncio.sleep(min(1.0 / rate, max(0.0, end - time.monotonic())))
    finally:
        try:
            stop()
            await asyncio.sleep(0.02)  # let the neutral frame leave before the bus closes
        except Exception:
            pass
    return sent


def _deflection_option(axis: str) -> Callable[[Any], Any]:
    return click.option(
        f"--{axis}", type=deflection(), default=0.0, help=f"{axis.title()} stick deflection, -1.0..1.0."
    )


@gimbal_command("joystick")
@_deflection_option("yaw")
@_deflection_option("roll")
@_deflection_option("pitch")
@click.option("--for", "duration", type=HOLD, default=1.0, show_default=True, metavar="SECONDS")
@click.option(
    "--rate", type=stream_rate(), default=20.0, show_default=True, metavar="HZ", help="Repeat rate (8..200 Hz)."
)
def joystick_cmd(settings: Settings, yaw: float, roll: float, pitch: float, duration: float, rate: float) -> Action:
    """Hold the joystick input (0E/0A type 1) for a time, then centre it. No reply."""
    from ..client.gimbal import joystick_command

    validate(lambda: joystick_command(pitch, roll, yaw))

    async def body(g: Gimbal) -> dict[str, Any]:
        sent = await _repeat(lambda: g.joystick(pitch, roll, yaw), lambda: g.joystick(0.0, 0.0, 0.0), duration, rate)
        return {"joystick": {"yaw": yaw, "roll": roll, "pitch": pitch}, "sent": sent}

    return Action(body, lambda obj: f"joystick held for {duration:g} s ({obj['sent']} commands), then centred")


@gimbal_command("dial", context_settings={"ignore_unknown_options": True})  # `djir dial -0.5`
@click.argument("value", type=deflection())
@click.option("--for", "duration", type=HOLD, default=1.0, show_default=True, metavar="SECONDS")
@click.option(
    "--rate", type=stream_rate(), default=20.0, show_default=True, metavar="HZ", help="Repeat rate (8..200 Hz)."
)
def dial_cmd(settings: Settings, value: float, duration: float, rate: float) -> Action:
    """Turn the dial input (0E/0A type 2) at VALUE, -1.0..1.0, for a time, then stop. No reply."""
    from ..client.gimbal import dial_command

    validate(lambda: dial_command(value))

    async def body(g: Gimbal) -> dict[str, Any]:
        sent = await _repeat(lambda: g.dial(value), lambda: g.dial(0.0), duration, rate)
        return {"dial": value, "sent": sent}

    return Action(body, lambda obj: f"dial held for {duration:g} s ({obj['sent']} commands), then stopped")
