"""Planner maths: property tests (hypothesis) of continuity, limits and keyframes, plus the
exact cases the format promises."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from djir.motion import MotionLimits, PlanLimitError, Sequence, plan
from djir.motion.planner import STEP_S, AxisLimits, _velocity_in, _velocity_out, sample_track

EASES = ["linear", "in-out", "spline"]


@st.composite
def sequences(draw: st.DrawFn, eases: list[str] = EASES) -> Sequence:
    n = draw(st.integers(2, 7))
    t = 0.0
    kfs = []
    for i in range(n):
        if i:
            t = round(t + draw(st.floats(0.2, 6.0)), 3)
        kf: dict[str, object] = {"t": t, "yaw": round(draw(st.floats(-170, 170)), 2)}
        if draw(st.booleans()) or i == 0:
            kf["pitch"] = round(draw(st.floats(-50, 50)), 2)
        if i:
            kf["ease"] = draw(st.sampled_from(eases))
        kfs.append(kf)
    return Sequence.from_dict({"yaw_wrap": "continuous", "keyframes": kfs})


def _dense(duration: float, n: int = 400) -> list[float]:
    return [duration * i / n for i in range(n + 1)]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(sequences())
def test_keyframes_are_hit_exactly_and_the_path_is_continuous(seq: Sequence) -> None:
    p = plan(seq, MotionLimits(*(AxisLimits(1e6, 1e6),) * 3))
    for k in seq.keyframes:
        s = p.sample(k.t)
        assert s.pose is not None
        for axis in ("yaw", "pitch"):
            want = getattr(k, axis)
            if want is not None:
                assert s.pose.axes()[axis] == pytest.approx(want, abs=1e-9)
    # continuity of position everywhere, of velocity across spline joints
    for axis, tr in p.tracks.items():
        for i in range(1, len(tr) - 1):
            t = tr.t[i]
            eps = 1e-9
            before, v_before = sample_track(tr, t - eps)
            after, _ = sample_track(tr, t)
            assert after == pytest.approx(before, abs=1e-6 + 4 * eps * abs(v_before)), (axis, i)
            if tr.ease[i] == 2 or tr.ease[i + 1] == 2:  # a spline segment on either side: C1
                v_in, v_out = _velocity_in(tr, i), _velocity_out(tr, i)
                assert v_out == pytest.approx(v_in, abs=1e-9 * (1 + abs(v_in))), (axis, i)
        # ends at rest for in-out and spline, and after the end
        assert sample_track(tr, tr.t[-1] + 1)[1] == 0.0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(sequences(), st.floats(20, 200), st.floats(40, 400))
def test_a_plan_never_exceeds_its_limits(seq: Sequence, speed: float, accel: float) -> None:
    lim = MotionLimits(AxisLimits(speed, accel), AxisLimits(speed, accel), AxisLimits(speed, accel))
    try:
        p = plan(seq, lim)
    except PlanLimitError as exc:
        assert exc.axis in ("yaw", "pitch") and 0 <= exc.keyframe < len(seq.keyframes)
        assert exc.value > exc.limit
        assert f"keyframe {exc.keyframe}" in str(exc) and exc.axis in str(exc)
        p = plan(seq, lim, stretch=True)  # stretching always finds a plan that fits
        assert p.stretched and p.duration > seq.duration
    _check_within(p, speed, accel)


def _check_within(p, speed: float, accel: float) -> None:  # type: ignore[no-untyped-def]
    for tr in p.tracks.values():
        for i in range(1, len(tr)):
            t0, t1 = tr.t[i - 1], tr.t[i]
            ts = [t0 + (t1 - t0) * k / 64 for k in range(1, 64)]
            vs = [sample_track(tr, t)[1] for t in ts]
            assert max(abs(v) for v in vs) <= speed * (1 + 1e-6)
            h = (t1 - t0) / 64
            accs = [(vs[k + 1] - vs[k]) / h for k in range(len(vs) - 1)]
            assert max(abs(a) for a in accs) <= accel * 1.02 + 1e-6
        # speed steps at linear keys stay within accel x STEP_S
        for k in range(len(tr)):
            if (k > 0 and tr.ease[k] == 0) or (k + 1 < len(tr) and tr.ease[k + 1] == 0):
                before = sample_track(tr, tr.t[k] - 1e-7)[1] if k > 0 else 0.0
                after = sample_track(tr, tr.t[k] + 1e-7)[1] if k + 1 < len(tr) else 0.0
                assert abs(after - before) <= accel * STEP_S * 1.001 + 1e-3


def test_issue_minimal_example_plans() -> None:
    seq = Sequence.loads(
        '{"keyframes": [{"t": 0, "yaw": 0, "pitch": 0}, {"t": 4, "yaw": 60, "pitch": -20, "ease": "in-out"},'
        ' {"t": 8, "yaw": 0, "pitch": 0, "shutter": true}]}'
    )
    p = plan(seq)
    assert p.duration == 8.0 and p.axes == ("yaw", "pitch")
    assert p.sample(2).pose.yaw == pytest.approx(30.0)  # type: ignore[union-attr]
    assert p.sample(4 - 1e-9).velocity["yaw"] == pytest.approx(0.0, abs=1e-6)  # in-out arrives at rest
    assert p.sample(6).pose.yaw == pytest.approx(30.0)  # type: ignore[union-attr]  # linear back
    assert [(e.t, e.index, e.shutter) for e in p.events] == [(8.0, 2, True)]


def test_limit_errors_name_keyframe_axis_and_line() -> None:
    text = (
        '{"keyframes": [\n {"t": 0, "yaw": 0},\n {"t": 1, "yaw": 10, "ease": "in-out"},\n'
        ' {"t": 1.5, "pitch": 80, "yaw": 170, "ease": "spline"}\n]}'
    )
    seq = Sequence.loads(text, source="fast.json")
    with pytest.raises(PlanLimitError) as ei:
        plan(seq)
    e = ei.value
    assert (e.keyframe, e.axis, e.quantity, e.line) == (2, "yaw", "speed", 4)
    assert str(e).startswith("keyframe 2 (line 4), yaw: speed")
    stretched = plan(seq, stretch=True)
    assert stretched.duration > 1.5 and stretched.stretched[-1][0] == 2
    assert stretched.peaks["yaw"]["speed"] <= 120.0


def test_gimbal_angle_limits_refuse_and_are_never_stretched() -> None:
    seq = Sequence.from_dict({"keyframes": [{"t": 0, "pitch": 0}, {"t": 5, "pitch": 60, "ease": "in-out"}]})
    lim = MotionLimits(pitch=AxisLimits(120, 240, lo=-55, hi=45))
    for stretch in (False, True):
        with pytest.raises(PlanLimitError) as ei:
            plan(seq, lim, stretch=stretch)
        assert (ei.value.keyframe, ei.value.axis, ei.value.quantity) == (1, "pitch", "angle")
        assert "outside the gimbal's range -55..45" in str(ei.value)


def test_spline_overshoot_is_checked_against_angle_limits() -> None:
    # A spline through 0, 40, 40.5 overshoots 40.5 between the last two keys.
    seq = Sequence.from_dict(
        {
            "keyframes": [
                {"t": 0, "pitch": 0},
                {"t": 2, "pitch": 40, "ease": "spline"},
                {"t": 6, "pitch": 45, "ease": "spline"},
                {"t": 6.2, "pitch": 45, "ease": "spline"},
            ]
        }
    )
    p = plan(seq)
    peak = max(p.sample(t / 100).pose.pitch for t in range(621))  # type: ignore[union-attr]
    assert p.peaks["pitch"]["max"] == pytest.approx(peak, abs=1e-3)
    with pytest.raises(PlanLimitError):
        plan(seq, MotionLimits(pitch=AxisLimits(120, 240, lo=-90, hi=45.0 + (peak - 45.0) / 2)))


def test_yaw_wrap_shortest_and_continuous() -> None:
    kfs = [{"t": 0, "yaw": 170}, {"t": 8, "yaw": -170, "ease": "in-out"}]
    short = plan(Sequence.from_dict({"keyframes": kfs}))
    assert short.sample(4).pose.yaw == pytest.approx(180.0)  # type: ignore[union-attr]  # through ±180
    assert short.end_pose().yaw == pytest.approx(190.0)  # type: ignore[union-attr]  # continuous
    cont = plan(Sequence.from_dict({"yaw_wrap": "continuous", "keyframes": kfs}))
    assert cont.sample(4).pose.yaw == pytest.approx(0.0)  # type: ignore[union-attr]  # the long way, as written


def test_subset_axes_and_focus() -> None:
    seq = Sequence.from_dict(
        {"keyframes": [{"t": 0, "yaw": 0, "focus": 0}, {"t": 2, "pitch": 10}, {"t": 4, "yaw": 20, "focus": 4000}]}
    )
    p = plan(seq)
    s = p.sample(1)
    assert s.pose is not None and s.pose.pitch == 10.0  # held at its only key
    assert s.pose.yaw == pytest.approx(5.0) and s.focus == pytest.approx(1000.0)
    assert math.isclose(p.sample(4).focus or 0, 4000)
