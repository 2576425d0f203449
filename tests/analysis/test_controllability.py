"""Tests of the Lie-bracket tools and the 3-nSPU controllability (thesis seed 000, sec. 5.2.4 and 5.3)."""

import numpy as np
import pytest

from parakin.analysis.controllability import (
    bracket_matrix,
    controllability_report,
    controllability_sweep,
    depth2_brackets,
    distribution_rank,
    four_step_maneuver,
    lie_bracket,
    nspu_local_fields,
)
from parakin.geometry import rot_z
from parakin.robots.nspu import example_design

ROBOT = example_design()
P0, R0 = np.array([0.0, 0.0, 25.0]), rot_z(-np.pi / 6)


def test_bracket_of_unicycle_complex_and_central():
    """[f, g] = Dg f - Df g (5.34) for f = (cos th, sin th, 0), g = (0, 0, 1): (sin th, -cos th, 0)."""
    f = lambda x: np.stack([np.cos(x[..., 2]), np.sin(x[..., 2]), 0 * x[..., 2]], -1)
    g = lambda x: np.stack([0 * x[..., 2], 0 * x[..., 2], 1 + 0 * x[..., 2]], -1)
    x = np.array([[0.3, -1.0, 0.7], [1.0, 2.0, -2.0]])
    expected = np.stack([np.sin(x[:, 2]), -np.cos(x[:, 2]), 0 * x[:, 2]], -1)
    np.testing.assert_allclose(lie_bracket(f, g, x), expected, atol=1e-14)
    np.testing.assert_allclose(lie_bracket(f, g, x, method="central"), expected, atol=1e-8)


def test_depth2_needed_for_chained_form():
    """Chained form g1 = (1, 0, x2, x3), g2 = (0, 1, 0, 0) on R^4: rank 3 at depth 1, 4 at depth 2."""
    def fields(x):
        one, zero = np.ones_like(x[..., 0]), np.zeros_like(x[..., 0])
        g1 = np.stack([one, zero, x[..., 1], x[..., 2]], -1)
        g2 = np.stack([zero, one, zero, zero], -1)
        return np.stack([g1, g2], -1)

    x = np.array([0.2, -0.4, 0.1, 0.5])
    L = bracket_matrix(fields, x)
    assert distribution_rank(L) == 3
    d2 = depth2_brackets(fields, x)
    assert distribution_rank(np.concatenate([L, d2], -1)) == 4


def test_four_step_maneuver_matches_brackets():
    """(5.33): x(4 eps) = x0 + eps^2 [v_i, v_j] + O(eps^3) for the 3-nSPU fields in (p, eta)."""
    fields = nspu_local_fields(ROBOT, R0)
    x0 = np.r_[P0, 0.0, 0.0, 0.0]
    L = bracket_matrix(fields, x0)
    np.testing.assert_allclose(L, bracket_matrix(fields, x0, method="central"), atol=1e-8)
    for col, (i, j) in zip((3, 4, 5), ((0, 1), (1, 2), (2, 0))):
        errs = []
        for eps in (4e-3, 2e-3):
            x = four_step_maneuver(fields, x0, i, j, eps, steps=20)
            errs.append(np.linalg.norm((x - x0) / eps**2 - L[:, col]))
        assert errs[1] < 0.6 * errs[0]  # first-order convergence
        assert errs[1] < 0.02 * np.linalg.norm(L[:, col])


def test_det_L_is_det_L_smooth_over_det_M_to_the_ninth():
    """v_i = v~_i / det M implies det L = det L~ / det M^9 (sec. 5.2.4 with the adjugate)."""
    x0 = np.r_[P0, 0.0, 0.0, 0.0]
    det_L = np.linalg.det(bracket_matrix(nspu_local_fields(ROBOT, R0), x0))
    rep = controllability_report(ROBOT, P0, R0)
    assert det_L == pytest.approx(rep["det_L"], rel=1e-6)
    assert rep["det_L_smooth"] == pytest.approx(det_L * rep["det_M"] ** 9, rel=1e-6)


def test_report_at_planning_start():
    """The start pose of the thesis example (sec. 6.3) is non-singular and locally controllable."""
    rep = controllability_report(ROBOT, P0, R0)
    assert set(rep) >= {"det_L", "det_L_smooth", "rank", "rank_depth2", "locally_controllable"}
    assert rep["rank"] == 6 and rep["rank_depth2"] == 6 and rep["locally_controllable"]
    assert not rep["type_II_singular"]
    with pytest.raises(ValueError):
        controllability_report(ROBOT, np.zeros((2, 3)), R0)


def test_sweep_fig_5_5_small_grid():
    """Fig. 5.5 analog on a coarse 9^3 grid (XZX (0, 1, 0) = Rz(1)): a connected good region exists,
    inside both measures are non-zero with constant sign."""
    sw = controllability_sweep(ROBOT, rot_z(1.0), np.linspace(-50, 50, 9))
    assert 0 < sw["region_fraction"] <= sw["fraction_both"] <= sw["fraction_nonsingular"] <= 1
    reg = sw["region"]
    sm, sl = sw["region_signs"]
    assert np.all(np.sign(sw["det_M"][reg]) == sm) and np.all(np.sign(sw["det_L_smooth"][reg]) == sl)
    # the singular surface det M = 0 does cut the box (both signs occur)
    assert np.any(sw["det_M"] > 0) and np.any(sw["det_M"] < 0)


def test_exactly_singular_rows_give_nan_not_a_failed_batch():
    """A grid pose where M is exactly singular must not abort a whole sweep (its fields are NaN)."""
    from parakin.analysis.controllability import _solve_or_nan

    rng = np.random.default_rng(3)
    M = rng.normal(size=(4, 6, 6)) + 1e-20j * rng.normal(size=(4, 6, 6))
    M[2] = 0.0
    M[2, 0, 0] = 1.0  # rank 1
    rhs = rng.normal(size=(4, 6, 3)).astype(complex)
    out = _solve_or_nan(M, rhs)
    assert np.all(np.isnan(out[2]))
    for k in (0, 1, 3):
        assert np.allclose(M[k] @ out[k], rhs[k], atol=1e-12)
