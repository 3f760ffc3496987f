"""A plan (and, after a run, the executed path) as an SVG: one panel per axis.

Written by hand (no plotting dependency): polylines for the planned path, dots for the
measured attitude, dashed lines at the keyframes.
"""

from __future__ import annotations

from html import escape

from .planner import Plan
from .pose import wrap180

__all__ = ["plot_svg"]

_W, _PANEL_H, _MARGIN_L, _MARGIN_R, _GAP = 900, 180, 60, 20, 40


def plot_svg(
    plan: Plan, executed: list[tuple[float, dict[str, float]]] | None = None, *, title: str | None = None
) -> str:
    """SVG text: the planned angle of every axis over time (degrees), with ``executed``
    samples ``(t, {axis: degrees})`` overlaid when given."""
    axes = list(plan.axes) or ["focus"]
    dur = max(plan.duration, 1e-6)
    n = max(2, min(2000, int(dur * 50) + 1))
    ts = [dur * i / (n - 1) for i in range(n)]
    height = _GAP + len(axes) * (_PANEL_H + _GAP)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_W}" height="{height}" '
        f'viewBox="0 0 {_W} {height}" font-family="sans-serif" font-size="12">',
        f'<rect width="{_W}" height="{height}" fill="white"/>',
        f'<text x="{_MARGIN_L}" y="20" font-size="14">{escape(title or plan.sequence.name or "planned path")}</text>',
    ]
    pw = _W - _MARGIN_L - _MARGIN_R
    for pi, axis in enumerate(axes):
        top = _GAP + pi * (_PANEL_H + _GAP)
        if axis == "focus":
            assert plan.focus is not None
            vals = [plan.sample(t).focus or 0.0 for t in ts]
        else:
            vals = []
            for t in ts:
                pose = plan.sample(t).pose
                assert pose is not None
                vals.append(pose.axes()[axis])
        meas: list[tuple[float, float]] = []
        for t, att in executed or []:
            if axis in att and 0 <= t <= dur * 1.2:
                planned = plan.sample(min(t, dur)).pose
                v = att[axis]
                if axis == "yaw" and planned is not None and planned.yaw is not None:
                    v = planned.yaw - wrap180(planned.yaw - v)  # unwrap next to the plan
                meas.append((t, v))
        lo = min(vals + [v for _, v in meas])
        hi = max(vals + [v for _, v in meas])
        if hi - lo < 1.0:
            lo, hi = lo - 0.5, hi + 0.5
        pad = (hi - lo) * 0.08
        lo, hi = lo - pad, hi + pad
        tmax = max([dur] + [t for t, _ in meas])

        def x(t: float, tmax: float = tmax) -> float:
            return _MARGIN_L + pw * t / tmax

        def y(v: float, lo: float = lo, hi: float = hi, top: int = top) -> float:
            return top + _PANEL_H * (1 - (v - lo) / (hi - lo))

        out.append(f'<rect x="{_MARGIN_L}" y="{top}" width="{pw}" height="{_PANEL_H}" fill="none" stroke="#999"/>')
        unit = "" if axis == "focus" else "°"
        out.append(f'<text x="8" y="{top + 14}">{axis}</text>')
        out.append(f'<text x="8" y="{top + 30}" fill="#666">{hi:.1f}{unit}</text>')
        out.append(f'<text x="8" y="{top + _PANEL_H}" fill="#666">{lo:.1f}{unit}</text>')
        for kt in plan.keyframe_times:
            out.append(
                f'<line x1="{x(kt):.1f}" y1="{top}" x2="{x(kt):.1f}" y2="{top + _PANEL_H}" '
                'stroke="#ccc" stroke-dasharray="4 3"/>'
            )
        pts = " ".join(f"{x(t):.1f},{y(v):.1f}" for t, v in zip(ts, vals, strict=True))
        out.append(f'<polyline points="{pts}" fill="none" stroke="#1f77b4" stroke-width="2"/>')
        for t, v in meas[:: max(1, len(meas) // 600)]:
            out.append(f'<circle cx="{x(t):.1f}" cy="{y(v):.1f}" r="1.6" fill="#d62728"/>')
        out.append(f'<text x="{_W - _MARGIN_R}" y="{top + _PANEL_H + 16}" text-anchor="end">{tmax:.1f} s</text>')
    legend_y = height - 10
    out.append(f'<text x="{_MARGIN_L}" y="{legend_y}" fill="#1f77b4">planned</text>')
    if executed:
        out.append(f'<text x="{_MARGIN_L + 70}" y="{legend_y}" fill="#d62728">measured</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"
