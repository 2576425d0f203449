"""Figures of the internal singular loci of the articulated-plate robots (seed 001 sec. III).

For a horizontal slice (fixed z and theta) the internal-singularity measure of
:func:`parakin.robots.schoenflies_singularity.internal_singularity_sweep` is
drawn over (x, y); for H4 the zero level of the signed determinant (the
singular locus) is overlaid.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from parakin.robots.schoenflies import SchoenfliesRobot  # noqa: E402
from parakin.robots.schoenflies_singularity import internal_singularity_sweep  # noqa: E402

__all__ = ["internal_singularity_slice", "plot_internal_singular_loci"]


def internal_singularity_slice(robot: SchoenfliesRobot, z: float, theta: float, n: int = 161,
                               extent: float | None = None) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """Grid (x, y) of half-width ``extent`` (default the workspace box) and the sweep over it."""
    if n < 2:
        raise ValueError(f"n must be >= 2, got {n}")
    half = extent if extent is not None else max(abs(v) for k in ("x", "y") for v in robot.workspace[k])
    x = np.linspace(-half, half, n)
    X, Y = np.meshgrid(x, x)
    poses = np.stack([X, Y, np.full_like(X, z), np.full_like(X, theta)], -1)
    return X, Y, internal_singularity_sweep(robot, poses)


def plot_internal_singular_loci(robots: list[SchoenfliesRobot], path: str | Path, thetas=(0.0, np.pi / 8),
                                n: int = 161) -> Path:
    """One row per robot, one column per theta: measure map and singular locus; saved as PNG."""
    path = Path(path)
    fig, axes = plt.subplots(len(robots), len(thetas), figsize=(4.2 * len(thetas), 3.6 * len(robots)),
                             squeeze=False)
    for row, robot in enumerate(robots):
        z = float(robot.home_pose[2]) if robot.home_pose[2] != 0 else float(np.mean(robot.workspace["z"]))
        for col, theta in enumerate(thetas):
            ax = axes[row, col]
            X, Y, sw = internal_singularity_slice(robot, z, theta, n)
            scale = 1e3
            im = ax.pcolormesh(X * scale, Y * scale, sw["internal"], shading="auto", cmap="viridis", vmin=0)
            signed = np.ma.masked_invalid(sw["internal_signed"])
            if not robot.coupled_halves and signed.count() and signed.min() < 0 < signed.max():
                ax.contour(X * scale, Y * scale, signed, levels=[0.0], colors="red", linewidths=1.5)
            ax.set_title(f"{robot.name}: z = {z * scale:.0f} mm, theta = {theta:.2f}", fontsize=9)
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            ax.set_aspect("equal")
            fig.colorbar(im, ax=ax, label="internal measure" + (" |det|" if not robot.coupled_halves else " max|D|"))
    fig.suptitle("Internal singularities (red: singular locus of H4; 0 = singular)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
