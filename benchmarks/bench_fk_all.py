"""Benchmark of issue #9: all assembly modes of the Gough-Stewart platform by homotopy continuation.

Side by side in one run: parakin's all-solutions forward kinematics (parameter
homotopy, 40 paths) for Dietmeier's 6-6 instance and for random 6-6 instances,
against Newton's method from many random starting poses run until it stops
finding new roots (the usual workaround), with the published 346 s of an
interval branch-and-prune solver on one core as a reference line; and the
2RS-2US structure of the 4-bRRPS (32 paths, seed 000 sec. 3.2.1) on random
instances against the same Newton multistart on its closure quadrics.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import yaml

from parakin.solvers.allsolutions import forward_kinematics_all, forward_kinematics_all_many
from parakin.solvers import two_rs_two_us
from parakin.solvers.study import pose_to_study, quadric_matrices, quat_matrix, study_system, study_to_pose

DIETMEIER = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "dietmeier.yaml"
PUBLISHED_INTERVAL_S = 346.0
TARGET_MS = 100.0
ALGORITHM_LIMIT_MS = (1.0, 3.0)


def _dietmeier() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    try:
        data = yaml.safe_load(DIETMEIER.read_text())
        return np.array(data["base_points"]), np.array(data["platform_points"]), np.array(data["leg_lengths"])
    except OSError:
        # Same numbers as the shared file (Dietmeier 1998), for a checkout without ../shared.
        base = [[0, 0, 0], [1.107915, 0, 0], [0.549094, 0.756063, 0], [0.735077, -0.223935, 0.525991],
                [0.514188, -0.526063, -0.368418], [0.590473, 0.094733, -0.205018]]
        plat = [[0, 0, 0], [0.542805, 0, 0], [0.956919, -0.528915, 0], [0.665885, -0.353482, 1.402538],
                [0.478359, 1.158742, 0.107672], [-0.137087, -0.235121, 0.353913]]
        lengths = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071]
        return np.array(base, float), np.array(plat, float), np.array(lengths)


def _random_instances(n: int, seed: int = 99) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1, 1, (n, 6, 3))
    b = rng.uniform(-0.6, 0.6, (n, 6, 3))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.normal(size=(n, 3)) * 0.3 + [0.0, 0.0, 1.0]
    w, x, y, z = q.T
    R = np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )
    lengths = np.linalg.norm(p[:, None] + np.einsum("nij,nkj->nki", R, b) - a, axis=2)
    return a, b, lengths


def _random_2rs2us(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A random real 2RS-2US instance ``(base_points, axes, platform_points, leg_lengths)`` with a real pose."""
    a = rng.uniform(-1, 1, (4, 3))
    b = rng.uniform(-0.5, 0.5, (4, 3))
    w = rng.normal(size=(2, 3))
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    p = rng.normal(size=3) * 0.3 + [0.0, 0.0, 1.0]
    R = quat_matrix(q).real
    v = p + b @ R.T - a
    a[:2] += np.sum(v[:2] * w, axis=1)[:, None] * w
    return a, w, b, np.linalg.norm(p + b @ R.T - a, axis=1)


def newton_multistart(
    a: np.ndarray,
    b: np.ndarray,
    lengths: np.ndarray,
    rng: np.random.Generator,
    batch: int = 500,
    patience: int = 3,
    budget_s: float = 20.0,
) -> tuple[int, float, int]:
    """Newton from random real starting poses until ``patience`` batches bring no new root.

    Real Newton iterations on the same polynomial system (Study coordinates,
    per-start real chart ``c . E = 1``), vectorised over a batch of starts;
    starts are uniform orientations and positions in a box that contains every
    assembly mode. Returns (distinct real roots, seconds, starts used).
    """
    Q = quadric_matrices(a, b, lengths**2).real
    box = float(np.max(lengths) + np.max(np.linalg.norm(a, axis=1)) + np.max(np.linalg.norm(b, axis=1)))
    return _newton_multistart_quadrics(Q, box, rng, batch, patience, budget_s)


def _newton_multistart_quadrics(
    Q: np.ndarray, box: float, rng: np.random.Generator, batch: int, patience: int, budget_s: float
) -> tuple[int, float, int]:
    """:func:`newton_multistart` on any 7 real Study-coordinate quadrics ``Q`` (7, 8, 8)."""
    roots = np.zeros((0, 7))
    quiet, starts = 0, 0
    t0 = time.perf_counter()
    while quiet < patience and time.perf_counter() - t0 < budget_s:
        q = rng.normal(size=(batch, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        x = pose_to_study(rng.uniform(-box, box, (batch, 3)), q).real
        chart = x[:, :4] / np.sum(x[:, :4] ** 2, axis=1, keepdims=True)
        with np.errstate(all="ignore"):
            for _ in range(30):
                F, J = study_system(x, Q, chart)
                try:
                    x = x - np.linalg.solve(J, F[..., None])[..., 0]
                except np.linalg.LinAlgError:
                    x = x - (np.linalg.pinv(J) @ F[..., None])[..., 0]
            F, _ = study_system(x, Q, chart)
        ok = np.all(np.isfinite(x), axis=1) & (np.max(np.abs(F), axis=1) < 1e-10)
        starts += batch
        if not np.any(ok):
            quiet += 1
            continue
        p, qq = study_to_pose(x[ok])
        cand = np.concatenate([p.real, qq.real], axis=1)
        before = roots.shape[0]
        flip = np.concatenate([np.ones(3), -np.ones(4)])  # q and -q are the same pose (w = 0 ones)
        for c in cand:
            if roots.shape[0] == 0 or min(
                np.min(np.linalg.norm(roots - c, axis=1)), np.min(np.linalg.norm(roots - flip * c, axis=1))
            ) > 1e-6:
                roots = np.vstack([roots, c])
        quiet = 0 if roots.shape[0] > before else quiet + 1
    return roots.shape[0], time.perf_counter() - t0, starts


def run(quick: bool = False) -> list[dict[str, str]]:
    """Benchmark rows (see the benchmark contract)."""
    a, b, lengths = _dietmeier()
    forward_kinematics_all(a, b, lengths)  # warm-up: loads the start system
    times, cpu = [], []
    for _ in range(3 if quick else 15):
        t0, c0 = time.perf_counter(), time.process_time()
        sol = forward_kinematics_all(a, b, lengths)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    # The best of the repeats (the usual estimator on a shared machine) and the CPU time
    # of this process, which other processes competing for the cores inflate much less.
    ms = 1e3 * float(np.min(times))
    ms_median = 1e3 * float(np.median(times))
    ms_cpu = 1e3 * float(np.median(cpu))
    t0 = time.perf_counter()
    cert = forward_kinematics_all(a, b, lengths, certify=True)
    ms_cert = 1e3 * (time.perf_counter() - t0)

    rng = np.random.default_rng(5)
    n_found, newton_s, n_starts = newton_multistart(a, b, lengths, rng, budget_s=1.0 if quick else 60.0)

    n_inst = 5 if quick else 100
    ra, rb, rl = _random_instances(n_inst)
    t0 = time.perf_counter()
    many = forward_kinematics_all_many(ra, rb, rl)
    batch_ms = 1e3 * (time.perf_counter() - t0) / n_inst
    t0 = time.perf_counter()
    single = [forward_kinematics_all(ra[i], rb[i], rl[i]) for i in range(n_inst)]
    single_ms = 1e3 * (time.perf_counter() - t0) / n_inst
    complete = sum(s.complete for s in many)
    real_hc = np.array([s.real_count for s in single])

    n_newton = 3 if quick else 20
    newton_found, newton_time = [], []
    for i in range(n_newton):
        k, secs, _ = newton_multistart(ra[i], rb[i], rl[i], rng, batch=200, budget_s=0.5 if quick else 10.0)
        newton_found.append(k)
        newton_time.append(secs)
    frac = np.sum(newton_found) / max(1, np.sum(real_hc[:n_newton]))

    # The 2RS-2US structure (4-bRRPS clutch mode): 32 paths per instance.
    n_2rs = 3 if quick else 20
    inst = [_random_2rs2us(np.random.default_rng(1000 + i)) for i in range(n_2rs)]
    two_rs_two_us.two_rs_two_us_all(*inst[0])  # warm-up: loads the start system
    t0 = time.perf_counter()
    sols = [two_rs_two_us.two_rs_two_us_all(*x) for x in inst]
    ms_2rs = 1e3 * (time.perf_counter() - t0) / n_2rs
    complete_2rs = sum(s.complete and s.count == 32 for s in sols)
    found_2rs, time_2rs = [], []
    for x in inst:
        Q2 = two_rs_two_us.quadric_matrices(x[0], x[2], x[3] ** 2, x[1]).real
        box = float(np.max(x[3]) + np.max(np.linalg.norm(x[0], axis=1)) + np.max(np.linalg.norm(x[2], axis=1)))
        k, secs, _ = _newton_multistart_quadrics(Q2, box, rng, 200, 3, 0.5 if quick else 10.0)
        found_2rs.append(k)
        time_2rs.append(secs)
    frac_2rs = np.sum(found_2rs) / max(1, sum(s.real_count for s in sols))

    lo, hi = ALGORITHM_LIMIT_MS
    return [
        {
            "benchmark": "FK all solutions, Dietmeier 6-6 (40 real), one robot",
            "parakin": (
                f"{ms:.1f} ms best, {ms_median:.1f} ms median wall, {ms_cpu:.1f} ms CPU "
                f"({sol.count} found, {sol.real_count} real, complete={sol.complete})"
            ),
            "baseline": f"Newton multistart: {newton_s:.2f} s for {n_found}/40 roots ({n_starts} starts, until no new root)",
            "ratio": f"{1e3 * newton_s / ms:.2g}x",
            "target": f"< {TARGET_MS:.0f} ms",
            "met": "yes" if ms < TARGET_MS and sol.count == 40 else "no",
        },
        {
            "benchmark": "FK all solutions, Dietmeier, vs interval branch-and-prune",
            "parakin": f"{ms:.1f} ms ({ms_cert:.1f} ms with alpha-test certification: {int(cert.certified.sum())}/40)",
            "baseline": f"{PUBLISHED_INTERVAL_S:.0f} s (published, one core)",
            "ratio": f"{1e3 * PUBLISHED_INTERVAL_S / ms:.0f}x",
            "target": "-",
            "met": "-",
        },
        {
            "benchmark": f"FK all solutions, {n_inst} random 6-6 instances, per instance",
            "parakin": f"{batch_ms:.1f} ms batched, {single_ms:.1f} ms one by one ({complete}/{n_inst} complete with 40)",
            "baseline": (
                f"Newton multistart ({n_newton} instances): {np.mean(newton_time) * 1e3:.0f} ms, "
                f"{100 * frac:.0f}% of the real roots, no complex ones"
            ),
            "ratio": f"{np.mean(newton_time) * 1e3 / single_ms:.2g}x",
            "target": "-",
            "met": "-",
        },
        {
            "benchmark": f"FK all solutions, 2RS-2US (4-bRRPS mode, 32 paths), {n_2rs} random instances, per instance",
            "parakin": f"{ms_2rs:.1f} ms, certified ({complete_2rs}/{n_2rs} complete with 32)",
            "baseline": (
                f"Newton multistart: {np.mean(time_2rs) * 1e3:.0f} ms, "
                f"{100 * frac_2rs:.0f}% of the real roots, no complex ones"
            ),
            "ratio": f"{np.mean(time_2rs) * 1e3 / ms_2rs:.2g}x",
            "target": "-",
            "met": "-",
        },
        {
            "benchmark": "Dietmeier: distance to the algorithmic limit (40 paths, compiled tracker)",
            "parakin": f"{ms:.1f} ms (numpy, Python loop over steps)",
            "baseline": f"{lo:.0f}-{hi:.0f} ms (issue #9 estimate)",
            "ratio": f"{ms / hi:.0f}-{ms / lo:.0f}x slower",
            "target": f"{lo:.0f}-{hi:.0f} ms (later issue)",
            "met": "no" if ms > hi else "yes",
        },
    ]


if __name__ == "__main__":
    for row in run(quick=False):
        print(" | ".join(row.values()))
