"""The sequence file: keyframes of time, angles, focus and camera actions, in JSON.

Format version 1 (``docs/motion.md`` is the reference)::

    {"djir_motion": 1,                      # optional; the only version so far
     "name": "pan",                         # optional
     "yaw_wrap": "shortest",                # or "continuous" (optional, default shortest)
     "limits": {"yaw": {"speed": 60, "accel": 120}},   # optional, per axis, tighter or looser
     "keyframes": [
       {"t": 0, "yaw": 0, "pitch": 0},
       {"t": 4, "yaw": 60, "pitch": -20, "ease": "in-out", "focus": 1800},
       {"t": 8, "yaw": 0, "pitch": 0, "shutter": true, "record": "stop"}]}

``t`` is seconds from the start (strictly increasing), angles are degrees, ``ease`` (on a
keyframe: how the path *arrives* at it) is ``linear`` (default), ``in-out`` or ``spline``.
Any keyframe may leave out any axis: each axis is interpolated through the keyframes that
give it. A recording (``djir record``) is a sequence with a ``"recorded"`` object.

The schema check reports the first error with the file's line and the keyframe index
(:class:`MotionFileError`); nothing is half-loaded.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import DjirError

__all__ = ["Keyframe", "Sequence", "MotionFileError", "EASES", "FORMAT_VERSION", "atomic_write"]

FORMAT_VERSION = 1
#: Interpolation names as the file spells them.
EASES = ("linear", "in-out", "spline")
RECORD_ACTIONS = ("start", "stop")
FOCUS_MAX = 4095
_KEYFRAME_KEYS = {"t", "yaw", "pitch", "roll", "focus", "ease", "shutter", "record", "note"}
_TOP_KEYS = {"djir_motion", "name", "note", "yaw_wrap", "limits", "keyframes", "recorded"}
_ANGLE_RANGE = {"yaw": 3600.0, "pitch": 180.0, "roll": 180.0}
MAX_KEYFRAMES = 100_000
MAX_DURATION_S = 24 * 3600.0


class MotionFileError(DjirError, ValueError):
    """A sequence (file or dict) that does not follow the format.

    ``source`` (file name or None), ``line`` (1-based, when known), ``keyframe`` (index,
    when the error is in one), ``field`` and ``problem`` say exactly where and what.
    """

    def __init__(
        self,
        problem: str,
        *,
        source: str | None = None,
        line: int | None = None,
        keyframe: int | None = None,
        field: str | None = None,
    ) -> None:
        self.problem = problem
        self.source = source
        self.line = line
        self.keyframe = keyframe
        self.field = field
        where = []
        if source is not None:
            where.append(source if line is None else f"{source}:{line}")
        elif line is not None:
            where.append(f"line {line}")
        if keyframe is not None:
            where.append(f"keyframe {keyframe}")
        if field is not None:
            where.append(f"'{field}'")
        super().__init__((" ".join(where) + ": " if where else "") + problem)


@dataclass(frozen=True, slots=True)
class Keyframe:
    """One keyframe: ``t`` seconds from the start; angles in degrees (None: not given);
    ``focus`` 0..4095; ``ease`` how the path arrives here; actions at ``t``."""

    t: float
    yaw: float | None = None
    pitch: float | None = None
    roll: float | None = None
    focus: float | None = None
    ease: str = "linear"
    shutter: bool = False
    record: str | None = None
    note: str | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"t": _num(self.t)}
        for k in ("yaw", "pitch", "roll", "focus"):
            v = getattr(self, k)
            if v is not None:
                d[k] = _num(v)
        if self.ease != "linear":
            d["ease"] = self.ease
        if self.shutter:
            d["shutter"] = True
        if self.record is not None:
            d["record"] = self.record
        if self.note is not None:
            d["note"] = self.note
        return d


def _num(v: float) -> float | int:
    return int(v) if float(v).is_integer() and abs(v) < 2**53 else round(v, 6)


@dataclass(frozen=True)
class Sequence:
    """A checked sequence. Build with :meth:`load`, :meth:`loads` or :meth:`from_dict`."""

    keyframes: tuple[Keyframe, ...]
    name: str | None = None
    yaw_wrap: str = "shortest"
    #: Per-axis limit overrides from the file: ``{"yaw": {"speed": 60.0, "accel": 120.0}}``.
    limits: dict[str, dict[str, float]] = field(default_factory=dict)
    #: Recording metadata (``djir record``), else None.
    recorded: dict[str, Any] | None = None
    note: str | None = None
    #: Line of each keyframe in the file it came from (empty when built from a dict).
    lines: tuple[int, ...] = ()
    source: str | None = None

    @property
    def duration(self) -> float:
        return self.keyframes[-1].t

    def line_of(self, index: int) -> int | None:
        return self.lines[index] if 0 <= index < len(self.lines) else None

    def error(self, problem: str, keyframe: int | None = None, field: str | None = None) -> MotionFileError:
        """An error located in this sequence (file, line, keyframe)."""
        line = None if keyframe is None else self.line_of(keyframe)
        return MotionFileError(problem, source=self.source, line=line, keyframe=keyframe, field=field)

    # -- reading ----------------------------------------------------------------------------

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Sequence:
        """Read and check a sequence file (JSON)."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise MotionFileError(f"cannot read the file: {exc}", source=str(p)) from None
        return cls.loads(text, source=str(p))

    @classmethod
    def loads(cls, text: str, source: str | None = None) -> Sequence:
        """Parse and check JSON text; errors carry the line of the offending keyframe."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise MotionFileError(
                f"not valid JSON: {exc.msg} (column {exc.colno})", source=source, line=exc.lineno
            ) from None
        return cls.from_dict(data, source=source, lines=_keyframe_lines(text))

    @classmethod
    def from_dict(cls, d: object, *, source: str | None = None, lines: tuple[int, ...] = ()) -> Sequence:
        """Check a decoded sequence; raises :class:`MotionFileError` on the first problem."""

        def err(problem: str, keyframe: int | None = None, fld: str | None = None) -> MotionFileError:
            line = lines[keyframe] if keyframe is not None and keyframe < len(lines) else None
            return MotionFileError(problem, source=source, line=line, keyframe=keyframe, field=fld)

        if isinstance(d, list):
            d = {"keyframes": d}
        if not isinstance(d, dict):
            raise err("a sequence is a JSON object with a 'keyframes' list")
        unknown = sorted(set(d) - _TOP_KEYS)
        if unknown:
            raise err(f"unknown key (allowed: {', '.join(sorted(_TOP_KEYS))})", fld=unknown[0])
        version = d.get("djir_motion", FORMAT_VERSION)
        if version != FORMAT_VERSION or isinstance(version, bool):
            raise err(f"format version {version!r} is not supported (this djir reads version 1)", fld="djir_motion")
        name = d.get("name")
        if name is not None and not isinstance(name, str):
            raise err("must be a string", fld="name")
        note = d.get("note")
        if note is not None and not isinstance(note, str):
            raise err("must be a string", fld="note")
        yaw_wrap = d.get("yaw_wrap", "shortest")
        if yaw_wrap not in ("shortest", "continuous"):
            raise err(f"{yaw_wrap!r} is not 'shortest' or 'continuous'", fld="yaw_wrap")
        limits = _check_limits(d.get("limits", {}), err)
        recorded = d.get("recorded")
        if recorded is not None and not isinstance(recorded, dict):
            raise err("must be an object", fld="recorded")
        raw = d.get("keyframes")
        if not isinstance(raw, list) or not raw:
            raise err("'keyframes' must be a non-empty list", fld="keyframes")
        if len(raw) > MAX_KEYFRAMES:
            raise err(f"{len(raw)} keyframes; at most {MAX_KEYFRAMES}", fld="keyframes")
        keyframes: list[Keyframe] = []
        for i, kf in enumerate(raw):
            keyframes.append(_check_keyframe(kf, i, keyframes[-1] if keyframes else None, err))
        if not any(getattr(k, a) is not None for k in keyframes for a in ("yaw", "pitch", "roll", "focus")):
            raise err("no keyframe gives yaw, pitch, roll or focus: nothing to move", fld="keyframes")
        return cls(
            tuple(keyframes),
            name=name,
            yaw_wrap=yaw_wrap,
            limits=limits,
            recorded=recorded,
            note=note,
            lines=tuple(lines[: len(keyframes)]) if len(lines) >= len(keyframes) else (),
            source=source,
        )

    # -- writing ----------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"djir_motion": FORMAT_VERSION}
        if self.name is not None:
            d["name"] = self.name
        if self.note is not None:
            d["note"] = self.note
        if self.yaw_wrap != "shortest":
            d["yaw_wrap"] = self.yaw_wrap
        if self.limits:
            d["limits"] = self.limits
        if self.recorded is not None:
            d["recorded"] = self.recorded
        d["keyframes"] = [k.to_dict() for k in self.keyframes]
        return d

    def dumps(self) -> str:
        """JSON text with one keyframe per line (so errors point at a line)."""
        d = self.to_dict()
        kfs = d.pop("keyframes")
        head = json.dumps(d, separators=(", ", ": "))[:-1]
        body = ",\n".join("  " + json.dumps(k, separators=(", ", ": ")) for k in kfs)
        sep = ", " if len(head) > 1 else ""
        return f'{head}{sep}"keyframes": [\n{body}\n]}}\n'

    def dump(self, path: str | os.PathLike[str]) -> None:
        """Write atomically (a crash leaves the old file or the new one, never half)."""
        atomic_write(Path(path), self.dumps())

    def with_times(self, times: list[float]) -> Sequence:
        """The same keyframes at new times (used by stretching)."""
        from dataclasses import replace

        kfs = tuple(replace(k, t=t) for k, t in zip(self.keyframes, times, strict=True))
        return replace(self, keyframes=kfs)


def _check_limits(raw: object, err: Any) -> dict[str, dict[str, float]]:
    if not isinstance(raw, dict):
        raise err('must be an object like {"yaw": {"speed": 60, "accel": 120}}', fld="limits")
    out: dict[str, dict[str, float]] = {}
    for axis, spec in raw.items():
        if axis not in ("yaw", "pitch", "roll"):
            raise err("limits are per axis: yaw, pitch, roll", fld=f"limits.{axis}")
        if not isinstance(spec, dict) or not spec or set(spec) - {"speed", "accel"}:
            raise err("must be an object with 'speed' (deg/s) and/or 'accel' (deg/s²)", fld=f"limits.{axis}")
        out[axis] = {}
        for k, v in spec.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not 0 < v <= 10000:
                raise err(f"{v!r} is not a number in 0 < x <= 10000", fld=f"limits.{axis}.{k}")
            out[axis][k] = float(v)
    return out


def _check_keyframe(kf: object, i: int, prev: Keyframe | None, err: Any) -> Keyframe:
    if not isinstance(kf, dict):
        raise err('a keyframe is an object like {"t": 0, "yaw": 0}', i)
    unknown = sorted(set(kf) - _KEYFRAME_KEYS)
    if unknown:
        raise err(f"unknown key (allowed: {', '.join(sorted(_KEYFRAME_KEYS))})", i, unknown[0])
    if "t" not in kf:
        raise err("missing: the time in seconds from the start", i, "t")
    t = kf["t"]
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or not 0 <= t <= MAX_DURATION_S:
        raise err(f"{t!r} is not a time in 0..{MAX_DURATION_S:g} seconds", i, "t")
    if prev is not None and not t > prev.t:
        raise err(f"{t:g} s is not after the previous keyframe's {prev.t:g} s (times must increase)", i, "t")
    values: dict[str, float | None] = {}
    for axis, lim in _ANGLE_RANGE.items():
        v = kf.get(axis)
        if v is not None and (
            isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not -lim <= v <= lim
        ):
            raise err(f"{v!r} is not an angle in -{lim:g}..{lim:g} degrees", i, axis)
        values[axis] = None if v is None else float(v)
    focus = kf.get("focus")
    if focus is not None and (
        isinstance(focus, bool) or not isinstance(focus, (int, float)) or not 0 <= focus <= FOCUS_MAX
    ):
        raise err(f"{focus!r} is not a focus position 0..{FOCUS_MAX}", i, "focus")
    ease = kf.get("ease", "linear")
    if ease not in EASES:
        raise err(f"{ease!r} is not one of {', '.join(EASES)}", i, "ease")
    shutter = kf.get("shutter", False)
    if not isinstance(shutter, bool):
        raise err(f"{shutter!r} is not true or false", i, "shutter")
    record = kf.get("record")
    if record is not None and record not in RECORD_ACTIONS:
        raise err(f"{record!r} is not 'start' or 'stop'", i, "record")
    note = kf.get("note")
    if note is not None and not isinstance(note, str):
        raise err("must be a string", i, "note")
    return Keyframe(
        float(t),
        values["yaw"],
        values["pitch"],
        values["roll"],
        None if focus is None else float(focus),
        ease,
        shutter,
        record,
        note,
    )


def _keyframe_lines(text: str) -> tuple[int, ...]:
    """The 1-based line where each element of the top-level ``keyframes`` list starts
    (empty when the text is not a JSON object with such a list)."""
    dec = json.JSONDecoder()
    ws = " \t\r\n"

    def skip(i: int) -> int:
        while i < len(text) and text[i] in ws:
            i += 1
        return i

    def line(i: int) -> int:
        return text.count("\n", 0, i) + 1

    try:
        i = skip(0)
        if text[i] == "[":
            arr = i
        else:
            if text[i] != "{":
                return ()
            i = skip(i + 1)
            arr = -1
            while i < len(text) and text[i] != "}":
                key, i = dec.raw_decode(text, i)
                i = skip(i)
                i = skip(i + 1)  # ':'
                if key == "keyframes":
                    arr = i
                _, i = dec.raw_decode(text, i)
                i = skip(i)
                if i < len(text) and text[i] == ",":
                    i = skip(i + 1)
            if arr < 0 or text[arr] != "[":
                return ()
        out = []
        i = skip(arr + 1)
        while i < len(text) and text[i] != "]":
            out.append(line(i))
            _, i = dec.raw_decode(text, i)
            i = skip(i)
            if i < len(text) and text[i] == ",":
                i = skip(i + 1)
        return tuple(out)
    except (ValueError, IndexError):
        return ()


def atomic_write(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory, fsync'd,
    then renamed over it: readers (and a crash) see the old file or the new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    try:
        dfd = os.open(path.parent, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)
