"""Figures of the Par4 dynamics (seed 001 Fig. 7) and of the pick-and-place torques (sec. V).

PNG files through the Agg backend.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

__all__ = ["plot_cycle_torques", "plot_model_comparison"]


def plot_model_comparison(t: NDArray, simplified: NDArray, multibody: NDArray, path: str | Path,
                          title: str = "Par4 actuator torques: simplified model vs multibody") -> Path:
    """Like seed 001 Fig. 7: per actuator, the eq. (35) torques and the full multibody ones.

    ``t`` (N,), ``simplified`` and ``multibody`` (N, 4) in N m; a second row
    shows their difference.
    """
    t, simplified, multibody = np.asarray(t), np.asarray(simplified), np.asarray(multibody)
    if simplified.shape != (t.size, 4) or multibody.shape != simplified.shape:
        raise ValueError(f"torques must be (N, 4) with N = len(t) = {t.size}, got {simplified.shape}, "
                         f"{multibody.shape}")
    path = Path(path)
    fig, axes = plt.subplots(2, 4, figsize=(14, 5.5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    for i in range(4):
        ax = axes[0, i]
        ax.plot(t, multibody[:, i], color="tab:blue", lw=2.0, label="multibody (MuJoCo)")
        ax.plot(t, simplified[:, i], color="tab:red", lw=1.0, ls="--", label="simplified, eq. (35)")
        ax.set_title(f"actuator {i + 1}")
        ax.grid(alpha=0.3)
        axes[1, i].plot(t, simplified[:, i] - multibody[:, i], color="k", lw=1.0)
        axes[1, i].set_xlabel("t (s)")
        axes[1, i].grid(alpha=0.3)
    axes[0, 0].set_ylabel("torque (N m)")
    axes[1, 0].set_ylabel("difference (N m)")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_cycle_torques(reports: list[dict[str, Any]], path: str | Path) -> Path:
    """Actuator torques along Adept cycles (one column per :func:`cycle_report` result) and the path.

    Top row: the plate-centre path (x, z); bottom row: the four torques.
    """
    if not reports:
        raise ValueError("reports must hold at least one cycle_report result")
    path = Path(path)
    fig, axes = plt.subplots(2, len(reports), figsize=(6 * len(reports), 7), squeeze=False)
    for c, rep in enumerate(reports):
        smp = rep["samples"]
        t, pos, tau = np.asarray(smp["t"]), np.asarray(smp["position"]), np.asarray(smp["torque"])
        par = rep["parameters"]
        ax = axes[0, c]
        ax.plot(pos[:, 0] * 1e3, pos[:, 2] * 1e3, "k-")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"v = {par['vmax']} m/s, a = {par['amax']} m/s^2: cycle {rep['cycle_time']:.3f} s"
                     + (f" (measured {rep['paper']['measured_cycle_time']} s)" if rep.get("paper") else ""))
        ax.grid(alpha=0.3)
        ax = axes[1, c]
        for i in range(tau.shape[1]):
            ax.plot(t, tau[:, i], label=f"actuator {i + 1}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("torque (N m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
