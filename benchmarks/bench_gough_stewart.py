"""Gough-Stewart: batched IK + Jacobian + inverse condition, batched FK, single-pose FK latency."""

from __future__ import annotations

import math
import time

import numpy as np

from parakin.analysis.singularity import singularity_measures
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_exp
from parakin.parallel import ProcessExecutor, SerialExecutor, chunks, default_workers
from parakin.robots import load_robot


def per_pose_loop(base, platform, positions, rpys, length):
    """The kind of loop found in typical open-source hexapod scripts: one pose at a time."""
    out = []
    for p, (roll, pitch, yaw) in zip(positions, rpys):
        cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
        R = np.array(
            [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ]
        )
        J = np.zeros((6, 6))
        lengths = []
        for i in range(6):
            rb = R @ platform[i]
            leg = p + rb - base[i]
            l = np.linalg.norm(leg)
            g = leg / l
            lengths.append(l)
            J[i, :3] = g
            J[i, 3:] = np.cross(rb, g) / length
        out.append((lengths, 1.0 / np.linalg.cond(J)))
    return out


def _poses(robot, n, seed=0):
    rng = np.random.default_rng(seed)
    positions = robot.home.position + rng.uniform(-0.1, 0.1, (n, 3))
    rpys = rng.uniform(-0.2, 0.2, (n, 3))
    return positions, rpys


def evaluate(item):
    """IK + Jacobian + 1/cond of one chunk of poses (module level: it runs in worker processes)."""
    from parakin.geometry.euler import rpy_to_matrix

    robot, positions, rpys = item
    pose = Pose(positions, rpy_to_matrix(rpys))
    ik = robot.inverse_kinematics(pose)
    return singularity_measures(robot, pose, ik=ik).inverse_condition  # Jacobian + extreme singular values


def run(quick: bool = False) -> list[dict[str, str]]:
    robot = load_robot("hexapod")
    n = 20_000 if quick else 1_000_000
    positions, rpys = _poses(robot, n)

    def items(size):
        return ((robot, positions[part], rpys[part]) for part in chunks(n, size))

    # This machine's speed drifts (the CPU time of identical work varies by up to 1.7x between
    # runs), so each rate is the best of three rounds, taken in turns so that the ratio compares
    # like with like.
    n_loop = 2_000 if quick else 20_000
    serial = batched = loop = 0.0
    for _ in range(1 if quick else 3):
        t0 = time.perf_counter()
        list(SerialExecutor().map(evaluate, items(20_000)))
        serial = max(serial, n / (time.perf_counter() - t0))
        # What parakin.parallel.executor_for(None) gives a sweep: one process per core (threads do
        # not scale: the batched LAPACK calls keep the GIL). Includes starting the pool and pickling.
        t0 = time.perf_counter()
        list(ProcessExecutor(default_workers()).map(evaluate, items(20_000)))
        batched = max(batched, n / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        per_pose_loop(robot.base_points, robot.platform_points, positions[:n_loop], rpys[:n_loop],
                      robot.characteristic_length)
        loop = max(loop, n_loop / (time.perf_counter() - t0))

    n_fk = 2_000 if quick else 100_000
    rng = np.random.default_rng(1)
    pos = robot.home.position + rng.uniform(-0.08, 0.08, (n_fk, 3))
    rot = so3_exp(rng.uniform(-0.2, 0.2, (n_fk, 3)))
    joints = robot.inverse_kinematics(Pose(pos, rot)).joints
    t0 = time.perf_counter()
    fk = robot.forward_kinematics(joints)
    fk_rate = n_fk / (time.perf_counter() - t0)
    assert fk.converged.all()

    n_single = 200 if quick else 2_000
    latency = np.inf
    for _ in range(1 if quick else 5):
        t0 = time.perf_counter()
        for k in range(n_single):
            robot.forward_kinematics(joints[k])
        latency = min(latency, (time.perf_counter() - t0) / n_single * 1e6)

    return [
        {
            "benchmark": f"hexapod IK + Jacobian + 1/cond, {n:.0e} poses (batched, {default_workers()} processes)",
            "parakin": f"{batched:.3g} poses/s (best of 3)",
            "baseline": f"{loop:.3g} poses/s (per-pose Python loop, {n_loop} poses)",
            "ratio": f"{batched / loop:.0f}x",
            "target": ">= 100x and >= 2e5 poses/s",
            "met": "yes" if batched / loop >= 100 and batched >= 2e5 else "no",
        },
        {
            "benchmark": "same, batched in one process",
            "parakin": f"{serial:.3g} poses/s",
            "baseline": f"{loop:.3g} poses/s",
            "ratio": f"{serial / loop:.0f}x",
            "target": "-",
            "met": "-",
        },
        {
            "benchmark": f"hexapod FK, damped Newton, {n_fk} poses batched",
            "parakin": f"{fk_rate:.3g} solves/s",
            "baseline": "-",
            "ratio": "-",
            "target": "-",
            "met": "-",
        },
        {
            "benchmark": "hexapod FK, single pose latency",
            "parakin": f"{latency:.0f} us/pose (mean over {n_single} poses, best of 5 rounds)",
            "baseline": "-",
            "ratio": "-",
            "target": "< 200 us",
            "met": "yes" if latency < 200 else "no",
        },
    ]
