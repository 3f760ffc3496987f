"""``djir``: the command-line entry point. Subcommands live in sibling modules.

The group parses the global options (bus, ``--sim``, ``--json``, ``--timeout``, ``-v``) into
a :class:`~djir.cli._settings.Settings`; each subcommand accepts the same options after its
name too. Exit codes are in :class:`~djir.cli._exit.ExitCode` and ``docs/cli.md``.

Subcommands are imported only when they run (``djir --help`` imports none of them, nor
python-can, rich or asyncio): :data:`COMMANDS` maps each name to ``module:object`` and the
one-line help shown by ``djir --help`` (a test checks that it matches the command's own).
Adding a command module: one line per command here (see the package docstring).
"""

from __future__ import annotations

import importlib
import os
import sys
from typing import Any

import click

from .. import __version__
from ._exit import ExitCode
from ._settings import Settings, global_options

#: name -> ("module:object", one-line help). Keep one line per command: merges stay trivial.
COMMANDS: dict[str, tuple[str, str]] = {
    "activetrack": ("mode_cmds:activetrack_cmd", "Toggle ActiveTrack (0E/11 03)."),
    "angles": ("angles_cmds:angles_cmd", "Read attitude and joint angles, in degrees."),
    "announce": (
        "info_cmds:announce_cmd",
        "Send the host's own version (v2.5 0E/09 announcement, AA.BB.CC.DD, no reply) at 1 Hz.",
    ),
    "autotune": ("mode_cmds:autotune_cmd", "Run auto-tune with a progress bar (stopped on Ctrl-C and SIGTERM)."),
    "camera": ("camera_cmds:camera_group", "Camera control through the gimbal's camera port (0D/00, 0D/01)."),
    "decode": ("decode_cmd:decode_cmd", "Decode SOURCE (a file, or - for stdin) and print one JSON object per line."),
    "demo": ("demo_cmd:demo_cmd", "Run the emulator and a short scripted session against it (no hardware needed)."),
    "dial": ("move_cmds:dial_cmd", "Turn the dial input (0E/0A type 2) at VALUE, -1.0..1.0, for a time, then stop."),
    "focus": ("focus_cmds:focus_group", "The focus motor (0E/12): position 0..4095, calibration."),
    "follow": ("mode_cmds:follow_cmd", "Follow mode (0E/0E): lock, yaw_follow or sport."),
    "gamepad": ("gamepad_cmd:gamepad_cmd", "Drive the gimbal with a gamepad (Linux evdev): left stick pans and tilts."),
    "frame": (
        "frame_cmd:frame_group",
        "Build a packet offline and print it: hex (pipe it into `djir decode`), cansend-style lines with --can, or JSON with --json.",  # noqa: E501
    ),
    "info": (
        "info_cmds:info_cmd",
        "The gimbal's R SDK version and which reply layout its firmware uses (alias: info).",
    ),
    "joystick": ("move_cmds:joystick_cmd", "Hold the joystick input (0E/0A type 1) for a time, then centre it."),
    "limits": ("angles_cmds:limits_group", "Angle limits, in whole degrees (magnitudes)."),
    "move": ("move_cmds:move_cmd", "Move to angles (or by them with --relative); axes not given do not move."),
    "orientation": ("mode_cmds:orientation_cmd", "Landscape/portrait orientation (0E/0D)."),
    "pano": ("motion_cmds:pano_cmd", "Panorama: a ROWS x COLS grid of shots, serpentine."),
    "param": ("param_cmds:param_group", "User parameters (0E/0B, 0E/0C): documented ones by name, any ID raw."),
    "preset": ("motion_cmds:preset_group", "Named positions: save the current attitude, go back to it, list, delete."),
    "push": (
        "push_cmds:push_cmd",
        "Parameter push (0E/08): on, off, or listen (enable, print pushes, disable at the end).",
    ),
    "recenter": ("mode_cmds:recenter_cmd", "Recenter the gimbal (0E/0E FE 01)."),
    "record": (
        "motion_cmds:record_cmd",
        "Record the attitude while you move the gimbal (by hand or joystick) into FILE.",
    ),
    "replay": ("motion_cmds:replay_cmd", "Replay a recording FILE (from `djir record`) with its timing."),
    "ros2": ("ros2_cmd:ros2_group", "Serve the gimbal on ROS 2 topics over DDS (Cyclone DDS, as rmw_cyclonedds_cpp)."),
    "run": ("motion_cmds:run_cmd", "Run a keyframe sequence FILE (docs/motion.md); Ctrl-C stops and releases."),
    "serve": (
        "serve_cmd:serve_cmd",
        "Serve the web dashboard, the REST + WebSocket API and other surfaces on one gimbal.",
    ),
    "selfie": ("mode_cmds:selfie_cmd", "Selfie: turn the camera towards the operator (0E/0E FE 02)."),
    "sim": ("sim_cmd:sim_cmd", "Run a virtual DJI RS gimbal in the foreground until Ctrl-C (or SIGTERM)."),
    "sniff": ("sniff_cmd:sniff_cmd", "Decode the live bus: every packet on 0x222/0x223 as it happens, until Ctrl-C."),
    "speed": (
        "move_cmds:speed_cmd",
        "Rotate at speeds for a time, then stop and release control (also on Ctrl-C and SIGTERM).",
    ),
    "stiffness": ("angles_cmds:stiffness_group", "Motor stiffness per axis, 0..100."),
    "timelapse": ("motion_cmds:timelapse_cmd", "Motionlapse: SHOTS shots from --start to --end, each verified still."),
    "version": (
        "info_cmds:version_cmd",
        "The gimbal's R SDK version and which reply layout its firmware uses (alias: info).",
    ),
    "watch": ("watch_cmd:watch_cmd", "Live view of attitude, joint angles, limits and stiffness, refreshed in place."),
}


def load(name: str) -> click.Command:
    """Import a subcommand (``KeyError`` if there is none of that name)."""
    module, _, attr = COMMANDS[name][0].partition(":")
    cmd: click.Command = getattr(importlib.import_module(f"{__package__}.{module}"), attr)
    return cmd


class LazyGroup(click.Group):
    """A group whose subcommands are imported when used, not when listed."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*COMMANDS, *self.commands})

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name in self.commands:
            return self.commands[cmd_name]
        if cmd_name not in COMMANDS:
            return None
        return load(cmd_name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = []
        for name in self.list_commands(ctx):
            if name in self.commands:
                cmd = self.commands[name]
                if cmd.hidden:
                    continue
                text = cmd.get_short_help_str(formatter.width - 6 - max(len(n) for n in COMMANDS))
            else:
                text = COMMANDS[name][1]
            rows.append((name, text))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="djir")
@global_options(subcommand=False)
@click.pass_context
def cli(ctx: click.Context) -> None:
    """Drive DJI RS-series gimbals over CAN with the DJI R SDK protocol.

    Not affiliated with or endorsed by DJI.

    \b
    Examples:
      djir --sim angles                                   # no hardware: the built-in emulator
      djir -i socketcan -c can0 move --yaw 30 --time 2 --wait
      djir frame position_control --yaw 10 --can          # offline packet builder
      candump -L can0 | djir decode -

    \b
    Exit codes: 0 ok, 1 the gimbal refused or failed, 2 usage or value out of range
    (nothing sent), 3 CAN adapter missing or unusable, 4 no reply (timeout), 130 Ctrl-C,
    143 SIGTERM.
    """
    ctx.ensure_object(Settings)


def main() -> None:
    """Run the CLI with our exit codes (click's standalone mode would make Ctrl-C exit 1)."""
    rv: Any = None
    try:
        rv = cli.main(standalone_mode=False)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    except (click.Abort, KeyboardInterrupt):
        click.echo("djir: interrupted", err=True)
        sys.exit(int(ExitCode.INTERRUPTED))
    except BrokenPipeError:
        # `djir sniff | head`: the reader left; exit quietly like other Unix tools.
        try:
            sys.stdout = open(os.devnull, "w")  # keep interpreter shutdown from failing again
        finally:
            sys.exit(0)
    sys.exit(rv if isinstance(rv, int) else 0)


if __name__ == "__main__":  # pragma: no cover
    main()
