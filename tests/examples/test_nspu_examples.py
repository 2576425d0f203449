"""The 3-nSPU seed examples (thesis seed 000_da51c03f9b928e57.txt, sec. 5.3 and sec. 6.3).

Each entry of :mod:`parakin.examples.nspu` is evaluated as the registry, ``parakin examples`` and
the report evaluate it; the tests below also check, element by element, how the printed table
was read (truncated unit vectors, the two slips of the table), that a perturbed geometry would
not agree, and the Fig. 5.5 region and the sec. 6.3 plan by independent computations.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

import parakin.examples.nspu as ex_nspu
from parakin.analysis.controllability import controllability_report
from parakin.examples import agrees
from parakin.geometry import rot_z
from parakin.planning.endogenous import FourierControls, nspu_plan, thesis_example
from parakin.robots import load_robot
from parakin.robots.nspu import NSPURobot

ROBOT = load_robot("3nspu")
BY_ID = {e.id: e for e in ex_nspu.EXAMPLES}


def perturbed(base_radius: float = 39.7, platform_radius: float = 11.76, tilt_deg: float = 45.0) -> NSPURobot:
    """The sec. 5.3 design with other triangle radii or another tilt of r_i = w4_i^e."""
    phi = np.deg2rad([-60.0, 60.0, 180.0])
    radial = np.stack([np.cos(phi), np.sin(phi), np.zeros(3)], -1)
    t = np.deg2rad(tilt_deg)
    axes = np.cos(t) * radial + np.sin(t) * np.array([0.0, 0.0, 1.0])
    return NSPURobot(base_radius * radial, axes, platform_radius * radial, axes)


def test_every_entry_agrees_or_is_a_stated_discrepancy():
    """Seed 000 sec. 5.3 / 6.3: each entry agrees, or is flagged with a note and really disagrees
    (a stale flag would hide a fix)."""
    assert len(BY_ID) == len(ex_nspu.EXAMPLES) == 8
    for entry in ex_nspu.EXAMPLES:
        row = entry.evaluate()
        assert row["seed"] == "000_da51c03f9b928e57.txt" and row["robot"] == "3nspu"
        if entry.known_discrepancy:
            assert not row["agrees"] and entry.note, row
        else:
            assert row["agrees"], row


def test_catalog_is_the_texts_geometry_and_perturbed_designs_disagree():
    """Sec. 5.3: circumradii 39.7 and 11.76; a design 0.1 aul larger, or tilted one degree, fails the
    entries that agree (so they are not vacuous)."""
    assert BY_ID["thesis-5.3-circumradii"].evaluate()["agrees"]
    np.testing.assert_allclose(np.linalg.norm(ROBOT.base_points, axis=-1), 39.7, rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(ROBOT.platform_points, axis=-1), 11.76, rtol=1e-14)
    for key in ("a", "r", "b", "w4"):
        np.testing.assert_allclose(ex_nspu.table_rows(ROBOT)[key], ex_nspu.table_rows(perturbed())[key],
                                   atol=1e-12)
    radii = BY_ID["thesis-5.3-circumradii"]
    assert not agrees(radii.published, ex_nspu.circumradii(perturbed(base_radius=39.8)), radii.tolerance)
    assert not agrees(radii.published, ex_nspu.circumradii(perturbed(platform_radius=11.77)), radii.tolerance)
    for key in ("r", "w4"):
        entry = BY_ID[f"thesis-5.3-table-{key}"]
        assert not agrees(entry.published, ex_nspu.table_rows(perturbed(tilt_deg=46.0))[key], entry.tolerance)


def test_printed_unit_vectors_are_truncated_not_rounded():
    """Sec. 5.3 table, rows r_i and w4_i^e: every printed component is the exact one truncated to
    three decimals; rounding would print 0.354 for sqrt(2)/4 = 0.35355, so the tolerance of these
    entries is one unit of the last digit. The printed vectors are not unit (norms 0.9995 to 0.9998)."""
    for key in ("r", "w4"):
        exact = ex_nspu.table_rows(ROBOT)[key]
        printed = np.asarray(ex_nspu.TABLE[key])
        truncated = np.trunc(np.round(exact * 1e3, 9)) / 1e3
        np.testing.assert_array_equal(truncated, printed)
        assert not np.array_equal(np.round(exact, 3), printed)
        norms = np.linalg.norm(printed, axis=-1)
        assert np.all((norms > 0.9994) & (norms < 0.9999))
        np.testing.assert_allclose(np.linalg.norm(exact, axis=-1), 1.0, rtol=1e-15)


def test_table_a_one_slip():
    """Sec. 5.3 table, row a_i: all entries agree to half a unit of the last digit except a_1's x,
    printed 19.84 where its mirror image a_2 has 19.85 = 39.7 cos 60 deg: one unit off."""
    computed = ex_nspu.table_rows(ROBOT)["a"]
    printed = np.asarray(ex_nspu.TABLE["a"])
    diff = np.abs(computed - printed)
    mask = np.ones_like(diff, dtype=bool)
    mask[0, 0] = False
    assert np.all(diff[mask] <= 5e-3)
    assert diff[0, 0] == pytest.approx(0.01, abs=1e-12)
    assert computed[0, 0] == pytest.approx(computed[1, 0], abs=1e-14) == pytest.approx(39.7 / 2, abs=1e-14)


def test_table_b_is_not_the_texts_triangle():
    """Sec. 5.3 table, row b_i^e: the printed b_1, b_2 are 11.766 and 11.767 from P, not 11.76 (b_3 is),
    and are not mirror images (x: 5.883 vs 5.884): no rounding of the text's triangle of circumradius
    11.76 (x = 5.880, y = -+10.1845) gives them. b_3 and every z agree."""
    printed = np.asarray(ex_nspu.TABLE["b"])
    computed = ex_nspu.table_rows(ROBOT)["b"]
    r = np.linalg.norm(printed, axis=-1)
    assert r[0] == pytest.approx(11.766, abs=5e-4) and r[1] == pytest.approx(11.767, abs=5e-4)
    assert r[2] == 11.76 and printed[0, 0] != printed[1, 0]
    assert np.all(np.abs(computed[2] - printed[2]) <= 5e-3) and np.all(computed[:, 2] == printed[:, 2])
    assert np.all(np.abs(computed[:2, 0] - printed[:2, 0]) >= 2.5e-3)  # 3-4 units of the third decimal
    assert np.all(np.abs(computed[:2, 1] - printed[:2, 1]) > 5e-3)  # more than half a unit of 10.19


def test_fig55_region_is_connected_good_and_controllable():
    """Sec. 5.3 / Fig. 5.5 (XZX (0, 1, 0) = Rz(1), p in [-50, 50]^3): the region of the entry is one
    connected set where both normalised measures are non-zero with one sign each, covers more than
    10% of the box, and poses in it are locally controllable by the one-pose report (rank test)."""
    assert BY_ID["thesis-5.3-fig5.5-wide-region"].evaluate()["agrees"]
    sweep = ex_nspu.fig55_sweep(ROBOT)
    region = sweep["region"]
    assert region.shape == (15, 15, 15)
    assert ndimage.label(region)[1] == 1
    assert sweep["region_fraction"] == pytest.approx(region.mean()) and sweep["region_fraction"] >= 0.1
    sm, sl = sweep["region_signs"]
    assert np.all(np.sign(sweep["det_M"][region]) == sm) and np.all(np.sign(sweep["det_L_smooth"][region]) == sl)
    assert np.all(np.abs(sweep["normalised_M"][region]) > sweep["singular_tol"])
    assert np.all(np.abs(sweep["normalised_L"][region]) > sweep["controllable_tol"])
    axis = sweep["axis"]
    picks = np.argwhere(region)[np.random.default_rng(0).choice(int(region.sum()), 5, replace=False)]
    for ix, iy, iz in picks:
        rep = controllability_report(ROBOT, np.array([axis[ix], axis[iy], axis[iz]]), rot_z(1.0))
        assert rep["locally_controllable"] and rep["rank"] == 6
        assert np.sign(rep["det_L_smooth"]) == sl and np.sign(rep["det_M"]) == sm
    # The region is not the whole box: some grid poses have the other sign of det M or det L~.
    assert sweep["fraction_both"] > sweep["region_fraction"]
    # The numbers the entry's note quotes (26% of the box; 82-84% non-singular and controllable).
    assert 0.24 <= sweep["region_fraction"] <= 0.28 and 0.80 <= sweep["fraction_both"] <= 0.86


def test_wide_region_threshold_can_fail():
    """The 'wide' test is not vacuous: with a share threshold above the region's, it is false."""
    sweep = ex_nspu.fig55_sweep(ROBOT)
    assert sweep["region_fraction"] < 0.5
    assert not (sweep["region"].any() and sweep["region_fraction"] >= 0.5)


def test_coefficient_count():
    """Sec. 6.3, eq. (6.15): Lambda has 6h + 3 entries (three controls, h harmonics)."""
    assert BY_ID["thesis-6.3-coefficients"].evaluate()["agrees"]
    for h in range(5):
        assert FourierControls(3, h, 1.0).n_coefficients == 6 * h + 3


def test_plan_reaches_goal_in_an_independent_integration():
    """Sec. 6.3: the plan's coefficients, integrated in (p, R) (no quaternions) with DOP853 on the
    feedback system (6.7) (p_dot = S^-1 J v, R_dot = -[v]x R), end within E < 1e-3 of the goal; the
    planner's own error is below 1e-3; stopping after two iterations would not agree."""
    entry = BY_ID["thesis-6.3-plan-error"]
    assert entry.evaluate()["agrees"]
    res = ex_nspu.thesis_plan()
    assert res.converged and res.error < 1e-3
    assert len(res.crossings) == 2 and res.iterations == 13  # as the entry's note says
    ex = thesis_example()
    (p0, R0), (pd, Rd) = ex["start"], ex["goal"]
    ctrl = res.controls

    def rhs(t, y):
        p, R = y[:3], y[3:].reshape(3, 3)
        v = ctrl.controls(res.coefficients, np.array([t]))[0]
        tw = ROBOT.feedback_vector_fields(p, R) @ v
        w = tw[3:]
        W = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return np.r_[tw[:3], (W @ R).ravel()]

    sol = solve_ivp(rhs, (0.0, ctrl.horizon), np.r_[p0, R0.ravel()], method="DOP853", rtol=1e-10, atol=1e-10)
    assert sol.status == 0
    pT, RT = sol.y[:3, -1], sol.y[3:, -1].reshape(3, 3)
    E = np.linalg.norm(np.r_[pT - pd, Rotation.from_matrix(RT @ Rd.T).as_rotvec()])
    assert E < 1e-3
    early = nspu_plan(ROBOT, ex["start"], ex["goal"], gamma=1.0, adaptive=True, initial=ex["initial"],
                      max_iter=2, steps=20, sample_steps=20, replay=False)
    assert not early.converged and not agrees(entry.published, early.error, entry.tolerance)
