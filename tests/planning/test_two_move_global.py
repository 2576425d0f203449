"""The closed-form global minimum of theta_1^2 + theta_2^2 of the two-move maneuver (seed 000_da51c03f9b928e57.txt
sec. 8.4, eqs. (8.11)-(8.15), criterion of sec. 8.6.2), checked against brute force.

Two independent references are used: (i) the seed's own parametrisation, a dense grid of the free angle alpha_1
through (8.13)-(8.15) (:func:`two_move_from_free_angle`); (ii) a dense sampling of every first move q1 on the great
circle of valid decompositions (null space of the horizontality constraints by SVD), with the rotation angles
measured by scipy's ``Rotation.magnitude``. Neither uses the bisector formula under test.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from parakin.examples import examples
from parakin.geometry import quat_conjugate, quat_distance, quat_multiply
from parakin.planning import orienting as o

RNG = np.random.default_rng(20261215)
N_DENSE = 4096


def _random_quats(n, rng=RNG):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _cost(theta):
    return np.sum(np.asarray(theta) ** 2, axis=-1)


def _circle_basis(qT):
    """Orthonormal u, v spanning the first moves q1 = (w, x, y, 0) with z(q_T q1*) = 0: the null space (SVD) of
    two linear constraints in R^4, z(q1) = 0 and the z part of q_T q1* (a row, from applying it to the basis)."""
    basis = np.eye(4)
    row = quat_multiply(np.broadcast_to(qT, (4, 4)), quat_conjugate(basis))[:, 3]
    _, _, vt = np.linalg.svd(np.stack([basis[3], row]))
    return vt[2], vt[3]


def _angles_squared(q1, qT):
    """theta_1^2 + theta_2^2 for first moves q1 (n, 4), q2 = q_T q1*, by scipy's magnitudes (scalar last)."""
    q2 = quat_multiply(np.broadcast_to(qT, q1.shape), quat_conjugate(q1))
    mag = lambda q: Rotation.from_quat(np.roll(q, -1, axis=-1)).magnitude()  # noqa: E731
    return q2[:, 3], mag(q1) ** 2 + mag(q2) ** 2


def _circle_costs(qT, n=N_DENSE):
    """Cost of every decomposition q_T = q2 q1 on n samples phi in [0, pi) of the circle of first moves.

    Returns (q1 samples (n, 4), z components of q2 (n,), costs (n,)).
    """
    u, v = _circle_basis(qT)
    phi = np.pi * np.arange(n) / n
    q1 = np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v
    return (q1, *_angles_squared(q1, qT))


def test_closed_form_beats_dense_alpha1_grid_of_the_seed():
    """Over 300 random pairs and three r_hat the closed form is never above the minimum of a 4096-point grid of
    alpha_1 through (8.13)-(8.15), and the grid minimum is above it by no more than the grid resolution."""
    for r_hat in ((0, 0, 1), (1, 1, 0), (0.3, -0.5, 0.8)):
        qi, qf = _random_quats(100), _random_quats(100)
        alpha, theta = o.two_move_parameters(qi, qf, r_hat)
        qT = o.relative_rotation(qi, qf, r_hat)
        assert np.all(quat_distance(o.compose_two_move(alpha, theta), qT) < 1e-12)
        assert np.all((theta >= 0.0) & (theta <= np.pi)) and np.all(np.abs(alpha) <= np.pi)
        a1 = np.linspace(-np.pi, np.pi, N_DENSE, endpoint=False)
        _, th_grid = o.two_move_from_free_angle(np.broadcast_to(qT[:, None, :], (100, N_DENSE, 4)), a1)
        grid_min = _cost(th_grid).min(axis=-1)
        gap = grid_min - _cost(theta)
        assert gap.min() > -1e-12
        assert np.median(gap) < 1e-6


def test_closed_form_is_the_minimum_over_the_circle_of_decompositions():
    """Brute force over every first move (great circle, 4096 samples, scipy magnitudes): the closed form is never
    above the sampled minimum, and is within the sampling resolution of it, for generic pairs and for the cases
    that defeat an alpha_1 grid (|d| tiny or 0, where the alpha_1 basin is O(|d|) wide)."""
    qT = _random_quats(40)
    q_small_d = qT.copy()
    q_small_d[:20, 3] *= 1e-6
    q_small_d[20:, 3] = 0.0
    q_small_d /= np.linalg.norm(q_small_d, axis=-1, keepdims=True)
    for q in np.concatenate([qT, q_small_d]):
        alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], q)
        assert quat_distance(o.compose_two_move(alpha, theta), q) < 1e-12
        _, z2, costs = _circle_costs(q)
        assert np.abs(z2).max() < 1e-12  # the sampled circle holds valid decompositions only
        assert _cost(theta) <= costs.min() + 1e-12
        assert costs.min() - _cost(theta) < 1e-5


def test_the_cost_has_exactly_two_basins_centred_on_the_bisectors():
    """The proof's claim: on the circle of first moves the cost has exactly two strict local minima, the global
    one at the closed form's q1 (the bisector of the projections of 1 and q_T), where theta_1 = theta_2."""
    for q in _random_quats(30):
        alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], q)
        q1s, _, costs = _circle_costs(q)
        is_min = (costs < np.roll(costs, 1)) & (costs < np.roll(costs, -1))  # periodic: phi and phi + pi agree
        assert is_min.sum() == 2
        best = q1s[np.argmin(costs)]
        q1 = o.compose_two_move(alpha * [1, 0], theta * [1, 0])  # the first move alone
        assert abs(abs(np.dot(best, q1)) - 1.0) < 1e-5
        assert abs(abs(theta[0]) - abs(theta[1])) < 1e-9


def test_minimum_is_stationary_under_finite_differences():
    """Moving the first move along the circle of decompositions by +-1e-4 rad raises the cost on both sides, by
    the second-order amount (not first order): the closed form is a strict stationary minimum."""
    for q in _random_quats(20):
        alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], q)
        q1 = o.compose_two_move(alpha * [1, 0], theta * [1, 0])
        u, v = _circle_basis(q)
        assert abs(np.hypot(np.dot(q1, u), np.dot(q1, v)) - 1.0) < 1e-12  # q1 lies on the circle
        phi0 = np.arctan2(np.dot(q1, v), np.dot(q1, u))
        h = 1e-4
        qs = np.stack([np.cos(p) * u + np.sin(p) * v for p in (phi0 - h, phi0, phi0 + h)])
        _, c = _angles_squared(qs, q)
        assert c[0] > c[1] and c[2] > c[1]
        assert abs(c[2] - c[0]) < 1e-9  # first derivative ~0
        assert c[0] + c[2] - 2 * c[1] > 1e-10  # positive curvature


def test_horizontal_target_is_split_into_two_equal_turns():
    """d = 0 (q_T already a turn about a horizontal axis): the optimum is two half-turns about that axis, cost
    2 (angle/2)^2 = angle^2 / 2, half that of the single turn; the alpha_1 grid through (8.13) cannot see it (it gives
    theta_1 = 0 for every alpha_1 but the 0/0 one), which is why the minimum is not found by a grid."""
    angle = 1.3
    axis = np.array([np.sin(0.4), np.cos(0.4), 0.0])
    q = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
    alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], q)
    assert np.allclose(theta, [angle / 2, angle / 2], atol=1e-12)
    assert np.allclose(np.abs(np.cos(alpha)), np.cos(0.4), atol=1e-12)
    a1 = np.linspace(-np.pi, np.pi, N_DENSE, endpoint=False)
    _, th_grid = o.two_move_from_free_angle(np.broadcast_to(q, (N_DENSE, 4)), a1)
    assert _cost(th_grid).min() > 1.9 * _cost(theta)


def test_degenerate_targets():
    """rho = 0 (a turn about r_hat): every decomposition costs 2 pi^2 (two half-turns) and the one returned
    composes to q_T; q_T = 1: no motion; near q_T = 1 the formula keeps full accuracy (1 - a without
    cancellation)."""
    for g in (0.3, np.pi, -2.0):
        q = np.array([np.cos(g / 2), 0.0, 0.0, np.sin(g / 2)])
        alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], q)
        assert quat_distance(o.compose_two_move(alpha, theta), q) < 1e-12
        assert np.allclose(theta, [np.pi, np.pi], atol=1e-12)
        _, _, costs = _circle_costs(q, n=64)
        assert np.allclose(costs, 2 * np.pi**2, atol=1e-9)
    alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], [1.0, 0, 0, 0])
    assert np.all(theta == 0.0) and np.all(np.isfinite(alpha))
    # Near q_T = 1 the optimum is small only without a turn about r_hat (d = 0); with d ~ rho it stays large,
    # 2 arccos(rho / |v|) (non-holonomy: no small horizontal moves compose to a small turn about r_hat).
    flat = np.array([1.0, 1e-9, -2e-9, 0.0])
    alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], flat)
    assert np.allclose(theta, np.sqrt(5e-18), rtol=1e-9)
    near = np.array([1.0, 1e-9, -2e-9, 3e-9])
    alpha, theta = o.two_move_parameters([1.0, 0, 0, 0], near)
    assert quat_distance(o.compose_two_move(alpha, theta), near / np.linalg.norm(near)) < 1e-15
    assert np.allclose(theta, 2 * np.arccos(np.sqrt(5 / 14)), atol=1e-9)
    _, _, costs = _circle_costs(near / np.linalg.norm(near))
    assert _cost(theta) <= costs.min() + 1e-12 and costs.min() - _cost(theta) < 1e-5


def test_batched_over_leading_axes():
    """Shapes (3, 5, 4) -> (3, 5, 2), identical to the pair-by-pair results."""
    qi, qf = _random_quats(15).reshape(3, 5, 4), _random_quats(15).reshape(3, 5, 4)
    alpha, theta = o.two_move_parameters(qi, qf)
    assert alpha.shape == theta.shape == (3, 5, 2)
    for i in range(3):
        for j in range(5):
            a, t = o.two_move_parameters(qi[i, j], qf[i, j])
            assert np.array_equal(a, alpha[i, j]) and np.array_equal(t, theta[i, j])


def test_seed_8_6_2_example_still_agrees():
    """Seed 000 sec. 8.6.2: the registry entry (first move 1.7384 / 1.1713, names swapped in the text) agrees, and
    the printed theta_1 = 1.1713, theta_2 = -1.1708 have (nearly) equal magnitudes, as the proof predicts for the
    minimum (the 5e-4 difference is the 4-digit rounding)."""
    assert examples()["thesis-8.6.2-two-move-first"].evaluate()["agrees"]
    q_i = np.array([0.9355, 0.0233, -0.2188, 0.2765])
    q_f = np.array([0.9664, 0.2543, 0.0335, -0.0188])
    _, theta = o.two_move_parameters(q_i, q_f)
    assert abs(abs(theta[0]) - abs(theta[1])) < 1e-12 and abs(abs(theta[0]) - 1.1713) < 1e-3
