"""Par4 dynamics (seed 001 sec. IV-V): batched eq. (35) torques, the independent reference, the Adept cycle."""

from __future__ import annotations

import time

import numpy as np

from parakin.dynamics import Par4DynamicParameters, inverse_dynamics
from parakin.dynamics.virtual_work_reference import virtual_work_inverse_dynamics
from parakin.planning.pick_and_place import cycle_report
from parakin.robots.par4 import par4


def _motion(robot, n, seed=0):
    """Random states in the workspace: poses, velocities up to 4 m/s, accelerations up to 130 m/s^2."""
    rng = np.random.default_rng(seed)
    ws = robot.workspace
    pose = np.stack([rng.uniform(*ws["x"], n), rng.uniform(*ws["y"], n), rng.uniform(*ws["z"], n),
                     rng.uniform(-np.pi, np.pi, n)], -1)
    vel = rng.uniform(-1, 1, (n, 4)) * np.array([2.3, 2.3, 2.3, 20.0])
    acc = rng.uniform(-1, 1, (n, 4)) * np.array([75.0, 75.0, 75.0, 500.0])
    return pose, vel, acc


def run(quick: bool = False) -> list[dict[str, str]]:
    robot, params = par4(), Par4DynamicParameters()
    rows: list[dict[str, str]] = []
    n = 2_000 if quick else 200_000
    pose, vel, acc = _motion(robot, n)
    inverse_dynamics(robot, params, pose[:10], vel[:10], acc[:10])  # warm up
    t, c = time.perf_counter(), time.process_time()
    res = inverse_dynamics(robot, params, pose, vel, acc)
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    m = 20 if quick else 200
    t = time.perf_counter()
    for k in range(m):  # what a controller calling the model once per sample would pay
        inverse_dynamics(robot, params, pose[k], vel[k], acc[k])
    per_sample = (time.perf_counter() - t) / m
    rate = n / dt
    rows.append({"benchmark": f"Par4 eq. (35) actuator torques, {n} random states (batched)",
                 "parakin": f"{rate:.3g} states/s wall, {n / cpu:.3g} per CPU second "
                            f"({np.mean(res.reachable) * 100:.0f}% reachable)",
                 "baseline": f"{1 / per_sample:.3g} states/s (one call per state)",
                 "ratio": f"{rate * per_sample:.0f}x", "target": "1e5 states/s",
                 "met": "yes" if rate >= 1e5 else "no"})

    ok = res.reachable
    k = min(int(ok.sum()), 500 if quick else 20_000)
    p, v, a = pose[ok][:k], vel[ok][:k], acc[ok][:k]
    t = time.perf_counter()
    ref = virtual_work_inverse_dynamics(robot, params, p, v, a)
    dtr = time.perf_counter() - t
    t = time.perf_counter()
    simp = inverse_dynamics(robot, params, p, v, a).total
    dts = time.perf_counter() - t
    gap = np.max(np.abs(simp - ref.torque)) / np.max(np.abs(ref.torque))
    rows.append({"benchmark": f"full multibody reference (virtual power, finite differences), {k} states",
                 "parakin": f"eq. (35): {k / dts:.3g} states/s",
                 "baseline": f"reference: {k / dtr:.3g} states/s (max difference {gap * 100:.1f}% of peak: "
                             "the neglected rod inertia)",
                 "ratio": f"{dtr / dts:.1f}x", "target": "-", "met": "-"})

    t = time.perf_counter()
    rep = cycle_report(robot, 3.8, 130.0, n_samples=101 if quick else 401)
    dtc = time.perf_counter() - t
    rows.append({"benchmark": "Adept cycle at (3.8 m/s, 130 m/s^2): phase-plane time law + torque samples",
                 "parakin": f"{dtc:.2f} s (cycle {rep['cycle_time']:.3f} s, peak {max(rep['peak_torque']):.1f} N m)",
                 "baseline": "-", "ratio": "-", "target": "< 2 s", "met": "yes" if dtc < 2 else "no"})
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
