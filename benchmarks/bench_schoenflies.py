"""Schoenflies robots: internal-singularity sweep and all-solutions FK of H4 (issue #7)."""

from __future__ import annotations

import time

import numpy as np

from parakin.robots.h4 import MM, h4_example
from parakin.robots.par4 import par4
from parakin.robots.schoenflies import inverse_kinematics
from parakin.robots.schoenflies_fk import forward_kinematics_all, forward_kinematics_newton
from parakin.robots.schoenflies_singularity import internal_singularity_sweep


def _workspace_poses(robot, n, seed=0):
    rng = np.random.default_rng(seed)
    ws = robot.workspace
    return np.stack([rng.uniform(*ws["x"], n), rng.uniform(*ws["y"], n), rng.uniform(*ws["z"], n),
                     rng.uniform(*robot.theta_range, n)], -1)


def run(quick: bool = False) -> list[dict[str, str]]:
    rows: list[dict[str, str]] = []
    robot = par4()
    n = 20_000 if quick else 1_000_000
    poses = _workspace_poses(robot, n)
    t, c = time.perf_counter(), time.process_time()
    sweep = internal_singularity_sweep(robot, poses)
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    t10 = dt * 1e6 / n
    # CPU time beside the wall time: on a shared 2-core machine the wall time mostly measures the load
    rows.append({"benchmark": f"Par4 internal-singularity sweep ({n:.0e} poses, IK + J_int + D_ijk + det J_x, J_q)",
                 "parakin": f"{dt:.2f} s wall, {cpu:.2f} s CPU ({n / dt:.2e} poses/s; "
                            f"min max|D| = {np.nanmin(sweep['internal']):.3f})",
                 "baseline": "-", "ratio": "-", "target": "1e6 poses < 10 s",
                 "met": "yes" if t10 < 10 else "no"})

    h4 = h4_example()
    m = 20 if quick else 300
    rng = np.random.default_rng(1)
    p = np.stack([rng.uniform(-5, 5, m) * MM, rng.uniform(-5, 5, m) * MM, rng.uniform(-40, -10, m) * MM,
                  rng.uniform(-np.pi / 4, np.pi / 4, m)], -1)
    q, _ = inverse_kinematics(h4, p)
    forward_kinematics_all(h4, q[:2])  # warm up flint
    t = time.perf_counter()
    sol = forward_kinematics_all(h4, q)
    dt = time.perf_counter() - t
    # Baseline: Newton from 50 random guesses per joint vector, which finds only some real modes.
    guesses = np.stack([rng.uniform(-0.03, 0.03, 50), rng.uniform(-0.03, 0.03, 50), rng.uniform(-0.08, 0.03, 50),
                        rng.uniform(-np.pi, np.pi, 50)], -1)
    t = time.perf_counter()
    nw = forward_kinematics_newton(h4, np.repeat(q[:, None, :], 50, 1), guesses[None])
    dtn = time.perf_counter() - t
    rows.append({"benchmark": f"H4 all-solutions FK (degree-8 eliminant, flint roots, Newton polish), {m} joint vectors",
                 "parakin": f"{m / dt:.0f} FK/s (8 modes each: {np.mean(sol.count == 8) * 100:.0f}%)",
                 "baseline": f"{m / dtn:.0f} FK/s Newton from 50 starts ({nw.converged.mean() * 100:.0f}% of starts converge, "
                             f"real modes only)",
                 "ratio": f"{(m / dt) / (m / dtn):.2f}x", "target": "-", "met": "-"})
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
