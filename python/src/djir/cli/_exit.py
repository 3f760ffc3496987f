"""Exit codes and the errors that end a ``djir`` command.

Scripts branch on the exit code, so each failure class has its own and keeps it
(documented in ``docs/cli.md``). Every error message names what was wrong and what to try.
"""

from __future__ import annotations

import enum
from typing import IO, Any

import click

from ..errors import FieldRangeError

__all__ = [
    "ExitCode",
    "CliError",
    "UsageFailure",
    "AdapterError",
    "NoReplyError",
    "GimbalRefusedError",
    "Terminated",
    "usage_error",
    "range_error",
    "TIMEOUT_CAUSES",
]


class ExitCode(enum.IntEnum):
    OK = 0
    #: The gimbal answered but refused or failed the command, or its reply made no sense.
    FAILED = 1
    #: Bad usage or a value out of range; nothing was sent.
    USAGE = 2
    #: The CAN adapter is missing, down or unusable.
    ADAPTER = 3
    #: The gimbal did not answer in time.
    TIMEOUT = 4
    #: Interrupted with Ctrl-C (after releasing whatever was under control).
    INTERRUPTED = 130
    #: Stopped by SIGTERM (systemd, docker stop, timeout), after releasing the same way.
    TERMINATED = 143


class CliError(click.ClickException):
    """A failure with a message for the user and its own exit code."""

    exit_code = int(ExitCode.FAILED)

    def show(self, file: IO[Any] | None = None) -> None:
        click.echo(f"djir: {self.format_message()}", err=True, file=file)


class UsageFailure(CliError):
    """Exit 2, like click's own usage errors: bad usage or a value out of range."""

    exit_code = int(ExitCode.USAGE)


class AdapterError(CliError):
    exit_code = int(ExitCode.ADAPTER)


class NoReplyError(CliError):
    exit_code = int(ExitCode.TIMEOUT)


class GimbalRefusedError(CliError):
    exit_code = int(ExitCode.FAILED)


class Terminated(CliError):
    """SIGTERM ended the command (what it held was released first, as on Ctrl-C)."""

    exit_code = int(ExitCode.TERMINATED)

    def __init__(self, message: str = "terminated (SIGTERM)") -> None:
        super().__init__(message)


#: Printed after every timeout: what usually keeps a gimbal from answering.
TIMEOUT_CAUSES = """\
usual causes:
  - the gimbal is off or still booting (wait for the motors to lock, then retry);
  - CAN H/L swapped, no common ground, or no 120 ohm termination on the adapter side;
  - wrong bitrate: the gimbal speaks 1000000 bit/s (--bitrate 1000000);
  - the accessory port is switched to S-BUS instead of CAN (gimbal settings);
  - another program holds the adapter, or the interface is listen-only;
  - a slow link (slcan over USB, a busy bus): try a longer --timeout.
See docs/troubleshooting.md ("No replies")."""


def usage_error(message: str) -> CliError:
    """Exit 2, like click's own usage errors."""
    return UsageFailure(message)


def option_name(field: str, options: dict[str, str] | None = None) -> str:
    """The command-line option that sets codec field ``field``."""
    if options and field in options:
        return options[field]
    return "--" + field.replace("_", "-")


def range_error(exc: FieldRangeError, options: dict[str, str] | None = None) -> CliError:
    """A codec's :class:`FieldRangeError` as exit 2, naming the option and the allowed range."""
    return usage_error(f"invalid value for {option_name(exc.field, options)}: {exc}")
