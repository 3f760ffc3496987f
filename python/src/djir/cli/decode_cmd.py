"""``djir decode``: candump logs, ID#HEX lines or hex packets to JSON lines."""

from __future__ import annotations

import json
import os
import sys
from typing import Any, BinaryIO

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
@click.option(
    "--table",
    is_flag=True,
    help="One aligned, human-readable row per object (timestamp, CAN ID, kind, SEQ, name, fields) instead of JSON.",
)
def decode_cmd(source: BinaryIO, stats: bool, max_len: int, table: bool) -> None:
    """Decode SOURCE (a file, or - for stdin) and print one JSON object per line.

    Input lines may be candump log lines ("(1700000000.000000) can0 222#AA1A..."), bare
    ID#HEX frames ("222#AA1A..."), or hex bytes of packets. Frames on 0x222/0x223 are
    reassembled per ID; any other ID is reported as foreign.

    Each packet prints can_id, seq, cmd_type, is_reply, enc, cmd_set, cmd_id, name,
    layout, payload and fields (real units), after "ts" (the line's timestamp, as a
    string) for candump log lines; legacy-layout replies are decoded by pairing
    them with the command seen earlier with the same SEQ. Everything skipped prints an
    {"error": ...} object. The exact format (shared with the C library's djir-decode) is
    specified in vectors/README.md of the source tree.

    \b
    Examples:
      candump -L can0 | djir decode
      djir decode session.log --stats
      djir decode session.log --table
    """
    out = sys.stdout
    # Reading a live pipe (candump | djir decode), print each line as it is decoded; a
    # file is written in buffered blocks, which is several times faster on big logs.
    live = getattr(source, "name", None) in ("<stdin>", "-") or source is sys.stdin.buffer
    lines = (raw.decode("utf-8", errors="replace") for raw in source)
    try:
        if table:
            out.write(TABLE_HEADER + "\n")
        for line in decode_lines(lines, stats=stats, max_len=max_len):
            out.write((table_row(json.loads(line)) if table else line) + "\n")
            if live:
                out.flush()
        out.flush()
    except BrokenPipeError:
        # The reader went away (djir decode log | head): stop quietly, as cat does.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, out.fileno())
        sys.exit(1)


TABLE_HEADER = f"{'ts':<18} {'id':<4} {'kind':<8} {'seq':>5}  {'name':<22} fields"


def table_row(obj: dict[str, Any]) -> str:
    """One decode-driver object as an aligned row for people (``--table``)."""
    if "stats" in obj:
        return "stats: " + " ".join(f"{k}={v}" for k, v in obj["stats"].items())
    ts = obj.get("ts") or "-"
    can_id = obj.get("can_id")
    ident = "-" if can_id is None else f"{can_id:03X}"
    if "name" not in obj:
        rest = " ".join(f"{k}={v}" for k, v in obj.items() if k not in ("ts", "error", "can_id"))
        return f"{ts:<18} {ident:<4} {'error':<8} {'':>5}  {obj['error']:<22} {rest}".rstrip()
    if obj["is_reply"]:
        kind = "reply"
    elif obj["name"] in ("parameter_push", "auto_tune_status"):
        kind = "push"
    else:
        kind = "command"
    name = obj["name"] or (f"0x{obj['cmd_set']:02X}/0x{obj['cmd_id']:02X}" if obj["cmd_set"] is not None else "?")
    if obj.get("fields") is not None:
        detail = " ".join(f"{k}={_short(v)}" for k, v in obj["fields"].items())
    else:
        detail = f"{obj.get('error')} payload={obj['payload']}"
    return f"{ts:<18} {ident:<4} {kind:<8} {obj['seq']:>5}  {name:<22} {detail}".rstrip()


def _short(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, list):
        return "[" + ",".join(_short(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ",".join(f"{k}:{_short(v)}" for k, v in value.items()) + "}"
    return str(value)
