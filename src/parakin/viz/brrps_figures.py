"""Figures for nbRRPS robots (thesis ch. 3): an executed plan's leg lengths and clutch modes, roadmap statistics.

PNG (or PDF/SVG by extension) with the Agg backend; every function returns the path it wrote.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from parakin.geometry.euler import matrix_to_rpy  # noqa: E402

__all__ = ["plot_execution", "plot_roadmap_statistics"]


def plot_execution(robot: Any, run: Any, path: str | Path, title: str = "") -> Path:
    """Leg lengths along an executed plan, each motion shaded and labelled by its engaged clutches, and the pose.

    ``run`` is a :class:`parakin.planning.roadmap.Execution`. Top: leg lengths
    (mm) against the sample index, with the stroke limits; middle: the
    platform position relative to home (mm); bottom: roll, pitch, yaw (mrad).
    """
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    k = np.arange(len(run.lengths))
    colours = plt.get_cmap("tab10")
    modes = sorted({tuple(s["locked"]) for s in run.steps})
    for index, step in enumerate(run.steps):
        where = np.flatnonzero(run.motion == index)
        lo, hi = (where.min() - (index > 0), where.max()) if where.size else (0, 0)
        colour = colours(modes.index(tuple(step["locked"])) % 10)
        for ax in axes:
            ax.axvspan(lo, hi, color=colour, alpha=0.12, lw=0)
        axes[0].text(0.5 * (lo + hi), 1.0, "locked " + ",".join(map(str, step["locked"])), ha="center",
                     va="bottom", fontsize=7, transform=axes[0].get_xaxis_transform())
    for i in range(robot.n_legs):
        axes[0].plot(k, 1e3 * run.lengths[:, i], label=f"l{i + 1}")
    for bound in (robot.stroke_min, robot.stroke_max):
        if np.all(np.isfinite(bound)):
            axes[0].axhline(1e3 * float(bound[0]), color="grey", ls=":", lw=0.8)
    axes[0].set_ylabel("leg length (mm)")
    axes[0].legend(fontsize=7, ncol=robot.n_legs, loc="lower right")
    rel = 1e3 * (run.poses.position - robot.home.position)
    for i, name in enumerate("xyz"):
        axes[1].plot(k, rel[:, i], label=name)
    axes[1].set_ylabel("position - home (mm)")
    axes[1].legend(fontsize=7, ncol=3)
    rpy = 1e3 * matrix_to_rpy(run.poses.rotation)
    for i, name in enumerate(("roll", "pitch", "yaw")):
        axes[2].plot(k, rpy[:, i], label=name)
    axes[2].set_ylabel("orientation (mrad)")
    axes[2].set_xlabel("sample (motions tracked by FK; shading = engaged clutch pair)")
    axes[2].legend(fontsize=7, ncol=3)
    fig.suptitle(title or f"{robot.name}: executed plan", fontsize=10)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_roadmap_statistics(roadmap: Any, path: str | Path, reference: dict[str, int] | None = None) -> Path:
    """Roadmap figure: nodes and edges projected on x-y (left) and the Table 3.2 rates (right).

    ``roadmap`` is a :class:`parakin.planning.roadmap.Roadmap`; ``reference`` (e.g.
    :data:`parakin.planning.roadmap.TABLE_3_2`) adds the thesis' rates beside ours
    (:data:`parakin.planning.roadmap.RATES`: counts of different run sizes compare
    only as fractions).
    """
    stats = roadmap.statistics()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1, 1.4]})
    xy = 1e3 * roadmap.nodes.position[:, :2]
    edges = roadmap.edges()
    for a, b in edges.pairs:
        ax.plot(xy[[a, b], 0], xy[[a, b], 1], color="tab:blue", lw=0.4, alpha=0.5)
    n = roadmap.n_samples
    ax.scatter(xy[:n, 0], xy[:n, 1], s=14, color="black", label="random configurations", zorder=3)
    ax.scatter(xy[n:, 0], xy[n:, 1], s=8, color="tab:orange", label="intermediate configurations", zorder=3)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"{roadmap.robot_name} roadmap: {stats['configurations']} nodes, {stats['edges']} edges", fontsize=9)
    from parakin.planning.roadmap import rates

    ours = rates(stats)
    names = list(ours)
    y = np.arange(len(names))
    bx.barh(y - 0.2, [ours[k] or 0.0 for k in names], height=0.4, label="parakin")
    if reference:
        theirs = rates(reference)
        bx.barh(y + 0.2, [theirs[k] or 0.0 for k in names], height=0.4, label="thesis Table 3.2")
    bx.set_yticks(y, names, fontsize=7)
    bx.invert_yaxis()
    bx.legend(fontsize=7, loc="lower right")
    bx.set_title(f"rates of Table 3.2 ({stats['random_configurations']} samples)", fontsize=9)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
