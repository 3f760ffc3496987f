"""``djir``: the command-line entry point. Subcommands live in sibling modules.

The group parses the global options (bus, ``--sim``, ``--json``, ``--timeout``, ``-v``) into
a :class:`~djir.cli._settings.Settings`; each subcommand accepts the same options after its
name too. Exit codes are in :class:`~djir.cli._exit.ExitCode` and ``docs/cli.md``.
"""

from __future__ import annotations

import os
import sys

import click

from .. import __version__
from ._exit import ExitCode
from ._settings import Settings, global_options
from .decode_cmd import decode_cmd
from .demo_cmd import demo_cmd
from .frame_cmd import frame_group
from .gimbal_cmds import COMMANDS
from .sim_cmd import sim_cmd
from .sniff_cmd import sniff_cmd
from .watch_cmd import watch_cmd


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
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
    (nothing sent), 3 CAN adapter missing or unusable, 4 no reply (timeout), 130 Ctrl-C.
    """
    ctx.ensure_object(Settings)


cli.add_command(decode_cmd)
cli.add_command(frame_group)
cli.add_command(sniff_cmd)
for _cmd in COMMANDS:
    cli.add_command(_cmd)
cli.add_command(watch_cmd)
cli.add_command(sim_cmd)
cli.add_command(demo_cmd)
from .ros2_cmd import ros2_group  # noqa: E402

cli.add_command(ros2_group)


def main() -> None:
    """Run the CLI with our exit codes (click's standalone mode would make Ctrl-C exit 1)."""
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
