"""Figures of the one-motor linapod: rack states and sequences (thesis Fig. 2.3 style) and a 3-D view.

:func:`plot_sequence_png` draws one panel per state of a rack-move sequence:
the cross of guides seen from above, the hooks of both racks, and the six
housings as numbered boxes (Roman numerals, as in Fig. 2.3), the housings that
the next move carries outlined in red. :func:`linapod_html` is a plotly 3-D
view of the linapod (guides, T-paths, legs, platform) with one frame per state
whose assembly mode is known. Files are written atomically
(:func:`parakin.fileio.atomic_path`); by default a page loads ``plotly.min.js``
from beside it, so it works offline.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import plotly.graph_objects as go  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from parakin.fileio import atomic_path  # noqa: E402
from parakin.geometry.pose import Pose  # noqa: E402
from parakin.planning.rack_sequences import RackPlan  # noqa: E402
from parakin.robots.linapod import HousingState, Linapod  # noqa: E402

__all__ = ["plot_states_png", "plot_sequence_png", "linapod_html"]

ROMAN = ("I", "II", "III", "IV", "V", "VI")


def _draw_state(ax: plt.Axes, robot: Linapod, state: HousingState, moving: str | None, title: str) -> None:
    p, w = robot.pitch, robot.housing_width
    (x0, x1), (y0, y1) = robot.extents
    ax.plot([x0, x1], [0, 0], color="0.6", lw=6, solid_capstyle="butt", zorder=1)
    ax.plot([0, 0], [y0, y1], color="0.8", lw=6, solid_capstyle="butt", zorder=1)
    lo, hi = robot.hook_range[0]
    hooks = np.arange(lo, hi + 1) * p + state.offsets[0]
    ax.plot(hooks, np.zeros_like(hooks), "|", color="0.3", ms=8, zorder=2)
    lo, hi = robot.hook_range[1]
    hooks = np.arange(lo, hi + 1) * p + state.offsets[1]
    ax.plot(np.zeros_like(hooks), hooks, "_", color="0.3", ms=8, zorder=2)
    xy = state.positions(robot.pitch)
    for i, ((x, y), (rack, _)) in enumerate(zip(xy, state.housings)):
        carried = moving is not None and (rack == moving or rack == "X")
        ax.add_patch(Rectangle((x - w / 2, y - w / 2), w, w, facecolor="white",
                               edgecolor="tab:red" if carried else "black", lw=1.5, zorder=3))
        ax.text(x, y, ROMAN[i], ha="center", va="center", fontsize=7, zorder=4)
    ax.set_aspect("equal")
    ax.set_xlim(x0 - w, x1 + w)
    ax.set_ylim(y0 - w, y1 + w)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)


def plot_states_png(robot: Linapod, states: Sequence[HousingState], path: str | Path,
                    titles: Sequence[str] | None = None, moving: Sequence[str | None] | None = None,
                    columns: int = 3, dpi: int = 110) -> Path:
    """One panel per state (thesis Fig. 2.3 style); ``moving[k]`` is the rack the next move drives."""
    path = Path(path)
    n = max(1, len(states))
    cols = min(columns, n)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    for k, ax in enumerate(axes.ravel()):
        if k >= len(states):
            ax.axis("off")
            continue
        title = titles[k] if titles is not None else f"({chr(ord('a') + k % 26)}) state {k}"
        _draw_state(ax, robot, states[k], moving[k] if moving is not None else None, title)
    fig.suptitle(f"{robot.name}: housing states (rack I along x, rack II along y)", fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    plt.close(fig)
    return path


def plot_sequence_png(robot: Linapod, result: RackPlan, path: str | Path, dpi: int = 110) -> Path:
    """The states of a rack-move sequence, each titled with the move that produced it."""
    titles = []
    for k in range(len(result.states)):
        label = f"({chr(ord('a') + k % 26)})"
        if k == 0:
            titles.append(f"{label} start ({result.strategy})")
        else:
            rack, d = result.moves[k - 1]
            titles.append(f"{label} rack {rack} {d * 1000:+.0f} mm")
        if k in result.singular_states:
            titles[-1] += " SINGULAR"
    moving = [r for r, _ in result.moves] + [None]
    return plot_states_png(robot, result.states, path, titles, moving, dpi=dpi)


def _frame(robot: Linapod, state: HousingState, pose: Pose | None) -> list[go.Scatter3d]:
    u = robot.universal_joint_centres(state)
    data = [go.Scatter3d(x=u[:, 0], y=u[:, 1], z=u[:, 2], mode="markers+text", text=list(ROMAN),
                         marker={"size": 4, "color": "black"}, name="U joints")]
    if pose is not None:
        s = pose.position + robot.platform_points @ pose.rotation.T
        xs, ys, zs = [], [], []
        for a, b in zip(u, s):
            xs += [a[0], b[0], None]
            ys += [a[1], b[1], None]
            zs += [a[2], b[2], None]
        data.append(go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", line={"width": 5, "color": "royalblue"}, name="legs"))
        ring = np.vstack([s, s[:1]])
        data.append(go.Scatter3d(x=ring[:, 0], y=ring[:, 1], z=ring[:, 2], mode="lines",
                                 line={"width": 7, "color": "seagreen"}, name="platform"))
    return data


def linapod_html(robot: Linapod, result: RackPlan | HousingState, path: str | Path,
                 pose: Pose | None = None, include_plotlyjs: str | bool = "directory") -> Path:
    """Interactive 3-D view: guides and T-paths, U-joint centres, legs and platform; a slider over states.

    ``result`` is one state (drawn at ``pose``, default: its assembly mode
    from the robot's home) or a :class:`RackPlan` after
    :func:`parakin.planning.rack_sequences.kinetostatic_check` (its tracked
    poses; states without a pose show the housings only).
    """
    path = Path(path)
    if isinstance(result, HousingState):
        if pose is None:
            fk = robot.forward_kinematics(result)
            pose = fk.pose if bool(fk.converged) else None
        states, poses = [result], [pose]
    else:
        states = list(result.states)
        poses = list(result.poses) if result.poses else [None] * len(states)
    (x0, x1), (y0, y1) = robot.extents
    static = []
    for h in robot.heights:
        static.append(go.Scatter3d(x=[x0, x1, None, 0, 0], y=[0, 0, None, y0, y1], z=[h, h, None, h, h],
                                   mode="lines", line={"color": "lightgray", "width": 2}, showlegend=False))
    static.append(go.Scatter3d(x=[x0, x1, None, 0, 0], y=[0, 0, None, y0, y1], z=[0, 0, None, 0, 0],
                               mode="lines", line={"color": "gray", "width": 8}, name="guides"))
    frames = [go.Frame(data=static + _frame(robot, s, p), name=str(k)) for k, (s, p) in enumerate(zip(states, poses))]
    fig = go.Figure(data=frames[0].data, frames=frames)
    fig.update_layout(
        title=f"{robot.name}: {len(states)} state(s)",
        scene={"aspectmode": "data", "xaxis_title": "x (m)", "yaxis_title": "y (m)", "zaxis_title": "z (m)"},
        sliders=[{"steps": [{"label": str(k), "method": "animate",
                             "args": [[str(k)], {"mode": "immediate", "frame": {"duration": 0, "redraw": True}}]}
                            for k in range(len(frames))]}],
    )
    with atomic_path(path) as tmp:
        fig.write_html(tmp, include_plotlyjs=include_plotlyjs, full_html=True)
    return path
