"""I4 and Par4 kinematics and the complete singularity analysis of seed 001 (eqs. (2)-(16))."""

import numpy as np
import pytest

from parakin.geometry import rotvec_to_quat, quat_to_matrix
from parakin.robots import schoenflies as S
from parakin.robots import schoenflies_fk as F
from parakin.robots import schoenflies_singularity as G
from parakin.robots.h4 import h4_example, h4_symmetric
from parakin.robots.par4 import i4, par4

ROBOTS = {"par4": par4, "i4": i4, "h4": h4_example}


def _poses(robot, n, seed=0):
    """Uniform poses of the documented workspace box, keeping the reachable ones (H4's box is not all reachable)."""
    rng = np.random.default_rng(seed)
    ws = robot.workspace
    p = np.stack([rng.uniform(*ws["x"], 3 * n), rng.uniform(*ws["y"], 3 * n), rng.uniform(*ws["z"], 3 * n),
                  rng.uniform(*robot.theta_range, 3 * n)], -1)
    return p[S.inverse_kinematics(robot, p)[1]][:n]


def _rot(phi):
    return quat_to_matrix(rotvec_to_quat(phi))


def test_par4_amplification():
    """Seed 001 sec. II: rho = 4 maps the parallelogram range +-pi/4 to theta = +-pi."""
    r = par4()
    np.testing.assert_allclose(S.internal_coordinate(r, np.array([-np.pi, np.pi])), [-np.pi / 4, np.pi / 4])
    np.testing.assert_allclose(S.theta_from_internal(r, np.pi / 8), np.pi / 2)
    with pytest.raises(ValueError, match="rho"):
        par4(rho=0.0)


@pytest.mark.parametrize("name", ["par4", "i4"])
def test_ik_fk_roundtrip_and_jacobian(name):
    """IK, inverse Jacobian against finite differences, FK all modes and Newton (seed 001: "models of H4")."""
    r = ROBOTS[name]()
    poses = _poses(r, 8, seed=1)
    q, ok = S.inverse_kinematics(r, poses)
    assert ok.all()
    np.testing.assert_allclose(S.rod_residuals(r, poses, q), 0, atol=1e-14)
    J = S.inverse_jacobian(r, poses)
    fd = np.empty_like(J)
    for k in range(4):
        d = np.zeros(4)
        d[k] = 1e-6
        fd[..., k] = (S.inverse_kinematics(r, poses + d)[0] - S.inverse_kinematics(r, poses - d)[0]) / 2e-6
    np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-7)
    sol = F.forward_kinematics_all(r, q)
    # I4's plate is linear with symmetric levers: eliminant of degree 4 (4 modes); Par4: 8.
    assert np.all(sol.count == (8 if r.platform == "circular" else 4))
    assert np.nanmax(sol.residual) < 1e-9
    for b in range(len(poses)):
        real = sol.poses[b][sol.real[b]].real
        assert np.any(np.abs(real - poses[b]).max(-1) < 1e-9)
    nw = F.forward_kinematics_newton(r, q, poses + np.array([0.01, -0.01, 0.01, 0.1]))
    assert nw.converged.all()
    np.testing.assert_allclose(nw.pose, poses, atol=1e-9)


def test_par4_fk_count():
    """Par4 (circular plate) has the H4 eliminant: degree 8, 8 complex modes for generic joints."""
    r = par4()
    q, _ = S.inverse_kinematics(r, _poses(r, 5, seed=2))
    sol = F.forward_kinematics_all(r, q)
    assert np.all(sol.degree == 8) and np.all(sol.count == 8)


def test_par4_accelerations_finite_differences():
    """Seed 002 sec. 3.5 relation for revolute arms (second derivative of A_i included)."""
    r = par4()
    rng = np.random.default_rng(3)
    p0 = _poses(r, 6, seed=4)
    v = rng.normal(size=(6, 4)) * np.array([1, 1, 1, 10.0])
    a = rng.normal(size=(6, 4)) * np.array([50, 50, 50, 300.0])
    h = 1e-4

    def q_of(t):
        return S.inverse_kinematics(r, p0 + v * t + 0.5 * a * t * t)[0]

    fd = (q_of(h) - 2 * q_of(0.0) + q_of(-h)) / h**2
    np.testing.assert_allclose(S.joint_accelerations(r, p0, v, a), fd, rtol=1e-4, atol=1e-3)
    qd = S.joint_velocities(r, p0, v)
    np.testing.assert_allclose(S.pose_acceleration(r, p0, qd, S.joint_accelerations(r, p0, v, a)), a, atol=1e-8)


def _rod_rate_fd(r, pose, q, xdot_I, qdot, h=1e-7):
    """d/dt (|B_ij - A_ij|^2 / 2) by central differences of an explicit motion of all plate bodies."""
    def lengths(t):
        p = pose.copy()
        A, B = G.rod_endpoints(r, pose, q)
        A = G.rod_endpoints(r, pose, q + qdot * t)[0]
        X = pose[:3]
        v = xdot_I[:3]
        g, _, _ = S._g(r, S.internal_coordinate(r, pose[3]))
        if r.coupled_halves:
            w, eps = xdot_I[3:6], xdot_I[6]
            g_t, _, _ = S._g(r, S.internal_coordinate(r, pose[3]) + eps * t)
            local = B - X + (r.lever[:, None] * (g_t - g))[:, None, :]
            Bt = X + v * t + local @ _rot(w * t).T
        else:
            wx, wy, w1, w2, th = xdot_I[3:]
            Rbar = _rot(np.array([wx, wy, th]) * t)
            C = X + r.lever[:, None] * g
            Bt = np.empty_like(B)
            for i in range(4):
                Rk = _rot(np.array([wx, wy, (w1, w2)[r.halves[i]]]) * t)
                Ct = X + v * t + Rbar @ (C[i] - X)
                Bt[i] = Ct + (B[i] - C[i]) @ Rk.T
        d = Bt - A
        return 0.5 * np.sum(d * d, -1).reshape(8)

    return (lengths(h) - lengths(-h)) / (2 * h)


@pytest.mark.parametrize("name", ["par4", "i4", "h4"])
def test_tp_jacobian_against_rigid_motion(name):
    """Eq. (2)/(8): J_tp x_dot_I - J_act q_dot is the rate of the eight rod lengths of an explicit motion."""
    r = ROBOTS[name]()
    rng = np.random.default_rng(5)
    for pose in _poses(r, 3, seed=6):
        q, _ = S.inverse_kinematics(r, pose)
        Jtp, Jact = G.tp_jacobian(r, pose, q)
        assert Jtp.shape == ((8, 7) if r.coupled_halves else (8, 8)) and Jact.shape == (8, 4)
        xdot_I = rng.normal(size=Jtp.shape[1])
        qdot = rng.normal(size=4) * 0.1
        np.testing.assert_allclose(Jtp @ xdot_I - Jact @ qdot, _rod_rate_fd(r, pose, q, xdot_I, qdot),
                                   rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", ["par4", "i4", "h4"])
def test_block_form(name):
    """Eqs. (9)-(11): row/column operations give [[J_x, J_x^int], [0, J_int]] with J_int rows (f_i x l_i)."""
    r = ROBOTS[name]()
    poses = _poses(r, 5, seed=7)
    q, _ = S.inverse_kinematics(r, poses)
    bf = G.block_form(r, poses, q)
    assert np.abs(bf["zero"]).max() < 1e-14
    Jx, Jq = S.velocity_jacobians(r, poses, q)
    np.testing.assert_allclose(bf["J_x"], Jx, atol=1e-14)
    np.testing.assert_allclose(np.diagonal(bf["J_q"], axis1=-2, axis2=-1), Jq, atol=1e-14)
    np.testing.assert_allclose(bf["J_int"], G.internal_jacobian(r, poses, q), atol=1e-15)
    assert bf["J_int"].shape[-1] == (3 if r.coupled_halves else 4)


def test_triple_determinants_and_rank():
    """Eqs. (14)-(16): D_ijk = det(n_i, n_j, n_k); rank 3 iff some D_ijk != 0."""
    r = par4()
    J = G.internal_jacobian(r, r.home_pose)
    D = G.triple_determinants(J, normalize=False)
    for (i, j, k), d in zip(G.TRIPLES, D):
        assert d == pytest.approx(np.linalg.det(J[[i, j, k]]), rel=1e-12)
    assert np.linalg.matrix_rank(J) == 3 and np.max(np.abs(D)) > 0
    planar = J.copy()
    planar[:, 2] = 0.0  # all n_i in one plane: rank 2
    assert np.allclose(G.triple_determinants(planar), 0) and np.linalg.matrix_rank(planar) == 2
    rep = G.singularity_report(r, r.home_pose)
    assert rep["internal"]["rank"] == 3 and len(rep["internal"]["D"]) == 4 and not rep["internal"]["singular"]


@pytest.mark.parametrize("name", ["par4", "i4"])
def test_no_internal_singularity_over_workspace(name):
    """Seed 001 sec. III-B, eq. (15): with the actuators at 90 degrees the condition holds over the workspace.

    Sweep of 50 000 poses of the documented workspace (theta over +-pi):
    max |D_ijk| of unit rows stays above 0.5, and neither J_x nor J_q
    degenerates (no over- or under-mobility).
    """
    r = ROBOTS[name]()
    sw = G.internal_singularity_sweep(r, _poses(r, 50_000, seed=8), chunk=20_000)
    assert sw["reachable"].all()
    assert np.min(sw["internal"]) > 0.5
    assert np.min(np.abs(sw["det_Jx"])) > 1e-3 and np.min(np.abs(sw["det_Jq"])) > 1e-2


def test_symmetric_h4_versus_par4_at_home():
    """Same 90-degree arrangement, different plate: H4 (4x4, uncoupled bars) singular, Par4 (4x3) not."""
    assert G.singularity_report(h4_symmetric(), np.zeros(4))["internal"]["singular"]
    assert not G.singularity_report(par4(), par4().home_pose)["internal"]["singular"]


def test_sweep_shape_and_unreachable():
    r = par4()
    poses = np.concatenate([_poses(r, 6, seed=9), [[0, 0, 5.0, 0]]]).reshape(7, 4)
    sw = G.internal_singularity_sweep(r, poses.reshape(7, 1, 4))
    assert sw["internal"].shape == (7, 1)
    assert not sw["reachable"][-1, 0] and np.isnan(sw["internal"][-1, 0])
    assert G.singularity_report(r, np.array([0, 0, 5.0, 0]))["reachable"] is False


def test_json_descriptions():
    for make in (par4, i4):
        d = make().to_json()
        assert d["coupled_halves"] and len(d["rod_lengths"]) == 4
    fk = F.fk_newton_json(par4(), S.inverse_kinematics(par4(), par4().home_pose)[0])
    assert fk["converged"]


def test_singular_loci_figure(tmp_path):
    """Figure of the internal singular loci (PNG) for the symmetric H4 and Par4."""
    from parakin.viz.schoenflies_figures import internal_singularity_slice, plot_internal_singular_loci

    out = plot_internal_singular_loci([h4_symmetric(), par4()], tmp_path / "loci.png", n=21)
    assert out.exists() and out.stat().st_size > 1000
    X, Y, sw = internal_singularity_slice(h4_symmetric(), -0.025, 0.0, n=21)
    row = sw["internal"][10]  # y = 0: on the singular locus of the symmetric H4
    assert np.nanmax(row) < 1e-12


def test_benchmark_quick():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_schoenflies.py"
    spec = importlib.util.spec_from_file_location("bench_schoenflies", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rows = mod.run(quick=True)
    assert len(rows) == 2 and all({"benchmark", "parakin", "baseline", "ratio", "target", "met"} <= set(r) for r in rows)


@pytest.mark.parametrize("example_id", ["par4-amplification", "par4-no-internal-singularity"])
def test_seed_001_examples_agree(example_id):
    """Seed 001 sec. II (rho = 4 gives +-pi) and sec. III-B (eq. (15) holds over the workspace) through
    parakin.examples.schoenflies."""
    from parakin.examples import schoenflies as ex

    row = {e.id: e for e in ex.EXAMPLES}[example_id].evaluate()
    assert row["agrees"] and not row["known_discrepancy"], row


@pytest.mark.parametrize("name", ["par4", "i4", "h4"])
def test_joint_motion_equals_the_separate_relations(name):
    """joint_motion shares one IK between eq. (35) of seed 002 (velocities) and eqs. (40)-(41)
    (accelerations): it must return exactly what the separate functions return."""
    r = ROBOTS[name]()
    p = _poses(r, 50, seed=21)
    rng = np.random.default_rng(22)
    v, a = rng.normal(size=(2, 50, 4))
    q, ok, qd, qdd = S.joint_motion(r, p, v, a)
    assert ok.all()
    np.testing.assert_allclose(q, S.inverse_kinematics(r, p)[0], rtol=0, atol=0)
    np.testing.assert_allclose(qd, S.joint_velocities(r, p, v), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(qdd, S.joint_accelerations(r, p, v, a), rtol=1e-12, atol=1e-12)
