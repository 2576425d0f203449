"""Tests of parakin.geometry.euler against scipy and the explicit products."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from parakin.geometry import (
    EULER_SEQUENCES,
    euler_to_matrix,
    matrix_to_euler,
    matrix_to_rpy,
    quat_to_matrix,
    rot_x,
    rot_y,
    rot_z,
    rpy_to_matrix,
)

ELEMENTARY = {"X": rot_x, "Y": rot_y, "Z": rot_z}
CASES = [(seq, intr) for seq in EULER_SEQUENCES for intr in (True, False)]


def scipy_seq(seq, intrinsic):
    """scipy: upper case = intrinsic, lower case = extrinsic."""
    return seq if intrinsic else seq.lower()


def random_rotations(n, seed):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return quat_to_matrix(q / np.linalg.norm(q, axis=-1, keepdims=True))


def wrap(a):
    return np.angle(np.exp(1j * a))


def test_twelve_distinct_sequences():
    assert len(set(EULER_SEQUENCES)) == 12
    tait_bryan = [s for s in EULER_SEQUENCES if len(set(s)) == 3]
    proper = [s for s in EULER_SEQUENCES if s[0] == s[2]]
    assert len(tait_bryan) == 6 and len(proper) == 6


@pytest.mark.parametrize("seq,intrinsic", CASES)
def test_euler_to_matrix_matches_scipy_and_explicit_product(seq, intrinsic):
    angles = np.random.default_rng(EULER_SEQUENCES.index(seq)).uniform(-np.pi, np.pi, size=(4, 25, 3))
    R = euler_to_matrix(angles, seq, intrinsic)
    assert R.shape == (4, 25, 3, 3)
    ref = Rotation.from_euler(scipy_seq(seq, intrinsic), angles.reshape(-1, 3)).as_matrix()
    np.testing.assert_allclose(R.reshape(-1, 3, 3), ref, atol=1e-15)
    a, b, c = angles[..., 0], angles[..., 1], angles[..., 2]
    Ri, Rj, Rk = ELEMENTARY[seq[0]](a), ELEMENTARY[seq[1]](b), ELEMENTARY[seq[2]](c)
    explicit = Ri @ Rj @ Rk if intrinsic else Rk @ Rj @ Ri
    np.testing.assert_allclose(R, explicit, atol=1e-15)


@pytest.mark.parametrize("seq,intrinsic", CASES)
def test_matrix_to_euler_matches_scipy_and_reconstructs(seq, intrinsic):
    R = random_rotations(300, 7)
    angles = matrix_to_euler(R, seq, intrinsic)
    ref = Rotation.from_matrix(R).as_euler(scipy_seq(seq, intrinsic))
    np.testing.assert_allclose(wrap(angles - ref), 0.0, atol=1e-12)
    np.testing.assert_allclose(euler_to_matrix(angles, seq, intrinsic), R, atol=2e-15)
    middle = angles[:, 1]
    if seq[0] == seq[2]:
        assert np.all((middle >= 0) & (middle <= np.pi))
    else:
        assert np.all(np.abs(middle) <= np.pi / 2)
    assert np.all(np.abs(angles) <= np.pi)


@pytest.mark.parametrize("seq,intrinsic", CASES)
def test_gimbal_lock_is_deterministic_and_matches_scipy(seq, intrinsic):
    """At lock the last angle is 0 (scipy does the same) and R is reproduced."""
    rng = np.random.default_rng(3)
    angles = rng.uniform(-np.pi, np.pi, size=(40, 3))
    if seq[0] == seq[2]:
        angles[:, 1] = rng.choice([0.0, np.pi], size=40)
    else:
        angles[:, 1] = rng.choice([-np.pi / 2, np.pi / 2], size=40)
    R = euler_to_matrix(angles, seq, intrinsic)
    out = matrix_to_euler(R, seq, intrinsic)
    np.testing.assert_array_equal(out[:, 2], 0.0)
    np.testing.assert_allclose(euler_to_matrix(out, seq, intrinsic), R, atol=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's "Gimbal lock detected"
        ref = Rotation.from_matrix(R).as_euler(scipy_seq(seq, intrinsic))
    np.testing.assert_allclose(wrap(out - ref), 0.0, atol=1e-12)


@pytest.mark.parametrize("seq,intrinsic", CASES)
def test_near_gimbal_lock_reconstruction(seq, intrinsic):
    """Just off the lock (1e-15 .. 1e-3 rad) the angles still reproduce R."""
    rng = np.random.default_rng(4)
    angles = rng.uniform(-np.pi, np.pi, size=(60, 3))
    offset = rng.choice([-1.0, 1.0], size=60) * 10.0 ** rng.uniform(-15, -3, size=60)
    lock = np.pi / 2 if seq[0] != seq[2] else 0.0
    angles[:, 1] = lock + offset
    R = euler_to_matrix(angles, seq, intrinsic)
    out = matrix_to_euler(R, seq, intrinsic)
    # the lock threshold (cos/sin of the middle angle <= 1e-12) bounds the error
    np.testing.assert_allclose(euler_to_matrix(out, seq, intrinsic), R, atol=3e-12)
    # away from the threshold the reconstruction is at rounding level
    far = np.abs(offset) > 1e-9
    np.testing.assert_allclose(euler_to_matrix(out[far], seq, intrinsic), R[far], atol=3e-15)


@settings(max_examples=40, deadline=None)
@given(
    seq=st.sampled_from(EULER_SEQUENCES),
    intrinsic=st.booleans(),
    a=st.floats(-3.1, 3.1),
    b=st.floats(0.05, 1.5),
    c=st.floats(-3.1, 3.1),
)
def test_angles_round_trip_inside_principal_range(seq, intrinsic, a, b, c):
    if seq[0] == seq[2]:
        b = b + 0.05  # in (0.1, 1.6), inside (0, pi)
    else:
        b = b - 0.75  # in (-0.7, 0.75), inside (-pi/2, pi/2)
    angles = np.array([a, b, c])
    out = matrix_to_euler(euler_to_matrix(angles, seq, intrinsic), seq, intrinsic)
    np.testing.assert_allclose(out, angles, atol=1e-12)


# ------------------------------------------------------------------- RPY


def test_rpy_is_rz_ry_rx():
    rpy = np.random.default_rng(5).uniform(-np.pi, np.pi, size=(50, 3))
    R = rpy_to_matrix(rpy)
    explicit = rot_z(rpy[:, 2]) @ rot_y(rpy[:, 1]) @ rot_x(rpy[:, 0])
    np.testing.assert_allclose(R, explicit, atol=1e-15)
    np.testing.assert_allclose(R, euler_to_matrix(rpy, "XYZ", intrinsic=False), atol=0)
    np.testing.assert_allclose(R, euler_to_matrix(rpy[:, ::-1], "ZYX", intrinsic=True), atol=1e-15)
    np.testing.assert_allclose(R, Rotation.from_euler("xyz", rpy).as_matrix(), atol=1e-15)


def test_matrix_to_rpy_round_trip_and_lock():
    rpy = np.random.default_rng(6).uniform(-np.pi, np.pi, size=(200, 3))
    rpy[:, 1] *= 0.49  # pitch inside (-pi/2, pi/2)
    np.testing.assert_allclose(matrix_to_rpy(rpy_to_matrix(rpy)), rpy, atol=1e-13)
    # lock: pitch = +-pi/2, then yaw = 0 and roll carries roll -+ yaw
    locked = np.array([[0.1, np.pi / 2, 0.3], [0.1, -np.pi / 2, 0.3]])
    out = matrix_to_rpy(rpy_to_matrix(locked))
    np.testing.assert_allclose(out, [[0.1 - 0.3, np.pi / 2, 0.0], [0.1 + 0.3, -np.pi / 2, 0.0]], atol=1e-15)
    np.testing.assert_allclose(rpy_to_matrix(out), rpy_to_matrix(locked), atol=1e-15)


def test_scalar_shapes():
    assert euler_to_matrix([0.1, 0.2, 0.3], "ZYZ").shape == (3, 3)
    assert matrix_to_euler(np.eye(3), "ZYZ").shape == (3,)
    assert matrix_to_rpy(np.eye(3)).shape == (3,)
    np.testing.assert_array_equal(matrix_to_rpy(np.eye(3)), [0.0, 0.0, 0.0])


@pytest.mark.parametrize("bad", ["xyz", "XXY", "XY", "ABC", 3])
def test_bad_sequence_rejected(bad):
    with pytest.raises(ValueError, match="sequence must be one of"):
        euler_to_matrix([0.0, 0.0, 0.0], bad)
    with pytest.raises(ValueError, match="sequence must be one of"):
        matrix_to_euler(np.eye(3), bad)


def test_lower_case_hint_and_shape_errors():
    with pytest.raises(ValueError, match="intrinsic=False"):
        euler_to_matrix([0.0, 0.0, 0.0], "zyx")
    with pytest.raises(ValueError, match=r"angles must have shape \(\.\.\., 3\), got shape \(2,\)"):
        euler_to_matrix([0.0, 0.0], "ZYX")
    with pytest.raises(ValueError, match=r"R must have shape \(\.\.\., 3, 3\), got shape \(3,\)"):
        matrix_to_euler(np.zeros(3), "ZYX")
    with pytest.raises(ValueError, match=r"rpy must have shape"):
        rpy_to_matrix(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="gimbal_tol"):
        matrix_to_euler(np.eye(3), "ZYX", gimbal_tol=-1.0)
