"""Tests of the nS-2UPS orientation workspace (thesis sec. 7.6, seed 000_da51c03f9b928e57.txt)."""

import numpy as np
import pytest

from parakin.analysis.orientation_workspace import boundary_mask, orientation_workspace
from parakin.robots.ns2ups import workspace_example_design
from parakin.viz.orienting_figures import plot_plans_png, plot_workspace_html, plot_workspace_png


@pytest.fixture(scope="module")
def ws_z():
    return orientation_workspace(workspace_example_design(), n=25, m=24)


def test_masks_are_consistent(ws_z):
    ws = ws_z
    m = ws.masks
    assert np.array_equal(m["strokes"], m["stroke_leg1"] & m["stroke_leg2"])
    assert np.array_equal(m["cones"], m["cone_U1"] & m["cone_U2"] & m["cone_S1"] & m["cone_S2"])
    assert np.array_equal(m["feasible"], m["well_conditioned"] & m["strokes"] & m["cones"])
    assert not np.any(m["feasible"] & ~ws.inside_disk)
    assert 0 < ws.summary["fractions"]["feasible"] < 1
    # independent recomputation at a few points
    robot = workspace_example_design()
    idx = np.argwhere(ws.inside_disk)[::997]
    for i, j, k in idx:
        q = robot.orientation_from_midpoint(ws.ex[i, j, k], ws.ey[i, j, k], ws.gamma[i, j, k])
        assert m["well_conditioned"][i, j, k] == (robot.condition_number(q) <= 10)
        assert m["strokes"][i, j, k] == bool(robot.within_strokes(q).all())


def test_rz_design_is_well_conditioned_high_up(ws_z):
    """Sec. 7.6.2 (Fig. 7.6): with r_hat = z the orientations with e_z > sqrt(1 - 0.8^2) are well-conditioned.

    Checked at grid points with e_x^2 + e_y^2 < 0.75^2 (a margin for the grid; the thesis reads the bound off
    a figure)."""
    ws = ws_z
    sel = ws.inside_disk & (ws.ex**2 + ws.ey**2 < 0.75**2)
    assert np.all(ws.condition[sel] <= 10)


def test_singular_locus_moves_with_r_hat():
    """Sec. 7.6.2: r_hat = (1,1,1)/sqrt3 (Fig. 7.5) has more of its workspace ill-conditioned than r_hat = z
    (Fig. 7.6), and the small tilt (0.1, 0.1, sqrt(0.6)) (Fig. 7.7) changes little."""
    f = {}
    for key, r in (("skew", [1, 1, 1]), ("z", [0, 0, 1]), ("tilt", [0.1, 0.1, np.sqrt(0.6)])):
        f[key] = orientation_workspace(workspace_example_design(r), n=21, m=20).summary["fractions"]["well_conditioned"]
    assert f["skew"] < f["z"]
    assert abs(f["tilt"] - f["z"]) < abs(f["skew"] - f["z"])


def test_stroke_limits_fig_7_9(ws_z):
    """Sec. 7.6.3: strokes [0.5, 1] for both legs; leg lengths span [1 - k, 1 + k] = [0.5, 1.5] over SO(3)."""
    s = ws_z.summary
    assert np.all(np.array(s["min_leg_lengths"]) >= 0.5 - 1e-12)
    assert np.all(np.array(s["max_leg_lengths"]) <= 1.5 + 1e-12)
    legs = ws_z.leg_lengths
    assert np.array_equal(ws_z.masks["stroke_leg1"], ws_z.inside_disk & (legs[..., 0] >= 0.5) & (legs[..., 0] <= 1))


def test_boundary_mask():
    m = np.zeros((5, 5, 4), bool)
    m[1:4, 1:4, :] = True
    b = boundary_mask(m)
    assert b[2, 2].sum() == 0 and b[1, 1].all() and b[0, 2].all()


def test_figures_are_written(ws_z, tmp_path):
    assert plot_workspace_png(ws_z, tmp_path / "ws.png").stat().st_size > 1000
    assert plot_workspace_png(ws_z, tmp_path / "ws2.png", layers=("strokes", "cones")).exists()
    assert plot_workspace_html(ws_z, tmp_path / "ws.html").stat().st_size > 1000
    with pytest.raises(ValueError, match="n and m"):
        orientation_workspace(workspace_example_design(), n=2)
