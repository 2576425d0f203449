"""Plotly figures of the report: the animated 3-D scene and the workspace point cloud.

Figures are returned as HTML fragments (a ``div`` and the script that draws it)
without the plotly library itself: the site ships one shared ``plotly.min.js``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.analysis.workspace import WorkspaceResult
from parakin.report.scene import Scene

_PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]


def _segment_xyz(segments: NDArray[np.float64]) -> tuple[list[Any], list[Any], list[Any]]:
    """Line coordinates with ``None`` between segments (plotly draws one trace per group)."""
    xs: list[Any] = []
    ys: list[Any] = []
    zs: list[Any] = []
    for a, b in segments:
        xs += [float(a[0]), float(b[0]), None]
        ys += [float(a[1]), float(b[1]), None]
        zs += [float(a[2]), float(b[2]), None]
    return xs, ys, zs


def _frame_traces(frame: dict[str, Any]) -> list[dict[str, Any]]:
    traces: list[dict[str, Any]] = []
    for k, (name, seg) in enumerate(frame["segments"].items()):
        x, y, z = _segment_xyz(seg)
        width = 6 if name in ("legs", "rods") else 4
        traces.append({"type": "scatter3d", "mode": "lines", "name": name, "x": x, "y": y, "z": z,
                       "line": {"width": width, "color": _PALETTE[k % len(_PALETTE)]}})
    for k, (name, pts) in enumerate(frame["points"].items()):
        traces.append({"type": "scatter3d", "mode": "markers", "name": name,
                       "x": pts[:, 0].tolist(), "y": pts[:, 1].tolist(), "z": pts[:, 2].tolist(),
                       "marker": {"size": 4, "color": _PALETTE[(k + 4) % len(_PALETTE)]}})
    return traces


def _bounds(scene: Scene) -> list[list[float]]:
    """Axis ranges holding every frame, so the view does not jump while animating."""
    chunks = [arr.reshape(-1, 3) for f in scene["frames"] for group in ("points", "segments") for arr in f[group].values()]
    allpts = np.concatenate(chunks) if chunks else np.zeros((1, 3))
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    pad = 0.08 * float(np.max(hi - lo) or 1.0)
    return [[float(a - pad), float(b + pad)] for a, b in zip(lo, hi)]


def scene_figure(scene: Scene, title: str) -> dict[str, Any]:
    """A plotly figure (as a dict) of the scene; frames, a slider and play/pause when it has several."""
    frames = scene["frames"]
    ranges = _bounds(scene)
    layout: dict[str, Any] = {
        "title": {"text": title},
        "margin": {"l": 0, "r": 0, "t": 40, "b": 0},
        "scene": {
            "aspectmode": "data",
            "xaxis": {"title": {"text": "x (m)"}, "range": ranges[0]},
            "yaxis": {"title": {"text": "y (m)"}, "range": ranges[1]},
            "zaxis": {"title": {"text": "z (m)"}, "range": ranges[2]},
        },
    }
    figure: dict[str, Any] = {"data": _frame_traces(frames[0]), "layout": layout}
    if len(frames) > 1:
        names = [f"f{k}" for k in range(len(frames))]
        # The slider shows the path parameter; the title of each frame gives its pose.
        values = np.linspace(-1.0, 1.0, len(frames))
        figure["frames"] = [
            {"name": n, "data": _frame_traces(f), "layout": {"title": {"text": f"{title}: {f['label']}"}}}
            for n, f in zip(names, frames)
        ]
        layout["title"]["text"] = f"{title}: {frames[0]['label']}"
        step_args = {"mode": "immediate", "frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0}}
        layout["sliders"] = [{
            "active": 0,
            "currentvalue": {"prefix": f"path parameter ({scene['slider'] or 'pose'}), -1 to 1: "},
            "pad": {"t": 30},
            "steps": [{"label": f"{v:+.1f}", "method": "animate", "args": [[n], step_args]} for n, v in zip(names, values)],
        }]
        play = {"frame": {"duration": 120, "redraw": True}, "fromcurrent": True, "transition": {"duration": 0}}
        layout["updatemenus"] = [{
            "type": "buttons",
            "showactive": False,
            "direction": "left",
            "x": 0.0,
            "y": 1.0,
            "xanchor": "left",
            "yanchor": "top",
            "buttons": [
                {"label": "play", "method": "animate", "args": [None, play]},
                {"label": "pause", "method": "animate", "args": [[None], step_args]},
            ],
        }]
    return figure


def workspace_figure(result: WorkspaceResult) -> dict[str, Any]:
    """Feasible grid points coloured by the inverse condition number (plotly figure as a dict)."""
    names = list(result.axes)
    grids = np.meshgrid(*result.axes.values(), indexing="ij")
    feasible = result.feasible
    pts = [g[feasible] for g in grids]
    summary = result.summary()
    units = "m" if result.sweep == "constant-orientation" else "rad"
    trace = {
        "type": "scatter3d",
        "mode": "markers",
        "name": "feasible",
        "x": pts[0].tolist(),
        "y": pts[1].tolist(),
        "z": pts[2].tolist(),
        "marker": {"size": 3, "color": result.inverse_condition[feasible].tolist(), "colorscale": "Viridis",
                   "colorbar": {"title": {"text": "1/cond"}}},
    }
    layout = {
        "title": {"text": f"{result.robot}: {result.sweep} workspace, {summary['feasible']}/{summary['points']} feasible"},
        "margin": {"l": 0, "r": 0, "t": 40, "b": 0},
        "scene": {"aspectmode": "cube" if units == "rad" else "data",
                  **{f"{a}axis": {"title": {"text": f"{n} ({units})"}} for a, n in zip("xyz", names)}},
    }
    return {"data": [trace], "layout": layout}
