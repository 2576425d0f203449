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


def scene_figure(scene: Scene, title: str, slider_values: Any = None, slider_prefix: str | None = None) -> dict[str, Any]:
    """A plotly figure (as a dict) of the scene; frames, a slider and play/pause when it has several.

    The slider shows ``slider_values`` (one per frame; default the path parameter in [-1, 1])
    after ``slider_prefix``.
    """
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
        values = np.linspace(-1.0, 1.0, len(frames)) if slider_values is None else np.asarray(slider_values, float)
        if values.shape != (len(frames),):
            raise ValueError(f"slider_values: expected {len(frames)} values, got shape {values.shape}")
        prefix = slider_prefix or f"path parameter ({scene['slider'] or 'pose'}), -1 to 1: "
        figure["frames"] = [
            {"name": n, "data": _frame_traces(f), "layout": {"title": {"text": f"{title}: {f['label']}"}}}
            for n, f in zip(names, frames)
        ]
        layout["title"]["text"] = f"{title}: {frames[0]['label']}"
        step_args = {"mode": "immediate", "frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0}}
        layout["sliders"] = [{
            "active": 0,
            "currentvalue": {"prefix": prefix},
            "pad": {"t": 30},
            "steps": [{"label": f"{v:+.1f}" if slider_values is None else f"{v:.3g}", "method": "animate",
                       "args": [[n], step_args]} for n, v in zip(names, values)],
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


def line_figure(x: Any, series: dict[str, Any], title: str, xtitle: str, ytitle: str,
                vlines: list[tuple[float, str]] | None = None, hlines: list[tuple[float, str]] | None = None,
                log: bool = False, mode: str = "lines",
                markers: dict[str, tuple[Any, Any]] | None = None) -> dict[str, Any]:
    """A 2-D plot (SVG) of ``series`` (name -> y values, or ``(x, y)`` for a series with its own
    abscissa; NaN drawn as gaps) against ``x``.

    ``vlines`` / ``hlines``: dashed marker lines ``(value, label)`` (e.g. singularity crossings, zero);
    ``markers``: name -> ``(x, y)`` points drawn as crosses with a legend entry (events on the curves).
    """
    xs = np.asarray(x, dtype=float).tolist()
    data = []
    for k, (name, y) in enumerate(series.items()):
        own = xs
        if isinstance(y, tuple):
            own, y = np.asarray(y[0], dtype=float).tolist(), y[1]
        ys = [None if not np.isfinite(v) else float(v) for v in np.asarray(y, dtype=float).ravel()]
        if len(ys) != len(own):
            raise ValueError(f"series {name!r}: {len(ys)} values for {len(own)} x values")
        data.append({"type": "scatter", "mode": mode, "name": name, "x": own, "y": ys,
                     "line": {"color": _PALETTE[k % len(_PALETTE)]}})
    for k, (name, (mx, my)) in enumerate((markers or {}).items()):
        data.append({"type": "scatter", "mode": "markers", "name": name,
                     "x": np.asarray(mx, dtype=float).ravel().tolist(), "y": np.asarray(my, dtype=float).ravel().tolist(),
                     "marker": {"symbol": "x" if k == 0 else "diamond-open", "size": 10, "color": "#a00" if k == 0 else "#000"}})
    shapes, notes = [], []
    for value, label in vlines or []:
        shapes.append({"type": "line", "xref": "x", "yref": "paper", "x0": value, "x1": value, "y0": 0, "y1": 1,
                       "line": {"dash": "dash", "color": "#a00", "width": 1}})
        notes.append({"x": value, "y": 1, "xref": "x", "yref": "paper", "text": label, "showarrow": False,
                      "yanchor": "bottom", "font": {"size": 10, "color": "#a00"}})
    for value, label in hlines or []:
        shapes.append({"type": "line", "xref": "paper", "yref": "y", "x0": 0, "x1": 1, "y0": value, "y1": value,
                       "line": {"dash": "dot", "color": "#555", "width": 1}})
        if label:
            notes.append({"x": 1, "y": value, "xref": "paper", "yref": "y", "text": label, "showarrow": False,
                          "xanchor": "right", "yanchor": "bottom", "font": {"size": 10}})
    layout = {
        "title": {"text": title},
        "margin": {"l": 60, "r": 20, "t": 50, "b": 50},
        "xaxis": {"title": {"text": xtitle}},
        "yaxis": {"title": {"text": ytitle}, **({"type": "log"} if log else {})},
        "shapes": shapes,
        "annotations": notes,
        "legend": {"orientation": "h", "y": -0.2},
    }
    return {"data": data, "layout": layout}
