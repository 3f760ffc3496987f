"""``djir decode``: candump logs, ID#HEX lines or hex packets to JSON lines."""

from __future__ import annotations

import os
import sys
from typing import BinaryIO

import click

from ..decode import decode_lines
from ..protocol.packet import MAX_PACKET_LEN, MIN_PACKET_LEN


@click.command("decode")
# Read bytes and split on LF only, as the C driver does (text mode would also split on a
# lone CR); a binary or mis-encoded line becomes a bad_line, not a crash.
@click.argument("source", type=click.File("rb"), default="-")
@click.option("--stats", is_flag=True, help='End with a {"stats": ...} line of counters.')
@click.option(
    "--max-len",
    type=click.IntRange(MIN_PACKET_LEN, MAX_PACKET_LEN),
    default=MAX_PACKET_LEN,
    show_default=True,
    help="Longest packet accepted by the reassembler.",
)
def decode_cmd(source: BinaryIO, stats: bool, max_len: int) -> None:
    """Decode SOURCE (a file, or - for stdin) and print one JSON object per line.

    Input lines may be candump log lines ("(1700000000.000000) can0 222#AA1A..."), bare
    ID#HEX frames ("222#AA1A..."), or hex bytes of packets. Frames on 0x222/0x223 are
    reassembled per ID; any other ID is reported as foreign.

    Each packet prints can_id, seq, cmd_type, is_reply, enc, cmd_set, cmd_id, name,
    layout, payload and fields (real units); legacy-layout replies are decoded by pairing
    them with the command seen earlier with the same SEQ. Everything skipped prints an
    {"error": ...} object. The exact format (shared with the C library's djir-decode) is
    specified in vectors/README.md of the source tree.

    \b
    Examples:
      candump -L can0 | djir decode
      djir decode session.log --stats
    """
    out = sys.stdout
    # Reading a live pipe (candump | djir decode), print each line as it is decoded; a
    # file is written in buffered blocks, which is several times faster on big logs.
    live = getattr(source, "name", None) in ("<stdin>", "-") or source is sys.stdin.buffer
    lines = (raw.decode("utf-8", errors="replace") for raw in source)
    try:
        for line in decode_lines(lines, stats=stats, max_len=max_len):
            out.write(line + "\n")
            if live:
                out.flush()
        out.flush()
    except BrokenPipeError:
        # The reader went away (djir decode log | head): stop quietly, as cat does.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, out.fileno())
        sys.exit(1)
