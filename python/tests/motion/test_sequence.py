"""The file format: every bad file or value gives an error naming line, keyframe and field."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from djir.motion import MotionFileError, Sequence

GOOD = (
    '{"keyframes": [{"t": 0, "yaw": 0, "pitch": 0}, {"t": 4, "yaw": 60, "pitch": -20, "ease": "in-out"},'
    ' {"t": 8, "yaw": 0, "pitch": 0, "shutter": true}]}'
)

BAD = [
    # (text, line, keyframe, field, words)
    ('{"keyframes": [\n{"t": 0, "yaw": 0},\n{"t": 0, "yaw": 1}\n]}', 3, 1, "t", "times must increase"),
    ('{"keyframes": [\n{"t": 0, "yaw": 0},\n{"t": 1, "yaw": "x"}\n]}', 3, 1, "yaw", "not an angle"),
    (
        '{"keyframes": [\n{"t": 0, "yaw": 0},\n{"t": 1, "yaw": 1, "ease": "bounce"}\n]}',
        3,
        1,
        "ease",
        "linear, in-out, spline",
    ),
    ('{"keyframes": [\n{"t": 0, "yaw": 0},\n{"t": 1, "yaww": 1}\n]}', 3, 1, "yaww", "unknown key"),
    ('{"keyframes": [\n{"yaw": 0}\n]}', 2, 0, "t", "missing"),
    ('{"keyframes": [\n{"t": -1, "yaw": 0}\n]}', 2, 0, "t", "not a time"),
    ('{"keyframes": [\n{"t": 0, "pitch": 400}\n]}', 2, 0, "pitch", "-180..180"),
    ('{"keyframes": [\n{"t": 0, "yaw": 0, "focus": 5000}\n]}', 2, 0, "focus", "0..4095"),
    ('{"keyframes": [\n{"t": 0, "yaw": 0, "shutter": "yes"}\n]}', 2, 0, "shutter", "true or false"),
    ('{"keyframes": [\n{"t": 0, "yaw": 0, "record": "go"}\n]}', 2, 0, "record", "'start' or 'stop'"),
    ('{"keyframes": [\n{"t": 0, "yaw": 0},\n 7\n]}', 3, 1, None, "a keyframe is an object"),
    ('{"keyframes": [\n{"t": 0}\n]}', None, None, "keyframes", "nothing to move"),
    ('{"keyframes": []}', None, None, "keyframes", "non-empty"),
    ('{"djir_motion": 2, "keyframes": [{"t": 0, "yaw": 0}]}', None, None, "djir_motion", "not supported"),
    ('{"yaw_wrap": "long", "keyframes": [{"t": 0, "yaw": 0}]}', None, None, "yaw_wrap", "shortest"),
    ('{"limits": {"tilt": {"speed": 1}}, "keyframes": [{"t": 0, "yaw": 0}]}', None, None, "limits.tilt", "per axis"),
    ('{"limits": {"yaw": {"speed": -1}}, "keyframes": [{"t": 0, "yaw": 0}]}', None, None, "limits.yaw.speed", "0 < x"),
    ('{"frames": [], "keyframes": [{"t": 0, "yaw": 0}]}', None, None, "frames", "unknown key"),
    ('"just a string"', None, None, None, "JSON object"),
    ('{"keyframes": [\n{"t": 0, "yaw": 0},,\n]}', 2, None, None, "not valid JSON"),
    ('{"keyframes": [{"t": 0, "yaw": NaN}]}', 1, 0, "yaw", "not an angle"),
]


@pytest.mark.parametrize(("text", "line", "keyframe", "field", "words"), BAD)
def test_bad_files_name_what_is_wrong(
    tmp_path: Path, text: str, line: int | None, keyframe: int | None, field: str | None, words: str
) -> None:
    path = tmp_path / "seq.json"
    path.write_text(text)
    with pytest.raises(MotionFileError) as ei:
        Sequence.load(path)
    e = ei.value
    assert (e.line, e.keyframe, e.field) == (line, keyframe, field), str(e)
    assert words in str(e) and str(path) in str(e)
    if line is not None:
        assert f"{path}:{line}" in str(e)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(MotionFileError, match="cannot read"):
        Sequence.load(tmp_path / "nope.json")


def test_the_issue_example_and_a_round_trip(tmp_path: Path) -> None:
    seq = Sequence.loads(GOOD)
    assert [k.t for k in seq.keyframes] == [0, 4, 8]
    assert seq.keyframes[1].ease == "in-out" and seq.keyframes[2].shutter
    out = tmp_path / "copy.json"
    seq.dump(out)
    again = Sequence.load(out)
    assert again.keyframes == seq.keyframes
    assert again.lines == (2, 3, 4)  # one keyframe per line: errors point at them
    assert json.loads(out.read_text())["djir_motion"] == 1


def test_a_bare_list_is_a_sequence() -> None:
    assert len(Sequence.from_dict([{"t": 0, "yaw": 1}, {"t": 1, "yaw": 2}]).keyframes) == 2
