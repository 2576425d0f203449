"""The nbRRPS robots of thesis 000 ch. 3: model, IK/FK per mode, branch tracking."""

import numpy as np
import pytest

import parakin.robots.brrps as brrps
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.robots import load_robot
from parakin.robots.protocols import RobotKind


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


def sample_poses(robot, count, seed=0):
    rng = np.random.default_rng(seed)
    region = robot.sampling_region()
    lo = np.array([v[0] for v in region.values()])
    hi = np.array([v[1] for v in region.values()])
    x = rng.uniform(lo, hi, (count, 6))
    return Pose(x[:, :3], rpy_to_matrix(x[:, 3:]))


def test_thesis_setup_numbers(robot):
    """Thesis 000 sec. 3.5/3.6: base and platform diameters 0.4 m / 0.2 m, platform 0.3 m above the
    base with the legs at half their extension (mid-stroke); region of sec. 3.6 relative to home."""
    assert np.allclose(np.linalg.norm(robot.base_points[:, :2], axis=1), 0.2)
    assert np.allclose(np.linalg.norm(robot.platform_points[:, :2], axis=1), 0.1)
    assert robot.home.position[2] == pytest.approx(0.3)
    lengths = robot.legs(robot.home)[0]
    assert np.allclose(lengths, (robot.stroke_min + robot.stroke_max) / 2, atol=1e-8)
    region = robot.describe()["sampling_region"]
    assert region["x"] == pytest.approx([-0.04, 0.04])
    assert region["z"] == pytest.approx([0.415, 0.425])
    assert region["yaw"] == pytest.approx([-0.05, 0.05])
    assert robot.kind is RobotKind.SWITCHED


def test_modes_and_sequences(robot):
    """Thesis 000 sec. 3.3, Alg. 3.1: six locked pairs and the six locking sequences."""
    assert robot.modes() == ["locked-1-2", "locked-1-3", "locked-1-4", "locked-2-3", "locked-2-4", "locked-3-4"]
    seqs = [list(a + b) for a, b in robot.locking_sequences()]
    expected = [[1, 2, 3, 4], [1, 3, 2, 4], [1, 4, 2, 3], [2, 3, 1, 4], [2, 4, 1, 3], [3, 4, 1, 2]]
    assert [[i + 1 for i in s] for s in seqs] == expected
    five = load_robot("5brrps")
    assert five.n_locked == 1 and len(five.modes()) == 5
    with pytest.raises(ValueError, match="mode"):
        robot.mode("locked-1-1")


def test_configuration_angles(robot):
    """Sec. 3.3: phi_i is the angle of w_1i with x; w_1i is normal to the leg plane through z."""
    poses = sample_poses(robot, 20)
    config = robot.configuration(poses)
    _, unit, _, _ = robot.legs(poses)
    w = brrps.axis_direction(config.angles)
    assert np.abs(np.einsum("...k,...k->...", unit, w)).max() < 1e-12
    assert np.abs(config.angles - robot.home_angles).max() <= np.pi / 2
    g = np.cos(config.tilt)[..., None] * [0, 0, 1] + np.sin(config.tilt)[..., None] * np.cross(w, [0, 0, 1])
    assert np.allclose(g, unit, atol=1e-12)


@pytest.mark.parametrize("name", ["locked-1-2", "locked-1-3", "locked-1-4", "locked-2-3", "locked-2-4", "locked-3-4"])
def test_ik_fk_round_trip_every_mode(robot, name):
    """IK -> FK round trip per mode; the pose's released angles phi come out of IK (sec. 3.2.1)."""
    poses = sample_poses(robot, 30, seed=3)
    config = robot.configuration(poses)
    mode = robot.mode(name)
    mode = mode.with_locked_angles(config.angles[:, list(mode.locked)])
    ik = mode.inverse_kinematics(poses)
    assert ik.reachable.all()
    assert np.allclose(ik.details["angles"], config.angles)
    guess = Pose(poses.position + 0.003, rpy_to_matrix(np.full((30, 3), 0.01)) @ poses.rotation)
    fk = mode.forward_kinematics(ik.joints, guess)
    sv = np.linalg.svd(mode.full_jacobian(poses), compute_uv=False)
    regular = sv[:, -1] / sv[:, 0] > 1e-3
    assert fk.converged[regular].all()
    assert np.abs(fk.pose.position - poses.position)[regular].max() < 1e-9
    assert np.abs(fk.pose.rotation - poses.rotation)[regular].max() < 1e-9
    # Off the manifold (another locked angle), the mode cannot reach the pose.
    other = mode.with_locked_angles(config.angles[:, list(mode.locked)] + 0.1)
    assert not other.inverse_kinematics(poses).reachable.any()


def test_five_legged_round_trip():
    """The 5-bRRPS (Table 3.1, one clutch engaged): IK -> FK in every mode."""
    robot = load_robot("5brrps")
    poses = sample_poses(robot, 10, seed=4)
    config = robot.configuration(poses)
    for name in robot.modes():
        mode = robot.mode(name)
        mode = mode.with_locked_angles(config.angles[:, list(mode.locked)])
        fk = mode.forward_kinematics(config.lengths, robot.home)
        assert fk.converged.all()
        assert np.abs(fk.pose.position - poses.position).max() < 1e-9


def test_inverse_jacobian_by_finite_differences(robot):
    """l_dot = J t and C t = 0 rows: check by finite differences of leg lengths / plane residuals."""
    pose = sample_poses(robot, 1, seed=5)[0]
    config = robot.configuration(pose)
    mode = robot.mode("locked-2-4", config.angles[[1, 3]])
    jac = mode.full_jacobian(pose)
    eps = 1e-7
    for k in range(6):
        d = np.zeros(6)
        d[k] = eps
        plus = Pose(pose.position + d[:3], brrps.so3_exp(d[3:]) @ pose.rotation)
        minus = Pose(pose.position - d[:3], brrps.so3_exp(-d[3:]) @ pose.rotation)
        f = lambda p: np.concatenate([robot.legs(p)[0], mode.constraint_residual(p)])
        assert np.allclose((f(plus) - f(minus)) / (2 * eps), jac[:, k], atol=1e-7)


def _fold_and_other_branch(robot):
    """A constructed two-branch case of the 2RS-2US (legs 1, 2 locked at their home planes).

    Tracking from home along ``l_home + s (1, -1, 0, 0)`` stops at a fold (the leg-length image
    of a singularity): the last tracked pose ``P`` is close to it. Walking from ``P`` on the mode
    manifold along the kernel of the leg Jacobian (leg lengths change only to second order, the
    determinant of the closure Jacobian to first) crosses ``det = 0`` to a pose ``M`` of the
    other assembly branch. Returns (mode, fold track, P, M, determinants along the walk).
    """
    from parakin.planning.maneuvers import via_pose

    mode = robot.mode((0, 1))
    scale = robot.characteristic_length
    h = np.array([1, 1, 1, 1 / scale, 1 / scale, 1 / scale])
    l0 = robot.legs(robot.home)[0]
    fold = mode.track(robot.home, l0, l0 + 0.3 * np.array([1.0, -1.0, 0.0, 0.0]), 300)
    last = int(fold.failed_at) - 1
    pose = fold.poses[last]
    direction, dets = None, []
    for _ in range(20):
        jac = mode.full_jacobian(pose) * h
        tangent = np.linalg.svd(jac[4:])[2][2:].T
        kernel = tangent @ np.linalg.svd(jac[:4] @ tangent)[2][-1]
        direction = kernel if direction is None or kernel @ direction > 0 else -kernel
        p, rot = brrps._twist_update(pose.position, pose.rotation, 0.002 * direction, scale)
        pose, ok, _ = via_pose(robot, Pose(p, rot), (0, 1), mode.locked_angles, (), np.zeros(0))
        assert ok
        dets.append(np.linalg.det(mode.full_jacobian(pose)))
    return mode, fold, fold.poses[last], pose, np.array(dets)


def test_branch_jump_detected_across_singularity(robot):
    """Sec. 3.3: "the system reaches a different solution from the expected one" -- deterministic case.

    (1) Past the fold the tracker fails at the first sample beyond it and keeps the last good pose,
    which is near-singular. (2) ``M`` (other branch, by the sign of det) and the end ``M'`` of the
    straight leg-length path from home to ``l(M)`` have the same leg lengths and locked planes but
    are different assembly modes: the tracker stays on home's branch (no false jump) and the
    maneuver end check of Alg. 3.1 (distance to the expected pose > ``end_tol L``) is what rejects
    such a path ("changed branch"). (3) Alg. 3.1 from home to ``M`` rejects, for "changed branch",
    a candidate whose motions all converge.
    """
    from parakin.planning import maneuvers as M

    mode, fold, near, other, dets = _fold_and_other_branch(robot)
    scale = robot.characteristic_length
    det_home = np.linalg.det(mode.full_jacobian(robot.home))
    # (1) the fold: failure flagged, no refinement after it, the last good pose close to singular.
    k = int(fold.failed_at)
    assert 1 < k < 300 and not fold.converged
    assert np.allclose(fold.poses.position[k:], fold.poses.position[k - 1])
    assert abs(np.linalg.det(mode.full_jacobian(near))) < 0.5 * abs(det_home)
    # the walk crosses det = 0 once, within 15 steps of 2 mm (homogenised): P was near the singularity
    # and M is on the other branch, on the same manifold.
    assert np.sign(dets[0]) == np.sign(det_home) != np.sign(dets[-1])
    flips = np.flatnonzero(np.diff(np.sign(dets)))
    assert len(flips) == 1 and flips[0] < 15
    assert np.abs(mode.constraint_residual(other)).max() < 1e-10
    # (2) same leg lengths, other assembly mode; the tracker stays on its branch.
    l0, l_other = robot.legs(robot.home)[0], robot.legs(other)[0]
    track = mode.track(robot.home, l0, l_other, 40)
    end = Pose(track.poses.position[-1], track.poses.rotation[-1])
    assert track.failed_at == -1 and not track.branch_jump
    assert np.abs(robot.legs(end)[0] - l_other).max() < 1e-9
    assert np.abs(mode.constraint_residual(end)).max() < 1e-10
    assert np.sign(np.linalg.det(mode.full_jacobian(end))) == np.sign(det_home)
    assert brrps._pose_distance_h(end, other, scale) > 1e-3 > 1e-6 * scale
    # (3) Alg. 3.1 from home to M (on the other branch): no candidate is accepted, and one whose
    # motions all converge is rejected for "changed branch".
    batch = M.best_via_pose(robot, robot.home, other).batch
    assert not batch.valid.any()
    changed = batch.flags[:, M.REASONS.index("changed branch")]
    assert changed.any() and not batch.flags[changed, M.REASONS.index("did not converge")].any()
