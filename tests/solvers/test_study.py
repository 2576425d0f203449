"""Tests of the Study-coordinate formulation of the Gough-Stewart forward kinematics (issue #9)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from parakin.geometry import quat_multiply
from parakin.solvers.homotopy import QuadraticParameterHomotopy, distinct_points, newton
from parakin.solvers.start_systems import generate_start_system, load_start_system
from parakin.solvers.study import (
    COINCIDENT_PAIRS,
    GENERIC_COUNT,
    StudyHomotopy,
    detect_family,
    kinematic_condition,
    leg_length_residual,
    leg_lengths_squared,
    leg_vectors,
    parameter_coefficients,
    pose_to_study,
    quadric_matrices,
    quat_matrix,
    quat_mul,
    random_family_points,
    study_system,
    study_to_pose,
)


def _random_poses(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q *= np.sign(q[:, :1])
    return rng.normal(size=(n, 3)), q


def _scipy_ik(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Leg lengths |p + R b_i - a_i| with R from scipy (scalar-last quaternions): independent IK."""
    R = Rotation.from_quat(q[..., [1, 2, 3, 0]]).as_matrix()
    return np.linalg.norm(p[..., None, :] + np.einsum("...ij,kj->...ki", R, b) - a, axis=-1)


def test_quaternion_algebra_matches_geometry_and_scipy() -> None:
    rng = np.random.default_rng(0)
    p, q = rng.normal(size=(2, 7, 4))
    np.testing.assert_allclose(quat_mul(p, q), quat_multiply(p, q), atol=1e-14)
    _, qn = _random_poses(rng, 7)
    np.testing.assert_allclose(quat_matrix(qn), Rotation.from_quat(qn[:, [1, 2, 3, 0]]).as_matrix(), atol=1e-14)


def test_study_parameters_round_trip_and_study_quadric() -> None:
    rng = np.random.default_rng(1)
    p, q = _random_poses(rng, 9)
    x = pose_to_study(p, q)
    np.testing.assert_allclose(np.sum(x[:, :4] * x[:, 4:], axis=1), 0.0, atol=1e-14)
    # Any complex multiple is the same point of P^7, hence the same pose.
    pos, quat = study_to_pose(x * (0.3 - 1.7j))
    np.testing.assert_allclose(pos, p, atol=1e-13)
    np.testing.assert_allclose(quat, q, atol=1e-14)
    np.testing.assert_allclose(study_to_pose(-x)[1], q, atol=1e-14)  # sign of the quaternion: same pose


def test_leg_quadric_equals_inverse_kinematics() -> None:
    """The identity (E.E)(p + R b - a) = (2G + E b - a E) E* behind the leg quadrics (Husty 1996)."""
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=(2, 6, 3))
    p, q = _random_poses(rng, 5)
    x = pose_to_study(p, q) * 2.5  # not normalised: the quadric is homogeneous
    np.testing.assert_allclose(leg_lengths_squared(x, a, b).real, _scipy_ik(p, q, a, b) ** 2, rtol=1e-13)
    Q = quadric_matrices(a, b, _scipy_ik(p, q, a, b)[0] ** 2)
    vals = np.einsum("i,kij,j->k", x[0], Q, x[0])
    np.testing.assert_allclose(vals, 0.0, atol=1e-12)


def test_structured_homotopy_matches_dense_quadrics_and_finite_differences() -> None:
    """StudyHomotopy (4x4 blocks) against QuadraticParameterHomotopy of parameter_coefficients (9x9)."""
    rng = np.random.default_rng(3)
    fam = "6-6"
    p0 = (*random_family_points(fam, rng), rng.normal(size=6) + 1j * rng.normal(size=6))
    p1 = (*random_family_points(fam, rng), rng.normal(size=6) + 1j * rng.normal(size=6))
    c = rng.normal(size=4) + 1j * rng.normal(size=4)
    gamma = np.exp(0.7j)
    fast = StudyHomotopy(p0, p1, c, gamma)
    dense = QuadraticParameterHomotopy(parameter_coefficients(p0, p1, c), gamma)
    x = rng.normal(size=(6, 8)) + 1j * rng.normal(size=(6, 8))
    t = rng.uniform(size=6)
    idx = np.arange(6)
    for u, v in zip(fast.evaluate(x, t, idx), dense.evaluate(x, t)):
        np.testing.assert_allclose(u, v, atol=1e-11)
    h = 1e-6
    _, Hx, Ht = fast.evaluate(x, t, idx)
    fd_t = (fast.evaluate(x, t + h, idx)[0] - fast.evaluate(x, t - h, idx)[0]) / (2 * h)
    np.testing.assert_allclose(Ht, fd_t, atol=1e-6)
    dx = np.zeros(8, dtype=complex)
    dx[5] = h
    fd_x = (fast.evaluate(x + dx, t, idx)[0] - fast.evaluate(x - dx, t, idx)[0]) / (2 * h)
    np.testing.assert_allclose(Hx[:, :, 5], fd_x, atol=1e-6)
    # Batched instances: path i uses instance inst[i].
    P0 = tuple(np.stack([u, w]) for u, w in zip(p0, p1))
    P1 = tuple(np.stack([w, u]) for u, w in zip(p0, p1))
    inst = np.array([0, 1, 1, 0, 1, 0])
    batched = StudyHomotopy(P0, P1, c, gamma, instance=inst)
    reverse = StudyHomotopy(p1, p0, c, gamma)
    Hb = batched.evaluate(x, t, idx)[0]
    np.testing.assert_allclose(Hb[inst == 0], fast.evaluate(x, t, idx)[0][inst == 0], atol=1e-12)
    np.testing.assert_allclose(Hb[inst == 1], reverse.evaluate(x, t, idx)[0][inst == 1], atol=1e-12)


def test_kinematic_condition_from_finite_difference_jacobian() -> None:
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(2, 6, 3))
    p, q = _random_poses(rng, 1)
    p, q = p[0], q[0]
    h = 1e-6

    def qq(d: np.ndarray) -> np.ndarray:
        """Orientation after the small rotation d[3:] expressed in the base frame."""
        return (Rotation.from_rotvec(d[3:]) * Rotation.from_quat(q[[1, 2, 3, 0]])).as_quat()[[3, 0, 1, 2]]

    cols = []
    for j in range(6):
        d = np.zeros(6)
        d[j] = h
        lp = _scipy_ik(p + d[:3], qq(d), a, b)
        lm = _scipy_ik(p - d[:3], qq(-d), a, b)
        cols.append((lp - lm) / (2 * h))
    J = np.stack(cols, axis=1)
    np.testing.assert_allclose(kinematic_condition(p, q, a, b), np.linalg.cond(J), rtol=1e-6)
    np.testing.assert_allclose(leg_length_residual(p, q, a, b, _scipy_ik(p, q, a, b)), 0.0, atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(leg_vectors(p, q, a, b), axis=-1), _scipy_ik(p, q, a, b), rtol=1e-14)


def test_detect_family_patterns_under_leg_permutation() -> None:
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=(2, 6, 3))
    assert detect_family(a, b).family == "6-6"
    b63 = b.copy()
    b63[[1, 3, 5]] = b63[[0, 2, 4]]
    perm = rng.permutation(6)
    lay = detect_family(a[perm], b63[perm])
    assert lay.family == "6-3" and not lay.inverted
    bp = b63[perm][list(lay.permutation)]
    np.testing.assert_array_equal(bp[[0, 2, 4]], bp[[1, 3, 5]])
    lay = detect_family(b63[perm], a[perm])
    assert lay.family == "6-3" and lay.inverted
    a33, b33 = a.copy(), b.copy()
    a33[[1, 3, 5]] = a33[[0, 2, 4]]
    b33[[2, 4, 0]] = b33[[1, 3, 5]]
    lay = detect_family(a33[perm], b33[perm])
    assert lay.family == "3-3"
    ap, bp = a33[perm][list(lay.permutation)], b33[perm][list(lay.permutation)]
    np.testing.assert_array_equal(ap[[0, 2, 4]], ap[[1, 3, 5]])
    np.testing.assert_array_equal(bp[[1, 3, 5]], bp[[2, 4, 0]])
    # One coincident pair only: no stored family, solved as 6-6 and flagged.
    b1 = b.copy()
    b1[1] = b1[0]
    lay = detect_family(a, b1)
    assert lay.family == "6-6" and not lay.exact


@pytest.mark.parametrize("family", sorted(GENERIC_COUNT))
def test_shipped_start_systems_are_solutions(family: str) -> None:
    """Each stored start system has the generic count of distinct, regular solutions off E = 0."""
    start = load_start_system(family)
    assert start.solutions.shape == (GENERIC_COUNT[family], 8)
    Q = quadric_matrices(*start.parameters)
    F, J = study_system(start.solutions, Q, start.patch)
    assert np.max(np.abs(F)) < 1e-10
    assert np.all(np.linalg.cond(J) < 1e8)
    assert len(distinct_points(start.solutions, 1e-6)) == GENERIC_COUNT[family]
    assert np.min(np.linalg.norm(start.solutions[:, :4], axis=1)) > 1e-3
    pa, pb = random_family_points(family, np.random.default_rng(0))
    def eq(pts: np.ndarray, pairs: tuple[tuple[int, int], ...]) -> bool:
        return all(np.array_equal(pts[i], pts[j]) for i, j in pairs)

    pairs_a, pairs_b = COINCIDENT_PAIRS[family]
    assert eq(start.base_points, pairs_a) and eq(start.platform_points, pairs_b)
    assert eq(pa, pairs_a) and eq(pb, pairs_b)


def test_unknown_family_is_an_error() -> None:
    """The monodromy itself is tested through its command in test_start_systems.py."""
    with pytest.raises(ValueError, match="family"):
        generate_start_system("6-4")
