"""Tests of the endogenous configuration space planner (thesis seed 000, ch. 6) and its open-loop replay."""

import numpy as np
import pytest

from parakin.geometry import quat_multiply, quat_to_matrix, rot_z, so3_log
from parakin.planning.endogenous import (
    FourierControls,
    _end_error,
    _end_variation,
    _initial_state,
    nspu_plan,
    plan_endogenous,
    plan_to_json,
    simulate,
    system_from_quaternion_fields,
    system_from_rotation_fields,
    thesis_example,
)
from parakin.robots.nspu import example_design

ROBOT = example_design()
EX = thesis_example()


def test_fourier_basis_and_thesis_initial_guess():
    """(6.15) ordering: Lambda = (lambda_1,0..lambda_1,2h, ...); sec. 6.3 initial guess
    lambda_11 = lambda_21 = lambda_32 = 0.5, lambda_30 = 1 gives v = (0.5 s, 0.5 s, 1 + 0.5 c)."""
    ctrl = FourierControls(3, 2, 1.0)
    t = np.array([0.1, 0.37])
    v = ctrl.controls(EX["initial"], t)
    s, c = np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)
    np.testing.assert_allclose(v, np.stack([0.5 * s, 0.5 * s, 1 + 0.5 * c], -1))
    assert ctrl.n_coefficients == 15
    with pytest.raises(ValueError):
        FourierControls(3, 2, 0.0)


def test_complex_step_jacobian_matches_finite_differences():
    """J of (6.16) (end-point variation (w_T, s_T) of (6.10)) by complex step vs central differences."""
    system = system_from_rotation_fields(ROBOT.feedback_vector_fields, 3)
    ctrl = FourierControls(3, 2, 1.0)
    y0 = _initial_state(system, EX["start"])
    lam = EX["initial"]
    _, Y = simulate(system, ctrl, lam + 1j * 1e-30 * np.eye(15), y0, 40)
    J = _end_variation(system, np.imag(Y[:, -1]) / 1e-30, np.real(Y[0, -1, 3:])).T
    k, h = 10, 1e-6
    _, Yp = simulate(system, ctrl, lam + h * np.eye(15)[k], y0, 40)
    _, Ym = simulate(system, ctrl, lam - h * np.eye(15)[k], y0, 40)
    dp = (Yp[-1, :3] - Ym[-1, :3]) / (2 * h)
    dR = (quat_to_matrix(Yp[-1, 3:]) - quat_to_matrix(Ym[-1, 3:])) / (2 * h)
    s = so3_log(np.eye(3) + dR @ quat_to_matrix(np.real(Y[0, -1, 3:])).T * 1e-8) / 1e-8
    np.testing.assert_allclose(J[:3, k], dp, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(J[3:, k], s, rtol=1e-5, atol=1e-6)


def test_thesis_example_converges_but_crosses_type_II_singularity():
    """Seed 000 sec. 6.3 example (h = 2, T = 1, initial guess of the text, stop at E < 1e-3).

    The planner converges (damped Newton form of (6.17)), but the converged
    path crosses det M = 0 (type II, det S regular): the feedback (6.6) maps v
    to leg rates u through a singular Q there, and driving the physical system
    (6.3) open loop with u(t) does not reach the goal. The thesis prints no
    numbers for this example (only Figs. 6.1-6.2), so the test asserts the
    convergence and the failed replay.
    """
    res = nspu_plan(ROBOT, EX["start"], EX["goal"], gamma=1.0, adaptive=True, initial=EX["initial"])
    assert res.converged and res.error < 1e-3
    assert len(res.crossings) >= 1
    assert res.extra["det_S_min"] > 1e-2
    rep = res.extra["replay"]
    assert not rep["verified"] and rep["error"] > 0.1


@pytest.mark.slow
def test_thesis_scheme_fixed_gamma_converges():
    """The Euler scheme (6.17) with a fixed gamma = 0.1 (the text's scheme) also converges, and also crosses."""
    res = nspu_plan(ROBOT, EX["start"], EX["goal"], gamma=0.1, initial=EX["initial"], replay=False)
    assert res.converged and len(res.crossings) >= 1


def test_singularity_avoiding_plan_verifies_against_physical_system():
    """Beyond the thesis: with the null-space penalty on the normalised det M (floor = half the smaller
    |m| of start and goal) and T = 2 (a time rescaling of the h = 2, T = 1 family, i.e. another initial
    guess), the plan keeps det M away from 0 and the open-loop replay of (6.3) reaches the goal."""
    ctrl = FourierControls(3, 2, 2.0)
    lam = np.zeros(15)
    for (i, j), val in {(1, 1): 0.5, (2, 1): 0.5, (3, 2): 0.5, (3, 0): 0.5}.items():
        lam[ctrl.index(i, j)] = val
    res = nspu_plan(ROBOT, EX["start"], EX["goal"], horizon=2.0, gamma=1.0, adaptive=True, initial=lam,
                    avoid_singularities=True)
    assert res.converged and res.crossings == []
    assert np.min(np.abs(res.measure)) > 0.5 * res.extra["avoid_floor"]
    rep = res.extra["replay"]
    assert rep["verified"] and rep["error"] < 2e-3 and rep["deviation"]["position"] < 1e-4
    out = plan_to_json(res)
    assert set(out) >= {"status", "iterations", "error", "reached", "replay", "singularity_crossings",
                        "min_singularity_measure", "coefficients", "samples"}
    assert len(out["samples"]["t"]) >= 200
    for key in ("position", "quaternion", "leg_lengths", "leg_rates"):
        assert len(out["samples"][key]) == len(out["samples"]["t"])
    np.testing.assert_allclose(out["samples"]["leg_lengths"][0], ROBOT.actuator_coordinates(*EX["start"]))


def test_plans_so3_system_given_by_quaternion_fields():
    """Generic planner on SO(3) with quaternion fields q_dot = 1/2 q (0, u1, u2, 0) (body x and y
    rotations, a nS-2UPS-like 2-input system), not complex-safe: central differences are used."""
    def fields(q):
        q = np.asarray(q, dtype=float)
        ex = np.broadcast_to([0.0, 1.0, 0.0, 0.0], q.shape)
        ey = np.broadcast_to([0.0, 0.0, 1.0, 0.0], q.shape)
        return np.stack([0.5 * quat_multiply(q, ex), 0.5 * quat_multiply(q, ey)], -1)

    system = system_from_quaternion_fields(fields, 2)
    ctrl = FourierControls(2, 1, 1.0)
    lam = np.zeros(ctrl.n_coefficients)
    lam[ctrl.index(1, 1)] = 1.0
    lam[ctrl.index(2, 2)] = 1.0
    goal = rot_z(0.6)
    res = plan_endogenous(system, np.eye(3), goal, harmonics=1, gamma=1.0, adaptive=True, initial=lam,
                          tol=1e-6, steps=100)
    assert res.converged
    y0 = _initial_state(system, np.eye(3))
    _, Y = simulate(system, ctrl, res.coefficients, y0, 100)
    assert np.linalg.norm(_end_error(system, Y[-1], None, goal)) < 1e-6
    _, Y = simulate(system, ctrl, res.coefficients, y0, 400)  # RK4 discretisation error only
    assert np.linalg.norm(_end_error(system, Y[-1], None, goal)) < 1e-3
