"""4-bRRPS maneuvers (thesis ch. 3, Alg. 3.1): candidate maneuvers evaluated per second."""

from __future__ import annotations

import time

import numpy as np

import parakin.robots.brrps  # noqa: F401  (registration)
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.planning.maneuvers import best_via_pose, evaluate_maneuvers
from parakin.robots import load_robot


def _poses(robot, count, seed):
    rng = np.random.default_rng(seed)
    region = robot.sampling_region()
    lo = np.array([v[0] for v in region.values()])
    hi = np.array([v[1] for v in region.values()])
    x = rng.uniform(lo, hi, (count, 6))
    return Pose(x[:, :3], rpy_to_matrix(x[:, 3:]))


def run(quick: bool = False) -> list[dict[str, str]]:
    robot = load_robot("4brrps")
    pairs = 20 if quick else 200
    poses = _poses(robot, 2 * pairs, 0)
    t0 = time.perf_counter()
    batch = evaluate_maneuvers(robot, poses[:pairs], poses[pairs:])
    batched = pairs * len(batch.sequences) / (time.perf_counter() - t0)
    singles = 2 if quick else 10
    t0 = time.perf_counter()
    for k in range(singles):
        best_via_pose(robot, poses[k], poses[pairs + k])
    single = singles * len(batch.sequences) / (time.perf_counter() - t0)
    return [
        {"benchmark": f"4-bRRPS maneuver candidates, batched ({pairs} pairs x 6)", "parakin": f"{batched:.0f} /s",
         "baseline": f"{single:.0f} /s (one pair at a time)", "ratio": f"{batched / single:.1f}x",
         "target": "-", "met": "-"},
        {"benchmark": "4-bRRPS pairs with a valid direct maneuver", "parakin": f"{np.mean(batch.best >= 0):.0%}",
         "baseline": "54% (thesis Table 3.2: 2675 of 4950)", "ratio": "-", "target": "-", "met": "-"},
    ]
