"""Figures of the nS-2UPS robot: workspace (thesis Figs. 7.5-7.10) and maneuvers (Figs. 8.5-8.7).

Every function writes to the path it is given and returns that path: figures
through matplotlib's Agg backend (the extension picks the format: PNG, PDF,
SVG, ...), pages through plotly. Files are written atomically (a temporary file
renamed onto the target, :func:`parakin.fileio.atomic_path`); by default a page
loads ``plotly.min.js`` from beside it (written once per directory), so it
works offline.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import plotly.graph_objects as go  # noqa: E402

from parakin.fileio import atomic_path  # noqa: E402
from parakin.geometry import quat_conjugate, quat_rotate  # noqa: E402
from parakin.analysis.orientation_workspace import OrientationWorkspace, boundary_mask  # noqa: E402
from parakin.planning.orienting_plans import Plan  # noqa: E402
from parakin.robots.ns2ups import NS2UPSRobot  # noqa: E402

__all__ = ["plot_workspace_png", "plot_workspace_html", "plot_plans_png", "plot_plan_paths_png",
           "animate_plan_html"]

_COLORS = {"singularity": "tab:blue", "condition": "tab:red", "feasible": "tab:green"}
PlotlyJs = str | bool


def _save_figure(fig: plt.Figure, path: Path, dpi: int) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    plt.close(fig)
    return path


def _save_page(fig: go.Figure, path: Path, include_plotlyjs: PlotlyJs) -> Path:
    with atomic_path(path) as tmp:
        fig.write_html(tmp, include_plotlyjs=include_plotlyjs, full_html=True)
    return path


def _surfaces(ws: OrientationWorkspace, layers: Sequence[str]) -> list[tuple[str, np.ndarray]]:
    out = []
    for name in layers:
        if name == "singularity":
            pts = boundary_mask(ws.det > 0) & ws.inside_disk
        elif name == "condition":
            pts = boundary_mask(ws.masks["well_conditioned"]) & ws.inside_disk
        else:
            pts = boundary_mask(ws.masks[name]) & ws.masks[name]
        out.append((name, pts))
    return out


def plot_workspace_png(ws: OrientationWorkspace, path: str | Path,
                       layers: Sequence[str] = ("singularity", "condition"), title: str = "") -> Path:
    """Isometric and top views of workspace surfaces (like Figs. 7.5-7.10), as boundary voxels.

    ``layers``: ``"singularity"`` (det J = 0, blue), ``"condition"``
    (cond J = limit, red) or any mask name of :class:`OrientationWorkspace`.
    """
    path = Path(path)
    fig = plt.figure(figsize=(11, 5))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (elev, azim, label) in enumerate(((25, -60, "isometric"), (90, -90, "top"))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        for i, (name, pts) in enumerate(_surfaces(ws, layers)):
            c = _COLORS.get(name, colors[i % len(colors)])
            ax.scatter(ws.ex[pts], ws.ey[pts], ws.gamma[pts], s=1, alpha=0.35, color=c, label=name)
        ax.set_xlabel("$e_x$")
        ax.set_ylabel("$e_y$")
        ax.set_zlabel(r"$\gamma$ (rad)")
        ax.view_init(elev=elev, azim=azim)
        ax.set_title(f"{title} ({label})" if title else label)
        if k == 0:
            ax.legend(loc="upper left", markerscale=8)
    fig.tight_layout()
    return _save_figure(fig, path, 110)


def plot_workspace_html(ws: OrientationWorkspace, path: str | Path,
                        layers: Sequence[str] = ("singularity", "condition"), title: str = "",
                        include_plotlyjs: PlotlyJs = "directory") -> Path:
    """Interactive plotly isosurfaces of ``det J = 0`` and ``cond J = limit`` and/or masks."""
    path = Path(path)
    traces = []
    x, y, z = ws.ex.ravel(), ws.ey.ravel(), ws.gamma.ravel()
    for name in layers:
        if name == "singularity":
            val, level, color = np.where(ws.inside_disk, ws.det, np.nan), 0.0, "blue"
        elif name == "condition":
            val = np.where(ws.inside_disk, np.log10(np.minimum(ws.condition, 1e6)), np.nan)
            level, color = float(np.log10(ws.summary["max_condition"])), "red"
        else:
            val, level, color = np.where(ws.inside_disk, ws.masks[name].astype(float), np.nan), 0.5, "green"
        traces.append(go.Isosurface(x=x, y=y, z=z, value=np.nan_to_num(val.ravel(), nan=np.nanmax(val)),
                                    isomin=level, isomax=level, surface_count=1, opacity=0.5, name=name,
                                    colorscale=[[0, color], [1, color]], showscale=False,
                                    caps=dict(x_show=False, y_show=False, z_show=False)))
    fig = go.Figure(traces)
    fig.update_layout(title=title, scene=dict(xaxis_title="e_x", yaxis_title="e_y", zaxis_title="gamma (rad)"))
    return _save_page(fig, path, include_plotlyjs)


def plot_plans_png(plans: Sequence[Plan], path: str | Path, robot: NS2UPSRobot | None = None) -> Path:
    """Orientation (quaternion components) and leg lengths vs time for several plans (like Fig. 8.6)."""
    path = Path(path)
    styles = ["--", ":", "-", "-."]
    fig, (ax_q, ax_l) = plt.subplots(2, 1, figsize=(8, 7), sharex=False)
    for i, plan in enumerate(plans):
        ls = styles[i % len(styles)]
        tau = plan.t / plan.t[-1]
        for j, c in enumerate(("tab:gray", "tab:orange", "tab:purple", "tab:brown")):
            ax_q.plot(tau, plan.quaternion[:, j], ls, color=c, label=f"{plan.method} q{j}" if j == 0 else None)
        ax_l.plot(tau, plan.leg_lengths[:, 0], ls, color="tab:blue", label=f"$L_1$ {plan.method}")
        ax_l.plot(tau, plan.leg_lengths[:, 1], ls, color="tab:red", label=f"$L_2$ {plan.method}")
    if robot is not None:
        for lim in np.unique(robot.strokes):
            ax_l.axhline(lim, color="k", lw=0.6, alpha=0.5)
    ax_q.set_ylabel("quaternion components")
    ax_q.legend(fontsize=7)
    ax_l.set_xlabel("normalised time t / T")
    ax_l.set_ylabel("leg length")
    ax_l.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return _save_figure(fig, path, 110)


def plot_plan_paths_png(plans: Sequence[Plan], robot: NS2UPSRobot, path: str | Path) -> Path:
    """Path of the S joint b_1 in the base frame and of the disk contact in the platform frame (like Fig. 8.5)."""
    path = Path(path)
    fig = plt.figure(figsize=(10, 4.5 * len(plans)))
    for i, plan in enumerate(plans):
        b = robot.platform_points_world(plan.quaternion)[:, 0]
        contact = quat_rotate(quat_conjugate(plan.quaternion), -robot.r_hat)  # disk contact seen from the platform
        for k, (pts, label) in enumerate(((b, "b_1 in base frame"), (contact, "disk contact in platform frame"))):
            ax = fig.add_subplot(len(plans), 2, 2 * i + k + 1, projection="3d")
            ax.plot(*pts.T, color="tab:blue")
            ax.scatter(*pts[0], color="lightgray", s=30)
            ax.scatter(*pts[-1], color="dimgray", s=30)
            ax.set_title(f"{plan.method}: {label}", fontsize=9)
    fig.tight_layout()
    return _save_figure(fig, path, 100)


def animate_plan_html(plan: Plan, robot: NS2UPSRobot, path: str | Path, n_frames: int = 60,
                      include_plotlyjs: PlotlyJs = "directory") -> Path:
    """Plotly animation of the platform triangle (centre, b_1, b_2) and the legs along a plan."""
    path = Path(path)
    idx = np.linspace(0, len(plan.t) - 1, min(n_frames, len(plan.t))).astype(int)
    b = robot.platform_points_world(plan.quaternion[idx])
    a = robot.base_points

    def data(k: int) -> list[go.Scatter3d]:
        tri = np.array([[0, 0, 0], b[k, 0], b[k, 1], [0, 0, 0]])
        legs = np.array([a[0], b[k, 0], [np.nan] * 3, a[1], b[k, 1]])
        return [go.Scatter3d(x=tri[:, 0], y=tri[:, 1], z=tri[:, 2], mode="lines", name="platform"),
                go.Scatter3d(x=legs[:, 0], y=legs[:, 1], z=legs[:, 2], mode="lines+markers", name="legs")]

    frames = [go.Frame(data=data(k), name=str(k)) for k in range(len(idx))]
    fig = go.Figure(data=data(0), frames=frames)
    fig.update_layout(
        title=f"{robot.name}: {plan.method} ({plan.status})",
        scene=dict(xaxis=dict(range=[-1.2, 1.2]), yaxis=dict(range=[-1.2, 1.2]), zaxis=dict(range=[-1.2, 1.2]),
                   aspectmode="cube"),
        updatemenus=[dict(type="buttons", buttons=[dict(label="play", method="animate", args=[None])])],
        sliders=[dict(steps=[dict(method="animate", args=[[str(k)]], label=f"{plan.t[i]:.2f}")
                             for k, i in enumerate(idx)])],
    )
    return _save_page(fig, path, include_plotlyjs)
