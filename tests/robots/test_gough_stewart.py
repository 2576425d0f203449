"""Gough-Stewart family: IK, Jacobian, statics, FK, limits (thesis sec. 1.1)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from parakin.analysis.singularity import singularity_measures
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import rot_z, so3_exp
from parakin.model.loading import build, validate
from parakin.robots import load_robot


def random_design(seed: int):
    """A random 6-6 design: base joints on a ring of radius ~1, platform on a ring of ~0.5."""
    rng = np.random.default_rng(seed)
    base = np.column_stack([*(lambda a, r: (r * np.cos(a), r * np.sin(a)))(rng.uniform(0, 2 * np.pi, 6), rng.uniform(0.8, 1.2, 6)), rng.uniform(-0.1, 0.1, 6)])
    plat = np.column_stack([*(lambda a, r: (r * np.cos(a), r * np.sin(a)))(rng.uniform(0, 2 * np.pi, 6), rng.uniform(0.3, 0.6, 6)), rng.uniform(-0.1, 0.1, 6)])
    data = {"name": f"random-{seed}", "architecture": "gough-stewart", "base_points": base.tolist(), "platform_points": plat.tolist(), "home": {"position": [0, 0, 1.0]}}
    return build(validate(data, "random"))


def test_ik_matches_an_independent_computation():
    robot = load_robot("hexapod")
    rng = np.random.default_rng(1)
    pos = robot.home.position + rng.uniform(-0.1, 0.1, (50, 3))
    rot = Rotation.random(50, random_state=2)
    ik = robot.inverse_kinematics(Pose(pos, rot.as_matrix()))
    for k in range(50):
        expected = [np.linalg.norm(pos[k] + rot[k].apply(b) - a) for a, b in zip(robot.base_points, robot.platform_points)]
        assert np.allclose(ik.joints[k], expected, atol=1e-14)
    assert np.allclose(np.linalg.norm(ik.details["unit"], axis=-1), 1.0)


@pytest.mark.parametrize("name", ["hexapod", "stewart-6-3", "octahedral-3-3", "dietmeier"])
def test_inverse_jacobian_against_finite_differences(name):
    """l_dot = J [v, omega]: central differences of IK along random twists."""
    robot = load_robot(name)
    rng = np.random.default_rng(3)
    pose = Pose(robot.home.position + rng.uniform(-0.05, 0.05, 3), so3_exp(rng.uniform(-0.2, 0.2, 3)))
    jac = robot.inverse_jacobian(pose)
    h = 1e-6
    for _ in range(5):
        twist = rng.normal(size=6)
        plus = Pose(pose.position + h * twist[:3], so3_exp(h * twist[3:]) @ pose.rotation)
        minus = Pose(pose.position - h * twist[:3], so3_exp(-h * twist[3:]) @ pose.rotation)
        rate = (robot.inverse_kinematics(plus).joints - robot.inverse_kinematics(minus).joints) / (2 * h)
        assert np.allclose(jac @ twist, rate, atol=1e-8)


def test_batched_jacobian_equals_per_pose():
    robot = load_robot("hexapod")
    rng = np.random.default_rng(4)
    pos = robot.home.position + rng.uniform(-0.1, 0.1, (4, 5, 3))
    rot = so3_exp(rng.uniform(-0.3, 0.3, (4, 5, 3)))
    batch = robot.inverse_jacobian(Pose(pos, rot))
    assert batch.shape == (4, 5, 6, 6)
    assert np.allclose(batch[2, 3], robot.inverse_jacobian(Pose(pos[2, 3], rot[2, 3])))


def test_statics_power_balance_and_symmetric_load():
    """J^T tau = -w; so tau . (J t) = -w . t for every twist t (virtual work)."""
    robot = load_robot("hexapod")
    rng = np.random.default_rng(5)
    pose = Pose(robot.home.position + [0.02, -0.03, 0.01], so3_exp([0.05, -0.02, 0.1]))
    wrench = rng.normal(size=6)
    tau = robot.static_forces(pose, wrench)
    twist = rng.normal(size=6)
    assert tau @ (robot.inverse_jacobian(pose) @ twist) == pytest.approx(-wrench @ twist, rel=1e-10)
    # A weight at the centre of the symmetric home pose loads all legs alike, in compression-pushing.
    tau_home = robot.static_forces(robot.home, np.array([0, 0, -100.0, 0, 0, 0]))
    assert np.allclose(tau_home, tau_home[0], rtol=1e-6) and tau_home[0] > 0


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), data=st.data())
def test_fk_round_trip_on_random_designs(seed, data):
    """IK then FK (Newton from a guess near the pose) recovers the pose on random 6-6 designs."""
    robot = random_design(seed)
    rng = np.random.default_rng(seed)
    pose = Pose(np.array([0, 0, 1.0]) + rng.uniform(-0.2, 0.2, 3), so3_exp(rng.uniform(-0.3, 0.3, 3)))
    assume(singularity_measures(robot, pose).inverse_condition > 0.02)
    joints = robot.inverse_kinematics(pose).joints
    offset = data.draw(st.floats(0.0, 0.02))
    guess = Pose(pose.position + offset, so3_exp(np.full(3, offset)) @ pose.rotation)
    fk = robot.forward_kinematics(joints, guess)
    assert fk.converged
    assert fk.residual < 1e-11
    assert np.allclose(fk.pose.position, pose.position, atol=1e-9)
    assert np.allclose(fk.pose.rotation, pose.rotation, atol=1e-9)


def test_batched_fk_recovers_poses_and_single_path_agrees():
    robot = load_robot("hexapod")
    rng = np.random.default_rng(6)
    pos = robot.home.position + rng.uniform(-0.08, 0.08, (200, 3))
    rot = so3_exp(rng.uniform(-0.2, 0.2, (200, 3)))
    joints = robot.inverse_kinematics(Pose(pos, rot)).joints
    fk = robot.forward_kinematics(joints)
    assert fk.converged.all()
    assert np.abs(fk.pose.position - pos).max() < 1e-9
    # The single-pose path (scalar Newton + LAPACK dgesv) is a separate implementation of the
    # same iteration: it must land on the batched solution, pose for pose.
    for k in range(0, 200, 10):
        single = robot.forward_kinematics(joints[k])
        assert single.converged and single.residual < 1e-12 * robot.characteristic_length
        assert np.allclose(single.pose.position, fk.pose.position[k], atol=1e-11)
        assert np.allclose(single.pose.rotation, fk.pose.rotation[k], atol=1e-11)
        assert np.allclose(single.pose.rotation @ single.pose.rotation.T, np.eye(3), atol=1e-12)


def test_fk_that_cannot_converge_says_so():
    """Leg lengths no pose can have (one leg far shorter than the base-platform gap)."""
    robot = load_robot("hexapod")
    joints = np.array([0.01, 3.0, 3.0, 3.0, 3.0, 3.0])
    fk = robot.forward_kinematics(joints, max_iter=30)
    assert not fk.converged
    assert fk.residual > 1e-3
    assert fk.iterations > 0


def test_known_singularity_rotation_about_the_axis():
    """Semi-regular 6-6, 6-3 and 3-3 platforms are singular when turned 90 deg about their axis."""
    for name in ("hexapod", "stewart-6-3", "octahedral-3-3"):
        robot = load_robot(name)
        at = singularity_measures(robot, Pose(robot.home.position, rot_z(np.pi / 2)))
        home = singularity_measures(robot, robot.home)
        assert at.inverse_condition < 1e-12
        assert home.inverse_condition > 0.1
        # The determinant changes sign through the singularity.
        before = singularity_measures(robot, Pose(robot.home.position, rot_z(np.pi / 2 - 0.02))).determinant
        after = singularity_measures(robot, Pose(robot.home.position, rot_z(np.pi / 2 + 0.02))).determinant
        assert before * after < 0


def test_limit_checks():
    robot = load_robot("hexapod")
    assert all(bool(v) for v in robot.limit_checks(robot.home).values())
    high = Pose(robot.home.position + [0, 0, 0.5], np.eye(3))
    assert not robot.limit_checks(high)["stroke"]
    tilted = Pose(robot.home.position + [0.35, 0, -0.1], np.eye(3))
    checks = robot.limit_checks(tilted)
    base, platform = robot.joint_angles(tilted)
    assert bool(checks["joint_cones"]) == bool(np.all(base <= robot.base_cone) and np.all(platform <= robot.platform_cone))
    # At home every joint sits on its cone axis.
    base0, platform0 = robot.joint_angles(robot.home)
    assert np.allclose(base0, 0, atol=1e-7) and np.allclose(platform0, 0, atol=1e-7)


def test_leg_distances_against_dense_sampling():
    robot = load_robot("hexapod")
    pose = Pose(robot.home.position + [0.1, 0.05, 0.0], so3_exp([0.1, 0.2, 0.3]))
    distances = robot.leg_distances(pose)
    world = robot.inverse_kinematics(pose).details["platform_points_world"]
    s = np.linspace(0, 1, 801)
    for k, (i, j) in enumerate(robot.clearance_pairs):
        seg_i = robot.base_points[i] + s[:, None] * (world[i] - robot.base_points[i])
        seg_j = robot.base_points[j] + s[:, None] * (world[j] - robot.base_points[j])
        brute = np.min(np.linalg.norm(seg_i[:, None] - seg_j[None], axis=-1))
        assert distances[k] <= brute + 1e-12
        assert distances[k] == pytest.approx(brute, abs=2e-3)


def test_leg_clearance_with_thick_legs():
    data = {
        "name": "thick",
        "architecture": "gough-stewart",
        "base_points": load_robot("hexapod").base_points.tolist(),
        "platform_points": load_robot("hexapod").platform_points.tolist(),
        "leg_radius": 0.2,
        "home": {"position": [0, 0, 0.75]},
    }
    robot = build(validate(data, "thick"))
    assert not robot.limit_checks(robot.home)["leg_clearance"]
    assert robot.geometry == "6-6"
    assert len(robot.clearance_pairs) == 15


def test_shared_joints_are_excluded_from_clearance():
    robot = load_robot("octahedral-3-3")
    # Each leg shares a joint with two others: 15 - 6 pairs remain.
    assert len(robot.clearance_pairs) == 15 - 6
