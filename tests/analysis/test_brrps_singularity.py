"""2RS-2US singularities of the 4-bRRPS modes, thesis 000 sec. 3.2.2 (eqs. (3.1)-(3.25))."""

import numpy as np
import pytest
from scipy.optimize import brentq

import parakin.robots.brrps  # noqa: F401  (registration)
from parakin.analysis import brrps_singularity as S
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.robots import load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


POSE = Pose(np.array([0.01, -0.02, 0.42]), rpy_to_matrix([0.02, -0.03, 0.04]))


def locked_mode(robot, name, pose):
    mode = robot.mode(name)
    return mode.with_locked_angles(robot.configuration(pose).angles[list(mode.locked)])


@pytest.mark.parametrize("name", ["locked-1-2", "locked-1-3", "locked-2-4", "locked-3-4"])
def test_closure_and_matrix_against_finite_differences(robot, name):
    """Eqs. (3.1)-(3.9) vanish at a pose of the mode, and M of (3.22) built from (3.13)-(3.21)
    equals the finite-difference derivative of (3.2), (3.3) with theta_2 slaved by (3.1)."""
    mode = locked_mode(robot, name, POSE)
    s = S.rsrs_structure(robot, mode.locked)
    theta = S.rsrs_angles(mode, POSE)
    lengths = robot.legs(POSE)[0]
    angles = S._thesis_locked_angles(mode, s)
    assert np.abs(S.rsrs_closure(robot, s, theta, lengths, angles)).max() < 1e-15
    eps = 1e-6
    jac = np.stack([
        (S.rsrs_closure(robot, s, theta + eps * e, lengths, angles)
         - S.rsrs_closure(robot, s, theta - eps * e, lengths, angles)) / (2 * eps)
        for e in np.eye(3)
    ], axis=-1)
    rho = -jac[0, 0] / jac[0, 1]
    l3, l4 = lengths[s.order[2]], lengths[s.order[3]]
    m_fd = np.array([
        [(jac[1, 0] + rho * jac[1, 1]) / (2 * l3), jac[1, 2] / (2 * l3)],
        [(jac[2, 0] + rho * jac[2, 1]) / (2 * l4), jac[2, 2] / (2 * l4)],
    ])
    ind = S.rsrs_indices(mode, POSE)
    assert ind.ratio == pytest.approx(rho, rel=1e-7)
    assert np.allclose(ind.matrix, m_fd, atol=1e-8)


def test_theta_forward_kinematics_matches_pose_newton(robot):
    """FK by Newton on (3.1)-(3.3) in theta gives the pose that the pose-space Newton gives."""
    mode = locked_mode(robot, "locked-1-4", POSE)
    theta = S.rsrs_angles(mode, POSE)
    fk = S.rsrs_forward_kinematics(mode, robot.legs(POSE)[0], theta + 0.02)
    assert fk.converged
    assert np.allclose(fk.pose.position, POSE.position, atol=1e-10)
    assert np.allclose(fk.pose.rotation, POSE.rotation, atol=1e-10)


def test_objective_formula():
    """Eq. (3.25): n = k1/(k1-1)^4 + (k2-1); infinite at k1 = 1, 0 at k1 = 0 with k2 = 1."""
    assert S.objective_from_k(2.0, 3.0) == pytest.approx(2.0 + 2.0)
    assert S.objective_from_k(0.0, 1.0) == 0.0
    assert np.isinf(S.objective_from_k(1.0, 2.0))
    assert S.objective_from_k(np.inf, 1.0) == 0.0


def test_singularity_against_unreduced_rank(robot):
    """Along a line of poses the 2x2 determinant (3.23) changes sign exactly where the unreduced
    closure Jacobian (pose + all passive angles, finite differences) loses rank (sec. 3.2.2)."""
    base = Pose(np.array([0.0, 0.01, 0.42]), rpy_to_matrix([0.01, 0.02, -0.03]))

    def pose_at(s):
        return Pose(base.position + np.array([s, 0.0, 0.0]), base.rotation)

    def det_at(s):
        p = pose_at(s)
        return S.rsrs_indices(locked_mode(robot, "locked-2-4", p), p).determinant

    grid = np.linspace(-0.12, 0.12, 121)
    dets = np.array([det_at(s) for s in grid])
    idx = np.nonzero(np.sign(dets[:-1]) != np.sign(dets[1:]))[0]
    assert idx.size > 0
    s_star = brentq(det_at, grid[idx[0]], grid[idx[0] + 1], xtol=1e-14)
    p_star = pose_at(s_star)
    mode = locked_mode(robot, "locked-2-4", p_star)
    ind = S.rsrs_indices(mode, p_star)
    assert ind.rssr > 1e-3  # not an RSSR-loop singularity: a singularity of the 2x2 system
    assert ind.objective < 1e-3 or ind.k2 < 1 + 1e-6 or ind.k1 < 1e-6
    sv_star = S.unreduced_singular_values(mode, p_star)
    p_off = pose_at(s_star + 0.02)
    sv_off = S.unreduced_singular_values(locked_mode(robot, "locked-2-4", p_off), p_off)
    assert sv_star[-1] < 1e-7
    assert sv_off[-1] > 1e-4
    full = mode.full_jacobian(p_star)
    assert abs(np.linalg.det(full)) < 1e-10


def test_regular_pose_is_regular_in_both_measures(robot):
    """Far from singularity both the index n (3.25) and the unreduced rank agree."""
    mode = locked_mode(robot, "locked-1-4", POSE)
    ind = S.rsrs_indices(mode, POSE)
    assert abs(ind.determinant) > 1e-3 and ind.objective > 0.1
    assert S.unreduced_singular_values(mode, POSE)[-1] > 1e-3
