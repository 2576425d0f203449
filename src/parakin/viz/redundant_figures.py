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

from parakin.fileio import atomic_path  # noqa: E402

__all__ = ["plot_singularity_path", "write_seed003_figures"]

_FLOOR = 1e-17  # log axes cannot show exact zeros


def plot_singularity_path(
    steps: Sequence[Mapping[str, Mapping[str, Any]]],
    path: str | Path,
    *,
    x: ArrayLike | None = None,
    xlabel: str = "step",
    title: str | None = None,
    threshold: float | None = None,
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
    threshold : float, optional
        Draw this level (e.g. a singularity threshold) as a dashed line.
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
    if threshold is not None:
        ax0.axhline(threshold, color="grey", ls="--", lw=0.8)
    singular = np.array([bool(s["rigidity"]["singular"]) for s in steps])
    if singular.any():
        ax0.plot(xs[singular], np.maximum(rig[singular], _FLOOR), "rx", label="rigidity matrix rank-deficient")
    ax0.set_ylabel("measure")
    ax0.legend(fontsize=8, loc="lower left")
    ax0.grid(True, which="both", alpha=0.3)
    ax1.step(xs, rank, where="mid", color="k")
    ax1.set_ylabel("rigidity rank")
    ax1.set_xlabel(xlabel)
    ax1.yaxis.get_major_locator().set_params(integer=True)
    ax1.grid(True, alpha=0.3)
    if title:
        ax0.set_title(title, fontsize=9)
    fig.tight_layout()
    out = Path(path)
    try:
        with atomic_path(out) as tmp:
            fig.savefig(tmp, dpi=120)
    finally:
        plt.close(fig)
    return out


def write_seed003_figures(directory: str | Path, *, examples: str = "ABC", n_steps_b: int = 101) -> dict[str, Path]:
    """The figures of seed 003 sec. V with the new measures: A (approach to the false positive),
    B (like Fig. 8, the 101-step trajectory) and C (like Fig. 10, against the x of b1).

    Returns the written PNG paths by example letter (``"A"``, ``"B"``, ``"C"``).
    """
    from parakin.robots import redundant as R

    out_dir = Path(directory)
    out_dir.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    bad = sorted(set(examples) - set("ABC"))
    if bad:
        raise ValueError(f"examples: expected letters from 'ABC', got {examples!r}")
    if "A" in examples:
        fractions, path = R.example_a_path(41)
        steps = [R.singularity_report("redundant-planar-ternary", p) for p in path]
        written["A"] = plot_singularity_path(
            steps, out_dir / "seed003-A-false-positive.png", x=fractions,
            xlabel="fraction of the P7 rounding left (0 = exact Fig. 6 configuration)",
            title="Seed 003 Ex. A: 1/kappa(J) -> 0, rigidity full rank (false positive)",
        )
    if "B" in examples:
        steps = [R.singularity_report("redundant-spatial", p) for p in R.example_b_path(n_steps_b)]
        written["B"] = plot_singularity_path(
            steps, out_dir / "seed003-B-false-negative.png", xlabel="trajectory step",
            title="Seed 003 Ex. B (Fig. 8): rank drops at the last step, 1/kappa(J) does not vanish",
        )
    if "C" in examples:
        xs, path = R.example_c_path()
        steps = [R.singularity_report("redundant-planar-binary", p) for p in path]
        written["C"] = plot_singularity_path(
            steps, out_dir / "seed003-C-false-negative.png", x=xs, xlabel="x of b1",
            title="Seed 003 Ex. C (Fig. 10): singular at x = 3.5, 1/kappa(J) stays ~0.5",
        )
    return written
