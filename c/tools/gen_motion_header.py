#!/usr/bin/env python3
"""Turn vectors/motion.json into a C header for tests/test_motion.c (host build step).

    gen_motion_header.py VECTORS_DIR OUT.h

Numbers are written as C99 hexadecimal floating constants (``float.hex``), so the C test
sees exactly the doubles Python parsed from the JSON file.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def cstr(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def hexf(x: float) -> str:
    return float(x).hex()


def main() -> int:
    src, out = Path(sys.argv[1]), Path(sys.argv[2])
    data = json.loads((src / "motion.json").read_text())
    w = ["/* Generated from vectors/motion.json by tools/gen_motion_header.py. Do not edit. */", ""]
    for i, tr in enumerate(data["tracks"]):
        keys = ", ".join(f"{{{hexf(t)}, {hexf(v)}, {int(e)}u}}" for t, v, e in tr["keys"])
        w.append(f"static const djir_motion_key_t mv_keys_{i}[] = {{{keys}}};")
        samples = ", ".join(f"{{{hexf(t)}, {int(p)}L, {int(v)}L}}" for t, p, v in tr["samples"])
        w.append(f"static const mv_sample_t mv_samples_{i}[] = {{{samples}}};")
    w.append("static const mv_track_t mv_tracks[] = {")
    for i, tr in enumerate(data["tracks"]):
        w.append(
            f"    {{{cstr(tr['name'])}, mv_keys_{i}, {len(tr['keys'])}u, mv_samples_{i}, {len(tr['samples'])}u}},"
        )
    w.append("};")
    for i, inv in enumerate(data["invalid"]):
        keys = ", ".join(f"{{{hexf(t)}, {hexf(v)}, {int(e)}u}}" for t, v, e in inv["keys"])
        w.append(f"static const djir_motion_key_t mv_bad_keys_{i}[] = {{{keys}}};")
    w.append("static const mv_invalid_t mv_invalid[] = {")
    for i, inv in enumerate(data["invalid"]):
        w.append(f"    {{{cstr(inv['name'])}, mv_bad_keys_{i}, {len(inv['keys'])}u, {int(inv['bad_index'])}u}},")
    w.append("};")
    out.write_text("\n".join(w) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
