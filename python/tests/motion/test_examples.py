"""The example sequences in examples/motion/ (docs/motion.md shows them) check and plan."""

from __future__ import annotations

from pathlib import Path

import pytest

from djir.motion import Sequence, plan

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ["examples/motion/pan.json", "examples/motion/reveal.json"]


@pytest.mark.parametrize("rel", EXAMPLES)
def test_example_sequences_plan(rel: str) -> None:
    p = plan(Sequence.load(ROOT / rel))
    assert p.duration > 0 and p.axes


def test_every_example_is_listed() -> None:
    found = sorted(str(f.relative_to(ROOT)) for f in (ROOT / "examples" / "motion").glob("*.json"))
    assert found == sorted(EXAMPLES)


def test_the_vectors_file_is_what_the_generator_writes() -> None:
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, str(ROOT / "python" / "tools" / "gen_motion_vectors.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr


def test_the_python_reference_passes_the_vectors() -> None:
    import json

    from djir.motion.planner import Track, sample_track

    sys_path = ROOT / "python" / "tools"
    import importlib.util

    spec = importlib.util.spec_from_file_location("gen_motion_vectors", sys_path / "gen_motion_vectors.py")
    assert spec is not None and spec.loader is not None
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    data = json.loads((ROOT / "vectors" / "motion.json").read_text())
    n = 0
    for tr in data["tracks"]:
        keys = tr["keys"]
        track = Track(
            tuple(k[0] for k in keys), tuple(k[1] for k in keys), tuple(k[2] for k in keys), tuple(range(len(keys)))
        )
        for t, value, velocity in tr["samples"]:
            p, v = sample_track(track, t)
            assert (gen.round_milli(p), gen.round_milli(v)) == (value, velocity), (tr["name"], t)
            n += 1
    assert n > 400
