"""H4 kinematics (seed 002 sec. 3) and its internal singularities (seed 001 sec. III-B)."""

import numpy as np
import pytest

from parakin.robots import schoenflies as S
from parakin.robots import schoenflies_fk as F
from parakin.robots import schoenflies_singularity as G
from parakin.robots.h4 import MM, h4_example, h4_symmetric

SEED_POSE = np.array([5 * MM, -5 * MM, -30 * MM, np.pi / 6])


@pytest.fixture(scope="module")
def robot():
    return h4_example()


def _random_poses(robot, n, seed=0, radius=5 * MM):
    rng = np.random.default_rng(seed)
    return np.stack([rng.uniform(-radius, radius, n), rng.uniform(-radius, radius, n),
                     rng.uniform(-40 * MM, -10 * MM, n), rng.uniform(-np.pi / 4, np.pi / 4, n)], -1)


def test_seed_inverse_kinematics(robot):
    """Seed 002 sec. 3.2.2, eq. (33): pose (5, -5, -30, pi/6) mm gives q = (13.021, -7.488, 9.679, 15.770) mm."""
    q, ok = S.inverse_kinematics(robot, SEED_POSE)
    assert ok
    np.testing.assert_allclose(q / MM, [13.021, -7.488, 9.679, 15.770], atol=6e-4)
    np.testing.assert_allclose(S.rod_residuals(robot, SEED_POSE, q), 0, atol=1e-15)


def test_ik_batched_and_unreachable(robot):
    poses = _random_poses(robot, 50).reshape(5, 10, 4)
    q, ok = S.inverse_kinematics(robot, poses)
    assert q.shape == (5, 10, 4) and ok.all()
    far = np.array([1.0, 0, 0, 0])
    q, ok = S.inverse_kinematics(robot, far)
    assert not ok and np.isnan(q).all()
    with pytest.raises(ValueError, match="pose"):
        S.inverse_kinematics(robot, np.zeros(3))


def test_inverse_jacobian_at_origin(robot):
    """Seed 002 sec. 3.4: the printed inverse Jacobian at the origin pose (signs lost in extraction).

    Rows +-1 / 0 in the translation columns and +-6 (= h, mm) in the rotation column.
    """
    J = S.inverse_jacobian(robot, np.zeros(4)) / np.array([1, 1, 1, MM])
    expected = [[-1, -1, 1, 6], [-1, 1, 1, -6], [0, 1, 1, 6], [1, 0, 1, 0]]
    np.testing.assert_allclose(J, expected, atol=1e-12)


def test_inverse_jacobian_finite_differences(robot):
    """Eqs. (34)-(35) against central differences of the inverse kinematics."""
    poses = _random_poses(robot, 20, seed=3)
    J = S.inverse_jacobian(robot, poses)
    eps = np.array([1e-7, 1e-7, 1e-7, 1e-6])
    fd = np.empty_like(J)
    for k in range(4):
        dp = np.zeros(4)
        dp[k] = eps[k]
        fd[..., k] = (S.inverse_kinematics(robot, poses + dp)[0] - S.inverse_kinematics(robot, poses - dp)[0]) / (2 * eps[k])
    np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-9)


def test_velocities_both_ways(robot):
    """Sec. 3.4: q_dot = J^-1 x_dot and back; the seed's q_dot = (1, -1, 1, 1) at the origin.

    The nacelle speed printed for q_dot = (1, -1, 1, 1) was lost in the
    extraction; the inversion gives v = (0.5, -0.25, 0.5) m/s, theta_dot = 125 rad/s.
    """
    poses = _random_poses(robot, 30, seed=4)
    xdot = np.random.default_rng(5).normal(size=(30, 4))
    qdot = S.joint_velocities(robot, poses, xdot)
    np.testing.assert_allclose(S.pose_velocity(robot, poses, qdot), xdot, rtol=1e-9, atol=1e-9)
    v = S.pose_velocity(robot, np.zeros(4), np.array([1.0, -1, 1, 1]))
    np.testing.assert_allclose(v, [0.5, -0.25, 0.5, 125.0], rtol=1e-12)


def test_accelerations_finite_differences(robot):
    """Sec. 3.5, eqs. (39)-(41): q_ddot = J_q^-1 (J_x x_ddot + bias) against a second difference of the IK.

    The seed's example (origin pose, q_ddot = (10, -10, 10, 10) m/s^2 giving
    "23 m/s^2" and "2.5 rad/s^2") is not reproducible: it does not give the
    velocities that the derivative term needs, and at rest that term vanishes,
    so x_ddot = J q_ddot = (5, -2.5, 5) m/s^2 (norm 7.5, not 23) and
    theta_ddot = 1250 rad/s^2 (1.25 if the m/s^2 joint values are mixed with
    the Jacobian in mm, half of the printed 2.5).  We test those rest values
    and the full relation against finite differences.
    """
    rng = np.random.default_rng(6)
    p0 = _random_poses(robot, 10, seed=7)
    v = rng.normal(size=(10, 4)) * np.array([0.1, 0.1, 0.1, 3.0])
    a = rng.normal(size=(10, 4)) * np.array([10, 10, 10, 100.0])
    h = 1e-4

    def q_of(t):
        return S.inverse_kinematics(robot, p0 + v * t + 0.5 * a * t * t)[0]

    qdd_fd = (q_of(h) - 2 * q_of(0.0) + q_of(-h)) / h**2
    qdd = S.joint_accelerations(robot, p0, v, a)
    np.testing.assert_allclose(qdd, qdd_fd, rtol=1e-4, atol=1e-4)
    qdot = S.joint_velocities(robot, p0, v)
    np.testing.assert_allclose(S.pose_acceleration(robot, p0, qdot, qdd), a, rtol=1e-8, atol=1e-8)
    rest = S.pose_acceleration(robot, np.zeros(4), np.zeros(4), np.array([10.0, -10, 10, 10]))
    np.testing.assert_allclose(rest, [5, -2.5, 5, 1250], rtol=1e-12)


def test_condition_number_seed_value(robot):
    """Sec. 3.6.2: "the condition number of H4 is about 8.56" at the origin pose.

    It is the 2-norm condition number of the unscaled J^-1 in the paper's
    millimetres, i.e. rotation column divided by 1 mm (length_scale = 1e-3 m);
    with the lever h = 6 mm as length it is 2.12.
    """
    assert S.condition_number(robot, np.zeros(4), 1e-3) == pytest.approx(8.559, abs=1e-3)
    assert S.condition_number(robot, np.zeros(4)) == pytest.approx(2.1189, abs=1e-3)
    with pytest.raises(ValueError, match="length_scale"):
        S.condition_number(robot, np.zeros(4), -1.0)


def test_no_isotropic_pose(robot):
    """Sec. 3.6.2: no isotropic pose of H4 (Company et al.): the best normalisation stays above 1.5."""
    for pose in _random_poses(robot, 5, seed=8):
        L, cond = S.isotropic_length_scale(robot, pose)
        assert cond > 1.5 and L > 0


def test_fk_seed_example_all_modes(robot):
    """Sec. 3.2.2: FK of q (33) has the real roots T = 0.268 (the pose) and T = -2.882
    (x = 3, y = -7.95, z = -14.58 mm, theta = -2.47 rad).

    The text's "16th degree" polynomial with "twelve solutions" comes from
    squaring eq. (29); the exact eliminant (Delta affine and N quadratic in
    (cos, sin)) has degree 8 in T, and all 8 roots give distinct solutions.
    """
    q = np.array([13.021, -7.488, 9.679, 15.770]) * MM
    sol = F.forward_kinematics_all(robot, q)
    assert sol.degree == 8 and sol.count == 8 and sol.real_count == 2
    assert np.all(sol.residual[:8] < 1e-12)
    real = sol.poses[sol.real].real
    order = np.argsort(real[:, 3])
    other, pose = real[order]
    np.testing.assert_allclose(pose[:3] / MM, [5, -5, -30], atol=5e-3)
    np.testing.assert_allclose(np.tan(pose[3] / 2), 0.268, atol=5e-4)
    np.testing.assert_allclose(other[:3] / MM, [3.0, -7.95, -14.58], atol=6e-3)
    assert other[3] == pytest.approx(-2.47, abs=5e-3)
    np.testing.assert_allclose(np.sort(sol.T[sol.real].real), [-2.882, 0.268], atol=5e-4)


def test_fk_count_is_eight_generically(robot):
    """Count of complex assembly modes: 8 at random joint values, every root a true solution."""
    q, _ = S.inverse_kinematics(robot, _random_poses(robot, 6, seed=9))
    sol = F.forward_kinematics_all(robot, q)
    assert np.all(sol.count == 8) and np.all(sol.degree == 8)
    assert np.all(sol.real_count % 2 == 0) and np.all(sol.real_count >= 2)
    assert np.nanmax(sol.residual) < 1e-12


def test_fk_against_complex_newton_from_many_starts(robot):
    """No assembly mode is missed: complex Newton from 400 random starts finds only the 8 of the eliminant."""
    q = np.array([13.021, -7.488, 9.679, 15.770]) * MM
    sol = F.forward_kinematics_all(robot, q)
    rng = np.random.default_rng(10)
    y0 = (rng.normal(size=(400, 4)) + 1j * rng.normal(size=(400, 4))) * np.array([0.03, 0.03, 0.03, 1.0])
    c = robot.offsets - S.actuator_points(robot, q)
    y, res = F._newton_complex(robot, np.broadcast_to(c, (400, 4, 3)), y0, iters=60)
    found = y[res < 1e-12]
    assert len(found) > 100
    g = np.stack([np.cos(found[:, 3]), np.sin(found[:, 3])], -1)
    keys = np.concatenate([found[:, :3], g * 0.1], -1)
    ref = sol.poses[sol.valid]
    tau = ref[:, 3]
    ref_keys = np.concatenate([ref[:, :3], 0.1 * np.stack([np.cos(tau), np.sin(tau)], -1)], -1)
    dist = np.abs(keys[:, None, :] - ref_keys[None]).max(-1).min(-1)
    assert dist.max() < 1e-9
    hit = np.abs(keys[:, None, :] - ref_keys[None]).max(-1).argmin(-1)
    assert set(hit) <= set(range(8)) and len(set(hit)) >= 6


def test_fk_real_modes_match_real_newton(robot):
    """FK all-solutions against real Newton from 300 random guesses: every converged guess lands on a real mode."""
    poses = _random_poses(robot, 3, seed=11)
    q, _ = S.inverse_kinematics(robot, poses)
    sol = F.forward_kinematics_all(robot, q)
    rng = np.random.default_rng(12)
    for b in range(3):
        guesses = np.stack([rng.uniform(-0.03, 0.03, 300), rng.uniform(-0.03, 0.03, 300),
                            rng.uniform(-0.08, 0.03, 300), rng.uniform(-np.pi, np.pi, 300)], -1)
        nw = F.forward_kinematics_newton(robot, q[b], guesses)
        assert nw.converged.sum() > 30
        real = sol.poses[b][sol.real[b]].real
        for p in nw.pose[nw.converged]:
            d = np.abs(p[:3] - real[:, :3]).max(-1) + np.abs(np.angle(np.exp(1j * (p[3] - real[:, 3]))))
            assert d.min() < 1e-8
        assert np.any(np.abs(real - poses[b]).max(-1) < 1e-9)


def test_fk_home_mirror_modes():
    """All A_i at one height (home of the example, q_i = 42 mm): the eliminant is a square and each
    double root gives the two mirror solutions about the plane of the A_i."""
    robot = h4_example()
    q, _ = S.inverse_kinematics(robot, np.zeros(4))
    np.testing.assert_allclose(q / MM, 42, atol=1e-12)
    sol = F.forward_kinematics_all(robot, q)
    assert sol.count == 8
    z = np.sort(sol.poses[sol.real].real[:, 2] / MM)
    np.testing.assert_allclose(z + z[::-1], 2 * 42, atol=1e-9)


def test_newton_from_guess_batched(robot):
    poses = _random_poses(robot, 40, seed=13)
    q, _ = S.inverse_kinematics(robot, poses)
    nw = F.forward_kinematics_newton(robot, q, poses + np.array([1e-3, -1e-3, 1e-3, 0.05]))
    assert nw.converged.all() and nw.residual.max() < 1e-12
    np.testing.assert_allclose(nw.pose, poses, atol=1e-10)
    assert np.all(nw.iterations >= 2)
    # One slide 1 m above the others: the rods (<= 73 mm) cannot close the loop.
    bad = F.forward_kinematics_newton(robot, np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(4), max_iter=20)
    assert not bad.converged and bad.residual > 0.1


def test_symmetric_h4_has_internal_singularities():
    """Seed 001 sec. III-B: actuators at 90 degrees give internal singularities.

    For h4-symmetric the 4x4 internal matrix is singular on the whole vertical
    axis x = y = 0 (every z and theta), and its determinant changes sign.
    """
    robot = h4_symmetric()
    th = np.linspace(-np.pi / 4, np.pi / 4, 9)
    axis = np.stack([0 * th, 0 * th, -25 * MM + 0 * th, th], -1)
    sw = G.internal_singularity_sweep(robot, axis)
    assert np.all(sw["internal"] < 1e-12)
    rep = G.singularity_report(robot, np.zeros(4))
    assert rep["internal"]["rank"] == 3 and rep["internal"]["singular"]
    sw = G.internal_singularity_sweep(robot, _random_poses(robot, 20000, seed=14))
    assert np.nanmin(sw["internal_signed"]) < -0.05 and np.nanmax(sw["internal_signed"]) > 0.05


def test_non_symmetric_h4_avoids_internal_singularities():
    """Seed 001 sec. III-B: the non-symmetric arrangement (the seed 002 example) moves them off the axis.

    Over the central workspace |x|, |y| <= 5 mm, z in [-40, -10] mm,
    |theta| <= pi/4 the determinant keeps one sign (min 0.17).  With our
    parallelogram-axis assumption the singular surface of this small example
    robot still crosses its reachable set 10-13 mm off the axis towards +y
    (see the figure of :mod:`parakin.viz.schoenflies_figures`).
    """
    robot = h4_example()
    sw = G.internal_singularity_sweep(robot, _random_poses(robot, 20000, seed=15))
    assert sw["reachable"].all()
    assert np.min(sw["internal_signed"]) > 0.1
    assert G.singularity_report(robot, np.zeros(4))["internal"]["rank"] == 4


def test_h4_json_api(robot):
    ik = S.ik_json(robot, SEED_POSE)
    assert ik["reachable"] and len(ik["joints"]) == 4
    jac = S.inverse_jacobian_json(robot, np.zeros(4), 1e-3)
    assert np.array(jac["inverse_jacobian"]).shape == (4, 4) and jac["condition_number"] == pytest.approx(8.559, abs=1e-3)
    fk = F.fk_all_json(robot, S.inverse_kinematics(robot, SEED_POSE)[0])
    assert fk["count"] == 8 and fk["real_count"] == 2 and len(fk["solutions"]) == 8
    assert {"pose", "real", "residual"} <= set(fk["solutions"][0])
    assert robot.to_json()["architecture"] == "h4"


def _seed_example(example_id):
    from parakin.examples import schoenflies as ex

    return {e.id: e for e in ex.EXAMPLES}[example_id].evaluate()


@pytest.mark.parametrize("example_id", ["h4-ik-seed-pose", "h4-fk-real-roots", "h4-fk-expected-mode",
                                        "h4-fk-second-mode", "h4-fk-real-count", "h4-inverse-jacobian-origin",
                                        "h4-condition-origin"])
def test_seed_002_examples_agree(example_id):
    """Seed 002 sec. 3.2.2-3.6 numbers through parakin.examples.schoenflies (the public API): IK of the
    seed pose, the two real FK roots and their poses, the inverse Jacobian and 8.56 at the origin."""
    row = _seed_example(example_id)
    assert row["agrees"] and not row["known_discrepancy"], row


def test_seed_002_examples_that_are_not_reproducible():
    """Sec. 3.2.2's "twelve solutions": the exact count is 8 (see test_fk_seed_example_all_modes);
    sec. 3.5's 23 m/s^2 and 2.5 rad/s^2: at rest the relation gives 7.5 m/s^2 and 1250 rad/s^2 (see
    test_accelerations_finite_differences).  Both are registered as known discrepancies with what is right."""
    count = _seed_example("h4-fk-complex-count")
    assert count["published"] == 12 and count["computed"] == 8 and count["known_discrepancy"] and not count["agrees"]
    acc = _seed_example("h4-acceleration-example")
    np.testing.assert_allclose(acc["computed"], [7.5, 1250.0], rtol=1e-12)
    assert acc["known_discrepancy"] and not acc["agrees"]


@pytest.mark.parametrize("example_id", ["h4-symmetric-internal-singularity", "h4-nonsymmetric-no-internal-singularity"])
def test_seed_001_h4_arrangement_claims(example_id):
    """Seed 001 sec. III-B: the symmetric H4 has internal singularities in its central workspace, the
    non-symmetric one (seed 002's robot) has none there."""
    row = _seed_example(example_id)
    assert row["agrees"] and not row["known_discrepancy"], row
