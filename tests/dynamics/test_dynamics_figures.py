"""Figures of the Par4 dynamics: the seed 001 Fig. 7 analog and the cycle torques (PNG, atomic)."""

import numpy as np
import pytest

from parakin.planning.pick_and_place import cycle_report
from parakin.robots.par4 import i4, par4
from parakin.viz.dynamics_figures import fig7_comparison, plot_cycle_torques, plot_model_comparison


def test_fig7_comparison(tmp_path):
    """Fig. 7 analog: eq. (35) vs the full multibody torques along the fast Adept cycle with rotation;
    the difference is the neglected rod inertia (visible, below 15% of the peak)."""
    out = fig7_comparison(tmp_path / "fig7.png", n_samples=61, dpi=40)
    assert (tmp_path / "fig7.png").stat().st_size > 5_000
    assert out["peak_torque"] > 10 and 1e-3 * out["peak_torque"] < out["max_difference"] < 0.15 * out["peak_torque"]
    assert not list(tmp_path.glob(".fig7.*"))  # no temporary file left behind


def test_cycle_torque_figure_and_bad_shapes(tmp_path):
    reps = [cycle_report(par4(), 2.5, 100.0, n_samples=61), cycle_report(i4(), 2.5, 100.0, n_samples=61)]
    path = plot_cycle_torques(reps, tmp_path / "cycle.png", dpi=40)
    assert path.stat().st_size > 5_000
    with pytest.raises(ValueError, match="reports"):
        plot_cycle_torques([], tmp_path / "x.png")
    with pytest.raises(ValueError, match="torques"):
        plot_model_comparison(np.arange(3.0), np.zeros((3, 4)), np.zeros((2, 4)), tmp_path / "y.png")
