"""3-D animation of an executed nbRRPS plan (thesis 000 sec. 3.3-3.4, 3.6; issue #6 item 5): one plotly page.

:func:`animate_execution_html` draws the trajectory that ``parakin plan``
re-simulates (:class:`parakin.planning.roadmap.Execution`: leg-length set points
followed by forward-kinematics tracking, clutches engaged at the angles the legs
have when each motion starts). Left: the base (outline and joints), the platform
(outline of its joints), the legs; the legs whose clutch is engaged in the
current motion, and their base joints, are drawn in red, the released ones in
blue; the title names the motion and its engaged clutches. Right: the leg
lengths along the plan (with the stroke limits) and a cursor at the current
sample. Play / pause buttons and a slider over the frames.

Frames: one per trajectory sample when there are at most ``max_frames``
samples, otherwise ``max_frames`` samples evenly spaced from the first to the
last (both included). The page is written atomically
(:func:`parakin.fileio.atomic_path`); by default it loads ``plotly.min.js``
from beside it (written once per directory, as the other animations do), so it
works offline; ``include_plotlyjs=True`` embeds it (a single, larger file).

The nbRRPS robots have no ``scene`` hook (:mod:`parakin.report.scene`): that
hook draws a robot's own illustrative motion, not a given trajectory, so the
geometry is drawn here from the robot's joints and
:meth:`parakin.robots.brrps.NBRRPS.legs`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import plotly.graph_objects as go
from numpy.typing import NDArray
from plotly.subplots import make_subplots

from parakin.fileio import atomic_path

__all__ = ["animate_execution_html", "frame_indices", "HTML_SUFFIXES"]

HTML_SUFFIXES = (".html", ".htm")
_ENGAGED, _RELEASED = "crimson", "royalblue"


def frame_indices(samples: int, max_frames: int) -> NDArray[np.int_]:
    """The samples shown as frames: all of them, or ``max_frames`` evenly spaced including the first and last."""
    if samples < 1:
        raise ValueError(f"an animation needs at least one sample, got {samples}")
    if max_frames < 2:
        raise ValueError(f"max_frames must be >= 2, got {max_frames}")
    if samples <= max_frames:
        return np.arange(samples)
    return np.unique(np.round(np.linspace(0, samples - 1, max_frames)).astype(int))


def _segments(starts: NDArray, ends: NDArray) -> tuple[list, list, list]:
    """x, y, z lists of line segments separated by ``None`` (one trace, many segments)."""
    xs: list = []
    ys: list = []
    zs: list = []
    for a, b in zip(starts, ends):
        xs += [a[0], b[0], None]
        ys += [a[1], b[1], None]
        zs += [a[2], b[2], None]
    return xs, ys, zs


def _ring(points: NDArray) -> NDArray:
    return np.vstack([points, points[:1]])


def _cube(points: NDArray) -> dict[str, Any]:
    """Fixed axis ranges holding every drawn point (the view must not rescale between frames)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.55 * float(np.max(hi - lo)) + 1e-6
    axes = {f"{k}axis": {"range": [float(c - half), float(c + half)], "title": f"{k} (m)"}
            for k, c in zip("xyz", centre)}
    return {**axes, "aspectmode": "cube"}


def animate_execution_html(
    robot: Any, run: Any, path: str | Path, *, max_frames: int = 240, title: str = "",
    include_plotlyjs: str | bool = "directory", frame_ms: int = 60,
) -> Path:
    """Write the plotly animation of an executed plan (see the module docstring); return ``path``.

    ``robot`` is an :class:`parakin.robots.brrps.NBRRPS`, ``run`` a
    :class:`parakin.planning.roadmap.Execution` (``lengths`` (K, n), ``poses``
    (K,), ``motion`` (K,) the motion of each sample, ``steps`` with the 1-based
    ``locked`` clutches of each motion). ``ValueError`` for an extension other
    than ``.html`` / ``.htm``.
    """
    path = Path(path)
    if path.suffix.lower() not in HTML_SUFFIXES:
        raise ValueError(f"{path}: an animation is an HTML page ({', '.join(HTML_SUFFIXES)})")
    samples = len(run.lengths)
    idx = frame_indices(samples, max_frames)
    base = robot.base_points
    world = robot.legs(run.poses)[3]  # (K, n, 3) platform joints in the base frame
    locked = [{i - 1 for i in step["locked"]} for step in run.steps]
    n = robot.n_legs

    def engaged_at(k: int) -> NDArray[np.bool_]:
        on = locked[int(run.motion[k])] if locked else set()
        return np.array([i in on for i in range(n)])

    def label(k: int) -> str:
        motion = int(run.motion[k])
        clutches = ", ".join(str(i + 1) for i in sorted(locked[motion])) if locked else "-"
        return f"sample {k}/{samples - 1}, motion {motion + 1}/{max(len(locked), 1)}: clutches {clutches} engaged"

    def animated(k: int) -> list[Any]:
        on = engaged_at(k)
        top = world[k]
        ring = _ring(top)
        out = [go.Scatter3d(x=ring[:, 0], y=ring[:, 1], z=ring[:, 2], mode="lines+markers",
                            line={"color": "seagreen", "width": 6}, marker={"size": 3, "color": "seagreen"},
                            name="platform")]
        for mask, colour, name in ((on, _ENGAGED, "legs, clutch engaged"), (~on, _RELEASED, "legs, clutch released")):
            xs, ys, zs = _segments(base[mask], top[mask])
            out.append(go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", line={"color": colour, "width": 7}, name=name))
        for mask, colour, name in ((on, _ENGAGED, "clutch engaged"), (~on, _RELEASED, "clutch released")):
            pts = base[mask]
            out.append(go.Scatter3d(x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], mode="markers",
                                    marker={"size": 7 if colour == _ENGAGED else 4, "color": colour,
                                            "symbol": "diamond" if colour == _ENGAGED else "circle"},
                                    name=name))
        lengths = 1e3 * run.lengths
        out.append(go.Scatter(x=[k, k], y=[float(lengths.min()) - 5, float(lengths.max()) + 5], mode="lines",
                              line={"color": "black", "dash": "dot"}, name="current sample", showlegend=False))
        return out

    fig = make_subplots(rows=1, cols=2, specs=[[{"type": "scene"}, {"type": "xy"}]], column_widths=[0.6, 0.4],
                        subplot_titles=("base, legs and platform", "leg lengths (mm); shading: motions, engaged clutches"))
    first = animated(int(idx[0]))
    for trace in first[:-1]:
        fig.add_trace(trace, row=1, col=1)
    fig.add_trace(first[-1], row=1, col=2)
    animated_count = len(first)
    ring = _ring(base)
    fig.add_trace(go.Scatter3d(x=ring[:, 0], y=ring[:, 1], z=ring[:, 2], mode="lines",
                               line={"color": "dimgray", "width": 4}, name="base"), row=1, col=1)
    steps_axis = np.arange(samples)
    for i in range(n):
        fig.add_trace(go.Scatter(x=steps_axis, y=1e3 * run.lengths[:, i], mode="lines", name=f"l{i + 1}"),
                      row=1, col=2)
    for bound in (robot.stroke_min, robot.stroke_max):
        if np.all(np.isfinite(bound)):
            fig.add_hline(y=1e3 * float(bound[0]), line={"color": "gray", "dash": "dash", "width": 1}, row=1, col=2)
    for motion, clutches in enumerate(locked):
        where = np.flatnonzero(run.motion == motion)
        if where.size:
            lo, hi = int(where.min()) - (motion > 0), int(where.max())
            fig.add_vrect(x0=lo, x1=hi, fillcolor="lightgray" if motion % 2 else "white", opacity=0.35, line_width=0,
                          annotation_text="locked " + ",".join(str(i + 1) for i in sorted(clutches)),
                          annotation_position="top", annotation_font_size=9, row=1, col=2)
    frames = [go.Frame(data=animated(int(k)), traces=list(range(animated_count)), name=str(j),
                       layout={"title": {"text": f"{title}<br><sub>{label(int(k))}</sub>"}})
              for j, k in enumerate(idx)]
    fig.frames = frames
    every = np.concatenate([base, world[idx].reshape(-1, 3)])
    play = {"frame": {"duration": frame_ms, "redraw": True}, "fromcurrent": True, "transition": {"duration": 0}}
    pause = {"frame": {"duration": 0, "redraw": False}, "mode": "immediate", "transition": {"duration": 0}}
    fig.update_layout(
        title={"text": f"{title}<br><sub>{label(int(idx[0]))}</sub>"},
        scene=_cube(every),
        xaxis={"title": "sample"},
        yaxis={"title": "leg length (mm)"},
        legend={"x": 1.02, "y": 1.0},
        margin={"b": 110},
        updatemenus=[{"type": "buttons", "direction": "left", "x": 0.0, "y": -0.04, "xanchor": "left",
                      "buttons": [{"label": "play", "method": "animate", "args": [None, play]},
                                  {"label": "pause", "method": "animate", "args": [[None], pause]}]}],
        sliders=[{"active": 0, "x": 0.12, "len": 0.85, "y": -0.04, "currentvalue": {"prefix": "sample "},
                  "steps": [{"label": str(int(k)), "method": "animate",
                             "args": [[str(j)], {"mode": "immediate", "frame": {"duration": 0, "redraw": True},
                                                 "transition": {"duration": 0}}]}
                            for j, k in enumerate(idx)]}],
    )
    with atomic_path(path) as tmp:
        fig.write_html(tmp, include_plotlyjs=include_plotlyjs, full_html=True, auto_play=False)
    return path
