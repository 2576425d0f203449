"""Benchmarks of the 3-nSPU (issue #5): M and det M over many poses, the Fig. 5.5 sweep, the planner."""

from __future__ import annotations

import time

import numpy as np

from parakin.analysis.controllability import controllability_sweep
from parakin.geometry import rot_z, so3_exp
from parakin.planning.endogenous import nspu_plan, thesis_example
from parakin.robots.nspu import example_design


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def run(quick: bool = False) -> list[dict[str, str]]:
    robot = example_design()
    rng = np.random.default_rng(0)
    n = 10_000 if quick else 100_000
    p = np.c_[rng.uniform(-5, 5, (n, 2)), rng.uniform(25, 40, n)]
    R = so3_exp(rng.normal(scale=0.3, size=(n, 3)))
    _, t_vec = _timed(lambda: np.linalg.det(robot.kinematic_matrix(p, R)))
    m = 200
    _, t_loop = _timed(lambda: [np.linalg.det(robot.kinematic_matrix(p[i], R[i])) for i in range(m)])
    rows = [{
        "benchmark": f"3-nSPU M and det M, {n} poses (batched)",
        "parakin": f"{n / t_vec:.2e} poses/s",
        "baseline": f"{m / t_loop:.2e} poses/s (per-pose loop)",
        "ratio": f"{(n / t_vec) / (m / t_loop):.0f}x",
        "target": "-", "met": "-",
    }]
    k = 9 if quick else 41
    _, t_sw = _timed(lambda: controllability_sweep(robot, rot_z(1.0), np.linspace(-50, 50, k)))
    rows.append({"benchmark": f"Fig. 5.5 sweep (det M, det L~), {k}^3 poses",
                 "parakin": f"{k**3 / t_sw:.2e} poses/s", "baseline": "-", "ratio": "-", "target": "-", "met": "-"})
    if not quick:
        ex = thesis_example()

        def damped():
            return nspu_plan(robot, ex["start"], ex["goal"], gamma=1.0, adaptive=True, initial=ex["initial"],
                             replay=False)

        # The machine may be shared: best of 3 wall-clock runs, with the CPU time of the process beside it.
        runs = []
        for _ in range(3):
            c0 = time.process_time()
            res, t_wall = _timed(damped)
            runs.append((t_wall, time.process_time() - c0))
        t_plan, c_plan = min(runs)
        res_f, t_fixed = _timed(lambda: nspu_plan(robot, ex["start"], ex["goal"], gamma=0.1,
                                                  initial=ex["initial"], replay=False))
        rows.append({"benchmark": "endogenous planner, thesis example (damped Newton, gamma0 = 1), best of 3",
                     "parakin": f"{t_plan:.2f} s wall, {c_plan:.2f} s CPU ({res.iterations} it, {res.status})",
                     "baseline": f"{t_fixed:.2f} s (fixed gamma = 0.1, {res_f.iterations} it, {res_f.status})",
                     "ratio": f"{t_fixed / t_plan:.1f}x", "target": "< 2 s", "met": "yes" if t_plan < 2 else "no"})
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
