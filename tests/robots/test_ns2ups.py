"""Tests of the nS-2UPS model (thesis ch. 7, seed 000_da51c03f9b928e57.txt)."""

import numpy as np
import pytest

from parakin.geometry import quat_from_axis_angle, quat_multiply
from parakin.robots.ns2ups import bilinear_design, example_design, from_design, workspace_example_design


def _random_quats(n, seed=0):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def test_example_design_matches_sec_8_6():
    """Seed 000 sec. 8.6: a1 = x, a2 = y, b1^e = (0.5,0,0), b2^e = (0,0.5,0), r_hat = z."""
    r = example_design()
    assert np.allclose(r.base_points, [[1, 0, 0], [0, 1, 0]], atol=1e-15)
    assert np.allclose(r.platform_points, [[0.5, 0, 0], [0, 0.5, 0]], atol=1e-15)
    assert np.allclose(r.r_hat, [0, 0, 1])
    assert np.allclose(bilinear_design().r_hat, [2**-0.5, 2**-0.5, 0])


def test_jacobian_against_finite_differences_of_leg_lengths():
    """J rows of eq. (7.3) are the leg-length derivatives along allowed rotations (omega . r_hat = 0)."""
    rng = np.random.default_rng(1)
    for robot in (example_design(), bilinear_design(), workspace_example_design([1, 1, 1])):
        q = _random_quats(20, 2)
        w = rng.normal(size=(20, 3))
        w -= (w @ robot.r_hat)[:, None] * robot.r_hat
        h = 1e-6
        ang = np.linalg.norm(w, axis=-1)
        qp = quat_multiply(quat_from_axis_angle(w, h * ang), q)
        qm = quat_multiply(quat_from_axis_angle(w, -h * ang), q)
        fd = (robot.leg_lengths(qp) - robot.leg_lengths(qm)) / (2 * h)
        assert np.allclose(robot.leg_rates(q, w), fd, atol=1e-8)
        assert np.allclose(robot.angular_velocity(q, fd), w, atol=1e-6 * np.linalg.norm(robot.jacobian(q), axis=(1, 2))[:, None] / robot.singularity_measures(q).sigma_min[:, None])


def test_k_matrix_eq_7_5_and_leg_rates_round_trip():
    """omega = K (l1 l1_dot, l2 l2_dot) (eqs. (7.5), (7.6)) equals J^{-1} (l_dot, 0), and is normal to r_hat."""
    r = workspace_example_design([1, 1, 1])
    q = _random_quats(30, 3)
    ld = np.random.default_rng(4).normal(size=(30, 2))
    w = r.angular_velocity(q, ld)
    K = r.k_matrix(q)
    assert np.allclose(np.einsum("nij,nj->ni", K, r.leg_lengths(q) * ld), w, rtol=1e-9, atol=1e-9)
    assert np.allclose(w @ r.r_hat, 0.0, atol=1e-9 * np.abs(w).max())
    assert np.allclose(r.leg_rates(q, w), ld, rtol=1e-8, atol=1e-8)
    with pytest.raises(ValueError, match="r_hat"):
        r.leg_rates(q[0], r.r_hat)


def test_control_vector_fields_are_quaternion_rates():
    """G(q) u = (1/2)(0, omega) q: a finite step along G keeps |q| = 1 and changes the legs by u dt."""
    r = example_design()
    q = r.reference_orientation
    G = r.control_vector_fields(q)
    assert G.shape == (4, 2)
    assert np.allclose(q @ G, 0.0, atol=1e-14)
    h = 1e-7
    for i in range(2):
        dl = (r.actuator_coordinates(q + h * G[:, i]) - r.actuator_coordinates(q - h * G[:, i])) / (2 * h)
        assert np.allclose(dl, np.eye(2)[i], atol=1e-6)


def test_singularity_classification_types():
    """Sec. 7.6.2: identity is Type I (a_i || b_i); a rotation about z with r_hat = z puts n1 || n2 || r (III-d) ..."""
    r = example_design()
    assert r.classify_singularity(np.array([1.0, 0, 0, 0])) == "I"
    q = quat_from_axis_angle([0, 0, 1], 0.7)  # platform plane = base plane: n1 || n2 (III-a), both || z
    assert r.classify_singularity(q) == "III-d"
    q_reg = r.reference_orientation
    assert r.classify_singularity(q_reg) == "regular"
    assert r.condition_number(q_reg) < 10
    rb = workspace_example_design([1, 1, 1])
    qs = _random_quats(4000, 7)
    det = rb.singularity_measures(qs).det
    # a Type II point: bisect det J between two orientations of opposite sign
    i, j = np.nonzero(det > 0)[0][0], np.nonzero(det < 0)[0][0]
    lo, hi = qs[i], qs[j]
    for _ in range(60):
        mid = (lo + hi) / np.linalg.norm(lo + hi)
        if rb.singularity_measures(mid).det > 0:
            lo = mid
        else:
            hi = mid
    assert rb.classify_singularity(mid, tol=1e-6) in ("II", "III-a", "III-b", "III-c", "I")
    assert rb.singularity_measures(mid).inverse_condition < 1e-6


def test_midpoint_representation_round_trip():
    """Sec. 7.6.1: (e_x, e_y, gamma) -> q -> (e_x, e_y, gamma); e is the unit vector to the midpoint of b1 b2."""
    r = workspace_example_design()
    rng = np.random.default_rng(5)
    ex, ey, g = rng.uniform(-0.6, 0.6, 50), rng.uniform(-0.6, 0.6, 50), rng.uniform(-3, 3, 50)
    q = r.orientation_from_midpoint(ex, ey, g)
    assert np.allclose(r.midpoint_representation(q), np.stack([ex, ey, g], -1), atol=1e-12)
    m = r.platform_points_world(q).mean(axis=-2)
    assert np.allclose(m[:, :2] / np.linalg.norm(m, axis=-1)[:, None], np.stack([ex, ey], -1), atol=1e-12)
    # gamma = 0: the segment b1 b2 is parallel to the xy-plane
    b = r.platform_points_world(r.orientation_from_midpoint(ex, ey, 0 * g))
    assert np.allclose(b[:, 0, 2], b[:, 1, 2], atol=1e-12)


def test_fig_7_8_degenerate_curve():
    """Seed 000 sec. 7.6.3: for leg 1 the surface l1 = 0.5 degenerates into a curve through e = (0.9239, 0.3827), gamma = 0.

    The printed point is (cos(pi/8), sin(pi/8)) rounded to 4 digits (its norm
    exceeds 1 by 5e-5), so the exact values are used; l1 = 1 - k = 0.5 is the
    minimum leg length, reached only on that curve.
    """
    r = workspace_example_design()
    assert np.allclose([np.cos(np.pi / 8), np.sin(np.pi / 8)], [0.9239, 0.3827], atol=5e-5)
    q = r.orientation_from_midpoint(np.cos(np.pi / 8), np.sin(np.pi / 8), 0.0)
    assert abs(r.leg_lengths(q)[0] - 0.5) < 1e-12
    q_off = r.orientation_from_midpoint(0.9 * np.cos(np.pi / 8), 0.9 * np.sin(np.pi / 8), 0.0)
    assert r.leg_lengths(q_off)[0] > 0.5 + 1e-3


def test_joint_cones_and_strokes():
    r = example_design()
    assert np.allclose(r.joint_cone_angles(r.reference_orientation), 0.0, atol=1e-7)
    assert r.within_joint_cones(r.reference_orientation).all()
    assert np.isclose(r.cone_half_angle, np.deg2rad(35))
    far = quat_from_axis_angle([1, 0, 0], 2.5)
    assert not r.within_joint_cones(quat_multiply(far, r.reference_orientation)).all()
    assert r.within_strokes(r.reference_orientation).all()


def test_bad_arguments():
    with pytest.raises(ValueError, match="k must be positive"):
        from_design(1.0, 1.0, -1.0, [0, 0, 1])
    with pytest.raises(ValueError, match="shape"):
        example_design().leg_lengths(np.zeros(3))
    with pytest.raises(ValueError, match="strokes"):
        from_design(1.0, 1.0, 0.5, [0, 0, 1], strokes=((1, 0.5), (0.5, 1)))
