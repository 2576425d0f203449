"""S-3SPS spherical robot (thesis sec. 1.1, ch. 3.1): IK, Jacobian, FK."""

from __future__ import annotations

import numpy as np
import pytest

from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import so3_exp
from parakin.robots import load_robot


def test_task_space_and_home():
    robot = load_robot("s-3sps")
    assert robot.task_space is TaskSpace.SO3
    assert robot.dof == 3 and robot.n_joints == 3
    assert robot.home.position is None


def test_jacobian_against_finite_differences():
    robot = load_robot("s-3sps")
    rng = np.random.default_rng(0)
    pose = Pose(None, so3_exp(rng.uniform(-0.3, 0.3, 3)))
    jac = robot.inverse_jacobian(pose)
    h = 1e-6
    for _ in range(5):
        omega = rng.normal(size=3)
        plus = robot.inverse_kinematics(Pose(None, so3_exp(h * omega) @ pose.rotation)).joints
        minus = robot.inverse_kinematics(Pose(None, so3_exp(-h * omega) @ pose.rotation)).joints
        assert np.allclose(jac @ omega, (plus - minus) / (2 * h), atol=1e-8)


def test_fk_round_trip_batched():
    robot = load_robot("s-3sps")
    rng = np.random.default_rng(1)
    rot = so3_exp(rng.uniform(-0.25, 0.25, (100, 3)))
    joints = robot.inverse_kinematics(Pose(None, rot)).joints
    fk = robot.forward_kinematics(joints)
    assert fk.converged.all()
    assert np.abs(fk.pose.rotation - rot).max() < 1e-9
    assert fk.pose.position is None


def test_wrong_joint_count_is_an_error():
    robot = load_robot("s-3sps")
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        robot.forward_kinematics(np.ones(6))
