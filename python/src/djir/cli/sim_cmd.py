"""``djir sim``: run the virtual gimbal in the foreground.

With ``--pty`` it sits behind a pseudo-terminal speaking slcan (a CANable-style adapter):
the terminal's path is the first line of stdout (a script can run it in the background
with stdout to a file and read that line, or ask for a fixed ``--link`` path), and any
slcan host can connect. With
``--interface``/``--channel`` it joins a python-can bus instead (SocketCAN, an adapter, a
``virtual`` channel). Then it logs, one line each, what it received and what it did. Ctrl-C
or SIGTERM stops it cleanly, with exit code 0.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from types import FrameType
from typing import Any

import can
import click

from ..angle_order import LegacyAngleOrder
from ..emulator import Emulator, EmulatorConfig, Faults, SlcanPtyBus
from ..errors import FieldRangeError
from ..protocol.message import ReplyLayout
from ._bus import open_adapter
from ._exit import AdapterError, UsageFailure
from ._settings import BusConfig, Settings

__all__ = ["sim_cmd"]

_FRACTION = click.FloatRange(0.0, 1.0)


def _handle(value: str | None) -> tuple[float, float, float] | None:
    if value is None:
        return None
    parts = value.split(",")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        nums = []
    if len(nums) != 3:
        raise UsageFailure(f"--handle {value!r}: expected YAW,ROLL,PITCH in degrees, e.g. 30,0,-10")
    return (nums[0], nums[1], nums[2])


class _Log:
    """Timestamped lines on stdout, safe from several threads, quiet once stdout is gone."""

    def __init__(self, quiet: bool) -> None:
        self._lock = threading.Lock()
        self._t0 = time.monotonic()
        self.quiet = quiet
        self._broken = False

    def __call__(self, line: str) -> None:
        if self.quiet or self._broken:
            return
        stamp = time.monotonic() - self._t0
        with self._lock:
            try:
                sys.stdout.write(f"[{stamp:9.3f}] {line}\n")
                sys.stdout.flush()
            except (BrokenPipeError, OSError, ValueError):
                self._broken = True


@click.command("sim")
@click.option("--pty", "use_pty", is_flag=True, help="Open an slcan pseudo-terminal; its path is stdout's first line.")
@click.option(
    "--link",
    type=click.Path(dir_okay=False),
    help="With --pty: also make this symlink to the pseudo-terminal (a fixed path for tools); removed on exit.",
)
@click.option("-i", "--interface", help="python-can interface to join instead (socketcan, slcan, pcan, virtual, ...).")
@click.option("-c", "--channel", help="python-can channel (can0, /dev/ttyACM0, a virtual channel name, ...).")
@click.option("--bitrate", type=click.IntRange(1), default=None, help="Bit rate for adapters that set it [1000000].")
@click.option(
    "--layout", type=click.Choice(["latest", "legacy"]), default="latest", show_default=True, help="Reply layout."
)
@click.option(
    "--push-rate",
    type=click.FloatRange(0.0, 1000.0, min_open=True),
    default=1.0,
    show_default=True,
    help="0E/08 pushes per second once enabled.",
)
@click.option(
    "--noise", type=click.FloatRange(0.0, 10.0), default=0.0, show_default=True, help="Angle noise (degrees, 1 sigma)."
)
@click.option("--drop", type=_FRACTION, default=0.0, help="Fraction of replies dropped.")
@click.option("--corrupt", type=_FRACTION, default=0.0, help="Fraction of replies with a flipped bit (bad CRC).")
@click.option("--duplicate", type=_FRACTION, default=0.0, help="Fraction of replies sent twice.")
@click.option("--delay", type=_FRACTION, default=0.0, help="Fraction of replies delayed by --delay-s.")
@click.option("--delay-s", type=click.FloatRange(0.0, 60.0), default=0.05, show_default=True, help="Reply delay.")
@click.option("--reorder", type=_FRACTION, default=0.0, help="Fraction of replies sent after the next one.")
@click.option("--seed", type=click.IntRange(0), default=0, show_default=True, help="Seed for faults and noise.")
@click.option(
    "--heartbeat-rate", type=click.FloatRange(0.0, 20000.0), default=0.0, help="Background frames/s on 0x426."
)
@click.option(
    "--focus-wheel-rate", type=click.FloatRange(0.0, 20000.0), default=0.0, help="Background frames/s on 0x530."
)
@click.option("--handle", "handle", metavar="YAW,ROLL,PITCH", help="Handle orientation in degrees (joint != attitude).")
@click.option("--no-camera", is_flag=True, help="No camera connected: camera commands fail with 0x02.")
@click.option(
    "--silent-autotune-track",
    is_flag=True,
    help="Never answer 0E/0F auto-tune and 0E/11 ActiveTrack (the document shows no reply for them).",
)
@click.option(
    "--legacy-angle-order",
    type=click.Choice([o.value for o in LegacyAngleOrder]),
    default=LegacyAngleOrder.YAW_ROLL_PITCH.value,
    show_default=True,
    help="Angle order of legacy-layout 0E/02 replies (yaw_pitch_roll: the quirk ArduPilot reads).",
)
@click.option("--duration", type=click.FloatRange(0.0, min_open=True), help="Stop after this many seconds.")
@click.option("-q", "--quiet", is_flag=True, help="Print only the pseudo-terminal path (with --pty), no log.")
@click.option("-v", "--verbose", is_flag=True, help="Also log every parameter push.")
@click.pass_context
def sim_cmd(
    ctx: click.Context,
    use_pty: bool,
    link: str | None,
    interface: str | None,
    channel: str | None,
    bitrate: int | None,
    layout: str,
    push_rate: float,
    noise: float,
    drop: float,
    corrupt: float,
    duplicate: float,
    delay: float,
    delay_s: float,
    reorder: float,
    seed: int,
    heartbeat_rate: float,
    focus_wheel_rate: float,
    handle: str | None,
    no_camera: bool,
    silent_autotune_track: bool,
    legacy_angle_order: str,
    duration: float | None,
    quiet: bool,
    verbose: bool,
) -> None:
    """Run a virtual DJI RS gimbal in the foreground until Ctrl-C (or SIGTERM).

    \b
    Examples:
      djir sim --pty                      # then: can.Bus(interface="slcan", channel=<path>)
      djir sim -i socketcan -c vcan0 --push-rate 10
      djir sim --pty --layout legacy --drop 0.1 --seed 7
    """
    settings = ctx.find_object(Settings)
    if interface is None and channel is None and not use_pty and settings is not None and settings.interface:
        interface, channel = settings.interface, settings.channel
        bitrate = bitrate or settings.bitrate
    if use_pty and (interface or channel):
        raise UsageFailure("choose one: --pty (an slcan pseudo-terminal) or --interface/--channel (a python-can bus)")
    if not use_pty and not interface:
        raise UsageFailure(
            "nothing to join: pass --pty for an slcan pseudo-terminal, "
            "or --interface and --channel for a python-can bus"
        )
    if link is not None:
        if not use_pty:
            raise UsageFailure("--link needs --pty (it links to the pseudo-terminal)")
        if os.path.lexists(link) and not os.path.islink(link):
            raise UsageFailure(f"--link {link}: exists and is not a symlink; refusing to replace it")
    handle_angles = _handle(handle)
    try:
        config = EmulatorConfig(
            layout=layout,
            push_rate_hz=push_rate,
            noise_deg=noise,
            heartbeat_hz=heartbeat_rate,
            focus_wheel_hz=focus_wheel_rate,
            camera_connected=not no_camera,
            silent_autotune_track=silent_autotune_track,
            legacy_angle_order=legacy_angle_order,
            seed=seed,
            faults=Faults(
                drop=drop,
                corrupt=corrupt,
                duplicate=duplicate,
                delay=delay,
                delay_s=delay_s,
                reorder=reorder,
                seed=seed,
            ),
        )
    except FieldRangeError as exc:
        raise UsageFailure(str(exc)) from None

    log = _Log(quiet)
    stop = threading.Event()

    def on_signal(signum: int, frame: FrameType | None) -> None:
        stop.set()

    # Handlers first: a Ctrl-C or SIGTERM any time after the path is printed stops cleanly.
    previous: dict[signal.Signals, Any] = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        previous[sig] = signal.signal(sig, on_signal)
    try:
        emu = _run(config, use_pty, link, interface, channel, bitrate, handle_angles, duration, log, stop, verbose)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    s = emu.stats
    log(
        f"stopped: {s.packets_received} packets received, {s.replies_sent} replies, {s.pushes_sent} pushes, "
        f"{s.bad_crc} bad CRC dropped"
    )


def _run(
    config: EmulatorConfig,
    use_pty: bool,
    link: str | None,
    interface: str | None,
    channel: str | None,
    bitrate: int | None,
    handle_angles: tuple[float, float, float] | None,
    duration: float | None,
    log: _Log,
    stop: threading.Event,
    verbose: bool,
) -> Emulator:
    bus: can.BusABC
    pty_path: str | None = None
    if use_pty:
        try:
            pty_bus = SlcanPtyBus()
        except OSError as exc:
            raise AdapterError(f"cannot open a pseudo-terminal: {exc}") from None
        pty_bus.add_listener(log)
        if link is not None:
            try:
                if os.path.islink(link):
                    os.unlink(link)
                os.symlink(pty_bus.pty_path, link)
            except OSError as exc:
                pty_bus.shutdown()
                raise AdapterError(f"--link {link}: cannot create the symlink: {exc}") from None
        pty_path = pty_bus.pty_path
        sys.stdout.write(pty_path + "\n")
        sys.stdout.flush()
        where = f"slcan pseudo-terminal {pty_bus.pty_path}" + (f" (also {link})" if link else "")
        bus = pty_bus
    else:
        assert interface is not None
        bus = open_adapter(BusConfig(interface=interface, channel=channel, bitrate=bitrate or 1_000_000))
        where = f"{interface} channel {channel}"

    emu = Emulator(bus, config, own_bus=True)
    emu.add_listener(log, details=verbose and not log.quiet)
    try:
        emu.start()
        if handle_angles is not None:
            emu.set_handle(*handle_angles)
        faults = config.faults
        names = ("drop", "corrupt", "duplicate", "delay", "reorder")
        fault_text = (", faults " + " ".join(f"{n}={getattr(faults, n):g}" for n in names)) if faults.any else ""
        layout = ReplyLayout(config.layout).value
        log(
            f"virtual DJI RS gimbal on {where}: layout {layout}, push {config.push_rate_hz:g} Hz{fault_text}; "
            "listening on 0x223, answering on 0x222. Ctrl-C stops."
        )
        deadline = None if duration is None else time.monotonic() + duration
        while not stop.is_set():
            wait = 0.5 if deadline is None else min(0.5, deadline - time.monotonic())
            if wait <= 0:
                break
            stop.wait(wait)
    finally:
        emu.stop()
        if link is not None and pty_path is not None and os.path.islink(link) and os.readlink(link) == pty_path:
            os.unlink(link)
    return emu
