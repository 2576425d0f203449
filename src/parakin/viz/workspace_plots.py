"""Figures of workspace sweeps: matplotlib PNG slices and a plotly interactive HTML view."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from parakin.analysis.workspace import WorkspaceResult  # noqa: E402
from parakin.fileio import atomic_path  # noqa: E402

# Order in which a failing point is attributed to a constraint in the pictures.
CONSTRAINT_ORDER = ("reachable", "stroke", "joint_cones", "leg_clearance", "singularity")
# Feasible first, then one colour per constraint (families may add their own masks).
COLORS = ["#2ca02c", "#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#7f7f7f",
          "#e377c2", "#bcbd22", "#17becf", "#1f77b4", "#aec7e8", "#ffbb78"]


def _colors(n: int) -> list[str]:
    """``n`` distinct colours (COLORS, then the tab20 cycle for very many constraints)."""
    extra = [matplotlib.colors.to_hex(c) for c in plt.get_cmap("tab20").colors]
    return (COLORS + extra * (1 + n // len(extra)))[:n]


def first_violation(result: WorkspaceResult) -> np.ndarray:
    """Per grid point: 0 if feasible, else 1 + index of the first violated constraint."""
    names = [n for n in CONSTRAINT_ORDER if n in result.masks] + [n for n in result.masks if n not in CONSTRAINT_ORDER]
    code = np.zeros(result.inverse_condition.shape, dtype=int)
    for k, name in reversed(list(enumerate(names))):
        code = np.where(~result.masks[name], k + 1, code)
    return code


def _labels(result: WorkspaceResult) -> list[str]:
    names = [n for n in CONSTRAINT_ORDER if n in result.masks] + [n for n in result.masks if n not in CONSTRAINT_ORDER]
    return ["feasible"] + [f"fails {n}" for n in names]


def plot_slices(result: WorkspaceResult, path: str | Path, slices: int = 6, dpi: int = 110) -> Path:
    """PNG of ``slices`` sections along the third axis, coloured by the first failed constraint."""
    names = list(result.axes)
    a, b, c = (result.axes[n] for n in names)
    code = first_violation(result)
    labels = _labels(result)
    colors = _colors(len(labels))
    cmap = ListedColormap(colors)
    # Slice where the workspace is: between the first and last section holding a feasible point.
    occupied = np.flatnonzero(code.reshape(-1, len(c)).min(axis=0) == 0) if code.size else np.array([])
    lo, hi = (occupied[0], occupied[-1]) if occupied.size else (0, len(c) - 1)
    picks = np.unique(np.linspace(lo, hi, min(slices, hi - lo + 1)).round().astype(int))
    cols = min(3, len(picks))
    rows = int(np.ceil(len(picks) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.8 * rows), squeeze=False, constrained_layout=True)
    for ax, k in zip(axes.flat, picks):
        ax.pcolormesh(a, b, code[:, :, k].T, cmap=cmap, vmin=-0.5, vmax=len(labels) - 0.5, shading="nearest")
        ax.set_title(f"{names[2]} = {c[k]:.3g}")
        ax.set_xlabel(names[0])
        ax.set_ylabel(names[1])
        ax.set_aspect("equal" if result.sweep == "constant-orientation" else "auto")
    for ax in list(axes.flat)[len(picks):]:
        ax.axis("off")
    handles = [plt.Rectangle((0, 0), 1, 1, color=colors[i]) for i in range(len(labels))]
    fig.legend(handles, labels, loc="outside lower center", ncols=len(labels), fontsize="small")
    summary = result.summary()
    fig.suptitle(
        f"{result.robot}: {result.sweep} workspace, feasible {summary['feasible']}/{summary['points']} "
        f"({summary['feasible_measure']:.4g} {summary['measure_unit']})"
    )
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=Path(path).suffix.lstrip(".") or "png")
    plt.close(fig)
    return Path(path)


def workspace_html(result: WorkspaceResult, path: str | Path, include_plotlyjs: str | bool = "directory") -> Path:
    """Interactive plotly 3-D view of the feasible points, coloured by inverse condition number.

    By default ``plotly.min.js`` is written once beside the page (``"directory"``), so
    pages work offline from ``file://`` and share one copy of the library.
    """
    import plotly.graph_objects as go

    names = list(result.axes)
    grids = np.meshgrid(*result.axes.values(), indexing="ij")
    feasible = result.feasible
    pts = [g[feasible] for g in grids]
    fig = go.Figure(
        go.Scatter3d(
            x=pts[0],
            y=pts[1],
            z=pts[2],
            mode="markers",
            marker={
                "size": 2.5,
                "color": result.inverse_condition[feasible],
                "colorscale": "Viridis",
                "colorbar": {"title": "1/cond"},
            },
            name="feasible",
        )
    )
    fig.update_layout(
        title=f"{result.robot}: {result.sweep} workspace ({int(feasible.sum())} feasible points)",
        scene={"xaxis_title": names[0], "yaxis_title": names[1], "zaxis_title": names[2], "aspectmode": "data"},
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
    )
    with atomic_path(path) as tmp:
        fig.write_html(tmp, include_plotlyjs=include_plotlyjs, full_html=True)
    return Path(path)
