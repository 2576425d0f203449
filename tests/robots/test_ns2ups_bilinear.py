"""Tests of the bilinear model of the nS-2UPS robot (thesis sec. 7.3-7.5, seed 000_da51c03f9b928e57.txt)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from parakin.geometry import quat_conjugate, quat_multiply
from parakin.robots import ns2ups_bilinear as bl
from parakin.robots.ns2ups import bilinear_design, example_design, from_design

I4 = np.eye(4)
unit_quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1).map(
    lambda v: np.array(v) / np.linalg.norm(v))


def test_quaternion_algebra_7_23_7_24():
    """Eq. (7.23): A^2 = B^2 = C^2 = ABC = -I, and the products (7.24); C of (7.22) equals AB."""
    A, B, C = bl.A, bl.B, bl.C
    for X in (A @ A, B @ B, C @ C, A @ B @ C):
        assert np.allclose(X, -I4, atol=1e-15)
    assert np.allclose(C * np.sqrt(2), [[0, 1, 1, 0], [-1, 0, 0, 1], [-1, 0, 0, -1], [0, -1, 1, 0]])
    assert np.allclose(B @ A, -C) and np.allclose(B @ C, A) and np.allclose(C @ B, -A)
    assert np.allclose(C @ A, B) and np.allclose(A @ C, -B)
    for X in (A, B, C):
        assert np.allclose(X, -X.T)


@settings(max_examples=25, deadline=None)
@given(st.floats(-10, 10))
def test_exponentials_7_25_7_27(w):
    """exp(w X) = sin(w) X + cos(w) I (7.25)-(7.27), against scipy's matrix exponential."""
    for name, X in (("A", bl.A), ("B", bl.B), ("C", bl.C)):
        assert np.allclose(bl.bilinear_exp(w, name), expm(w * X), atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(unit_quats, unit_quats)
def test_isoclinic_basis_7_28_7_32(x, r):
    """R^L(l) x = l x, R^R(r) x = x r (7.28), (7.29); R^R(r) = sum gamma_i X_i with r = (7.32) gamma (7.30)."""
    assert np.allclose(bl.left_isoclinic(r) @ x, quat_multiply(r, x), atol=1e-14)
    assert np.allclose(bl.right_isoclinic(r) @ x, quat_multiply(x, r), atol=1e-14)
    g = bl.GAMMA_FROM_R @ r
    assert np.allclose(bl.right_isoclinic_from_gamma(g), bl.right_isoclinic(r), atol=1e-14)
    assert np.allclose(bl.R_FROM_GAMMA @ g, r, atol=1e-14)


def test_printed_7_31_has_a_repeated_row():
    """Seed 000 eq. (7.31) prints its 4th row equal to the 2nd, so it cannot invert (7.32); the inverse of (7.32)
    is GAMMA_FROM_R, whose 4th row is (0, -1/sqrt2, -1/sqrt2, 0)."""
    s = 2**-0.5
    printed = np.array([[1, 0, 0, 0], [0, -s, s, 0], [0, 0, 0, 1], [0, -s, s, 0]])
    assert abs(np.linalg.det(printed)) < 1e-15
    assert np.allclose(bl.GAMMA_FROM_R @ bl.R_FROM_GAMMA, I4)


@settings(max_examples=30, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3))
def test_three_move_decomposition_7_33_7_40(w1, w2, w3):
    """exp(w3 A) exp(w2 B) exp(w1 A) = sum gamma_i X_i with gamma of (7.33); (7.38)-(7.40) invert it."""
    g = bl.three_move_gamma([w1, w2, w3])
    M = bl.bilinear_exp(w3, "A") @ bl.bilinear_exp(w2, "B") @ bl.bilinear_exp(w1, "A")
    assert np.allclose(M, bl.right_isoclinic_from_gamma(g), atol=1e-13)
    w = bl.three_move_angles(g)
    M2 = bl.bilinear_exp(w[2], "A") @ bl.bilinear_exp(w[1], "B") @ bl.bilinear_exp(w[0], "A")
    assert np.allclose(M2, M, atol=1e-12)


def test_seed_example_sec_8_2_gamma_and_omega():
    """Seed 000 sec. 8.2: q_I = (0.9537, 0.2300, -0.1835, 0.0624), q_F = (0.9537, 0.1835, -0.2300, -0.0624) as
    bilinear states give gamma = (0.9900, 0.0000, -0.0998, 0.0993) and omega = (-1.1793, 0.1413, 1.1793).

    The inputs carry 4-digit rounding: perturbing each component by up to 5e-5 moves omega_1 over
    [-1.1800, -1.1792] and omega_2 over [0.1411, 0.1413]; the printed values lie in these ranges (the unrounded
    inputs give -1.17957, 0.14118). The test checks that the printed values are within the spread plus half
    a unit of the 4th digit.
    """
    pI = np.array([0.9537, 0.2300, -0.1835, 0.0624])
    pF = np.array([0.9537, 0.1835, -0.2300, -0.0624])
    printed_g = np.array([0.9900, 0.0000, -0.0998, 0.0993])
    printed_w = np.array([-1.1793, 0.1413, 1.1793])
    rng = np.random.default_rng(0)
    a = pI + rng.uniform(-5e-5, 5e-5, (4000, 4))
    b = pF + rng.uniform(-5e-5, 5e-5, (4000, 4))
    a /= np.linalg.norm(a, axis=-1, keepdims=True)
    b /= np.linalg.norm(b, axis=-1, keepdims=True)
    g = bl.gamma_between(a, b)
    w = bl.three_move_angles(g)
    assert np.all(printed_g >= g.min(0) - 5e-5) and np.all(printed_g <= g.max(0) + 5e-5)
    assert np.all(printed_w >= w.min(0) - 5e-5) and np.all(printed_w <= w.max(0) + 5e-5)
    # the maneuver composes exactly (8.3)
    g0 = bl.gamma_between(pI / np.linalg.norm(pI), pF / np.linalg.norm(pF))
    w0 = bl.three_move_angles(g0)
    M = bl.bilinear_exp(w0[2], "A") @ bl.bilinear_exp(w0[1], "B") @ bl.bilinear_exp(w0[0], "A")
    assert np.allclose(M @ (pI / np.linalg.norm(pI)), pF / np.linalg.norm(pF), atol=1e-12)


def _random_quats(n, seed):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def test_bilinear_model_reproduces_the_physical_kinematics():
    """(7.13)+(7.14) (corrected) map leg rates to v with p_dot = (A v1 + B v2) p (7.15) for p = q*, where q_dot
    follows from J of (7.3); leg_rates_from_inputs (the corrected (8.2)) inverts them."""
    robot = bilinear_design()
    q = _random_quats(50, 1)
    ld = np.random.default_rng(2).normal(size=(50, 2))
    v = bl.inputs_from_leg_rates(robot, q, ld)
    p = bl.bilinear_state(q)
    pdot = np.einsum("nij,nj->ni", bl.bilinear_vector_fields(p), v)
    qdot = np.einsum("nij,nj->ni", robot.control_vector_fields(q), ld)
    assert np.allclose(pdot, quat_conjugate(qdot), atol=1e-9 * np.abs(qdot).max())
    assert np.allclose(bl.leg_rates_from_inputs(robot, q, v), ld, atol=1e-9)
    with pytest.raises(ValueError, match="bilinear arrangement"):
        bl.input_transform_713(example_design(), q, ld)


def test_printed_7_10_is_K_with_swapped_negated_columns():
    """Seed 000 eq. (7.10) printed K = sqrt2 k/det(J) [[-ad-bc, ad-bc], [ad+bc, bc-ad], [bd-ac, -ab-cd]] is not
    K of eq. (7.6): it equals -K with the columns exchanged, and with det M = l1 l2 det J in place of det J."""
    robot = bilinear_design()
    k = 0.5
    q = _random_quats(20, 3)
    a, b, c, d = q.T
    printed = np.stack([np.stack([-a * d - b * c, a * d - b * c], -1), np.stack([a * d + b * c, b * c - a * d], -1),
                        np.stack([b * d - a * c, -a * b - c * d], -1)], -2)
    detM = np.linalg.det(robot.unscaled_jacobian(q))
    K = robot.k_matrix(q)
    assert not np.allclose(np.sqrt(2) * k / detM[:, None, None] * printed, K, atol=1e-3)
    assert np.allclose(np.sqrt(2) * k / detM[:, None, None] * printed, -K[:, :, ::-1], atol=1e-10)


def test_singularity_condition_7_21_matches_det_J():
    """Eq. (7.21) is proportional to det J (det M = -(4k^2/sqrt2)(7.21)); its axis-angle form is 4 (7.21); the
    (corrected) matrix of (7.14) has determinant (7.21), so the input transformations add no singularity."""
    q = _random_quats(200, 4)
    for k in (0.5, 0.8):
        robot = from_design(np.pi / 2, np.pi / 2, k, [1, 1, 0])
        detM = np.linalg.det(robot.unscaled_jacobian(q))
        assert np.allclose(detM, -4 * k**2 / np.sqrt(2) * bl.singularity_polynomial(q), atol=1e-13)
        l = robot.leg_lengths(q)
        assert np.allclose(np.linalg.det(robot.jacobian(q)), detM / (l[:, 0] * l[:, 1]), atol=1e-12)
    phi = 2 * np.arccos(np.clip(q[:, 0], -1, 1))
    n = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=-1, keepdims=True)
    assert np.allclose(bl.singularity_polynomial_axis_angle(phi, n), 4 * bl.singularity_polynomial(q), atol=1e-12)
    assert np.allclose(np.linalg.det(bl.input_matrix_714(q)), bl.singularity_polynomial(q), atol=1e-14)
    # zeros of (7.21) are zeros of det J: bisect (7.21) along a great circle and check sigma_min
    robot = bilinear_design()
    s = bl.singularity_polynomial(q)
    lo, hi = q[np.nonzero(s > 0)[0][0]], q[np.nonzero(s < 0)[0][0]]
    for _ in range(60):
        mid = (lo + hi) / np.linalg.norm(lo + hi)
        lo, hi = (mid, hi) if bl.singularity_polynomial(mid) > 0 else (lo, mid)
    assert robot.singularity_measures(mid).sigma_min < 1e-8
