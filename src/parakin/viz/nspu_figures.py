"""Figures for the 3-nSPU: the Fig. 5.5 analog (singularity and controllability sweep) and Figs. 6.1/6.2 analogs.

PNG files with the Agg backend; every function returns the path it wrote.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from parakin.geometry import quat_to_matrix, so3_log  # noqa: E402

__all__ = ["plot_controllability_sweep", "plot_plan"]


def _boundary(sign: np.ndarray) -> np.ndarray:
    """Grid points with a neighbour of the other sign (the zero surface lies between them)."""
    out = np.zeros(sign.shape, dtype=bool)
    for ax in range(3):
        a = np.swapaxes(sign, 0, ax)
        b = np.swapaxes(out, 0, ax)
        change = a[1:] != a[:-1]
        b[1:] |= change
        b[:-1] |= change
    return out


def plot_controllability_sweep(sweep: dict[str, Any], path: str | Path) -> Path:
    """Fig. 5.5 analog: det M = 0 (top) and det L~ = 0 (bottom) loci, with the largest good region.

    ``sweep`` is the result of :func:`parakin.analysis.controllability.controllability_sweep`.
    """
    axis = sweep["axis"]
    X, Y, Z = np.meshgrid(axis, axis, axis, indexing="ij")
    fig = plt.figure(figsize=(11, 9))
    rows = [("det M = 0 (type-II singularity, eq. 5.26)", np.sign(sweep["det_M"])),
            ("det L~ = 0 (controllability not guaranteed, eq. 5.35)", np.sign(sweep["det_L_smooth"]))]
    region = sweep["region"]
    for r, (title, sign) in enumerate(rows):
        b = _boundary(sign)
        ax = fig.add_subplot(2, 2, 2 * r + 1, projection="3d")
        ax.scatter(X[b], Y[b], Z[b], s=2, c=Z[b], cmap="viridis")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x"); ax.set_ylabel("y"); ax.set_zlabel("z")
        ax2 = fig.add_subplot(2, 2, 2 * r + 2)
        ax2.scatter(X[b], Y[b], s=2, c=Z[b], cmap="viridis")
        ax2.set_title("zenithal view", fontsize=9)
        ax2.set_aspect("equal")
    fig.suptitle(f"3-nSPU, orientation XZX (0, 1, 0); largest connected non-singular controllable region: "
                 f"{100 * sweep['region_fraction']:.1f}% of the box", fontsize=10)
    if region.any():
        ax = fig.axes[0]
        ax.scatter(X[region][::7], Y[region][::7], Z[region][::7], s=1, c="red", alpha=0.15)
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plan_figure_data(plan: Any, goal: Any) -> dict[str, np.ndarray]:
    """Controls, leg lengths and errors of a plan (Figs. 6.1 and 6.2 of the thesis)."""
    t = plan.t
    v = plan.controls.controls(plan.coefficients, t)
    Rd = np.asarray(goal[1])
    e_r = so3_log(quat_to_matrix(plan.states[:, 3:7]) @ Rd.T)
    return {"t": t, "v": v, "l": np.asarray(plan.extra["leg_lengths"]), "u": np.asarray(plan.extra["leg_rates"]),
            "e_p": plan.states[:, :3] - np.asarray(goal[0]), "e_r": e_r,
            "m": np.zeros_like(t) if plan.measure is None else plan.measure}


def plot_plan(plan: Any, goal: Any, path: str | Path, title: str = "") -> Path:
    """Figs. 6.1/6.2 analogs: v(t), l(t) (6.1); e_p(t), e_r(t) (6.2); plus u(t) and the normalised det M."""
    d = plan_figure_data(plan, goal)
    fig, axs = plt.subplots(3, 2, figsize=(10, 9), sharex=True)
    for k in range(3):
        axs[0, 0].plot(d["t"], d["v"][:, k], label=f"v{k + 1}")
        axs[0, 1].plot(d["t"], d["l"][:, k], label=f"l{k + 1}")
        axs[1, 0].plot(d["t"], d["e_p"][:, k], label="xyz"[k])
        axs[1, 1].plot(d["t"], d["e_r"][:, k], label="xyz"[k])
        axs[2, 0].plot(d["t"], d["u"][:, k], label=f"u{k + 1}")
    axs[2, 1].plot(d["t"], d["m"], "k")
    axs[2, 1].axhline(0.0, color="r", lw=0.8)
    for tc in plan.crossings:
        axs[2, 1].axvline(tc, color="r", ls="--", lw=0.8)
    names = ["controls v(t) (Fig. 6.1)", "leg lengths l(t) (Fig. 6.1)", "position error e_p (Fig. 6.2)",
             "orientation error e_r (Fig. 6.2)", "leg rates u(t) = -Q v", "normalised det M (0 = type II)"]
    for ax, name in zip(axs.ravel(), names):
        ax.set_title(name, fontsize=9)
        if ax is not axs[2, 1]:
            ax.legend(fontsize=7)
    rep = plan.extra.get("replay") or {}
    fig.suptitle(f"{title} status={plan.status}, E={plan.error:.1e}, crossings={len(plan.crossings)}, "
                 f"replay error={rep.get('error', float('nan')):.2e}", fontsize=10)
    for ax in axs[2]:
        ax.set_xlabel("t")
    path = Path(path)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
