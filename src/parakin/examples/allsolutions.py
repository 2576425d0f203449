"""Seed 000 (thesis) counts of forward-kinematics solutions, by homotopy continuation (issue #9).

Sec. 5.2 quotes Innocenti and Parenti-Castelli: "at most sixteen end-effector
poses correspond to a given set of limb lengths" of the 6-3 parallel robot.
parakin tracks the 16 paths of the 6-3 start system for the catalog
``stewart-6-3`` at the limb lengths of a tilted pose and counts the distinct
solutions found and certified (complex ones included: the bound is reached by
the complex count, of which the real assembly modes are a subset).

Not reproduced here: sec. 3.2.1's "up to 32 platform poses" of the 2RS-2US
structure of the 4-bRRPS, whose all-solutions forward kinematics parakin does
not have yet.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.geometry.pose import Pose
from parakin.geometry.euler import rpy_to_matrix
from parakin.robots import load_robot

SEED = SEEDS["thesis"]
#: The pose whose limb lengths are solved (m, rad): tilted, off-centre, inside the strokes.
POSE = ((0.02, -0.03, 0.74), (0.05, -0.04, 0.1))


@lru_cache(maxsize=1)
def _stewart_6_3() -> tuple[int, bool, int]:
    """(distinct solutions, complete, real solutions) of ``stewart-6-3`` at the limb lengths of :data:`POSE`."""
    robot = load_robot("stewart-6-3")
    pose = Pose(np.array(POSE[0]), rpy_to_matrix(np.array(POSE[1])))
    joints = robot.inverse_kinematics(pose).joints
    sol = robot.forward_kinematics_all(joints)
    return sol.count, sol.complete, sol.real_count


EXAMPLES = [
    SeedExample(
        id="thesis-sec5.2-6-3-sixteen-poses",
        seed=SEED,
        section="sec. 5.2",
        quantity="forward-kinematics solutions of the 6-3 platform (stewart-6-3) for given limb lengths",
        published=16,
        compute=lambda: _stewart_6_3()[0],
        tolerance=0.0,
        robot="stewart-6-3",
        note="Counted over the complex numbers (the bound of Innocenti and Parenti-Castelli); every "
        "solution certified by Smale's alpha test, so the 16 are all of them.",
    ),
]

for _example in EXAMPLES:
    register(_example)
