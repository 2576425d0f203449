"""Thesis 000 sec. 3.5: the stagnation case of the 4-bRRPS, reproduced through the public API.

The thesis prints no number: with "all leg planes, defined by w_1i, [intersecting]
on a line and the legs [moving] with the same vertical velocity ... there is a
stagnation of the rotation, no matter neither the number of maneuver iterations,
nor which pair of clutches are engaged". The entries below turn that into values:

* the catalog ``4brrps`` with its legs rearranged (as the prototype's magnetic
  fixtures allow) so that at home every leg plane holds the vertical line through
  (0.03, -0.02) m (:func:`parakin.robots.brrps_stagnation.relocate_legs_through_line`);
* the program "same vertical velocity": every platform joint goes 50 mm down and
  back up at one common vertical speed
  (:func:`~parakin.robots.brrps_stagnation.translation_program`; here it is equal
  leg speeds, the legs having equal lengths and offsets);
* every locking sequence of Alg. 3.1 (down with one clutch pair engaged, up with
  the other), three maneuver iterations each, tracked by forward kinematics
  (:func:`~parakin.robots.brrps_stagnation.track_program`).

Published 0 rad (no rotation) and 6 of 6 clutch pairs; computed: the largest
rotation of the platform from its start over every sample of every run, and the
number of clutch pairs that keep it within 1e-9 rad. See the module docstring of
:mod:`parakin.robots.brrps_stagnation` for what the model adds (in it, the
program alone decides; the shared line is not needed).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.geometry.rotations import so3_log
from parakin.robots import load_robot
from parakin.robots.brrps_stagnation import relocate_legs_through_line, track_program, translation_program

SEED = SEEDS["thesis"]
LINE_POINT = (0.03, -0.02)
DEPTH = 0.05
SAMPLES = 10
ITERATIONS = 3
STILL = 1e-9


@lru_cache(maxsize=1)
def stagnation_rotations() -> dict[str, float]:
    """Largest rotation (rad) from the start, per locking sequence ``"i,j->k,l"`` (1-based), over all samples."""
    robot = relocate_legs_through_line(load_robot("4brrps"), LINE_POINT)
    start = robot.home
    down = translation_program(robot, start, np.linspace(0.0, -DEPTH, SAMPLES + 1))
    cycle = np.concatenate([down, down[::-1][1:]])
    program = np.concatenate([cycle] + [cycle[1:]] * (ITERATIONS - 1))
    out = {}
    for first, second in robot.locking_sequences():
        sets = ([first] * SAMPLES + [second] * SAMPLES) * ITERATIONS
        run = track_program(robot, start, program, sets)
        angle = np.linalg.norm(so3_log(run.poses.rotation @ start.rotation.T), axis=-1)
        key = ",".join(str(i + 1) for i in first) + "->" + ",".join(str(i + 1) for i in second)
        out[key] = float(np.max(angle)) if run.ok else float("inf")
    return out


def _still_pairs() -> int:
    """Clutch pairs engaged in some sequence under which the platform never turned (of the six)."""
    rotations = stagnation_rotations()
    moving = {pair for key, value in rotations.items() if value > STILL for pair in key.split("->")}
    pairs = {pair for key in rotations for pair in key.split("->")}
    return len(pairs - moving)


EXAMPLES = [
    SeedExample(
        id="brrps-sec3.5-stagnation-rotation",
        seed=SEED, section="sec. 3.5 (second video: the stagnation case)",
        quantity="largest platform rotation (rad) with every leg plane through one line and the same vertical "
        "leg velocity, over the six locking sequences, three maneuver iterations each",
        published=0.0, compute=lambda: max(stagnation_rotations().values()), tolerance=STILL, robot="4brrps",
        note="The thesis states the effect without a number (published 0 = no rotation). Legs of the catalog "
        "4brrps rearranged so that their planes share the vertical line at (0.03, -0.02) m at home; 50 mm "
        "down and up per iteration. The tolerance is the forward-kinematics tolerance, not a fit.",
    ),
    SeedExample(
        id="brrps-sec3.5-stagnation-pairs",
        seed=SEED, section="sec. 3.5 (\"nor which pair of clutches are engaged\")",
        quantity="clutch pairs (of the 6) under which the platform does not rotate in the stagnation case",
        published=6, compute=_still_pairs, tolerance=0.0, robot="4brrps",
    ),
]

for _example in EXAMPLES:
    register(_example)
