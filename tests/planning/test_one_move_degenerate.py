"""The one-move maneuver (seed 000_da51c03f9b928e57.txt, sec. 8.5, eqs. (8.16)-(8.31)) where (8.28) is
degenerate: ``q_T`` a rotation about ``r_hat`` (``q' = q(w, z)* q_T = -1`` at the root, ``v' = 0``, the axis
``p`` of ``q(delta, p)`` undefined), targets near it (ill-conditioned roots), ``q_T = +-1``, and random targets.

Every maneuver is checked twice: by the closed form :func:`compose_one_move` and by integrating, with
scipy's ``solve_ivp``, the quaternion kinematics ``q_dot = (1/2) Omega(t) q`` driven by the constant-speed
rates (8.18) ``Omega(t) = (A cos(w t + w0), A sin(w t + w0), 0)`` (Hamilton product written out here, so
that the check shares no code with parakin's composition).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from parakin.geometry import quat_distance, quat_from_axis_angle, quat_multiply
from parakin.planning import orienting as o
from parakin.robots.ns2ups import example_design

SQRT3_PI = np.pi * np.sqrt(3.0)
HALF_TURN_I = np.array([0.0, 0.0, 1.0, 0.0])  # half-turn about y
HALF_TURN_F = np.array([0.0, 1.0, 0.0, 0.0])  # half-turn about x: q_T = q_F q_I* = -k, a half-turn about r_hat = z


def integrate_rates(omega, A, omega0):
    """End (t = 1) of ``q_dot = (1/2) (0, Omega(t)) q``, ``q(0) = 1``, for the rates (8.18); batched in one
    solve_ivp call over the leading axis of the parameter arrays (state of size 4 n)."""
    w, amp, w0 = (np.atleast_1d(np.asarray(x, dtype=float)) for x in (omega, A, omega0))
    n = w.size

    def rhs(t, y):
        q = y.reshape(n, 4)
        ox, oy = amp * np.cos(w * t + w0), amp * np.sin(w * t + w0)
        a, b, c, d = q.T
        # (0, ox, oy, 0) * (a, b, c, d), Hamilton product
        dq = np.stack([-ox * b - oy * c, ox * a + oy * d, oy * a - ox * d, ox * c - oy * b], axis=-1)
        return 0.5 * dq.ravel()

    y0 = np.tile([1.0, 0.0, 0.0, 0.0], n)
    sol = solve_ivp(rhs, (0.0, 1.0), y0, method="DOP853", rtol=1e-12, atol=1e-13)
    assert sol.success
    return sol.y[:, -1].reshape(n, 4)


def check_reaches(s, qT, closed_tol=1e-12, ode_tol=1e-9):
    """The chosen maneuver is admissible (no rate about r_hat) and reaches q_T in closed form and by ODE."""
    assert np.all(s["converged"])
    assert np.all(s["constraint_residual"] < 1e-12)
    assert np.all(np.abs(s["delta"] - np.hypot(s["omega"], s["A"])) < 1e-12)  # (8.20)
    closed = quat_distance(o.compose_one_move(s["omega"], s["delta"], s["A"], s["omega0"]), qT)
    assert np.all(closed < closed_tol) and np.all(s["target_error"] < closed_tol)
    ode = quat_distance(integrate_rates(s["omega"], s["A"], s["omega0"]), np.reshape(qT, (-1, 4)))
    assert np.all(ode < ode_tol), ode.max()


def test_ode_check_is_discriminating():
    """The independent integration is not vacuous: rates of the right size with a wrong phase miss q_T."""
    s = o.one_move_parameters(HALF_TURN_I, HALF_TURN_F)
    q_end = integrate_rates(s["omega"], s["A"], s["omega0"])
    assert quat_distance(q_end, o.relative_rotation(HALF_TURN_I, HALF_TURN_F))[0] < 1e-9
    wrong = integrate_rates(0.9 * s["omega"], s["A"], s["omega0"])
    assert quat_distance(wrong, o.relative_rotation(HALF_TURN_I, HALF_TURN_F))[0] > 0.1


def test_half_turn_about_r_hat():
    """q_T = -k (the hypothesis example q_I = (0,0,1,0), q_F = (0,1,0,0)). Sec. 8.5: (8.28) vanishes only
    where q' = q(w, z)* q_T = -1, i.e. w = +-pi: (8.22) gives delta = 2 pi and (8.23)-(8.25) hold for *every*
    axis p, since sin(delta/2) = 0. The constraint p_z = -w/delta (8.19) then fixes p_z = -+1/2, (8.29)
    A = sqrt(delta^2 - w^2) = pi sqrt(3) = 5.4414, and w0 is free. (A maneuver with v' != 0 would need
    p = +-z, which composes to q(w + delta p_z, z) = 1 != q_T.)"""
    qT = o.relative_rotation(HALF_TURN_I, HALF_TURN_F)
    assert np.allclose(qT, [0, 0, 0, -1], atol=1e-15)
    s = o.one_move_parameters(HALF_TURN_I, HALF_TURN_F)
    assert abs(abs(s["omega"]) - np.pi) < 1e-12
    assert abs(s["delta"] - 2 * np.pi) < 1e-12 and abs(s["A"] - SQRT3_PI) < 1e-12
    check_reaches(s, qT)
    # both roots w = pi (for q_T) and w = -pi (for -q_T) are found, with the same A
    cand = o.one_move_candidates(qT)
    ok = np.isfinite(cand["A"])
    assert ok.sum() == 2 and np.allclose(np.sort(cand["omega"][ok]), [-np.pi, np.pi], atol=1e-12)
    assert np.allclose(cand["A"][ok], SQRT3_PI, atol=1e-12)


def test_full_turn_family_any_phase():
    """On the degenerate family w0 is free: every phase reaches the half-turn about r_hat (ODE)."""
    w0 = np.linspace(-np.pi, np.pi, 7)
    omega = np.full_like(w0, np.pi)
    q_end = integrate_rates(omega, np.full_like(w0, SQRT3_PI), w0)
    assert np.all(quat_distance(q_end, np.array([0.0, 0, 0, -1])) < 1e-9)
    closed = o.compose_one_move(omega, np.full_like(w0, 2 * np.pi), np.full_like(w0, SQRT3_PI), w0)
    assert np.all(quat_distance(closed, np.array([0.0, 0, 0, -1])) < 1e-12)


@pytest.mark.parametrize("theta", [0.3, 1.0, 2.0, -1.0, -2.5, 1e-6])
def test_rotations_about_r_hat(theta):
    """q_T = q(theta, z): q' = -1 needs q(w, z) = -q_T, i.e. w = theta - 2 pi sign(theta) (|w| <= 2 pi),
    so the smallest maneuver has A = sqrt(4 pi^2 - (2 pi - |theta|)^2) (8.29); small theta needs
    A ~ sqrt(4 pi |theta|) (the vertical rotation is the holonomy of the horizontal rates)."""
    qT = quat_from_axis_angle([0.0, 0.0, 1.0], theta)
    s = o.one_move_parameters(np.array([1.0, 0, 0, 0]), qT)
    assert abs(s["A"] - np.sqrt(4 * np.pi**2 - (2 * np.pi - abs(theta)) ** 2)) < 1e-9
    assert abs(s["omega"] - (theta - 2 * np.pi * np.sign(theta))) < 1e-9
    check_reaches(s, qT)


@pytest.mark.parametrize("eps", [1.1920929e-7, 1e-6, 1e-5, 1e-4, 1e-3])
def test_targets_near_the_half_turn(eps):
    """Targets eps away from the half-turn about r_hat: (8.28) = |v'| (w + delta p_z) with |v'| ~ eps at the
    root, so the rate about r_hat computed from q''s axis has an error ~1e-16/eps (3.5e-9 at eps ~ 1e-7
    before this fix). With A = sqrt(delta^2 - w^2) (8.29) the end moves only by ~|(8.28)|/A, so the
    maneuver reaches q_T to rounding, and tends to the degenerate family (A -> pi sqrt(3))."""
    rng = np.random.default_rng(int(1e9 * eps) % 2**32)
    for axis in rng.normal(size=(3, 3)):
        q_start = quat_multiply(quat_from_axis_angle(axis, eps), HALF_TURN_I)
        qT = o.relative_rotation(q_start, HALF_TURN_F)
        s = o.one_move_parameters(q_start, HALF_TURN_F)
        check_reaches(s, qT)
        assert abs(s["A"] - SQRT3_PI) < 10 * eps
        assert abs(o.one_move_residual(s["sign"] * qT, s["omega"])) < 1e-13


def test_stored_hypothesis_examples():
    """The two examples hypothesis stored for test_closed_forms_reach_any_target (test_orienting.py)."""
    for q1 in ([0.0, 0.0, 1.0, 1.1920929e-07], [0.0, 0.0, 1.0, 0.0]):
        q1 = np.array(q1) / np.linalg.norm(q1)
        s = o.one_move_parameters(q1, HALF_TURN_F)
        check_reaches(s, o.relative_rotation(q1, HALF_TURN_F))


@pytest.mark.parametrize("r_hat", [(0, 0, 1), (1, 1, 0), (0.3, -0.5, 0.8)])
def test_identity_and_minus_identity(r_hat):
    """q_F = q_I (q_T = 1) and q_F = -q_I (q_T = -1, the same orientation): the rest maneuver A = 0
    ((8.28) vanishes for every w there: q(w, z) q(|w|, -+z) = 1)."""
    q_start = quat_from_axis_angle([0.2, -0.7, 0.4], 1.3)
    for q_target in (q_start, -q_start):
        s = o.one_move_parameters(q_start, q_target, r_hat)
        assert s["A"] < 1e-12
        check_reaches(s, o.relative_rotation(q_start, q_target, r_hat))


def test_near_identity():
    """Small targets with a component about r_hat need A ~ sqrt(4 pi |theta_z|) (no small-A maneuver)."""
    rng = np.random.default_rng(4)
    qT = np.array([quat_from_axis_angle(rng.normal(size=3), e) for e in (1e-8, 1e-6, 1e-4, 1e-2)])
    s = o.one_move_parameters(np.array([1.0, 0, 0, 0]), qT)
    check_reaches(s, qT)


def test_random_targets():
    """Random pairs and r_hat: the chosen maneuver and every kept candidate reach q_T to rounding."""
    rng = np.random.default_rng(11)
    for r_hat in ((0, 0, 1), (0.3, -0.5, 0.8)):
        q1, q2 = rng.normal(size=(2, 400, 4))
        s = o.one_move_parameters(q1, q2, r_hat)
        qT = o.relative_rotation(q1, q2, r_hat)
        closed = quat_distance(o.compose_one_move(s["omega"], s["delta"], s["A"], s["omega0"]), qT)
        assert s["converged"].all() and closed.max() < 1e-12 and s["constraint_residual"].max() < 1e-12
        check_reaches({k: v[:40] for k, v in s.items()}, qT[:40])
        cand = o.one_move_candidates(qT)
        assert np.nanmax(cand["target_error"]) < 1e-12


def test_plan_of_the_half_turn_is_admissible():
    """The planner's continuous move for the half-turn about r_hat: no rate about r_hat, reaches q_F."""
    plan = o.plan_maneuver(example_design(), HALF_TURN_I, HALF_TURN_F, "one-move", verify=False)
    assert plan.closed_form_error < 1e-12 and plan.max_constraint_rate < 1e-12
    assert abs(plan.parameters["A"] - SQRT3_PI) < 1e-12
