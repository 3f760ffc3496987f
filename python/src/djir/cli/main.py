"""``djir``: the command-line entry point. Subcommands live in sibling modules."""

from __future__ import annotations

import click

from .. import __version__
from .decode_cmd import decode_cmd


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="djir")
def cli() -> None:
    """Drive DJI RS-series gimbals over CAN with the DJI R SDK protocol.

    Not affiliated with or endorsed by DJI.
    """


cli.add_command(decode_cmd)


def main() -> None:
    cli()


if __name__ == "__main__":  # pragma: no cover
    main()
