"""Tests of all-solutions forward kinematics of the Gough-Stewart platform (issue #9)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from parakin.solvers.allsolutions import (
    AllSolutions,
    _track,
    forward_kinematics_all,
    forward_kinematics_all_many,
)
from parakin.solvers.start_systems import load_start_system

# Dietmeier's instance (Advances in Robot Kinematics 1998), copied from
# ../shared/benchmarks/dietmeier.yaml: 40 real assembly modes.
DIETMEIER_BASE = np.array(
    [
        [0.0, 0.0, 0.0],
        [1.107915, 0.0, 0.0],
        [0.549094, 0.756063, 0.0],
        [0.735077, -0.223935, 0.525991],
        [0.514188, -0.526063, -0.368418],
        [0.590473, 0.094733, -0.205018],
    ]
)
DIETMEIER_PLATFORM = np.array(
    [
        [0.0, 0.0, 0.0],
        [0.542805, 0.0, 0.0],
        [0.956919, -0.528915, 0.0],
        [0.665885, -0.353482, 1.402538],
        [0.478359, 1.158742, 0.107672],
        [-0.137087, -0.235121, 0.353913],
    ]
)
DIETMEIER_LENGTHS = np.array([1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071])


def _ik(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Independent inverse kinematics l_i = |p + R b_i - a_i| (R from scipy, scalar-last)."""
    R = Rotation.from_quat(q[..., [1, 2, 3, 0]]).as_matrix()
    return np.linalg.norm(p[..., None, :] + np.einsum("...ij,kj->...ki", R, b) - a, axis=-1)


def _pose_distance(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Pairwise distances of (complex) poses, invariant under the sign of the quaternion."""
    dp = np.linalg.norm(p[:, None] - p[None], axis=2)
    dq = np.minimum(np.linalg.norm(q[:, None] - q[None], axis=2), np.linalg.norm(q[:, None] + q[None], axis=2))
    d = dp + dq
    np.fill_diagonal(d, np.inf)
    return d


def _random_robot(rng: np.random.Generator, family: str = "6-6") -> tuple[np.ndarray, ...]:
    a = rng.uniform(-1, 1, (6, 3))
    b = rng.uniform(-0.6, 0.6, (6, 3))
    if family in ("6-3", "3-3"):
        b[[1, 3, 5] if family == "6-3" else [2, 4, 0]] = b[[0, 2, 4] if family == "6-3" else [1, 3, 5]]
    if family in ("3-6", "3-3"):
        a[[1, 3, 5]] = a[[0, 2, 4]]
    perm = rng.permutation(6)
    a, b = a[perm], b[perm]
    q = rng.normal(size=4)
    q = q / np.linalg.norm(q) * np.sign(q[0])
    p = rng.normal(size=3) * 0.3 + [0.0, 0.0, 1.0]
    return a, b, _ik(p, q, a, b), p, q


def _check_recovers(sol: AllSolutions, p: np.ndarray, q: np.ndarray) -> None:
    d = np.linalg.norm(sol.position - p, axis=1) + np.minimum(
        np.linalg.norm(sol.quaternion - q, axis=1), np.linalg.norm(sol.quaternion + q, axis=1)
    )
    i = int(np.argmin(d))
    assert d[i] < 1e-9 and sol.real[i]


def _check_independent_ik(sol: AllSolutions, a: np.ndarray, b: np.ndarray, lengths: np.ndarray, tol: float) -> None:
    r = sol.real
    err = np.abs(_ik(sol.position[r], sol.quaternion[r], a, b) - lengths)
    assert np.max(err) < tol
    np.testing.assert_allclose(np.linalg.norm(sol.quaternion[r], axis=1), 1.0, atol=1e-14)
    assert np.all(sol.quaternion[r][:, 0] >= 0)


def test_dietmeier_has_40_distinct_real_certified_solutions() -> None:
    """Issue #9: Dietmeier's 6-6 instance, 40 real solutions, leg-length residuals below 1e-12."""
    sol = forward_kinematics_all(DIETMEIER_BASE, DIETMEIER_PLATFORM, DIETMEIER_LENGTHS, certify=True)
    assert sol.family == "6-6" and sol.generic_count == 40
    assert sol.count == 40 and sol.real_count == 40
    assert sol.complete and sol.paths_failed == 0
    assert np.all(sol.certified)
    assert np.all(sol.residual < 1e-12)
    _check_independent_ik(sol, DIETMEIER_BASE, DIETMEIER_PLATFORM, DIETMEIER_LENGTHS, 1e-12)
    assert np.min(_pose_distance(sol.position, sol.quaternion)) > 1e-6
    assert np.all(np.isfinite(sol.condition)) and np.all(sol.condition >= 1.0)


def test_dietmeier_same_solutions_through_an_intermediate_instance() -> None:
    """Re-tracking via a random complex instance (deliverable 3) reaches the same 40 solutions."""
    start = load_start_system("6-6")
    target = (
        DIETMEIER_BASE[None].astype(complex),
        DIETMEIER_PLATFORM[None].astype(complex),
        (DIETMEIER_LENGTHS**2)[None].astype(complex),
    )
    x, status, _, _ = _track(start, target, np.random.default_rng(7), None, via=True)
    good = status == 0
    assert np.count_nonzero(good) >= 38
    from parakin.solvers.study import study_to_pose

    p, q = study_to_pose(x[good])
    ref = forward_kinematics_all(DIETMEIER_BASE, DIETMEIER_PLATFORM, DIETMEIER_LENGTHS)
    for pi, qi in zip(p.real, q.real):
        d = np.linalg.norm(ref.position - pi, axis=1) + np.linalg.norm(ref.quaternion - qi, axis=1)
        assert np.min(d) < 1e-7


def test_random_6_6_instances_have_40_solutions_and_recover_the_pose() -> None:
    """Random real 6-6 robots, leg lengths from a known pose by direct IK: 40 finite solutions."""
    rng = np.random.default_rng(2024)
    robots = [_random_robot(rng) for _ in range(4)]
    a, b, lengths = (np.stack([r[i] for r in robots]) for i in range(3))
    sols = forward_kinematics_all_many(a, b, lengths)
    for sol, (ai, bi, li, p, q) in zip(sols, robots):
        assert sol.count == 40 and sol.complete
        assert np.all(np.isfinite(sol.position)) and np.all(np.isfinite(sol.quaternion))
        _check_recovers(sol, p, q)
        _check_independent_ik(sol, ai, bi, li, 1e-9)
        assert sol.real_count % 2 == 0  # 40 - real_count complex solutions in conjugate pairs
        # Each complex solution has its conjugate: same real part, opposite imaginary part.
        c = ~sol.real
        re = np.concatenate([sol.position[c], sol.quaternion[c]], axis=1)
        im = np.concatenate([sol.position_imag[c], sol.quaternion_imag[c]], axis=1)
        d = np.linalg.norm(re[:, None] - re[None], axis=2) + np.linalg.norm(im[:, None] + im[None], axis=2)
        assert np.all(np.min(d, axis=1) < 1e-8)
        assert np.all(sol.imag_norm[c] > 1e-8) and np.all(sol.imag_norm[sol.real] == 0)


@pytest.mark.parametrize("family, expected_family", [("6-3", "6-3"), ("3-6", "6-3"), ("3-3", "3-3")])
def test_degenerate_families_have_16_solutions(family: str, expected_family: str) -> None:
    """Seed 000 (thesis) sec. 5.2: "at most sixteen end-effector poses" of the 6-3 platform.

    The generic count is reached, so "at most" is attained by random robots. The
    octahedral 3-3 platform has the same count (16, in mirror pairs); the 3-6
    platform is the inverse of a 6-3.
    """
    rng = np.random.default_rng({"6-3": 1, "3-6": 2, "3-3": 3}[family])
    for _ in range(2):
        a, b, lengths, p, q = _random_robot(rng, family)
        sol = forward_kinematics_all(a, b, lengths)
        assert sol.family == expected_family
        assert sol.count == 16 and sol.complete and sol.paths_failed == 0
        _check_recovers(sol, p, q)
        _check_independent_ik(sol, a, b, lengths, 1e-9)
        pc = sol.position + 1j * sol.position_imag
        qc = sol.quaternion + 1j * sol.quaternion_imag
        assert np.min(_pose_distance(pc, qc)) > 1e-8


def test_6_6_start_system_on_6_3_data_is_honest() -> None:
    """Forcing the 6-6 system on a 6-3 robot finds its 16 poses but cannot claim completeness."""
    rng = np.random.default_rng(1)
    a, b, lengths, p, q = _random_robot(rng, "6-3")
    sol = forward_kinematics_all(a, b, lengths, family="6-6", max_retracks=0)
    assert sol.count == 16 and not sol.complete
    assert sol.paths_failed == 24
    _check_recovers(sol, p, q)


def test_json_output() -> None:
    rng = np.random.default_rng(9)
    a, b, lengths, _, _ = _random_robot(rng)
    sol = forward_kinematics_all(a, b, lengths)
    out = json.loads(json.dumps(sol.to_json()))
    assert set(out) >= {"count", "real_count", "solutions", "complete", "paths_failed"}
    assert out["count"] == len(out["solutions"]) == 40
    assert out["real_count"] == sum(s["real"] for s in out["solutions"])
    for s in out["solutions"]:
        assert len(s["pose"]["position"]) == 3 and len(s["pose"]["quaternion"]) == 4
        assert {"real", "residual", "condition"} <= set(s)
        assert ("imag_norm" in s) == (not s["real"])


def test_misuse_raises_value_error() -> None:
    a, b, lengths = DIETMEIER_BASE, DIETMEIER_PLATFORM, DIETMEIER_LENGTHS
    with pytest.raises(ValueError, match="shape"):
        forward_kinematics_all(a[:5], b, lengths)
    with pytest.raises(ValueError, match="positive"):
        forward_kinematics_all(a, b, -lengths)
    with pytest.raises(ValueError, match="family"):
        forward_kinematics_all(a, b, lengths, family="6-4")
    with pytest.raises(ValueError, match="family"):
        forward_kinematics_all(a, b, lengths, family="6-3")
    with pytest.raises(ValueError, match="finite"):
        forward_kinematics_all(a, b, lengths * np.nan)


def _benchmark_instance(index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Instance ``index`` of benchmarks/bench_fk_all.py's 100 random 6-6 robots (same generator, seed 99)."""
    n = 100
    rng = np.random.default_rng(99)
    a = rng.uniform(-1, 1, (n, 6, 3))
    b = rng.uniform(-0.6, 0.6, (n, 6, 3))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.normal(size=(n, 3)) * 0.3 + [0.0, 0.0, 1.0]
    return a[index], b[index], _ik(p[index], q[index], a[index], b[index])


def test_missing_solution_is_recovered_by_re_tracking() -> None:
    """Deliverable 3: on this instance one of the 40 paths fails (39 found); re-tracking through a
    random intermediate instance recovers the 40th.

    (Instance 61, where the former RK4 tracker let two paths end silently at one regular
    solution, is solved in one pass by the series predictor; a silent jump and a failed path
    are caught by the same count of distinct regular solutions.)
    """
    a, b, lengths = _benchmark_instance(51)
    once = forward_kinematics_all(a, b, lengths, max_retracks=0)
    assert once.paths_failed == 1 and once.count == 39 and not once.complete
    sol = forward_kinematics_all(a, b, lengths)
    assert sol.count == 40 and sol.complete and sol.passes == 2 and sol.paths_at_infinity == 0
    _check_independent_ik(sol, a, b, lengths, 1e-9)
