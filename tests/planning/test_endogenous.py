"""Tests of the endogenous configuration space planner (thesis seed 000, ch. 6) and its open-loop replay."""

import numpy as np
import pytest

from parakin.geometry import quat_multiply, quat_to_matrix, rot_z, so3_log
from parakin.planning.endogenous import (
    FourierControls,
    _end_error,
    _end_variation,
    _guarded_rate,
    _initial_state,
    _measure_variation,
    _nspu_measure,
    _rk4,
    _state_variation,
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


def body_xy_fields(q):
    """q_dot = 1/2 q (0, u1, u2, 0): body x and y rotations (a 2-input SO(3) system, not complex-safe)."""
    q = np.asarray(q, dtype=float)
    ex = np.broadcast_to([0.0, 1.0, 0.0, 0.0], q.shape)
    ey = np.broadcast_to([0.0, 0.0, 1.0, 0.0], q.shape)
    return np.stack([0.5 * quat_multiply(q, ex), 0.5 * quat_multiply(q, ey)], -1)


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


def _complex_step_variation(system, ctrl, lam, y0, steps):
    """dy_k/dLambda (steps + 1, n, nc) by a complex step through the whole RK4 integration."""
    _, Y = simulate(system, ctrl, lam + 1j * 1e-30 * np.eye(lam.size), y0, steps)
    return np.moveaxis(np.imag(Y) / 1e-30, 0, -1)


def test_discrete_variational_equation_equals_complex_step_through_integration():
    """The planner's Jacobian: the RK4-discretised variational equation (6.11)-(6.12) (one-step
    fundamental matrices Phi_k from A, B at the stored stage states) is the exact derivative of
    the discretised map, i.e. equal at every sample to a complex step through the integration;
    with A by central differences it agrees to ~1e-8."""
    system = system_from_rotation_fields(ROBOT.feedback_vector_fields, 3)
    ctrl = FourierControls(3, 2, 1.0)
    y0 = _initial_state(system, EX["start"])
    lam = EX["initial"] + 0.1 * np.random.default_rng(2).normal(size=15)
    t, Y, stages = _rk4(system, ctrl, lam[None], y0, 30, keep_stages=True)
    nominal = Y[0]
    st = type(stages)(stages.y[0], stages.v[0], stages.norms[0])
    ref = _complex_step_variation(system, ctrl, lam, y0, 30)
    dY = _state_variation(system, ctrl, t, nominal, st, "complex")
    scale = np.abs(ref).max(axis=(0, 1))
    np.testing.assert_allclose(dY / scale, ref / scale, rtol=0, atol=1e-12)
    dYc = _state_variation(system, ctrl, t, nominal, st, "central")
    np.testing.assert_allclose(dYc / scale, ref / scale, rtol=0, atol=1e-7)
    # The measure's derivative along the path by the chain rule equals a complex step through it.
    measure = _nspu_measure(ROBOT)
    _, Yc = simulate(system, ctrl, lam + 1j * 1e-30 * np.eye(15), y0, 30)
    dm_ref = np.imag(measure(Yc)) / 1e-30
    dm = _measure_variation(measure, nominal, dY, "complex")
    np.testing.assert_allclose(dm, dm_ref, rtol=1e-9, atol=1e-12 * np.abs(dm_ref).max())
    dm_c = _measure_variation(measure, nominal, dY, "central")
    np.testing.assert_allclose(dm_c, dm_ref, rtol=0, atol=1e-6 * np.abs(dm_ref).max())


def test_variation_of_so3_quaternion_system_matches_central_differences():
    """Same on SO(3) (quaternion state, fields that are not complex-safe): against central
    differences of the simulated end point."""
    system = system_from_quaternion_fields(body_xy_fields, 2)
    ctrl = FourierControls(2, 1, 1.0)
    lam = np.array([0.2, 1.0, -0.3, 0.1, 0.4, 1.0])
    y0 = _initial_state(system, rot_z(0.3))
    t, Y, stages = _rk4(system, ctrl, lam[None], y0, 40, keep_stages=True)
    st = type(stages)(stages.y[0], stages.v[0], stages.norms[0])
    dY = _state_variation(system, ctrl, t, Y[0], st, "central")
    h = 1e-6
    for k in range(lam.size):
        e = h * np.eye(lam.size)[k]
        ref = (simulate(system, ctrl, lam + e, y0, 40)[1][-1] - simulate(system, ctrl, lam - e, y0, 40)[1][-1]) / (2 * h)
        np.testing.assert_allclose(dY[-1, :, k], ref, atol=1e-7)


def test_guarded_rate_isolates_a_singular_row():
    """A batch row whose fields hit an exactly singular matrix gets a NaN rate; the others are exact."""
    def fields(p, q):
        S = np.broadcast_to(np.eye(3), p.shape[:-1] + (3, 3)).copy()
        S[..., 0, 0] = p[..., 0]  # singular where p_x = 0
        return np.concatenate([np.linalg.solve(S, np.broadcast_to(np.eye(3), S.shape)),
                               np.zeros(p.shape[:-1] + (3, 3))], -2)

    from parakin.planning.endogenous import DriftlessSystem

    system = DriftlessSystem("SE3", 3, fields)
    y = np.array([[1.0, 0, 0, 1, 0, 0, 0], [0.0, 0, 0, 1, 0, 0, 0], [2.0, 1, 0, 1, 0, 0, 0]])
    v = np.ones((3, 3))
    out = _guarded_rate(system)(y, v)
    assert np.all(np.isnan(out[1])) and np.all(np.isfinite(out[[0, 2]]))
    np.testing.assert_array_equal(out[2], system.state_rate(y[2], v[2]))
    with pytest.raises(np.linalg.LinAlgError):
        _guarded_rate(system)(y[1], v[1])
    # A plan whose very first path is singular is reported as diverged, not raised.
    res = plan_endogenous(system, (np.zeros(3), np.eye(3)), (np.ones(3), np.eye(3)), steps=5)
    assert res.status == "diverged" and not res.converged and res.states.shape == (6, 7)


def _reference_damped_newton(system, ctrl, lam, y0, goal, steps, max_iter):
    """The damped Newton form of (6.17) one trial at a time, Jacobian by a complex step through the
    integration (the planner's former implementation), as an independent reference."""
    def point(lam):
        with np.errstate(all="ignore"):
            _, Y = simulate(system, ctrl, lam + 1j * 1e-30 * np.eye(lam.size), y0, steps)
        nominal = np.real(Y[0])
        if not np.all(np.isfinite(Y)):
            return None
        e = _end_error(system, nominal[-1], goal[0], goal[1])
        J = _end_variation(system, np.imag(Y[:, -1]) / 1e-30, nominal[-1, -4:]).T
        return e, J

    cur, g, it, rejected = point(lam), 1.0, 0, 0
    while it < max_iter and np.linalg.norm(cur[0]) >= 1e-3:
        it += 1
        delta = -g * np.linalg.pinv(cur[1]) @ cur[0]
        trial = point(lam + delta)
        if trial is None or np.linalg.norm(trial[0]) >= np.linalg.norm(cur[0]):
            g, rejected = g / 4.0, rejected + 1
            continue
        g = min(1.0, 2.0 * g)
        lam, cur = lam + delta, trial
    return lam, it, rejected


def test_batched_line_search_follows_the_one_by_one_scheme():
    """The planner integrates the trial steps gamma, gamma/4, gamma/16 as one batch; its iterates,
    iteration count (rejected trials included) and coefficients are those of trying them in turn."""
    system = system_from_rotation_fields(ROBOT.feedback_vector_fields, 3)
    y0 = _initial_state(system, EX["start"])
    ctrl = FourierControls(3, 2, 1.0)
    for max_iter in (4, 9):
        ref, it, rejected = _reference_damped_newton(system, ctrl, EX["initial"], y0, EX["goal"], 25, max_iter)
        res = plan_endogenous(system, EX["start"], EX["goal"], gamma=1.0, adaptive=True, initial=EX["initial"],
                              steps=25, max_iter=max_iter)
        assert res.iterations == it
        np.testing.assert_allclose(res.coefficients, ref, rtol=1e-9, atol=1e-11)
    assert rejected >= 1  # the batch of trials was exercised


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
    system = system_from_quaternion_fields(body_xy_fields, 2)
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
