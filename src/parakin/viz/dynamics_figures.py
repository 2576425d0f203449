"""Figures of the Par4 dynamics (seed 001 Fig. 7) and of the pick-and-place torques (sec. V).

PNG files through the Agg backend, written atomically (:func:`parakin.fileio.atomic_path`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

from parakin.fileio import atomic_path  # noqa: E402

__all__ = ["fig7_comparison", "plot_cycle_torques", "plot_model_comparison"]


def _save(fig, path: Path, dpi: int) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    plt.close(fig)
    return path


def plot_model_comparison(t: NDArray, simplified: NDArray, multibody: NDArray, path: str | Path,
                          title: str = "Par4 actuator torques: simplified model vs multibody",
                          reference_label: str = "full multibody (virtual power)", dpi: int = 110) -> Path:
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
        ax.plot(t, multibody[:, i], color="tab:blue", lw=2.0, label=reference_label)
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
    return _save(fig, path, dpi)


def plot_cycle_torques(reports: list[dict[str, Any]], path: str | Path, dpi: int = 110) -> Path:
    """Actuator torques along Adept cycles (one column per :func:`cycle_report` result) and the path.

    Top row: the plate-centre path (x, z); bottom row: the four torques.
    """
    if not reports:
        raise ValueError("reports must hold at least one cycle_report result")
    path = Path(path)
    fig, axes = plt.subplots(2, len(reports), figsize=(6 * len(reports), 7), squeeze=False)
    for c, rep in enumerate(reports):
        smp = rep["samples"]
        t, pos, tau = np.asarray(smp["t"]), np.asarray(smp["position"]), smp.get("torque")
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
        if smp.get("torque") is None:
            q = np.asarray(smp["joints"])
            for i in range(q.shape[1]):
                ax.plot(t, q[:, i], ls="-" if i % 2 == 0 else "--", label=f"joint {i + 1}")
            ax.set_xlabel("t (s)")
            ax.set_ylabel("joint (SI)")
            ax.set_title("no dynamic model: joint motion")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
            continue
        tau = np.asarray(tau)
        for i in range(tau.shape[1]):  # dashed every other curve: symmetric chains overlap
            ax.plot(t, tau[:, i], ls="-" if i % 2 == 0 else "--", label=f"actuator {i + 1}")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("torque (N m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path, dpi)


def fig7_comparison(path: str | Path, vmax: float = 3.8, amax: float = 130.0, n_samples: int = 161,
                    dpi: int = 110) -> dict[str, Any]:
    """The Fig. 7 check of seed 001 sec. IV-C on our Par4: eq. (35) against the full multibody model.

    The motion is the Adept cycle at ``(vmax, amax)`` with the tool turning
    ``+-pi/2`` once per cycle (so that the rotation terms act); the reference
    is :func:`parakin.dynamics.virtual_work_reference.virtual_work_inverse_dynamics`
    with uniform rods.  Returns the figure path and the peak torque and
    largest difference (N m).
    """
    from parakin.dynamics import Par4DynamicParameters, inverse_dynamics
    from parakin.dynamics.virtual_work_reference import virtual_work_inverse_dynamics
    from parakin.planning.pick_and_place import adept_path, cycle_profile
    from parakin.robots.par4 import par4

    robot, params = par4(), Par4DynamicParameters()
    home = robot.home_pose
    prof = cycle_profile(vmax, amax, path=adept_path(origin=np.array([home[0] - 0.1525, home[1], home[2]])),
                         n_samples=n_samples)
    w, amp = 2 * np.pi / prof.cycle_time, np.pi / 2
    th = np.stack([amp * np.sin(w * prof.t), amp * w * np.cos(w * prof.t), -amp * w**2 * np.sin(w * prof.t)], -1)
    pose, vel, acc = (np.c_[prof.position, th[:, 0]], np.c_[prof.velocity, th[:, 1]],
                      np.c_[prof.acceleration, th[:, 2]])
    simplified = inverse_dynamics(robot, params, pose, vel, acc).total
    full = virtual_work_inverse_dynamics(robot, params, pose, vel, acc).torque
    out = plot_model_comparison(prof.t, simplified, full, path,
                                title=f"Par4, Adept cycle at {vmax} m/s, {amax} m/s^2, tool +-90 deg: "
                                      "eq. (35) vs full multibody", dpi=dpi)
    return {"path": str(out), "peak_torque": float(np.max(np.abs(full))),
            "max_difference": float(np.max(np.abs(simplified - full)))}
