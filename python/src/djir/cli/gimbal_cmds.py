"""The subcommands that talk to a gimbal: one per protocol function, in real units.

Each command checks its arguments by building the codec objects first (exit 2, nothing
sent, no adapter opened), then runs a coroutine against a client session
(:func:`~djir.cli._session.run`). Output: a readable table, or one JSON object with
``--json`` (JSON lines for the streaming commands).
"""

from __future__ import annotations

import asyncio
import sys
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

import click

from ..protocol.commands import (
    DEVICE_ID_REMOTE_CONTROLLER,
    DEVICE_ID_SDK,
    ActiveTrack,
    AutoTuneType,
    CameraCommand,
    FocusCalibrate,
    FocusCalibration,
    FocusSetPosition,
    FollowMode,
    GetUserParams,
    ModeAction,
    ModuleVersion,
    Orientation,
    PositionControl,
    RecenterSelfieFollow,
    SetAngleLimits,
    SetMotorStiffness,
    SetOperatingMode,
    SpeedControl,
    TrackAction,
)
from ..protocol.commands.user_params import (
    FOLLOW_FUNCTION,
    MOTOR_FUNCTION,
    PARAM_TABLE,
    FollowFunction,
    MotorFunction,
    ParameterTable,
    RawParam,
    RollMode,
    UserParam,
)
from ._exit import CliError, usage_error
from ._output import emit, kv_table
from ._session import jsonable, run, validate
from ._settings import get_settings, global_options

F = TypeVar("F", bound=Callable[..., Any])

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["COMMANDS"]


def _names(enum_cls: Any, skip: tuple[str, ...] = ()) -> list[str]:
    return [m.name.lower() for m in enum_cls if m.name.lower() not in skip]


def _angles_obj(a: Any) -> dict[str, float]:
    return {"yaw": a.yaw, "roll": a.roll, "pitch": a.pitch}


DEG = {"yaw": "°", "roll": "°", "pitch": "°"}


# --- version / info ---------------------------------------------------------------------------


DEVICES = {"sdk": DEVICE_ID_SDK, "remote_controller": DEVICE_ID_REMOTE_CONTROLLER}


@click.command("version")
@click.option(
    "--device",
    type=click.Choice(list(DEVICES)),
    default="sdk",
    show_default=True,
    help="Which module to ask (0E/09 device ID 1 or 2).",
)
@global_options(subcommand=True)
def version_cmd(device: str) -> None:
    """The gimbal's R SDK version and which reply layout its firmware uses (alias: info)."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        v = g.version if device == "sdk" and g.version is not None else await g.get_version(DEVICES[device])
        layout = g.reply_layout
        return {
            "device_id": v.device_id,
            "version": str(v),
            "reply_layout": layout.value if layout is not None else None,
            "interface": g.interface,
            "channel": str(g.channel) if g.channel is not None else None,
            "hardware_filter": g.hardware_filter,
        }

    obj = run(settings, body)
    emit(settings, obj, kv_table("gimbal", obj))


info_cmd = click.Command(
    "info", callback=version_cmd.callback, params=version_cmd.params, help=version_cmd.help, hidden=False
)


# --- angles -----------------------------------------------------------------------------------


@click.command("angles")
@click.option("--attitude", "which", flag_value="attitude", help="Only the attitude (camera orientation in space).")
@click.option("--joint", "which", flag_value="joint", help="Only the joint angles (motor positions).")
@global_options(subcommand=True)
def angles_cmd(which: str | None) -> None:
    """Read attitude and joint angles, in degrees."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if which in (None, "attitude"):
            out["attitude"] = _angles_obj(await g.get_attitude())
        if which in (None, "joint"):
            out["joint"] = _angles_obj(await g.get_joint_angles())
        return out

    obj = run(settings, body)
    if settings.json:
        emit(settings, obj)
        return
    from rich.table import Table

    table = Table("", "yaw", "roll", "pitch", box=None, pad_edge=False)
    for name, a in obj.items():
        table.add_row(name, *(f"{a[k]:7.1f}°" for k in ("yaw", "roll", "pitch")))
    emit(settings, obj, table)


# --- move -------------------------------------------------------------------------------------


@click.command("move")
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
    help="Time for the move, 0..25.5 s.",
)
@click.option("--wait", "-w", is_flag=True, help="Return when the move should be over, and print where it is.")
@global_options(subcommand=True)
def move_cmd(
    yaw: float | None, roll: float | None, pitch: float | None, relative: bool, duration: float, wait: bool
) -> None:
    """Move to angles (or by them with --relative); axes not given do not move."""
    settings = get_settings()
    if yaw is None and roll is None and pitch is None:
        raise usage_error("move: give at least one of --yaw, --roll, --pitch")
    validate(
        lambda: PositionControl(
            yaw=yaw or 0.0,
            roll=roll or 0.0,
            pitch=pitch or 0.0,
            absolute=not relative,
            ignore_yaw=yaw is None,
            ignore_roll=roll is None,
            ignore_pitch=pitch is None,
            time_for_action=duration,
        ),
        {"time_for_action": "--time"},
    )

    async def body(g: Gimbal) -> dict[str, Any]:
        await g.move_to(yaw, roll, pitch, duration=duration, relative=relative, wait=wait)
        out: dict[str, Any] = {
            "target": {"yaw": yaw, "roll": roll, "pitch": pitch},
            "relative": relative,
            "time": duration,
        }
        if wait:
            out["attitude"] = _angles_obj(await g.get_attitude())
        return out

    obj = run(settings, body)
    if settings.json:
        emit(settings, obj)
        return
    verb = "moving by" if relative else "moving to"
    axes = ", ".join(f"{k} {v:+.1f}°" for k, v in obj["target"].items() if v is not None)
    text = f"{verb} {axes} over {duration:g} s"
    if wait:
        a = obj["attitude"]
        text += f"\nnow at yaw {a['yaw']:.1f}°, roll {a['roll']:.1f}°, pitch {a['pitch']:.1f}°"
    emit(settings, obj, text)


# --- speed ------------------------------------------------------------------------------------


@click.command("speed")
@click.option("--yaw", type=float, default=0.0, metavar="DEG/S", help="Yaw speed, degrees/s (-360..360).")
@click.option("--roll", type=float, default=0.0, metavar="DEG/S", help="Roll speed, degrees/s (-360..360).")
@click.option("--pitch", type=float, default=0.0, metavar="DEG/S", help="Pitch speed, degrees/s (-360..360).")
@click.option(
    "--for",
    "duration",
    type=float,
    default=1.0,
    show_default=True,
    metavar="SECONDS",
    help="How long to hold the speed (0 < s <= 3600).",
)
@click.option(
    "--rate", type=float, default=20.0, show_default=True, metavar="HZ", help="Command refresh rate (2..100 Hz)."
)
@global_options(subcommand=True)
def speed_cmd(yaw: float, roll: float, pitch: float, duration: float, rate: float) -> None:
    """Rotate at speeds for a time, then stop and release control (also on Ctrl-C).

    The gimbal drops speed control 0.5 s after the last command, so the command is
    re-sent at --rate; if this process dies, that fail-safe stops the gimbal.
    """
    settings = get_settings()
    validate(
        lambda: SpeedControl(yaw, roll, pitch),
        {"yaw_speed": "--yaw", "roll_speed": "--roll", "pitch_speed": "--pitch"},
    )
    if not 0.0 < duration <= 3600.0:
        raise usage_error(f"invalid value for --for: {duration:g} is out of range (allowed: 0 < seconds <= 3600)")
    if not 2.0 <= rate <= 100.0:
        raise usage_error(f"invalid value for --rate: {rate:g} is out of range (allowed: 2..100 Hz)")
    if not settings.json:
        click.echo(
            f"yaw {yaw:+.1f}°/s, roll {roll:+.1f}°/s, pitch {pitch:+.1f}°/s for {duration:g} s (Ctrl-C stops)", err=True
        )

    async def body(g: Gimbal) -> dict[str, Any]:
        start = time.monotonic()
        async with g.speed_stream(rate) as stream:
            stream.set(yaw=yaw, roll=roll, pitch=pitch)
            await asyncio.sleep(duration)
        elapsed = time.monotonic() - start
        return {
            "speed": {"yaw": yaw, "roll": roll, "pitch": pitch},
            "duration": round(elapsed, 3),
            "rate": rate,
            "released": True,
            "attitude": _angles_obj(await g.get_attitude()),
        }

    obj = run(settings, body)
    a = obj["attitude"]
    emit(
        settings,
        obj,
        f"released after {obj['duration']:.2f} s; now at yaw {a['yaw']:.1f}°, roll {a['roll']:.1f}°, "
        f"pitch {a['pitch']:.1f}°",
    )


# --- joystick, dial (0E/0A) ---------------------------------------------------------------


def _deflection(option: str, value: float) -> float:
    if not -1.0 <= value <= 1.0:
        raise usage_error(
            f"invalid value for {option}: {value:g} is out of range (allowed: -1.0..1.0, full deflection)"
        )
    return value


def _hold_checks(duration: float, rate: float) -> None:
    if not 0.0 < duration <= 3600.0:
        raise usage_error(f"invalid value for --for: {duration:g} is out of range (allowed: 0 < seconds <= 3600)")
    if not 2.0 <= rate <= 100.0:
        raise usage_error(f"invalid value for --rate: {rate:g} is out of range (allowed: 2..100 Hz)")


async def _repeat(send: Callable[[], object], stop: Callable[[], object], duration: float, rate: float) -> int:
    """Send at ``rate`` for ``duration`` (external input must be repeated, like a held stick),
    then send the neutral position, also when cancelled."""
    sent = 0
    end = time.monotonic() + duration
    try:
        while time.monotonic() < end:
            send()
            sent += 1
            await asyncio.sleep(min(1.0 / rate, max(0.0, end - time.monotonic())))
    finally:
        stop()
        await asyncio.sleep(0.02)  # let the neutral frame leave before the bus closes
    return sent


@click.command("joystick")
@click.option("--yaw", type=float, default=0.0, help="Yaw stick deflection, -1.0..1.0.")
@click.option("--roll", type=float, default=0.0, help="Roll stick deflection, -1.0..1.0.")
@click.option("--pitch", type=float, default=0.0, help="Pitch stick deflection, -1.0..1.0.")
@click.option("--for", "duration", type=float, default=1.0, show_default=True, metavar="SECONDS")
@click.option("--rate", type=float, default=20.0, show_default=True, metavar="HZ", help="Repeat rate (2..100 Hz).")
@global_options(subcommand=True)
def joystick_cmd(yaw: float, roll: float, pitch: float, duration: float, rate: float) -> None:
    """Hold the joystick input (0E/0A type 1) for a time, then centre it. No reply."""
    settings = get_settings()
    yaw, roll, pitch = (_deflection(f"--{n}", v) for n, v in (("yaw", yaw), ("roll", roll), ("pitch", pitch)))
    _hold_checks(duration, rate)

    async def body(g: Gimbal) -> dict[str, Any]:
        sent = await _repeat(lambda: g.joystick(pitch, roll, yaw), lambda: g.joystick(0.0, 0.0, 0.0), duration, rate)
        return {"joystick": {"yaw": yaw, "roll": roll, "pitch": pitch}, "sent": sent}

    obj = run(settings, body)
    emit(settings, obj, f"joystick held for {duration:g} s ({obj['sent']} commands), then centred")


@click.command("dial", context_settings={"ignore_unknown_options": True})  # `djir dial -0.5`
@click.argument("value", type=float)
@click.option("--for", "duration", type=float, default=1.0, show_default=True, metavar="SECONDS")
@click.option("--rate", type=float, default=20.0, show_default=True, metavar="HZ", help="Repeat rate (2..100 Hz).")
@global_options(subcommand=True)
def dial_cmd(value: float, duration: float, rate: float) -> None:
    """Turn the dial input (0E/0A type 2) at VALUE, -1.0..1.0, for a time, then stop. No reply."""
    settings = get_settings()
    value = _deflection("VALUE", value)
    _hold_checks(duration, rate)

    async def body(g: Gimbal) -> dict[str, Any]:
        sent = await _repeat(lambda: g.dial(value), lambda: g.dial(0.0), duration, rate)
        return {"dial": value, "sent": sent}

    obj = run(settings, body)
    emit(settings, obj, f"dial held for {duration:g} s ({obj['sent']} commands), then stopped")


@click.command("announce")
@click.argument("version", default="01.00.00.00")
@click.option("--count", type=click.IntRange(1, 3600), default=1, show_default=True, help="How many, at 1 Hz.")
@global_options(subcommand=True)
def announce_cmd(version: str, count: int) -> None:
    """Send the host's own version (v2.5 0E/09 announcement, AA.BB.CC.DD, no reply) at 1 Hz."""
    settings = get_settings()
    validate(lambda: ModuleVersion(DEVICE_ID_SDK, version), {"version": "VERSION"})  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        for i in range(count):
            g.announce_version(version)
            await asyncio.sleep(1.0 if i + 1 < count else 0.02)
        return {"announced": version, "count": count}

    emit(settings, run(settings, body), f"announced host version {version} x{count}")


# --- limits, stiffness ------------------------------------------------------------------------

_LIMIT_FIELDS = ("pitch_max", "pitch_min", "yaw_max", "yaw_min", "roll_max", "roll_min")


@click.group("limits")
def limits_group() -> None:
    """Angle limits, in whole degrees (magnitudes)."""


@limits_group.command("get")
@global_options(subcommand=True)
def limits_get() -> None:
    """Read the angle limits."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        return dict(jsonable(await g.get_limits()))

    obj = run(settings, body)
    emit(settings, obj, kv_table("angle limits", obj, dict.fromkeys(obj, "°")))


def _limit_option(name: str) -> Callable[[F], F]:
    return click.option(
        "--" + name.replace("_", "-"),
        name,
        type=int,
        metavar="DEG",
        help=f"{name.replace('_', ' ')} (0..179; firmware: pitch max ≤145, pitch min ≤55, roll ≤30)",
    )


@limits_group.command("set")
@_limit_option("pitch_max")
@_limit_option("pitch_min")
@_limit_option("yaw_max")
@_limit_option("yaw_min")
@_limit_option("roll_max")
@_limit_option("roll_min")
@global_options(subcommand=True)
def limits_set(**given: int | None) -> None:
    """Set angle limits; limits not given keep their current value."""
    settings = get_settings()
    values = {k: v for k, v in given.items() if v is not None}
    if not values:
        raise usage_error("limits set: give at least one of " + ", ".join("--" + f.replace("_", "-") for f in given))
    validate(lambda: SetAngleLimits(True, **{**dict.fromkeys(_LIMIT_FIELDS, 0), **values}))

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..client.results import AngleLimits

        current = jsonable(await g.get_limits())
        await g.set_limits(AngleLimits(**{**current, **values}))
        return dict(jsonable(await g.get_limits()))

    obj = run(settings, body)
    emit(settings, obj, kv_table("angle limits", obj, dict.fromkeys(obj, "°")))


@click.group("stiffness")
def stiffness_group() -> None:
    """Motor stiffness per axis, 0..100."""


@stiffness_group.command("get")
@global_options(subcommand=True)
def stiffness_get() -> None:
    """Read the motor stiffness."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        return dict(jsonable(await g.get_stiffness()))

    obj = run(settings, body)
    emit(settings, obj, kv_table("motor stiffness", obj))


@stiffness_group.command("set")
@click.option("--pitch", type=int, help="Pitch stiffness 0..100.")
@click.option("--roll", type=int, help="Roll stiffness 0..100.")
@click.option("--yaw", type=int, help="Yaw stiffness 0..100.")
@global_options(subcommand=True)
def stiffness_set(pitch: int | None, roll: int | None, yaw: int | None) -> None:
    """Set motor stiffness; axes not given keep their current value."""
    settings = get_settings()
    values = {k: v for k, v in {"pitch": pitch, "roll": roll, "yaw": yaw}.items() if v is not None}
    if not values:
        raise usage_error("stiffness set: give at least one of --pitch, --roll, --yaw")
    validate(lambda: SetMotorStiffness(True, **{"pitch": 0, "roll": 0, "yaw": 0, **values}))

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..client.results import Stiffness

        current = jsonable(await g.get_stiffness())
        await g.set_stiffness(Stiffness(**{**current, **values}))
        return dict(jsonable(await g.get_stiffness()))

    obj = run(settings, body)
    emit(settings, obj, kv_table("motor stiffness", obj))


# --- push -------------------------------------------------------------------------------------


def _push_obj(p: Any) -> dict[str, Any]:
    return dict(p.to_fields())


@click.command("push")
@click.argument("state", type=click.Choice(["on", "off", "listen"]))
@click.option("--count", "-n", type=click.IntRange(1), help="listen: stop after this many pushes.")
@click.option(
    "--duration", "-d", type=click.FloatRange(0.0, min_open=True), help="listen: stop after this many seconds."
)
@global_options(subcommand=True)
def push_cmd(state: str, count: int | None, duration: float | None) -> None:
    """Parameter push (0E/08): on, off, or listen (enable, print pushes, disable at the end)."""
    settings = get_settings()
    if state != "listen" and (count is not None or duration is not None):
        raise usage_error("--count and --duration apply to `push listen` only")

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..protocol.commands import ParameterPush

        if state in ("on", "off"):
            await g.set_push(state == "on")
            return {"push": state}
        received = 0
        sub = g.subscribe(ParameterPush)
        await g.set_push(True)
        deadline = None if duration is None else time.monotonic() + duration
        try:
            while count is None or received < count:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    break
                try:
                    p = await sub.get(timeout=left)
                except (TimeoutError, asyncio.TimeoutError):
                    break
                received += 1
                obj = _push_obj(p)
                if settings.json:
                    sys.stdout.write(_dumps(obj) + "\n")
                    sys.stdout.flush()
                else:
                    click.echo(
                        f"attitude {p.yaw:7.1f} {p.roll:7.1f} {p.pitch:7.1f}   joint {p.joint_yaw:7.1f} "
                        f"{p.joint_roll:7.1f} {p.joint_pitch:7.1f}"
                    )
        finally:
            sub.close()
            await g.set_push(False)
        return {"push": "off", "received": received}

    obj = run(settings, body)
    if state == "listen":
        if not settings.json:
            click.echo(f"{obj['received']} pushes; push disabled", err=True)
        return
    emit(settings, obj, f"parameter push {state}")


def _dumps(obj: Any) -> str:
    from ._output import dumps

    return dumps(obj)


# --- user parameters --------------------------------------------------------------------------

#: Documented parameters by name (what `param get` accepts besides raw IDs).
PARAM_NAMES = {"parameter_table": PARAM_TABLE, "follow_function": FOLLOW_FUNCTION, "motor_function": MOTOR_FUNCTION}
#: Friendly write forms: NAME=VALUE.
SET_FORMS = "parameter_table=0..2, roll_mode=" + "|".join(_names(RollMode)) + ", motor_off=true|false, ID=HEX"


def _param_id(text: str) -> int:
    if text in PARAM_NAMES:
        return PARAM_NAMES[text]
    try:
        value = int(text, 0)
    except ValueError:
        raise usage_error(
            f"invalid parameter {text!r}: a name ({', '.join(PARAM_NAMES)}) or an ID 0..255 (e.g. 0x14)"
        ) from None
    if not 0 <= value <= 255:
        raise usage_error(f"invalid parameter {text!r}: ID out of range (allowed: 0..255)")
    return value


def _param_assignment(text: str) -> UserParam:
    key, sep, value = text.partition("=")
    if not sep:
        raise usage_error(f"invalid assignment {text!r}: use NAME=VALUE ({SET_FORMS})")
    key = key.strip()
    value = value.strip()
    if key in ("parameter_table", "table"):
        try:
            table: object = int(value, 0)
        except ValueError:
            table = value
        return validate(lambda: ParameterTable(table))  # type: ignore[arg-type]
    if key in ("roll_mode", "follow_function"):
        return validate(lambda: FollowFunction(value))  # type: ignore[arg-type]
    if key in ("motor_off", "motor_function"):
        flags = {"true": True, "on": True, "1": True, "false": False, "off": False, "0": False}
        if value.lower() not in flags:
            raise usage_error(f"invalid value for motor_off: {value!r} (allowed: true, false)")
        return MotorFunction(flags[value.lower()])
    pid = _param_id(key)
    try:
        raw = bytes.fromhex(value)
    except ValueError:
        raise usage_error(f"invalid value for parameter 0x{pid:02x}: {value!r} is not hex bytes (e.g. 0102)") from None
    return validate(lambda: RawParam(pid, raw))


def _param_row(p: UserParam) -> dict[str, Any]:
    return dict(p.to_fields())


@click.group("param")
def param_group() -> None:
    """User parameters (0E/0B, 0E/0C): documented ones by name, any ID raw."""


@param_group.command("get")
@click.argument("params", nargs=-1, required=True, metavar="NAME|ID...")
@global_options(subcommand=True)
def param_get(params: tuple[str, ...]) -> None:
    """Read parameters: parameter_table, follow_function, motor_function, or IDs (0x14)."""
    settings = get_settings()
    ids = [_param_id(p) for p in params]
    validate(lambda: GetUserParams(ids))

    async def body(g: Gimbal) -> dict[str, Any]:
        got = await g.get_user_params(*ids)
        return {"params": [_param_row(p) for p in got.values()]}

    obj = run(settings, body)
    _show_params(settings, obj)


@param_group.command("set")
@click.argument("assignments", nargs=-1, required=True, metavar="NAME=VALUE...")
@global_options(subcommand=True)
def param_set(assignments: tuple[str, ...]) -> None:
    """Write parameters: parameter_table=1, roll_mode=roll_360, motor_off=true, or 0x14=0102."""
    settings = get_settings()
    params = [_param_assignment(a) for a in assignments]

    async def body(g: Gimbal) -> dict[str, Any]:
        got = await g.set_user_params(*params)
        return {"params": [_param_row(p) for p in got.values()]}

    obj = run(settings, body)
    _show_params(settings, obj)


def _show_params(settings: Any, obj: dict[str, Any]) -> None:
    if settings.json:
        emit(settings, obj)
        return
    from rich.table import Table

    table = Table("id", "name", "raw", "value", box=None, pad_edge=False)
    for p in obj["params"]:
        extra = " ".join(f"{k}={v}" for k, v in p.items() if k not in ("id", "name", "raw"))
        table.add_row(f"0x{p['id']:02x}", p["name"] or "-", p["raw"], extra)
    emit(settings, obj, table)


# --- modes ------------------------------------------------------------------------------------


@click.command("orientation")
@click.argument("mode", type=click.Choice(_names(Orientation, ("none",)), case_sensitive=False))
@global_options(subcommand=True)
def orientation_cmd(mode: str) -> None:
    """Landscape/portrait orientation (0E/0D)."""
    settings = get_settings()
    validate(lambda: SetOperatingMode(orientation=mode))  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        await g.set_orientation(mode)
        return {"orientation": mode}

    emit(settings, run(settings, body), f"orientation: {mode}")


def _simple(name: str, help_text: str, build: Any, action: Any, done: str) -> click.Command:
    @click.command(name, help=help_text)
    @global_options(subcommand=True)
    def cmd() -> None:
        settings = get_settings()
        validate(build)

        async def body(g: Gimbal) -> dict[str, Any]:
            await action(g)
            return {"done": name}

        emit(settings, run(settings, body), done)

    return cmd


recenter_cmd = _simple(
    "recenter",
    "Recenter the gimbal (0E/0E FE 01).",
    lambda: RecenterSelfieFollow(FollowMode.UNCHANGED, ModeAction.RECENTER),
    lambda g: g.recenter(),
    "recentering",
)
selfie_cmd = _simple(
    "selfie",
    "Selfie: turn the camera towards the operator (0E/0E FE 02).",
    lambda: RecenterSelfieFollow(FollowMode.UNCHANGED, ModeAction.SELFIE),
    lambda g: g.selfie(),
    "selfie",
)
activetrack_cmd = _simple(
    "activetrack",
    "Toggle ActiveTrack (0E/11 03).",
    lambda: ActiveTrack(TrackAction.TOGGLE),
    lambda g: g.toggle_active_track(),
    "ActiveTrack toggled",
)


@click.command("follow")
@click.argument("mode", type=click.Choice(_names(FollowMode, ("unchanged",)), case_sensitive=False))
@global_options(subcommand=True)
def follow_cmd(mode: str) -> None:
    """Follow mode (0E/0E): lock, yaw_follow or sport."""
    settings = get_settings()
    validate(lambda: RecenterSelfieFollow(mode, ModeAction.NONE))  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        await g.set_follow_mode(mode)
        return {"follow_mode": mode}

    emit(settings, run(settings, body), f"follow mode: {mode}")


# --- auto-tune --------------------------------------------------------------------------------


@click.command("autotune")
@click.option(
    "--type",
    "tune_type",
    type=click.Choice(_names(AutoTuneType), case_sensitive=False),
    default="default",
    show_default=True,
)
@click.option(
    "--max-time",
    type=click.FloatRange(1.0, 3600.0),
    default=300.0,
    show_default=True,
    metavar="SECONDS",
    help="Give up (and send stop) after this long.",
)
@global_options(subcommand=True)
def autotune_cmd(tune_type: str, max_time: float) -> None:
    """Run auto-tune with a progress bar (stopped on Ctrl-C). Keep the gimbal still."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        if settings.json:

            def on_json(p: Any) -> None:
                sys.stdout.write(_dumps({"state": p.state.name.lower(), "progress": p.progress}) + "\n")
                sys.stdout.flush()

            final = await g.auto_tune(tune_type=tune_type, on_progress=on_json, timeout=max_time)
        else:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            with Progress(
                TextColumn("auto-tune"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn()
            ) as bar:
                task = bar.add_task("auto-tune", total=100)

                def on_bar(p: Any) -> None:
                    bar.update(task, completed=p.progress)

                final = await g.auto_tune(tune_type=tune_type, on_progress=on_bar, timeout=max_time)
        return {"state": final.state.name.lower(), "progress": final.progress, "error_code": final.error_code}

    obj = run(settings, body)
    emit(settings, obj, "auto-tune done")


# --- camera -----------------------------------------------------------------------------------


@click.group("camera")
def camera_group() -> None:
    """Camera control through the gimbal's camera port (0D/00, 0D/01)."""


def _camera(name: str, command: CameraCommand, help_text: str) -> click.Command:
    @click.command(name, help=help_text)
    @global_options(subcommand=True)
    def cmd() -> None:
        settings = get_settings()

        async def body(g: Gimbal) -> dict[str, Any]:
            await g.camera(command)
            return {"camera": command.name.lower()}

        emit(settings, run(settings, body), f"camera: {command.name.lower().replace('_', ' ')}")

    return cmd


camera_group.add_command(_camera("shutter", CameraCommand.SHUTTER, "Take a photo (press the shutter)."))
camera_group.add_command(_camera("stop-shutter", CameraCommand.STOP_SHUTTER, "Release the shutter."))
camera_group.add_command(_camera("record-start", CameraCommand.START_RECORDING, "Start recording."))
camera_group.add_command(_camera("record-stop", CameraCommand.STOP_RECORDING, "Stop recording."))
camera_group.add_command(_camera("center-focus", CameraCommand.CENTER_FOCUS, "Focus on the centre."))
camera_group.add_command(_camera("end-center-focus", CameraCommand.END_CENTER_FOCUS, "End centre focus."))


@camera_group.command("status")
@global_options(subcommand=True)
def camera_status() -> None:
    """Whether the camera is recording."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        s = await g.get_camera_status()
        return {"recording": s.recording, "state": s.state.name.lower()}

    obj = run(settings, body)
    emit(settings, obj, "recording" if obj["recording"] else "not recording")


# --- focus motor ------------------------------------------------------------------------------


@click.group("focus")
def focus_group() -> None:
    """The focus motor (0E/12): position 0..4095, calibration."""


@focus_group.command("set")
@click.argument("position", type=int)
@click.option(
    "--hold",
    type=click.FloatRange(0.0, 60.0),
    default=0.0,
    metavar="SECONDS",
    help="Keep re-sending the position for this long (0: once).",
)
@global_options(subcommand=True)
def focus_set(position: int, hold: float) -> None:
    """Drive the focus motor to POSITION (0..4095). The command has no reply."""
    settings = get_settings()
    validate(lambda: FocusSetPosition(position=position), {"position": "POSITION"})

    async def body(g: Gimbal) -> dict[str, Any]:
        if hold > 0:
            async with g.focus_stream(position=position):
                await asyncio.sleep(hold)
        else:
            g.set_focus_position(position)
            await asyncio.sleep(0.05)  # let the frames leave before the bus closes
        return {"position": position}

    emit(settings, run(settings, body), f"focus position {position} sent")


@focus_group.command("get")
@global_options(subcommand=True)
def focus_get() -> None:
    """Read the focus motor's position and calibration state."""
    settings = get_settings()

    async def body(g: Gimbal) -> dict[str, Any]:
        p = await g.get_focus_position()
        return {"position": p.position, "calibration": p.calibration.name.lower(), "motor_type": p.motor_type}

    obj = run(settings, body)
    emit(settings, obj, kv_table("focus motor", obj))


@focus_group.command("calibrate")
@click.argument(
    "operation",
    type=click.Choice(_names(FocusCalibration, ("none",)), case_sensitive=False),
    default="auto",
)
@global_options(subcommand=True)
def focus_calibrate(operation: str) -> None:
    """A calibration step: auto (default), manual, set_min, set_max, stop."""
    settings = get_settings()
    validate(lambda: FocusCalibrate(operation=operation))  # type: ignore[arg-type]

    async def body(g: Gimbal) -> dict[str, Any]:
        r = await g.calibrate_focus(operation)
        return {"operation": operation, "result": r.result.name.lower(), "motor_type": r.motor_type}

    obj = run(settings, body)
    if obj["result"] != "ok":
        if settings.json:
            emit(settings, obj)
        raise CliError(f"focus calibration {operation}: the gimbal reports failure")
    emit(settings, obj, f"focus calibration {operation}: ok")


COMMANDS: list[click.Command] = [
    version_cmd,
    info_cmd,
    angles_cmd,
    move_cmd,
    speed_cmd,
    joystick_cmd,
    dial_cmd,
    announce_cmd,
    limits_group,
    stiffness_group,
    push_cmd,
    param_group,
    orientation_cmd,
    recenter_cmd,
    selfie_cmd,
    follow_cmd,
    autotune_cmd,
    activetrack_cmd,
    camera_group,
    focus_group,
]
