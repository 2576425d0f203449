"""Thesis 000 ch. 3 (the reconfigurable nbRRPS robots): its numeric examples.

Table 3.1 (clutches engaged and motion dimension of the 5- and 4-bRRPS), the
sec. 3.6 setup (home 0.3 m above the base, diameters 0.4 m and 0.2 m) and the
counts of Table 3.2 that do not depend on the unstated robot dimensions: the
4950 evaluated pairs of 100 random configurations (every pair is a neighbour
pair) and the six maneuvers per connection (Alg. 3.1). The other rows of
Table 3.2 depend on strokes, joint cones, leg radius and the intermediate
strategy, which the thesis does not give: they are reported side by side in
the benchmark (benchmarks/bench_brrps.py), not asserted. Every value is
computed through the public API.
"""

from __future__ import annotations

import numpy as np

from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.planning.roadmap import neighbour_pairs, sample_poses
from parakin.robots import load_robot

SEED = SEEDS["thesis"]


def _manifold_dimension(robot_name: str) -> int:
    """Dimension of a clutch mode's motion manifold: 6 minus the rank of its constraint normals at home."""
    robot = load_robot(robot_name)
    mode = robot.mode(robot.modes()[0])
    return int(6 - np.linalg.matrix_rank(mode.constraint_jacobian(robot.home), tol=1e-9))


def _engaged(robot_name: str) -> int:
    robot = load_robot(robot_name)
    return len(robot.mode(robot.modes()[0]).locked)


def _diameter(points: np.ndarray) -> float:
    return float(2.0 * np.mean(np.linalg.norm(points[:, :2], axis=1)))


def _pairs_of_100() -> int:
    robot = load_robot("4brrps")
    return int(len(neighbour_pairs(sample_poses(robot, 100, np.random.default_rng(0)))))


EXAMPLES = [
    SeedExample(
        id="brrps-table3.1-5brrps-engaged",
        seed=SEED, section="sec. 3.1, Table 3.1 (row 5 legs replaced)",
        quantity="bR clutches engaged at any time in the 5-bRRPS (4UPS+RPS)",
        published=1, compute=lambda: _engaged("5brrps"), tolerance=0.0, robot="5brrps",
    ),
    SeedExample(
        id="brrps-table3.1-5brrps-dof",
        seed=SEED, section="sec. 3.1, Table 3.1 (row 5 legs replaced)",
        quantity="motion dimension of a 5-bRRPS clutch mode (5-DoF)",
        published=5, compute=lambda: _manifold_dimension("5brrps"), tolerance=0.0, robot="5brrps",
    ),
    SeedExample(
        id="brrps-table3.1-4brrps-engaged",
        seed=SEED, section="sec. 3.1, Table 3.1 (row 4 legs replaced)",
        quantity="bR clutches engaged at any time in the 4-bRRPS (2UPS+2RPS)",
        published=2, compute=lambda: _engaged("4brrps"), tolerance=0.0, robot="4brrps",
        note="Table 3.1's first column is garbled in the extraction (it reads 1, 1, 2, 3); six "
        "constraints for six pose coordinates need 6 - n engaged clutches, 2 for four legs (sec. 3.2).",
    ),
    SeedExample(
        id="brrps-table3.1-4brrps-dof",
        seed=SEED, section="sec. 3.1, Table 3.1 (row 4 legs replaced)",
        quantity="motion dimension of a 4-bRRPS clutch mode (4-DoF)",
        published=4, compute=lambda: _manifold_dimension("4brrps"), tolerance=0.0, robot="4brrps",
    ),
    SeedExample(
        id="brrps-sec3.6-home-height",
        seed=SEED, section="sec. 3.6",
        quantity="home platform height above the base (m)",
        published=0.3, compute=lambda: float(load_robot("4brrps").home.position[2]), tolerance=5e-4,
        robot="4brrps",
    ),
    SeedExample(
        id="brrps-sec3.6-diameters",
        seed=SEED, section="sec. 3.5-3.6",
        quantity="base and platform joint-circle diameters (m)",
        published=[0.4, 0.2],
        compute=lambda: [_diameter(load_robot("4brrps").base_points), _diameter(load_robot("4brrps").platform_points)],
        tolerance=5e-4, robot="4brrps",
        note="The thesis gives the plate diameters; the catalog puts the joint centres on those circles.",
    ),
    SeedExample(
        id="brrps-table3.2-possible-connections",
        seed=SEED, section="sec. 3.6, Table 3.2",
        quantity="neighbour pairs evaluated among 100 random configurations (all pairs, 100 * 99 / 2)",
        published=4950, compute=_pairs_of_100, tolerance=0.0, robot="4brrps",
        note="With the default (infinite) neighbour thresholds every pair of samples is evaluated, as in "
        "the thesis (\"each of these configurations have been tried to be connected to all others\").",
    ),
    SeedExample(
        id="brrps-table3.2-maneuvers-per-connection",
        seed=SEED, section="sec. 3.3 Alg. 3.1, Table 3.2 (\"Evaluated (6 per connection)\")",
        quantity="maneuvers (locking sequences) evaluated per connection of the 4-bRRPS",
        published=6, compute=lambda: len(load_robot("4brrps").locking_sequences()), tolerance=0.0,
        robot="4brrps",
        note="Table 3.2 is consistent with it: 114,420 maneuvers = 6 x 19,070 evaluated connections.",
    ),
]

for _example in EXAMPLES:
    register(_example)
