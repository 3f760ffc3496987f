#!/usr/bin/env python3
"""Write ``vectors/motion.json``: keyframe tracks and their samples, from the Python planner.

    gen_motion_vectors.py [VECTORS_DIR]      (default: vectors/ of this repository)
    gen_motion_vectors.py --check [DIR]      exit 1 if the committed file differs

Each vector is one track (``keys``: ``[t, value, ease]``, ease 0 linear, 1 in-out, 2 spline)
and ``samples``: ``[t, value, velocity]`` with value and velocity in integer thousandths
(millidegrees, millidegrees/s) after rounding half away from zero (``round_milli``). Times
and key values are short decimals, exact in JSON and in C. Sample times whose rounding would
be within 1e-6 of a tie are left out, so an ulp of difference could not flip a result.
``invalid`` vectors are tracks ``djir_motion_check`` must refuse at ``bad_index``.
"""

from __future__ import annotations

import itertools
import json
import math
import random
import sys
from pathlib import Path

from djir.motion.planner import Track, sample_track

EASE = {"linear": 0, "in-out": 1, "spline": 2}


def round_milli(x: float) -> int:
    """x * 1000 rounded half away from zero (libdjir's djir_motion_round_milli)."""
    v = x * 1000.0
    m = abs(v) + 0.5
    if not math.isfinite(v) or m >= 2147483647.0:
        return -(2**31) if v < 0 else 2**31 - 1
    return -math.floor(m) if v < 0 else math.floor(m)


def near_tie(x: float) -> bool:
    v = abs(x * 1000.0)
    return abs((v - math.floor(v)) - 0.5) < 1e-6


def track(keys: list[tuple[float, float, int]]) -> Track:
    return Track(
        tuple(k[0] for k in keys), tuple(k[1] for k in keys), tuple(k[2] for k in keys), tuple(range(len(keys)))
    )


def cases() -> list[tuple[str, list[tuple[float, float, int]]]]:
    out: list[tuple[str, list[tuple[float, float, int]]]] = [
        ("single key", [(0.0, 12.5, 0)]),
        ("linear pan", [(0.0, 0.0, 0), (4.0, 60.0, 0)]),
        ("in-out pan", [(0.0, 0.0, 0), (4.0, 60.0, 1)]),
        ("issue example yaw", [(0.0, 0.0, 0), (4.0, 60.0, 1), (8.0, 0.0, 0)]),
        (
            "spline 6 keys",
            [(0.0, 0.0, 0), (4.0, 50.0, 2), (8.0, 120.0, 2), (12.0, 80.0, 2), (16.0, 20.0, 2), (20.0, 60.0, 2)],
        ),
        ("spline uneven times", [(0.0, -10.0, 0), (0.7, 5.0, 2), (3.1, -30.0, 2), (3.5, -28.0, 2), (9.0, 40.0, 2)]),
        ("spline next to linear", [(0.0, 0.0, 0), (2.0, 20.0, 0), (5.0, 10.0, 2), (6.0, 30.0, 2), (8.0, 30.0, 0)]),
        ("spline next to in-out", [(0.0, 0.0, 0), (2.0, 20.0, 1), (5.0, -10.0, 2), (6.5, 15.0, 1), (9.0, 0.0, 2)]),
        ("continuous yaw past 180", [(0.0, 170.0, 0), (3.0, 190.0, 2), (6.0, 250.0, 2), (9.0, 359.5, 1)]),
        ("focus steps", [(0.0, 0.0, 0), (1.5, 4095.0, 1), (3.0, 1200.0, 2), (4.0, 1800.0, 2)]),
        ("start after zero", [(1.25, 3.0, 0), (2.5, -7.0, 2), (4.0, 2.0, 2)]),
    ]
    rng = random.Random(20261215)
    for n in range(6):
        t = round(rng.uniform(0.0, 2.0), 3)
        keys = [(t, round(rng.uniform(-90, 90), 3), 0)]
        for _ in range(rng.randint(2, 9)):
            t = round(t + rng.uniform(0.05, 5.0), 3)
            keys.append((t, round(rng.uniform(-150, 150), 3), rng.randint(0, 2)))
        out.append((f"random {n}", keys))
    return out


def sample_times(keys: list[tuple[float, float, int]]) -> list[float]:
    ts = {keys[0][0] - 1.0, keys[-1][0] + 1.0}
    for k in keys:
        ts.add(k[0])
    for a, b in itertools.pairwise(keys):
        dt = b[0] - a[0]
        for f in (0.001, 0.1, 0.25, 0.5, 0.7, 0.999):
            ts.add(round(a[0] + dt * f, 4))
    return sorted(ts)


def vectors() -> dict[str, object]:
    tracks = []
    for name, keys in cases():
        tr = track(keys)
        samples = []
        for t in sample_times(keys):
            p, v = sample_track(tr, t)
            if near_tie(p) or near_tie(v):
                continue
            samples.append([t, round_milli(p), round_milli(v)])
        tracks.append({"name": name, "source": "derived", "keys": [list(k) for k in keys], "samples": samples})
    invalid = [
        {"name": "times not increasing", "keys": [[0, 0, 0], [2, 10, 0], [2, 20, 0]], "bad_index": 2},
        {"name": "time going back", "keys": [[0, 0, 0], [3, 10, 2], [1, 20, 2]], "bad_index": 2},
        {"name": "unknown ease", "keys": [[0, 0, 0], [1, 10, 3]], "bad_index": 1},
    ]
    return {
        "rounding": "value and velocity x 1000, rounded half away from zero, as integers",
        "tracks": tracks,
        "invalid": invalid,
    }


def render() -> str:
    v = vectors()
    lines = ["{", f' "rounding": {json.dumps(v["rounding"])},', ' "tracks": [']
    tr = v["tracks"]
    assert isinstance(tr, list)
    lines.append(",\n".join("  " + json.dumps(t, ensure_ascii=True) for t in tr))
    lines.append(" ],")
    lines.append(' "invalid": [')
    inv = v["invalid"]
    assert isinstance(inv, list)
    lines.append(",\n".join("  " + json.dumps(t, ensure_ascii=True) for t in inv))
    lines.append(" ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def main() -> int:
    args = sys.argv[1:]
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    out = Path(args[0]) if args else Path(__file__).resolve().parents[2] / "vectors"
    path = out / "motion.json"
    text = render()
    if check:
        if not path.exists() or path.read_text() != text:
            print(f"{path} differs from what {Path(__file__).name} generates: run it and commit", file=sys.stderr)
            return 1
        return 0
    path.write_text(text)
    print(f"{path}: {len(json.loads(text)['tracks'])} tracks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
