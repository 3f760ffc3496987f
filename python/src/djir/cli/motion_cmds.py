"""Motion commands: presets, sequences (run, replay), timelapse, panorama, record.

Files and values are checked before anything is opened (exit 2, nothing sent); a
sequence is checked again against the gimbal's own angle limits once connected, still
before anything moves (exit 2). Moving commands show a progress bar on stderr, or print
one JSON object per event with ``--json``. Ctrl-C and SIGTERM stop the motion and
release control before the process exits 130.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Awaitable, Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click

from ..errors import FieldRangeError
from ..motion import (
    MotionFileError,
    MotionLimits,
    Plan,
    PlanLimitError,
    Pose,
    PresetFileError,
    PresetNotFoundError,
    PresetStore,
    Progress,
    Sequence,
    execute,
    plan,
)
from ..motion.executor import MotionAbortedError, check_options
from ..motion.lapse import Shot, ShotResult, panorama_poses, shoot, timelapse_poses
from ..motion.record import Recorder, record
from ._exit import CliError, ExitCode, Terminated, usage_error
from ._limits import ApiRange, cli_range
from ._output import dumps, emit, kv_table
from ._session import run, validate
from ._settings import Settings, get_settings, global_options

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["COMMANDS"]

T = TypeVar("T")


def _api(module: str, lo: str, hi: str, unit: str = "", *, integer: bool = False, min_open: bool = False) -> ApiRange:
    """An option range from the motion API's own constants (imported when first needed)."""

    def bounds() -> tuple[float, float]:
        import importlib

        mod = importlib.import_module(module)
        return (float(getattr(mod, lo)), float(getattr(mod, hi)))

    return ApiRange(bounds, unit=unit, source=f"{module}:{lo},{hi}", integer=integer, min_open=min_open)


_EXE, _LAPSE, _REC = "djir.motion.executor", "djir.motion.lapse", "djir.motion.record"


class Interrupted(CliError):
    exit_code = int(ExitCode.INTERRUPTED)


def _usage(exc: Exception) -> CliError:
    return usage_error(str(exc))


def _store(path: str | None) -> PresetStore:
    return PresetStore(path)


def _pose_option(text: str, option: str) -> Pose:
    try:
        return Pose.parse(text, option)
    except FieldRangeError as exc:
        raise usage_error(f"invalid value for {option}: {exc}") from None


def _motion_run(settings: Settings, body: Callable[[Gimbal], Awaitable[T]]) -> T:
    """:func:`run` (which turns SIGTERM into cancellation, so the motion releases) with the
    motion errors mapped to exit codes."""

    async def guarded(g: Gimbal) -> T:
        try:
            return await body(g)
        except (MotionFileError, PlanLimitError, PresetNotFoundError, PresetFileError) as exc:
            raise usage_error(str(exc)) from None
        except MotionAbortedError as exc:
            raise CliError(str(exc)) from None

    try:
        return run(settings, guarded)
    except KeyboardInterrupt:
        raise Interrupted("interrupted: motion stopped, control released") from None
    except Terminated:
        raise Terminated("terminated (SIGTERM): motion stopped, control released") from None


# --- progress ---------------------------------------------------------------------------------


@contextlib.contextmanager
def _progress(settings: Settings, total: float, label: str) -> Iterator[Callable[[float, str], None]]:
    """A rich progress bar on stderr (nothing with --json); yields ``update(done, text)``."""
    if settings.json or not sys.stderr.isatty():
        yield lambda done, text: None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from ._output import err_console

    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.fields[info]}"),
        TimeRemainingColumn(),
        console=err_console(),
        transient=False,
    ) as bar:
        task = bar.add_task(label, total=total, info="")

        def update(done: float, text: str) -> None:
            bar.update(task, completed=done, info=text)

        yield update


def _json_line(obj: dict[str, Any]) -> None:
    sys.stdout.write(dumps(obj) + "\n")
    sys.stdout.flush()


# --- preset -----------------------------------------------------------------------------------

_presets_option = click.option(
    "--presets",
    "presets_path",
    metavar="FILE",
    envvar="DJIR_PRESETS",
    help="Presets file (default: presets.json in the platform config dir; env DJIR_PRESETS).",
)


@click.group("preset")
def preset_group() -> None:
    """Named positions: save the current attitude, go back to it, list, delete."""


@preset_group.command("save")
@click.argument("name")
@click.option("--pose", "pose_text", metavar="AXIS=DEG,..", help="Save this pose instead of the current attitude.")
@_presets_option
@global_options(subcommand=True)
def preset_save(name: str, pose_text: str | None, presets_path: str | None) -> None:
    """Save the gimbal's attitude now (or --pose) as preset NAME."""
    settings = get_settings()
    store = _store(presets_path)
    try:
        from ..motion.presets import check_name

        check_name(name)
    except FieldRangeError as exc:
        raise usage_error(f"invalid preset name: {exc}") from None
    if pose_text is not None:
        pose = _pose_option(pose_text, "--pose")
    else:

        async def body(g: Gimbal) -> Pose:
            a = await g.get_attitude()
            return Pose(a.yaw, a.pitch, a.roll)

        pose = _motion_run(settings, body)
    try:
        store.save(name, pose)
    except PresetFileError as exc:
        raise CliError(str(exc)) from None
    emit(settings, {"saved": name, "pose": pose.to_dict(), "file": str(store.path)}, f"saved {name}: {pose}")


@preset_group.command("goto")
@click.argument("name")
@click.option(
    "--time",
    "duration",
    type=float,
    default=2.0,
    show_default=True,
    metavar="SECONDS",
    help="Time for the move, 0..25.5 s.",
)
@click.option("--wait", "-w", is_flag=True, help="Return when the move is over, and print where it is.")
@_presets_option
@global_options(subcommand=True)
def preset_goto(name: str, duration: float, wait: bool, presets_path: str | None) -> None:
    """Move to preset NAME over --time seconds."""
    settings = get_settings()
    store = _store(presets_path)
    try:
        pose = store.get(name)
    except (PresetNotFoundError, PresetFileError, FieldRangeError) as exc:
        raise usage_error(str(exc)) from None
    from ..protocol.commands import PositionControl

    validate(lambda: PositionControl(time_for_action=duration), {"time_for_action": "--time"})

    async def body(g: Gimbal) -> dict[str, Any]:
        from ..motion import goto_preset

        await goto_preset(g, store, name, time=duration, wait=wait)
        out: dict[str, Any] = {"preset": name, "pose": pose.to_dict(), "time": duration}
        if wait:
            a = await g.get_attitude()
            out["attitude"] = {"yaw": a.yaw, "pitch": a.pitch, "roll": a.roll}
        return out

    obj = _motion_run(settings, body)
    emit(settings, obj, f"moving to {name} ({pose}) over {duration:g} s")


@preset_group.command("list")
@_presets_option
@global_options(subcommand=True)
def preset_list(presets_path: str | None) -> None:
    """List the presets."""
    settings = get_settings()
    store = _store(presets_path)
    try:
        presets = store.list()
    except PresetFileError as exc:
        raise CliError(str(exc)) from None
    obj = {"file": str(store.path), "presets": {n: p.to_dict() for n, p in presets.items()}}
    if settings.json:
        emit(settings, obj)
        return
    if not presets:
        emit(settings, obj, f"no presets in {store.path}")
        return
    from rich.table import Table

    table = Table("name", "yaw", "pitch", "roll", box=None, pad_edge=False)
    for n, p in presets.items():
        table.add_row(n, *("-" if v is None else f"{v:7.1f}°" for v in (p.yaw, p.pitch, p.roll)))
    emit(settings, obj, table)


@preset_group.command("delete")
@click.argument("name")
@_presets_option
@global_options(subcommand=True)
def preset_delete(name: str, presets_path: str | None) -> None:
    """Delete preset NAME."""
    settings = get_settings()
    store = _store(presets_path)
    try:
        store.delete(name)
    except (PresetNotFoundError, FieldRangeError) as exc:
        raise usage_error(str(exc)) from None
    except PresetFileError as exc:
        raise CliError(str(exc)) from None
    emit(settings, {"deleted": name}, f"deleted {name}")


# --- run / replay -----------------------------------------------------------------------------


def _load_plan(path: str, stretch: bool, limits: MotionLimits | None = None) -> tuple[Sequence, Plan]:
    try:
        seq = Sequence.load(path)
        return seq, plan(seq, limits, stretch=stretch)
    except (MotionFileError, PlanLimitError) as exc:
        raise usage_error(f"invalid plan: {exc}") from None


def _write_plot(path: str, p: Plan, executed: list[tuple[float, dict[str, float]]] | None = None) -> None:
    from ..motion.svg import plot_svg

    if not path.lower().endswith(".svg"):
        raise usage_error(f"--plot {path}: only SVG is written (name the file *.svg)")
    try:
        Path(path).write_text(plot_svg(p, executed), encoding="utf-8")
    except OSError as exc:
        raise CliError(f"cannot write {path}: {exc}") from None


def _run_sequence(
    settings: Settings,
    path: str,
    *,
    dry_run: bool,
    plot: str | None,
    stretch: bool,
    latency: float,
    rate: float,
    lead_in: bool,
    camera: bool,
) -> None:
    seq, p = _load_plan(path, stretch)
    if plot is not None:
        _write_plot(plot, p)
    if dry_run:
        obj = {"file": path, "valid": True, **p.to_dict()}
        if settings.json:
            emit(settings, obj)
            return
        rows: dict[str, Any] = {
            "duration": f"{p.duration:g} s",
            "keyframes": len(seq.keyframes),
            "axes": ", ".join(p.axes) or "-",
        }
        for axis, pk in p.peaks.items():
            rows[f"{axis} peak"] = f"{pk['speed']:.1f} °/s, {pk['accel']:.1f} °/s², {pk['min']:.1f}..{pk['max']:.1f}°"
        for k, f in p.stretched:
            rows[f"stretched keyframe {k}"] = f"x{f:.3f}"
        rows["camera actions"] = len(p.events)
        emit(settings, obj, kv_table(f"{path}: valid plan", rows))
        return
    try:
        check_options(rate_hz=rate, latency=latency)
    except FieldRangeError as exc:
        raise usage_error(f"invalid value for --{exc.field.replace('_hz', '').replace('_', '-')}: {exc}") from None

    async def body(g: Gimbal) -> dict[str, Any]:
        limits = await MotionLimits.from_gimbal(g)
        gp = plan(seq, limits, stretch=stretch)  # the gimbal's angle limits: refused before moving
        with _progress(settings, gp.duration, Path(path).name) as update:

            def on_progress(ev: Progress) -> None:
                if settings.json:
                    if ev.kind != "tick" or int(ev.t * 10) % 2 == 0:
                        _json_line(ev.to_dict())
                    return
                update(min(ev.t, gp.duration), f"{ev.kind} err {ev.error:.2f}°")

            result = await execute(
                g,
                gp,
                on_progress=on_progress,
                rate_hz=rate,
                latency=latency,
                lead_in_speed=30.0 if lead_in else None,
                camera=camera,
            )
        if plot is not None:
            _write_plot(plot, gp, result.samples)
        a = await g.get_attitude()
        return {
            "event": "result",
            "file": path,
            **result.to_dict(),
            "attitude": {"yaw": a.yaw, "pitch": a.pitch, "roll": a.roll},
            "released": True,
        }

    obj = _motion_run(settings, body)
    emit(
        settings,
        obj,
        f"done in {obj['duration']:.2f} s: path error rms {obj['rms_error']:.2f}°, max {obj['max_error']:.2f}°, "
        f"end {obj['end_error']:.2f}°; control released",
    )


def _sequence_options(f: Callable[..., Any]) -> Callable[..., Any]:
    for opt in reversed(
        [
            click.option("--stretch", is_flag=True, help="Lengthen segments that exceed speed/accel limits."),
            click.option(
                "--latency",
                type=_api(_EXE, "MIN_LATENCY_S", "MAX_LATENCY_S", "s"),
                default=0.0,
                show_default=True,
                metavar="SECONDS",
                help="How long the gimbal takes to act on a speed command (feed-forward look-ahead).",
            ),
            click.option(
                "--rate",
                type=_api(_EXE, "MIN_RATE_HZ", "MAX_RATE_HZ", "Hz"),
                default=50.0,
                show_default=True,
                metavar="HZ",
                help="Control rate.",
            ),
            click.option("--no-lead-in", is_flag=True, help="Do not move to the first keyframe's pose first."),
            click.option("--no-camera", is_flag=True, help="Do not send the keyframes' shutter/record actions."),
        ]
    ):
        f = opt(f)
    return f


@click.command("run")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option(
    "--dry-run", is_flag=True, help="Check the file and print the plan; no gimbal needed (exit 2 if invalid)."
)
@click.option("--plot", metavar="OUT.svg", help="Draw the planned path (and, after a run, the measured one).")
@_sequence_options
@global_options(subcommand=True)
def run_cmd(
    file: str,
    dry_run: bool,
    plot: str | None,
    stretch: bool,
    latency: float,
    rate: float,
    no_lead_in: bool,
    no_camera: bool,
) -> None:
    """Run a keyframe sequence FILE (docs/motion.md); Ctrl-C stops and releases."""
    _run_sequence(
        get_settings(),
        file,
        dry_run=dry_run,
        plot=plot,
        stretch=stretch,
        latency=latency,
        rate=rate,
        lead_in=not no_lead_in,
        camera=not no_camera,
    )


@click.command("replay")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--plot", metavar="OUT.svg", help="Draw the recorded and the replayed path.")
@_sequence_options
@global_options(subcommand=True)
def replay_cmd(
    file: str, plot: str | None, stretch: bool, latency: float, rate: float, no_lead_in: bool, no_camera: bool
) -> None:
    """Replay a recording FILE (from `djir record`) with its timing."""
    _run_sequence(
        get_settings(),
        file,
        dry_run=False,
        plot=plot,
        stretch=stretch,
        latency=latency,
        rate=rate,
        lead_in=not no_lead_in,
        camera=not no_camera,
    )


# --- record -----------------------------------------------------------------------------------


@click.command("record")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option(
    "--for",
    "duration",
    type=_api(_REC, "MIN_DURATION_S", "MAX_DURATION_S", "s", min_open=True),
    required=True,
    metavar="SECONDS",
    help="How long to record.",
)
@click.option(
    "--rate",
    type=_api(_REC, "MIN_RATE_HZ", "MAX_RATE_HZ", "Hz"),
    default=20.0,
    show_default=True,
    metavar="HZ",
    help="Samples per second.",
)
@click.option("--focus", is_flag=True, help="Record the focus motor's position too.")
@global_options(subcommand=True)
def record_cmd(file: str, duration: float, rate: float, focus: bool) -> None:
    """Record the attitude while you move the gimbal (by hand or joystick) into FILE.

    The file is a sequence: `djir replay FILE` (or `djir run`) plays it back. Ctrl-C
    stops early and keeps what was recorded.
    """
    settings = get_settings()
    if not 0 < duration <= 86400:
        raise usage_error(f"invalid value for --for: {duration:g} (allowed: 0 < seconds <= 86400)")
    try:
        rec = Recorder(rate, focus=focus)
    except FieldRangeError as exc:
        raise usage_error(f"invalid value for --rate: {exc}") from None
    out = Path(file)
    if not out.parent.exists():
        raise usage_error(f"cannot write {file}: directory {out.parent} does not exist")

    def save() -> int:
        if not rec.keyframes:
            return 0
        rec.sequence(name=out.stem).dump(out)
        return len(rec.keyframes)

    async def body(g: Gimbal) -> dict[str, Any]:
        with _progress(settings, duration, f"recording {out.name}") as update:

            def on_sample(kf: Any) -> None:
                if settings.json:
                    _json_line({"event": "sample", "t": kf.t, "yaw": kf.yaw, "pitch": kf.pitch, "roll": kf.roll})
                update(kf.t, f"yaw {kf.yaw:.1f}° pitch {kf.pitch:.1f}°")

            try:
                await record(g, duration, on_sample=on_sample, recorder=rec)
            finally:
                save()
        return {"event": "result", "file": file, "samples": len(rec.keyframes), "duration": rec.keyframes[-1].t}

    try:
        obj = _motion_run(settings, body)
    except (Interrupted, Terminated):
        click.echo(f"djir: stopped early; {len(rec.keyframes)} samples saved to {file}", err=True)
        raise
    emit(settings, obj, f"recorded {obj['samples']} samples ({obj['duration']:g} s) to {file}")


# --- timelapse, pano --------------------------------------------------------------------------


def _shoot_cmd(
    settings: Settings,
    poses: list[Pose],
    *,
    interval: float,
    settle: float,
    tolerance: float,
    speed: float,
    start_at: int,
    camera: bool,
    label: str,
) -> None:
    if not 0 <= start_at < len(poses):
        raise usage_error(f"invalid value for --from: {start_at} (allowed: 0..{len(poses) - 1})")
    for name, v, lo, hi in (
        ("--interval", interval, 0.0, 86400.0),
        ("--settle", settle, 0.0, 60.0),
        ("--tolerance", tolerance, 0.01, 10.0),
        ("--speed", speed, 0.5, 180.0),
    ):
        if not lo <= v <= hi:
            raise usage_error(f"invalid value for {name}: {v:g} is out of range (allowed: {lo:g}..{hi:g})")
    res = ShotResult()

    async def body(g: Gimbal) -> dict[str, Any]:
        with _progress(settings, len(poses), label) as update:
            update(start_at, "")

            def on_shot(s: Shot) -> None:
                if settings.json:
                    _json_line({"event": "shot", **s.to_dict(), "of": len(poses)})
                update(s.index + 1, f"shot {s.index + 1}/{len(poses)}")

            await shoot(
                g,
                poses,
                interval=interval,
                settle=settle,
                tolerance=tolerance,
                speed=speed,
                start_at=start_at,
                on_shot=on_shot,
                camera=camera,
                result=res,
            )
        return {"event": "result", "shots": len(res.shots), "total": len(poses), "next_shot": res.next_shot}

    try:
        obj = _motion_run(settings, body)
    except CliError as exc:
        if res.next_shot < len(poses) and res.total:
            click.echo(f"djir: resume with --from {res.next_shot}", err=True)
        raise exc from None
    emit(settings, obj, f"{obj['shots']} shots taken ({obj['total']} in all)")


_shoot_options = [
    click.option(
        "--settle",
        type=_api(_LAPSE, "MIN_SETTLE_S", "MAX_SETTLE_S", "s"),
        default=0.5,
        show_default=True,
        metavar="SECONDS",
        help="Wait after each move.",
    ),
    click.option(
        "--tolerance",
        type=_api(_LAPSE, "MIN_TOLERANCE", "MAX_TOLERANCE", "deg"),
        default=0.1,
        show_default=True,
        metavar="DEG",
        help="How still before the shutter.",
    ),
    click.option(
        "--speed",
        type=_api(_LAPSE, "MIN_MOVE_SPEED", "MAX_MOVE_SPEED", "deg/s"),
        default=30.0,
        show_default=True,
        metavar="DEG/S",
        help="Speed of each move.",
    ),
    click.option(
        "--from",
        "start_at",
        type=cli_range(0, 100_000, why="checked against the number of shots", integer=True),
        default=0,
        show_default=True,
        metavar="K",
        help="Resume at shot K (0 = the first).",
    ),
    click.option("--no-camera", is_flag=True, help="Move and settle but send no shutter."),
]


def _with(options: list[Any]) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    def deco(f: Callable[..., Any]) -> Callable[..., Any]:
        for opt in reversed(options):
            f = opt(f)
        return f

    return deco


@click.command("timelapse")
@click.option("--start", "start", required=True, metavar="AXIS=DEG,..", help="First shot's pose, e.g. yaw=-40,pitch=0.")
@click.option("--via", "via", multiple=True, metavar="AXIS=DEG,..", help="Poses on the way (repeatable).")
@click.option("--end", "end", required=True, metavar="AXIS=DEG,..", help="Last shot's pose.")
@click.option(
    "--shots", type=_api(_LAPSE, "MIN_SHOTS", "MAX_SHOTS", integer=True), required=True, help="Number of shots."
)
@click.option(
    "--interval",
    type=_api(_LAPSE, "MIN_INTERVAL_S", "MAX_INTERVAL_S", "s"),
    required=True,
    metavar="SECONDS",
    help="From one shot's start to the next.",
)
@_with(_shoot_options)
@global_options(subcommand=True)
def timelapse_cmd(
    start: str,
    via: tuple[str, ...],
    end: str,
    shots: int,
    interval: float,
    settle: float,
    tolerance: float,
    speed: float,
    start_at: int,
    no_camera: bool,
) -> None:
    """Motionlapse: SHOTS shots from --start to --end, each verified still.

    Through --via poses if given; each shot after the gimbal is verified still from its
    attitude; resumable with --from K."""
    settings = get_settings()
    positions = [_pose_option(start, "--start"), *(_pose_option(v, "--via") for v in via), _pose_option(end, "--end")]
    try:
        poses = timelapse_poses(positions, shots)
    except FieldRangeError as exc:
        raise usage_error(f"invalid timelapse: {exc}") from None
    _shoot_cmd(
        settings,
        poses,
        interval=interval,
        settle=settle,
        tolerance=tolerance,
        speed=speed,
        start_at=start_at,
        camera=not no_camera,
        label="timelapse",
    )


@click.command("pano")
@click.option(
    "--rows", type=_api(_LAPSE, "MIN_ROWS", "MAX_ROWS", integer=True), required=True, help="Rows of the grid."
)
@click.option(
    "--cols", type=_api(_LAPSE, "MIN_COLS", "MAX_COLS", integer=True), required=True, help="Columns of the grid."
)
@click.option("--fov", required=True, metavar="HxV", help="The lens's field of view in degrees, e.g. 60x40.")
@click.option(
    "--overlap",
    type=_api(_LAPSE, "MIN_OVERLAP", "MAX_OVERLAP"),
    default=0.3,
    show_default=True,
    help="Overlap between neighbours (a fraction).",
)
@click.option("--center", metavar="AXIS=DEG,..", help="Centre of the grid (default yaw=0,pitch=0).")
@click.option(
    "--interval",
    type=_api(_LAPSE, "MIN_INTERVAL_S", "MAX_INTERVAL_S", "s"),
    default=0.0,
    show_default=True,
    metavar="SECONDS",
    help="Minimum time per shot.",
)
@click.option("--dry-run", is_flag=True, help="Print the grid; no gimbal needed.")
@_with(_shoot_options)
@global_options(subcommand=True)
def pano_cmd(
    rows: int,
    cols: int,
    fov: str,
    overlap: float,
    center: str | None,
    interval: float,
    dry_run: bool,
    settle: float,
    tolerance: float,
    speed: float,
    start_at: int,
    no_camera: bool,
) -> None:
    """Panorama: a ROWS x COLS grid of shots, serpentine.

    The grid steps by the field of view less the overlap, top row first, left to right
    then right to left; each shot after the gimbal is verified still."""
    settings = get_settings()
    try:
        h_text, _, v_text = fov.lower().partition("x")
        fov_h, fov_v = float(h_text), float(v_text)
    except ValueError:
        raise usage_error(f"invalid value for --fov: {fov!r} (expected HxV in degrees, e.g. 60x40)") from None
    c = _pose_option(center, "--center") if center else None
    try:
        poses = panorama_poses(rows, cols, fov_h, fov_v, overlap, c)
    except FieldRangeError as exc:
        raise usage_error(f"invalid panorama: {exc}") from None
    if dry_run:
        obj = {"shots": [p.to_dict() for p in poses]}
        if settings.json:
            emit(settings, obj)
        else:
            emit(settings, obj, "\n".join(f"{i:3d}  {p}" for i, p in enumerate(poses)))
        return
    _shoot_cmd(
        settings,
        poses,
        interval=interval,
        settle=settle,
        tolerance=tolerance,
        speed=speed,
        start_at=start_at,
        camera=not no_camera,
        label="panorama",
    )


COMMANDS = [preset_group, run_cmd, replay_cmd, record_cmd, timelapse_cmd, pano_cmd]
