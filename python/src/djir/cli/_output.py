"""Printing results: JSON for programs (``--json``), rich text for people.

JSON output is one compact object per line on stdout (the same dialect as ``djir decode``),
so ``djir --json angles | jq .yaw`` and line-by-line readers of streams both work.
Diagnostics go to stderr and never mix with it.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping
from typing import Any

from rich.console import Console
from rich.table import Table

from ._settings import Settings

__all__ = ["emit", "console", "err_console", "kv_table", "dumps"]


def dumps(obj: Any) -> str:
    return json.dumps(obj, separators=(",", ":"), ensure_ascii=True, default=_default)


def _default(value: Any) -> Any:
    if isinstance(value, (bytes, bytearray)):
        return bytes(value).hex()
    if hasattr(value, "to_fields"):
        return value.to_fields()
    name = getattr(value, "name", None)
    if isinstance(name, str):
        return name.lower()
    return str(value)


def console() -> Console:
    # highlight=False: numbers in our tables are data, not syntax.
    return Console(file=sys.stdout, highlight=False, soft_wrap=True)


def err_console() -> Console:
    return Console(file=sys.stderr, highlight=False, soft_wrap=True)


def kv_table(title: str | None, rows: Mapping[str, Any], units: Mapping[str, str] | None = None) -> Table:
    table = Table(title=title, show_header=False, box=None, pad_edge=False, title_justify="left")
    table.add_column(style="bold")
    table.add_column()
    for key, value in rows.items():
        unit = (units or {}).get(key, "")
        if isinstance(value, float):
            text = f"{value:.1f}"
        elif isinstance(value, bool):
            text = "yes" if value else "no"
        elif value is None:
            text = "-"
        else:
            text = str(value)
        table.add_row(key.replace("_", " "), f"{text}{unit}")
    return table


def emit(settings: Settings, obj: Mapping[str, Any], human: Any = None) -> None:
    """Print ``obj`` as a JSON line with ``--json``, else ``human`` (text or a rich renderable;
    a key/value table of ``obj`` when omitted)."""
    if settings.json:
        sys.stdout.write(dumps(dict(obj)) + "\n")
        sys.stdout.flush()
        return
    if human is None:
        human = kv_table(None, obj)
    console().print(human)
