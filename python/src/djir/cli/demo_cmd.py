"""``djir demo`` (``make demo``): the emulator and a short scripted session against it.

No hardware needed: the virtual gimbal runs in this process on a python-can ``virtual``
channel, and the session uses the public client API (:class:`djir.client.SyncGimbal`)
exactly as a script driving a real gimbal would. Only the bus differs.
"""

from __future__ import annotations

import os
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TypeVar

import can
import click
from rich.console import Console
from rich.table import Table

from ..emulator import Emulator, EmulatorConfig
from ..errors import DjirError

__all__ = ["demo_cmd", "run_demo"]

T = TypeVar("T")


def _fmt(a: object) -> str:
    yaw, roll, pitch = (getattr(a, n) for n in ("yaw", "roll", "pitch"))
    return f"yaw {yaw:7.1f}°  roll {roll:6.1f}°  pitch {pitch:6.1f}°"


@contextmanager
def _emulator(layout: str) -> Iterator[tuple[Emulator, can.BusABC]]:
    channel = f"djir-demo-{os.getpid()}-{uuid.uuid4().hex[:8]}"
    emu_bus = can.Bus(interface="virtual", channel=channel)
    host_bus = can.Bus(interface="virtual", channel=channel)
    emu = Emulator(emu_bus, EmulatorConfig(layout=layout, push_rate_hz=5.0))
    try:
        with emu:
            yield emu, host_bus
    finally:
        host_bus.shutdown()
        emu_bus.shutdown()


def run_demo(console: Console, layout: str = "latest") -> None:
    """The scripted session (about 6 seconds). Raises :class:`DjirError` if a step fails."""
    from ..client import SyncGimbal
    from ..protocol.commands.gimbal import DEVICE_ID_REMOTE_CONTROLLER, ParameterPush

    console.rule("[bold]djir demo[/]: a virtual DJI RS gimbal and a client session")
    with _emulator(layout) as (emu, bus):
        console.print(
            f"Emulator on a python-can virtual bus ({layout} reply layout). "
            "The client below is the same one you would point at a real gimbal."
        )

        def step(title: str, fn: Callable[[], T]) -> T:
            t0 = time.perf_counter()
            result = fn()
            ms = (time.perf_counter() - t0) * 1000
            console.print(f"[green]✓[/] {title} [dim]({ms:.1f} ms)[/]")
            return result

        with SyncGimbal(bus) as g:
            layout_seen = g.reply_layout.value if g.reply_layout is not None else "unknown"
            console.print(f"Connected: the gimbal answers with the [bold]{layout_seen}[/] reply layout.")
            console.rule("version and angles", style="dim")
            sdk = step("read the version (device 1, DJI R SDK)", g.get_version)
            rc = step(
                "read the version (device 2, remote controller)", lambda: g.get_version(DEVICE_ID_REMOTE_CONTROLLER)
            )
            console.print(f"    SDK module [bold]{sdk}[/], remote controller [bold]{rc}[/]")
            emu.set_handle(yaw=10.0, pitch=0.0)
            console.print(
                "    (the emulator's handle is turned to yaw 10°: in yaw-follow mode the camera turns with it)"
            )
            att = step("read the attitude", g.get_attitude)
            joint = step("read the joint angles", g.get_joint_angles)
            console.print(f"    attitude {_fmt(att)}\n    joint    {_fmt(joint)}")

            console.rule("position control", style="dim")
            step("move to yaw 40°, pitch -20° over 1.0 s", lambda: g.move_to(yaw=40.0, pitch=-20.0, duration=1.0))
            for _ in range(4):
                time.sleep(0.27)
                console.print(f"    on the way: {_fmt(g.get_attitude())}")

            console.rule("speed control", style="dim")
            with g.speed_stream(rate_hz=20.0) as stream:
                stream.set(yaw=-30.0, pitch=10.0)
                console.print("[green]✓[/] streaming yaw -30°/s, pitch +10°/s at 20 Hz for 1 s")
                time.sleep(1.0)
            console.print(f"    released; now at {_fmt(g.get_attitude())}")
            console.print(f"    the gimbal holds still: speed control active = {emu.state.speed_control}")
            step("one speed command (yaw 20°/s), then silence", lambda: g.send_speed(yaw=20.0))
            time.sleep(0.8)
            console.print(
                "    the 0.5 s fail-safe stopped it by itself: "
                f"speed control active = {emu.state.speed_control}, at {_fmt(g.get_attitude())}"
            )

            console.rule("parameter push", style="dim")
            with g.subscribe(ParameterPush) as pushes:
                step("enable the parameter push (the emulator pushes at 5 Hz)", lambda: g.set_push(True))
                table = Table("push", "t (s)", "attitude y/r/p (°)", "joint y/r/p (°)", "stiffness p/y/r")
                t0 = time.monotonic()
                last = None
                for i in range(3):
                    p = last = pushes.get(timeout=2.0)
                    table.add_row(
                        str(i + 1),
                        f"{time.monotonic() - t0:.2f}",
                        f"{p.yaw:.1f} / {p.roll:.1f} / {p.pitch:.1f}",
                        f"{p.joint_yaw:.1f} / {p.joint_roll:.1f} / {p.joint_pitch:.1f}",
                        f"{p.pitch_stiffness}/{p.yaw_stiffness}/{p.roll_stiffness}",
                    )
                console.print(table)
                if last is not None:
                    console.print(
                        f"    limits in the push: pitch +{last.pitch_max}/-{last.pitch_min}°, "
                        f"yaw +{last.yaw_max}/-{last.yaw_min}°, roll +{last.roll_max}/-{last.roll_min}°"
                    )
                step("disable the parameter push", lambda: g.set_push(False))

            console.rule("camera", style="dim")
            step("shutter", g.shutter)
            step("start recording", g.start_recording)
            console.print(f"    camera status: recording = {g.get_camera_status().recording}")
            step("stop recording", g.stop_recording)
            console.print(f"    camera status: recording = {g.get_camera_status().recording}")

        s = emu.stats
        console.rule("what the emulator saw", style="dim")
        summary = Table("packets received", "replies sent", "pushes sent", "bad CRC dropped", "photos")
        summary.add_row(
            str(s.packets_received), str(s.replies_sent), str(s.pushes_sent), str(s.bad_crc), str(emu.state.photos)
        )
        console.print(summary)
    console.print(
        "Next: [bold]djir sim --pty[/] runs this gimbal behind a virtual slcan adapter for your own code; "
        "see docs/emulator.md."
    )


@click.command("demo")
@click.option(
    "--layout",
    type=click.Choice(["latest", "legacy"]),
    default="latest",
    show_default=True,
    help="Reply layout of the emulated firmware.",
)
def demo_cmd(layout: str) -> None:
    """Run the emulator and a short scripted session against it (no hardware needed).

    Reads version and angles, moves, streams speed, shows the fail-safe, enables the
    parameter push and shows a few pushes, and triggers the camera.
    """
    console = Console(highlight=False)
    try:
        run_demo(console, layout)
    except (DjirError, TimeoutError) as exc:
        console.print(f"[red]demo failed:[/] {exc}")
        raise SystemExit(1) from None
