"""4-bRRPS (thesis ch. 3): maneuver candidates per second (Alg. 3.1) and the roadmap of Alg. 3.2 / Table 3.2.

The roadmap rows build the thesis setup's roadmap (100 samples in the full run,
10 with ``--quick``) on 1 worker and on 2 worker processes, then put its
statistics beside Table 3.2 as rates (counts of different run sizes compare
only as fractions). Only ``random configurations`` and ``possible direct
connections`` are equal by construction; the other rows depend on dimensions
the thesis does not give (strokes, cone limits, leg radius, joint placement;
catalog 4brrps.yaml says what was chosen) and on how intermediates are chosen
(the thesis adds 3229 for 2275 failed pairs, i.e. more than one per pair; we
add one midpoint per failed pair). The roadmap figure and the statistics are
written to ``benchmarks/brrps-roadmap.{png,json}``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

import parakin.robots.brrps  # noqa: F401  (registration)
from parakin.fileio import write_text_atomic
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.planning.maneuvers import best_via_pose, evaluate_maneuvers
from parakin.planning.roadmap import COMPARABLE, TABLE_3_2, ProcessExecutor, build_roadmap, rates
from parakin.robots import load_robot

HERE = Path(__file__).resolve().parent


def _poses(robot, count, seed):
    rng = np.random.default_rng(seed)
    region = robot.sampling_region()
    lo = np.array([v[0] for v in region.values()])
    hi = np.array([v[1] for v in region.values()])
    x = rng.uniform(lo, hi, (count, 6))
    return Pose(x[:, :3], rpy_to_matrix(x[:, 3:]))


def _maneuver_rows(robot, quick):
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


def _roadmap_rows(robot, quick):
    samples = 10 if quick else 100
    t0 = time.perf_counter()
    serial = build_roadmap(robot, samples, seed=0)
    t_serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    parallel = build_roadmap(robot, samples, seed=0, executor=ProcessExecutor(2))
    t_parallel = time.perf_counter() - t0
    same = serial.statistics() == parallel.statistics()
    speedup = t_serial / t_parallel
    stats = serial.statistics()
    rows = [
        {"benchmark": f"4-bRRPS roadmap build, {samples} samples, 2 processes", "parakin": f"{t_parallel:.1f} s",
         "baseline": f"{t_serial:.1f} s (1 worker)", "ratio": f"{speedup:.2f}x",
         "target": "< 300 s, speed-up >= 1.7x" + ("" if samples == 100 else " (at 100 samples)"),
         "met": ("yes" if t_parallel < 300 and speedup >= 1.7 and same else "no") if samples == 100 else "-"},
    ]
    for key in COMPARABLE:
        rows.append({"benchmark": f"Table 3.2 {key.replace('_', ' ')} (equal by construction at 100 samples)",
                     "parakin": str(stats[key]), "baseline": str(TABLE_3_2[key]), "ratio": "-", "target": "-",
                     "met": "-"})
    theirs = rates(TABLE_3_2)
    for name, value in rates(stats).items():
        rows.append({"benchmark": f"Table 3.2 rate: {name}", "parakin": "-" if value is None else f"{value:.3f}",
                     "baseline": f"{theirs[name]:.3f} (thesis)", "ratio": "-", "target": "-",
                     "met": "-"})
    if not quick:
        from parakin.viz.brrps_figures import plot_roadmap_statistics

        plot_roadmap_statistics(serial, HERE / "brrps-roadmap.png", TABLE_3_2)
        write_text_atomic(HERE / "brrps-roadmap.json",
                          json.dumps({"statistics": stats, "thesis_table_3_2": TABLE_3_2, "options": serial.options,
                                      "build_seconds": {"1": t_serial, "2": t_parallel}}, indent=2))
    return rows


def run(quick: bool = False) -> list[dict[str, str]]:
    robot = load_robot("4brrps")
    return _maneuver_rows(robot, quick) + _roadmap_rows(robot, quick)
