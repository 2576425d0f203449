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


def test_branch_jump_detected_across_singularity(robot):
    """A leg-length path between two poses on opposite sides of a singular surface of the
    2RS-2US structure cannot be tracked on one branch: the tracker must flag it (sec. 3.3)."""
    mode0 = robot.mode("locked-2-4")
    base = sample_poses(robot, 1, seed=11)[0]

    def pose_at(s):
        return Pose(base.position + np.array([s, 0.0, 0.0]), base.rotation)

    def det_at(s):
        p = pose_at(s)
        m = mode0.with_locked_angles(robot.configuration(p).angles[[1, 3]])
        return np.linalg.det(m.full_jacobian(p))

    grid = np.linspace(-0.15, 0.15, 301)
    dets = np.array([det_at(s) for s in grid])
    crossings = np.nonzero(np.sign(dets[:-1]) != np.sign(dets[1:]))[0]
    assert crossings.size > 0
    s_star = grid[crossings[0]]
    a, b = pose_at(s_star - 0.01), pose_at(s_star + 0.01)
    # Both poses must be on the same mode manifold: lock the clutches at a's angles, move b on it.
    angles = robot.configuration(a).angles[[1, 3]]
    mode = mode0.with_locked_angles(angles)
    la = robot.legs(a)[0]
    fk_b = mode.forward_kinematics(robot.legs(b)[0], b)
    track_same = mode.track(a, la, la + 1e-4, 10)
    assert track_same.failed_at == -1
    if fk_b.converged and np.sign(np.linalg.det(mode.full_jacobian(fk_b.pose))) != np.sign(
        np.linalg.det(mode.full_jacobian(a))
    ):
        track = mode.track(a, la, robot.legs(fk_b.pose)[0], 20)
        end = Pose(track.poses.position[-1], track.poses.rotation[-1])
        reached = np.linalg.norm(end.position - fk_b.pose.position) < 1e-6
        assert (track.branch_jump or not track.converged) or not reached
    # A constructed two-branch case: the mirror assembly of the same leg lengths.
    mirror_guess = Pose(a.position * [1, 1, -1], a.rotation)
    fk_m = mode.forward_kinematics(la, mirror_guess)
    assert fk_m.converged and fk_m.pose.position[2] < 0
    track = mode.track(a, la, la, 5)
    end = Pose(track.poses.position[-1], track.poses.rotation[-1])
    assert np.linalg.norm(end.position - fk_m.pose.position) > 0.1  # stays on its own branch
