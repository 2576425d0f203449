"""Tests of parakin.geometry.rotations against scipy and against identities."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation, Slerp

from parakin.geometry import (
    is_rotation_matrix,
    matrix_to_quat,
    quat_conjugate,
    quat_distance,
    quat_exp,
    quat_from_axis_angle,
    quat_identity,
    quat_inverse,
    quat_log,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_to_matrix,
    quat_to_rotvec,
    rot_x,
    rot_y,
    rot_z,
    rotvec_to_quat,
    skew,
    slerp,
    so3_exp,
    so3_log,
    unskew,
)

RNG_SEED = 20240601


def random_quats(n, seed=RNG_SEED):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def to_scipy(q):
    """Our scalar-first quaternions to scipy's scalar-last."""
    return np.asarray(q)[..., [1, 2, 3, 0]]


def from_scipy(q):
    return np.asarray(q)[..., [3, 0, 1, 2]]


def canonical(q):
    """Flip to w >= 0 (only for quaternions whose w is not ~0)."""
    return np.where(q[..., :1] < 0, -q, q)


def unit_axes(n, seed=RNG_SEED):
    a = np.random.default_rng(seed).normal(size=(n, 3))
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


# Angles over [0, pi] including the delicate ends (series near 0, symmetric
# part near pi) and the switch of so3_log at pi/2.
DELICATE_ANGLES = np.array(
    [0.0, 1e-12, 1e-9, 1e-6, 1e-4 * 0.999, 1e-4, 1e-4 * 1.001, 1e-2, 0.5, np.pi / 2 - 1e-9, np.pi / 2,
     np.pi / 2 + 1e-9, 2.0, 3.0, np.pi - 1e-6, np.pi - 1e-9, np.pi - 1e-12]
)  # fmt: skip


def delicate_rotvecs():
    axes = unit_axes(40)
    angles = np.concatenate([DELICATE_ANGLES, np.linspace(0.0, np.pi, 23)])
    phi = axes[:, None, :] * angles[None, :, None]
    # include the coordinate axes (exact zeros in the matrices at pi)
    eye = np.eye(3)[:, None, :] * angles[None, :, None]
    return np.concatenate([phi.reshape(-1, 3), eye.reshape(-1, 3), -eye.reshape(-1, 3)])


# --------------------------------------------------------------------- skew


def test_skew_is_cross_product_and_unskew_inverts():
    rng = np.random.default_rng(0)
    v, w = rng.normal(size=(2, 7, 3))
    S = skew(v)
    assert S.shape == (7, 3, 3)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", S, w), np.cross(v, w), atol=1e-14)
    np.testing.assert_allclose(S, -np.swapaxes(S, -1, -2), atol=0)
    np.testing.assert_allclose(unskew(S), v, atol=0)


def test_unskew_uses_antisymmetric_part():
    v = np.array([0.3, -1.0, 2.0])
    M = skew(v) + np.diag([1.0, 2.0, 3.0]) + np.ones((3, 3))
    np.testing.assert_allclose(unskew(M), v, atol=1e-15)


# --------------------------------------------------------- elementary rotations


@pytest.mark.parametrize("fn,axis", [(rot_x, "x"), (rot_y, "y"), (rot_z, "z")])
def test_elementary_rotations_match_scipy(fn, axis):
    a = np.random.default_rng(1).uniform(-4, 4, size=(3, 5))
    R = fn(a)
    assert R.shape == (3, 5, 3, 3)
    ref = Rotation.from_euler(axis, a.reshape(-1, 1)).as_matrix().reshape(3, 5, 3, 3)
    np.testing.assert_allclose(R, ref, atol=1e-15)
    assert fn(0.3).shape == (3, 3)


# --------------------------------------------------------------- quaternions


def test_quat_identity_shapes():
    assert quat_identity().shape == (4,)
    np.testing.assert_array_equal(quat_identity(), [1.0, 0.0, 0.0, 0.0])
    assert quat_identity(5).shape == (5, 4)
    q = quat_identity((2, 3))
    assert q.shape == (2, 3, 4)
    np.testing.assert_array_equal(quat_to_matrix(q), np.broadcast_to(np.eye(3), (2, 3, 3, 3)))


def test_quat_multiply_matches_scipy_composition():
    p, q = random_quats(50, 1), random_quats(50, 2)
    ref = (Rotation.from_quat(to_scipy(p)) * Rotation.from_quat(to_scipy(q))).as_quat()
    np.testing.assert_allclose(canonical(quat_multiply(p, q)), canonical(from_scipy(ref)), atol=1e-14)


def test_quat_multiply_hamilton_units():
    one, i, j, k = np.eye(4)
    np.testing.assert_array_equal(quat_multiply(i, j), k)
    np.testing.assert_array_equal(quat_multiply(j, k), i)
    np.testing.assert_array_equal(quat_multiply(k, i), j)
    np.testing.assert_array_equal(quat_multiply(i, i), -one)
    np.testing.assert_array_equal(quat_multiply(quat_multiply(i, j), k), -one)


quat_strategy = arrays(np.float64, (4,), elements=st.floats(-2.0, 2.0, allow_nan=False))


@settings(max_examples=60, deadline=None)
@given(p=quat_strategy, q=quat_strategy, r=quat_strategy)
def test_quat_multiply_associative(p, q, r):
    lhs = quat_multiply(quat_multiply(p, q), r)
    rhs = quat_multiply(p, quat_multiply(q, r))
    np.testing.assert_allclose(lhs, rhs, atol=1e-12 * (1 + np.abs(lhs).max()))


@settings(max_examples=60, deadline=None)
@given(p=quat_strategy, q=quat_strategy)
def test_quat_to_matrix_is_homomorphism(p, q):
    if np.linalg.norm(p) < 1e-3 or np.linalg.norm(q) < 1e-3:
        return
    p, q = quat_normalize(p), quat_normalize(q)
    np.testing.assert_allclose(
        quat_to_matrix(quat_multiply(p, q)), quat_to_matrix(p) @ quat_to_matrix(q), atol=1e-13
    )


def test_quat_multiply_broadcasts():
    p = random_quats(3).reshape(3, 1, 4)
    q = random_quats(4, 7)
    out = quat_multiply(p, q)
    assert out.shape == (3, 4, 4)
    np.testing.assert_allclose(out[2, 1], quat_multiply(p[2, 0], q[1]), atol=0)


def test_conjugate_and_inverse():
    q = random_quats(10) * np.random.default_rng(3).uniform(0.5, 3.0, size=(10, 1))
    inv = quat_inverse(q)
    np.testing.assert_allclose(quat_multiply(q, inv), quat_identity(10), atol=1e-14)
    np.testing.assert_allclose(quat_multiply(inv, q), quat_identity(10), atol=1e-14)
    u = quat_normalize(q)
    np.testing.assert_allclose(quat_inverse(u), quat_conjugate(u), atol=1e-15)
    with pytest.raises(ValueError, match="q contains a zero quaternion"):
        quat_inverse(np.zeros((2, 4)))


def test_quat_normalize():
    q = np.array([[3.0, 0.0, 4.0, 0.0], [0.0, 0.0, 0.0, -2.0]])
    np.testing.assert_allclose(quat_normalize(q), [[0.6, 0.0, 0.8, 0.0], [0.0, 0.0, 0.0, -1.0]])
    with pytest.raises(ValueError, match="q contains a zero"):
        quat_normalize([[1.0, 0, 0, 0], [0.0, 0, 0, 0]])


def test_quat_rotate_matches_matrix():
    q = random_quats(30)
    v = np.random.default_rng(4).normal(size=(30, 3))
    np.testing.assert_allclose(
        quat_rotate(q, v), np.einsum("nij,nj->ni", quat_to_matrix(q), v), atol=1e-14
    )
    # one quaternion, many vectors
    assert quat_rotate(q[0], v).shape == (30, 3)


def test_quat_to_matrix_matches_scipy_and_is_rotation():
    q = random_quats(200)
    R = quat_to_matrix(q)
    np.testing.assert_allclose(R, Rotation.from_quat(to_scipy(q)).as_matrix(), atol=1e-15)
    assert np.all(is_rotation_matrix(R, atol=1e-14))
    # non-unit quaternions give the rotation of their normalisation
    np.testing.assert_allclose(quat_to_matrix(3.0 * q), R, atol=1e-14)


def test_matrix_to_quat_canonical_round_trip_and_scipy():
    q = random_quats(500)
    qq = matrix_to_quat(quat_to_matrix(q))
    assert np.all(qq[..., 0] >= 0)
    np.testing.assert_allclose(qq, canonical(q), atol=1e-15)
    R = Rotation.from_quat(to_scipy(q))
    np.testing.assert_allclose(qq, canonical(from_scipy(R.as_quat())), atol=1e-15)


def test_matrix_to_quat_all_shepperd_branches():
    """Rotations by ~pi about each axis select each of the four pivots."""
    for axis in np.eye(3):
        for angle in (np.pi, np.pi - 1e-9, 3.0):
            q = quat_from_axis_angle(axis, angle)
            qq = matrix_to_quat(quat_to_matrix(q))
            np.testing.assert_allclose(qq, canonical(q), atol=1e-15)
    R = np.stack([np.eye(3), rot_x(np.pi), rot_y(np.pi), rot_z(np.pi)])
    q = matrix_to_quat(R)
    np.testing.assert_allclose(np.abs(q), np.eye(4), atol=1e-15)
    np.testing.assert_allclose(quat_to_matrix(q), R, atol=1e-15)


def test_quat_from_axis_angle_matches_scipy():
    axes = np.random.default_rng(5).normal(size=(20, 3))
    angles = np.random.default_rng(6).uniform(-7, 7, size=20)
    q = quat_from_axis_angle(axes, angles)
    unit = axes / np.linalg.norm(axes, axis=-1, keepdims=True)
    ref = Rotation.from_rotvec(unit * angles[:, None]).as_quat()
    np.testing.assert_allclose(canonical(q), canonical(from_scipy(ref)), atol=1e-14)
    # one axis, many angles
    assert quat_from_axis_angle([0.0, 0.0, 1.0], np.zeros(5)).shape == (5, 4)
    with pytest.raises(ValueError, match="axis contains a zero vector"):
        quat_from_axis_angle([0.0, 0.0, 0.0], 1.0)


# ------------------------------------------------------------------ exp / log


def test_so3_exp_matches_scipy_and_quaternion_path():
    phi = delicate_rotvecs()
    R = so3_exp(phi)
    np.testing.assert_allclose(R, Rotation.from_rotvec(phi).as_matrix(), atol=1e-15)
    # second, independent method: through the quaternion
    np.testing.assert_allclose(R, quat_to_matrix(rotvec_to_quat(phi)), atol=2e-15)


def test_so3_exp_derivative_at_zero_is_skew():
    """d/dt so3_exp(t phi) at t = 0 is [phi]x (central finite difference)."""
    phi = np.array([0.3, -0.7, 0.2])
    h = 1e-6
    fd = (so3_exp(h * phi) - so3_exp(-h * phi)) / (2 * h)
    np.testing.assert_allclose(fd, skew(phi), atol=1e-9)


def test_so3_log_round_trip_to_1e12_over_0_pi():
    phi = delicate_rotvecs()
    err = np.abs(so3_log(so3_exp(phi)) - phi).max(axis=-1)
    # at exactly pi the sign of the axis is a convention, compare the rotation
    at_pi = np.linalg.norm(phi, axis=-1) > np.pi - 1e-11
    assert np.all(err[~at_pi] < 1e-12), err.max()
    np.testing.assert_allclose(so3_exp(so3_log(so3_exp(phi[at_pi]))), so3_exp(phi[at_pi]), atol=1e-14)


def test_so3_log_exactly_pi_about_axes():
    for k, R in enumerate([rot_x(np.pi), rot_y(np.pi), rot_z(np.pi)]):
        phi = so3_log(R)
        expected = np.zeros(3)
        expected[k] = np.pi
        np.testing.assert_allclose(phi, expected, atol=1e-15)


def test_so3_log_matches_scipy():
    q = random_quats(300)
    R = quat_to_matrix(q)
    np.testing.assert_allclose(so3_log(R), Rotation.from_quat(to_scipy(q)).as_rotvec(), atol=1e-14)
    assert np.all(np.linalg.norm(so3_log(R), axis=-1) <= np.pi + 1e-15)


def test_quat_exp_log_round_trip():
    phi = delicate_rotvecs()
    u = 0.5 * phi
    np.testing.assert_allclose(quat_log(quat_exp(u)), u, atol=1e-12, rtol=0)
    # full domain |u| < pi of quat_exp: w < 0 for |u| > pi/2
    u2 = unit_axes(50)[:, None, :] * np.linspace(0, np.pi - 1e-9, 31)[None, :, None]
    u2 = u2.reshape(-1, 3)
    np.testing.assert_allclose(quat_log(quat_exp(u2)), u2, atol=1e-12, rtol=0)
    q = random_quats(100)
    np.testing.assert_allclose(quat_exp(quat_log(q)), q, atol=1e-15)


def test_quat_log_of_minus_one_and_identity():
    np.testing.assert_array_equal(quat_log([1.0, 0.0, 0.0, 0.0]), [0.0, 0.0, 0.0])
    np.testing.assert_allclose(quat_log([-1.0, 0.0, 0.0, 0.0]), [np.pi, 0.0, 0.0])
    np.testing.assert_allclose(quat_exp(quat_log([-1.0, 0.0, 0.0, 0.0])), [-1.0, 0, 0, 0], atol=1e-15)


def test_quat_exp_small_angle_series():
    u = np.array([1e-9, -2e-9, 3e-9])
    n = np.linalg.norm(u)
    np.testing.assert_allclose(quat_exp(u), np.r_[np.cos(n), np.sin(n) / n * u], rtol=1e-15, atol=0)


def test_rotvec_quat_round_trip_and_scipy():
    phi = delicate_rotvecs()
    q = rotvec_to_quat(phi)
    assert np.all(q[..., 0] >= -1e-15)  # |phi| may exceed pi by rounding
    ref = from_scipy(Rotation.from_rotvec(phi).as_quat())
    err = np.minimum(np.abs(q - ref).max(axis=-1), np.abs(q + ref).max(axis=-1))
    assert err.max() < 1e-15
    back = quat_to_rotvec(q)
    at_pi = np.linalg.norm(phi, axis=-1) > np.pi - 1e-11
    np.testing.assert_allclose(back[~at_pi], phi[~at_pi], atol=1e-12, rtol=0)
    # sign invariance
    np.testing.assert_allclose(quat_to_rotvec(-q[~at_pi]), phi[~at_pi], atol=1e-12, rtol=0)


# ----------------------------------------------------------- slerp, distance


def test_slerp_endpoints_and_constant_speed():
    q0, q1 = random_quats(2, 11)
    if np.dot(q0, q1) < 0:
        q1 = -q1
    t = np.linspace(0.0, 1.0, 21)
    q = slerp(q0, q1, t)
    assert q.shape == (21, 4)
    np.testing.assert_allclose(q[0], q0, atol=1e-15)
    np.testing.assert_allclose(q[-1], q1, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
    total = quat_distance(q0, q1)
    np.testing.assert_allclose(quat_distance(q0, q), t * total, atol=1e-14)
    np.testing.assert_allclose(quat_distance(q[:-1], q[1:]), total / 20, atol=1e-14)
    # against scipy's Slerp
    ref = Slerp([0.0, 1.0], Rotation.from_quat(to_scipy(np.stack([q0, q1]))))(t).as_matrix()
    np.testing.assert_allclose(quat_to_matrix(q), ref, atol=1e-14)


def test_slerp_shortest_path_and_batch():
    q0 = quat_identity()
    q1 = -quat_from_axis_angle([0.0, 1.0, 0.0], 0.4)  # w < 0: long way if not flipped
    mid = slerp(q0, q1, 0.5)
    np.testing.assert_allclose(quat_distance(q0, mid), 0.2, atol=1e-15)
    np.testing.assert_allclose(slerp(q0, q1, 1.0), -q1, atol=1e-15)
    mid_long = slerp(q0, q1, 0.5, shortest=False)
    np.testing.assert_allclose(quat_distance(q0, mid_long), np.pi - 0.2, atol=1e-14)
    np.testing.assert_allclose(slerp(q0, q1, 1.0, shortest=False), q1, atol=1e-15)
    # batches of pairs, one t each
    a, b = random_quats(6, 1), random_quats(6, 2)
    tt = np.linspace(0, 1, 6)
    out = slerp(a, b, tt)
    for n in range(6):
        np.testing.assert_allclose(out[n], slerp(a[n], b[n], tt[n]), atol=0)


def test_quat_distance_matches_so3_log_and_is_sign_invariant():
    p, q = random_quats(100, 1), random_quats(100, 2)
    d = quat_distance(p, q)
    R = np.swapaxes(quat_to_matrix(p), -1, -2) @ quat_to_matrix(q)
    np.testing.assert_allclose(d, np.linalg.norm(so3_log(R), axis=-1), atol=1e-14)
    np.testing.assert_allclose(quat_distance(-p, q), d, atol=1e-15)
    np.testing.assert_allclose(quat_distance(p, -q), d, atol=1e-15)
    # tiny angles are resolved (arccos of the dot product would give 0)
    small = quat_from_axis_angle([1.0, 2.0, 3.0], 1e-10)
    np.testing.assert_allclose(quat_distance(quat_identity(), small), 1e-10, rtol=1e-12)
    assert np.all((d >= 0) & (d <= np.pi))


# ------------------------------------------------------------ rotation check


def test_is_rotation_matrix():
    R = quat_to_matrix(random_quats(5))
    assert is_rotation_matrix(R).shape == (5,)
    assert np.all(is_rotation_matrix(R))
    assert not is_rotation_matrix(-np.eye(3))  # orthogonal, det -1
    assert not is_rotation_matrix(1.01 * np.eye(3))
    assert not is_rotation_matrix(np.full((3, 3), np.nan))
    assert is_rotation_matrix(np.eye(3) + 1e-11, atol=1e-9)
    assert not is_rotation_matrix(np.eye(3) + 1e-6, atol=1e-9)
    with pytest.raises(ValueError, match="atol"):
        is_rotation_matrix(np.eye(3), atol=-1.0)


# ------------------------------------------------------------ shape handling


def test_scalar_batch_shapes():
    q = quat_from_axis_angle([1.0, 0.0, 0.0], 0.2)
    assert q.shape == (4,)
    assert quat_to_matrix(q).shape == (3, 3)
    assert matrix_to_quat(np.eye(3)).shape == (4,)
    assert so3_log(np.eye(3)).shape == (3,)
    assert so3_exp([0.0, 0.0, 0.0]).shape == (3, 3)
    assert quat_distance(q, q).shape == ()
    assert slerp(q, q, 0.3).shape == (4,)
    assert is_rotation_matrix(np.eye(3)).shape == ()


@pytest.mark.parametrize(
    "fn,args,pattern",
    [
        (skew, ([1.0, 2.0],), r"v must have shape \(\.\.\., 3\), got shape \(2,\)"),
        (unskew, (np.eye(2),), r"S must have shape \(\.\.\., 3, 3\), got shape \(2, 2\)"),
        (quat_to_matrix, ([1.0, 0.0, 0.0],), r"q must have shape \(\.\.\., 4\), got shape \(3,\)"),
        (matrix_to_quat, (np.ones((4, 3)),), r"R must have shape \(\.\.\., 3, 3\), got shape \(4, 3\)"),
        (quat_multiply, ([1.0, 0, 0, 0], [1.0, 0, 0]), r"q must have shape"),
        (so3_exp, (1.0,), r"phi must have shape \(\.\.\., 3\), got shape \(\)"),
        (so3_log, (np.eye(4),), r"R must have shape"),
        (quat_exp, (np.zeros((2, 4)),), r"u must have shape \(\.\.\., 3\), got shape \(2, 4\)"),
        (slerp, ([1.0, 0, 0], [1.0, 0, 0, 0], 0.5), r"q0 must have shape"),
    ],
)
def test_shape_errors_name_argument(fn, args, pattern):
    with pytest.raises(ValueError, match=pattern):
        fn(*args)
