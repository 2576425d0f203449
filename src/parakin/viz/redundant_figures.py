"""Figures like seed 003 Figs. 8 and 10: singularity measures along a path.

Top panel: 1/kappa(J) of the eliminated Jacobian, the inverse condition
number of the unreduced system, and the smallest non-trivial singular value
of the rigidity matrix (log scale).  Bottom panel: the rigidity rank.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import ArrayLike  # noqa: E402

__all__ = ["plot_singularity_path"]

_FLOOR = 1e-17  # log axes cannot show exact zeros


def plot_singularity_path(
    steps: Sequence[Mapping[str, Mapping[str, Any]]],
    path: str | Path,
    *,
    x: ArrayLike | None = None,
    xlabel: str = "step",
    title: str | None = None,
) -> Path:
    """Write a PNG of the measures of :func:`parakin.robots.redundant.singularity_report` along a path.

    Parameters
    ----------
    steps : sequence of report dicts
        One ``singularity_report`` per configuration (the ``"steps"`` list of
        ``parakin singularity --path``).
    path : str or Path
        Output PNG file.
    x : array_like, optional
        Abscissa of each step (e.g. the x of b1 for Fig. 10); default the index.
    """
    if len(steps) == 0:
        raise ValueError("steps: expected at least one report")
    xs = np.arange(len(steps)) if x is None else np.asarray(x, dtype=float).ravel()
    if xs.size != len(steps):
        raise ValueError(f"x: expected {len(steps)} values, got {xs.size}")
    jac = np.array([s["jacobian"]["inverse_condition"] for s in steps], dtype=float)
    unr = np.array([s["unreduced"]["inverse_condition"] for s in steps], dtype=float)
    rig = np.array([s["rigidity"]["min_singular_value"] for s in steps], dtype=float)
    rank = np.array([s["rigidity"]["rank"] for s in steps], dtype=int)
    fig, (ax0, ax1) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), height_ratios=[3, 1])
    ax0.semilogy(xs, np.maximum(jac, _FLOOR), label=r"$1/\kappa(\mathbf{J})$ (eliminated Jacobian)")
    ax0.semilogy(xs, np.maximum(unr, _FLOOR), label=r"$1/\kappa$ of the unreduced system")
    ax0.semilogy(xs, np.maximum(rig, _FLOOR), label=r"smallest non-trivial $\sigma$ of the rigidity matrix")
    ax0.set_ylabel("measure")
    ax0.legend(fontsize=8, loc="lower left")
    ax0.grid(True, which="both", alpha=0.3)
    ax1.step(xs, rank, where="mid", color="k")
    ax1.set_ylabel("rigidity rank")
    ax1.set_xlabel(xlabel)
    ax1.yaxis.get_major_locator().set_params(integer=True)
    ax1.grid(True, alpha=0.3)
    if title:
        ax0.set_title(title)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
