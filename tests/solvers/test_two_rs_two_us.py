"""All assembly modes of the 2RS-2US structure (seed 000, thesis sec. 3.2.1, eqs. (3.1)-(3.9); issue #9).

The seed gives no numeric instance for sec. 3.2.1, only the generic count ("up to
32 platform poses", Innocenti): the tests check that count on random instances,
the recovery of the generating pose, and the completeness of the real solutions
against Newton's method from many random starts (two independent Newton codes:
scipy's hybrid method on the closure equations, and the robot's own
``BRRPSMode.forward_kinematics``).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import root
from scipy.spatial.transform import Rotation

from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_exp
from parakin.model.loading import load_robot
from parakin.solvers import two_rs_two_us as trs
from parakin.solvers.start_systems import main as start_systems_main
from parakin.solvers.study import pose_to_study, quat_matrix


def random_instance(rng: np.random.Generator):
    """A random real 2RS-2US instance and the pose that generated its leg lengths."""
    a = rng.uniform(-1, 1, (4, 3))
    b = rng.uniform(-0.5, 0.5, (4, 3))
    w = rng.normal(size=(2, 3))
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    q = rng.normal(size=4)
    q = q / np.linalg.norm(q) * np.sign(q[0])
    p = rng.normal(size=3) * 0.3 + np.array([0.0, 0.0, 1.0])
    v = p + b @ quat_matrix(q).T - a
    a[:2] += np.sum(v[:2] * w, axis=1)[:, None] * w  # put a_j on the plane of leg j
    ell = np.linalg.norm(p + b @ quat_matrix(q).T - a, axis=1)
    return a, w, b, ell, p, q


def contains(position, quaternion, p, q, tol=1e-7) -> bool:
    return bool(np.any(np.all(np.abs(position - p) < tol, axis=1) & np.all(np.abs(quaternion - q) < tol, axis=1)))


def test_quadrics_match_closure_equations():
    """Sphere and plane quadrics equal ``(E.E)(|v|^2 - l^2)`` and ``(E.E) v . w`` at a complex pose (sec. 3.2.1)."""
    rng = np.random.default_rng(11)
    a, b, l2, n = trs.random_parameters(rng)
    q = rng.normal(size=4) + 1j * rng.normal(size=4)
    q /= np.sqrt(np.sum(q * q))
    p = rng.normal(size=3) + 1j * rng.normal(size=3)
    scale = 0.3 - 1.7j
    x = pose_to_study(p, q) * scale
    Q = trs.quadric_matrices(a, b, l2, n)
    values = np.einsum("i,kij,j->k", x, Q, x)
    EE = np.sum(x[:4] * x[:4])
    v = p + b @ quat_matrix(q).T - a
    np.testing.assert_allclose(values[:4], EE * (np.sum(v * v, axis=1) - l2), atol=1e-12)
    np.testing.assert_allclose(values[4:6], EE * np.sum(v[:2] * n, axis=1), atol=1e-12)
    assert abs(values[6]) < 1e-12  # Study quadric
    np.testing.assert_allclose(Q, np.swapaxes(Q, -1, -2))


def test_line_coefficients_exact_and_homotopy_derivatives():
    """``Q(s)`` along a parameter line is the quadratic of ``_line_coefficients``; ``H_t``, ``H_x`` by differences."""
    rng = np.random.default_rng(12)
    p0, p1 = trs.random_parameters(rng), trs.random_parameters(rng)
    C = trs._line_coefficients(p0, p1)
    for s in (0.3 + 0.2j, -1.4 + 0.5j):
        direct = trs.quadric_matrices(*((1 - s) * u + s * v for u, v in zip(p0, p1)))
        np.testing.assert_allclose(C[0] + s * C[1] + s * s * C[2], direct, atol=1e-12)
    patch = rng.normal(size=4) + 1j * rng.normal(size=4)
    hom = trs.TwoRSTwoUSHomotopy(p0, p1, patch, gamma=np.exp(0.7j))
    x = rng.normal(size=(3, 8)) + 1j * rng.normal(size=(3, 8))
    t = np.array([0.2, 0.5, 0.9])
    H, Hx, Ht = hom.evaluate(x, t, np.arange(3))
    h = 1e-6
    Hp = hom.evaluate(x, t + h, np.arange(3))[0]
    Hm = hom.evaluate(x, t - h, np.arange(3))[0]
    np.testing.assert_allclose(Ht, (Hp - Hm) / (2 * h), rtol=1e-6, atol=1e-6)
    dx = np.zeros(8, dtype=complex)
    dx[5] = h
    fd = (hom.evaluate(x + dx, t, np.arange(3))[0] - hom.evaluate(x - dx, t, np.arange(3))[0]) / (2 * h)
    np.testing.assert_allclose(Hx[:, :, 5], fd, rtol=1e-6, atol=1e-6)


def test_shipped_start_system_has_the_generic_count():
    """The shipped start system: 32 distinct regular solutions of its instance (the seed's count)."""
    start = trs.load_start_system()
    assert start.solutions.shape == (trs.GENERIC_COUNT, 8) == (32, 8)
    hom = trs.TwoRSTwoUSHomotopy(start.parameters, start.parameters, start.patch)
    H, Hx, _ = hom.evaluate(start.solutions, np.ones(32), np.arange(32))
    assert np.max(np.abs(H)) < 1e-10
    assert np.min(np.linalg.svd(Hx, compute_uv=False)[:, -1]) > 1e-8
    z = start.solutions
    dist = np.linalg.norm(z[:, None] - z[None], axis=2) + np.eye(32) * 1e9
    assert dist.min() > 1e-4


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_instances_generic_count_and_generating_pose(seed):
    """Random real instances: 32 distinct certified solutions, the generating pose among the real ones."""
    a, w, b, ell, p, q = random_instance(np.random.default_rng(seed))
    sol = trs.two_rs_two_us_all(a, w, b, ell)
    assert sol.count == 32 and sol.complete and sol.paths_failed == 0
    assert np.all(sol.certified)
    assert contains(sol.position[sol.real], sol.quaternion[sol.real], p, q)
    assert np.max(sol.residual[sol.real]) < 1e-10
    assert np.max(sol.residual) < 1e-8
    assert np.all(np.isfinite(sol.condition))
    # Real solutions come first; complex ones carry a nonzero imaginary part.
    assert not np.any(np.diff(sol.real.astype(int)) > 0)
    assert np.all(sol.imag_norm[~sol.real] > 1e-8)
    # Every real solution satisfies the closure equations, checked directly.
    R = quat_matrix(sol.quaternion[sol.real])
    v = sol.position[sol.real][:, None] + np.einsum("mij,kj->mki", R, b) - a
    np.testing.assert_allclose(np.linalg.norm(v, axis=2), np.broadcast_to(ell, v.shape[:2]), atol=1e-10)
    np.testing.assert_allclose(np.sum(v[:, :2] * w, axis=2), 0.0, atol=1e-10)


def _newton_roots(a, w, b, ell, rng, starts):
    """Distinct real roots found by scipy's hybrid Newton from random starts (position, rotation vector)."""

    def closure(u):
        R = Rotation.from_rotvec(u[3:]).as_matrix()
        v = u[:3] + b @ R.T - a
        return np.concatenate([np.linalg.norm(v, axis=1) - ell, np.sum(v[:2] * w, axis=1)])

    roots = []
    for _ in range(starts):
        u0 = np.concatenate([rng.uniform(-2, 2, 3), Rotation.random(random_state=rng).as_rotvec()])
        res = root(closure, u0, method="hybr", options={"xtol": 1e-13})
        if res.success and np.max(np.abs(closure(res.x))) < 1e-10:
            qq = Rotation.from_rotvec(res.x[3:]).as_quat(scalar_first=True)
            qq *= np.sign(qq[0]) if qq[0] != 0 else 1.0
            roots.append(np.concatenate([res.x[:3], qq]))
    return np.array(roots).reshape(-1, 7)


def test_every_real_root_newton_finds_is_among_ours():
    """Newton (scipy hybr) from 200 random starts on 2 random instances finds nothing we miss."""
    rng = np.random.default_rng(21)
    total = 0
    for _ in range(2):
        a, w, b, ell, _, _ = random_instance(rng)
        sol = trs.two_rs_two_us_all(a, w, b, ell)
        assert sol.complete
        roots = _newton_roots(a, w, b, ell, rng, 100)
        assert roots.shape[0] > 0
        for r in roots:
            assert contains(sol.position[sol.real], sol.quaternion[sol.real], r[:3], r[3:], tol=1e-6)
        total += len({tuple(np.round(r, 6)) for r in roots})
    assert total >= 2


def test_catalog_4brrps_mode_against_robot_newton():
    """4-bRRPS, clutches 1-2 locked at a generic pose: every pose ``BRRPSMode.forward_kinematics`` reaches is ours."""
    robot = load_robot("4brrps")
    pose = Pose(np.array([0.02, -0.01, 0.31]), so3_exp(np.array([0.05, -0.03, 0.1])))
    angles = robot.configuration(pose).angles
    mode = robot.mode((0, 1), angles[[0, 1]])
    joints = mode.inverse_kinematics(pose).joints
    payload, ok = trs.two_rs_two_us_report(mode, joints)
    assert ok and payload["complete"] and payload["count"] == 32
    real = [s for s in payload["solutions"] if s["real"]]
    assert len(real) == payload["real_count"] >= 1
    pos = np.array([s["pose"]["position"] for s in real])
    rng = np.random.default_rng(4)
    n = 400
    guesses = Pose(pose.position + rng.normal(scale=0.15, size=(n, 3)), so3_exp(rng.normal(scale=0.6, size=(n, 3))))
    fk = mode.forward_kinematics(np.broadcast_to(joints, (n, 4)), guesses, max_iter=60)
    assert np.count_nonzero(fk.converged) > 10
    found = fk.pose.position[fk.converged]
    for p in found:
        assert np.min(np.linalg.norm(pos - p, axis=1)) < 1e-7
    # The generating pose is one of the real solutions.
    assert np.min(np.linalg.norm(pos - pose.position, axis=1)) < 1e-9


def test_report_payload_keys_and_json():
    """The ``fk --all`` payload has the keys of docs/fk_all.md and is JSON-serialisable."""
    robot = load_robot("4brrps")
    mode = robot.mode("locked-3-4")
    joints = mode.inverse_kinematics(robot.home).joints
    payload, ok = trs.two_rs_two_us_report(mode, joints)
    json.dumps(payload)
    assert ok and payload["status"] == "ok"
    for key in ("status", "joints", "family", "locked", "locked_angles", "generic_count", "count", "real_count",
                "solutions", "complete", "paths_failed", "paths_at_infinity", "passes"):
        assert key in payload
    assert payload["family"] == "2rs-2us" and payload["generic_count"] == 32 and payload["locked"] == [3, 4]
    for s in payload["solutions"]:
        assert {"pose", "real", "residual", "condition", "certified"} <= set(s)
        assert ("limits" in s) == s["real"] and ("pose_imag" in s) == (not s["real"])
    # Home is a real solution (leg order of the robot mapped back correctly).
    home = robot.home.position
    pos = np.array([s["pose"]["position"] for s in payload["solutions"] if s["real"]])
    assert np.min(np.linalg.norm(pos - home, axis=1)) < 1e-9
    with pytest.raises(ValueError, match="joints"):
        trs.two_rs_two_us_report(mode, joints[:3])


def test_parallel_locked_axes_are_non_generic():
    """Opposite legs 1, 3 locked at the catalog home: parallel leg planes, solutions at infinity, not complete.

    The home angles of legs 1 and 3 differ by 180 deg (the planes are parallel),
    a non-generic geometry: paths diverge, ``complete`` is false and the
    payload says how many paths went to infinity instead of claiming 32.
    """
    robot = load_robot("4brrps")
    mode = robot.mode("locked-1-3")
    payload, ok = trs.two_rs_two_us_report(mode, mode.inverse_kinematics(robot.home).joints)
    assert not ok and not payload["complete"]
    assert payload["count"] < 32 and payload["paths_at_infinity"] > 0
    assert payload["status"].startswith("incomplete")


def test_input_errors():
    a, w, b, ell, _, _ = random_instance(np.random.default_rng(5))
    with pytest.raises(ValueError, match="leg_lengths"):
        trs.two_rs_two_us_all(a, w, b, -ell)
    with pytest.raises(ValueError, match="axes"):
        trs.two_rs_two_us_all(a, np.zeros((2, 3)), b, ell)
    with pytest.raises(ValueError, match="base_points"):
        trs.two_rs_two_us_all(a[:3], w, b, ell)


def test_regeneration_command_and_retracking(tmp_path):
    """``python -m parakin.solvers.start_systems 2rs-2us --output F`` writes a start system that solves as well."""
    out = tmp_path / "2rs2us.npz"
    assert start_systems_main(["2rs-2us", "--output", str(out), "--seed", "7", "--extra-loops", "1"]) == 0
    start = trs.read_start_system(out)
    assert start.solutions.shape == (32, 8)
    a, w, b, ell, p, q = random_instance(np.random.default_rng(8))
    sol = trs.two_rs_two_us_all(a, w, b, ell, start_system=start, seed=3)
    assert sol.count == 32 and sol.complete
    assert contains(sol.position[sol.real], sol.quaternion[sol.real], p, q)
    # A start system missing solutions is completed by re-tracking through random instances.
    partial = trs.StartSystem(*start.parameters, start.patch, start.solutions[:20])
    sol = trs.two_rs_two_us_all(a, w, b, ell, start_system=partial, seed=3, max_retracks=0)
    assert sol.count == 20 and not sol.complete
    # Each pass through a random intermediate instance permutes the paths (monodromy): new solutions appear.
    sol = trs.two_rs_two_us_all(a, w, b, ell, start_system=partial, seed=3, max_retracks=2)
    assert sol.passes == 3 and 20 < sol.count <= 32
    assert np.max(sol.residual) < 1e-8


def test_five_leg_mode_is_an_input_error():
    """A 5-bRRPS mode (one locked leg) is not a 2RS-2US structure: a clear InputError (CLI exit 2)."""
    from parakin.model.errors import InputError

    robot = load_robot("5brrps")
    mode = robot.mode(robot.modes()[0])
    with pytest.raises(InputError, match="2 locked and 2 released"):
        trs.two_rs_two_us_report(mode, np.full(5, 0.3))
