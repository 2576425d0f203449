"""Seed 003 (rigidity matrix, kinematically redundant robots): its numeric examples.

Fig. 1 / eq. (3) (the rigidity matrix of a triangle, garbled in the
extracted text; the rows are the issue's), and the three configurations of
sec. V: A (false positive of eq. (14)), B (false negative of eq. (32) on the
101-step trajectory) and C (false negative of eq. (41), singular at x = 3.5).
Every value is computed through the public API.
"""

from __future__ import annotations

from typing import Any

from parakin.analysis.rigidity import Framework, analyze_rigidity, rigidity_matrix, rigidity_rank
from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.robots import redundant as R

SEED = SEEDS["redundant"]
_TRIANGLE = Framework(2, [[0, 0], [2, 0], [1, 1]], [[0, 1], [0, 2], [1, 2]])


def _b_rank_drop() -> int:
    path = R.example_b_path()
    before, final = (rigidity_rank(R.robot_framework("redundant-spatial", p)[0]) for p in path[-2:])
    return int(before - final)


def _b_constant_before_end() -> bool:
    path = R.example_b_path()
    ranks = {rigidity_rank(R.robot_framework("redundant-spatial", p)[0]) for p in path[:-1]}
    return len(ranks) == 1


def _c_singular_x() -> list[float]:
    xs, path = R.example_c_path()
    return [float(x) for x, p in zip(xs, path) if not analyze_rigidity(R.robot_framework("redundant-planar-binary", p)[0], basis=False).rigid]


def _verdict(robot: str, points: dict[str, Any], key: str) -> bool:
    rep = R.singularity_report(robot, points)
    return R.singularity_verdict(rep)[key]


EXAMPLES = [
    SeedExample(
        id="redundant-fig1-rigidity-matrix",
        seed=SEED,
        section="sec. II, Fig. 1, eq. (3)",
        quantity="rigidity matrix of the triangle P1=(0,0), P2=(2,0), P3=(1,1) (rows e12, e13, e23)",
        published=[[-2, 0, 2, 0, 0, 0], [-1, -1, 0, 0, 1, 1], [0, 0, 1, -1, -1, 1]],
        compute=lambda: rigidity_matrix(_TRIANGLE),
        tolerance=0.0,
        note="eq. (3) is garbled in the extracted text; the rows are those of the issue (sec. II's rule).",
    ),
    SeedExample(
        id="redundant-fig1-rank",
        seed=SEED,
        section="sec. II, Fig. 1, eq. (2)",
        quantity="rank of the triangle's rigidity matrix = S(3, 2)",
        published=3,
        compute=lambda: analyze_rigidity(_TRIANGLE).rank,
        tolerance=0.0,
    ),
    SeedExample(
        id="redundant-A-inverse-condition",
        seed=SEED,
        section="sec. V-A, eq. (14)",
        quantity="1/kappa(J) of eq. (14) at the configuration of Fig. 6 (print rounding removed)",
        published=0.0,
        compute=lambda: float(R.jacobian_measures(R.jacobian("redundant-planar-ternary", R.example_a_exact_points()))[0]),
        tolerance=1e-12,
        note="With the printed two-decimal points 1/kappa(J) = 0.0077 (the matrix inverted in eq. (11) is "
        "only nearly singular); P4 = P3 + (-1, 1)/sqrt(2) and P7 moved 0.46 mm in x make it exactly singular "
        "(parakin.robots.redundant.example_a_exact_points).",
        robot="redundant-planar-ternary",
    ),
    SeedExample(
        id="redundant-A-false-positive",
        seed=SEED,
        section="sec. V-A",
        quantity="rigidity matrix of full rank where 1/kappa(J) = 0 (false positive)",
        published=True,
        compute=lambda: _verdict("redundant-planar-ternary", R.example_a_exact_points(), "false_positive"),
        tolerance=0.0,
        robot="redundant-planar-ternary",
    ),
    SeedExample(
        id="redundant-B-rank-drop",
        seed=SEED,
        section="sec. V-B",
        quantity="drop of the rigidity rank at the last of the 101 steps (paper: 88 -> 87)",
        published=1,
        compute=_b_rank_drop,
        tolerance=0.0,
        note="parakin's framework has 43 vertices, rank S(43, 3) = 123 -> 122: the base is a free rigid "
        "subgraph (eq. (2) applies as is), every U joint three vertices and every revolute two, flat bodies "
        "completed by auxiliary vertices; the paper's absolute 88 depends on its (unpublished) model.",
        robot="redundant-spatial",
    ),
    SeedExample(
        id="redundant-B-rank-constant",
        seed=SEED,
        section="sec. V-B",
        quantity="rigidity rank constant over the first 100 steps",
        published=True,
        compute=_b_constant_before_end,
        tolerance=0.0,
        robot="redundant-spatial",
    ),
    SeedExample(
        id="redundant-B-false-negative",
        seed=SEED,
        section="sec. V-B, Fig. 8",
        quantity="final pose singular (rigidity) while 1/kappa(J) of eq. (32) is not zero",
        published=True,
        compute=lambda: _verdict("redundant-spatial", R.example_b_path()[-1], "false_negative"),
        tolerance=0.0,
        robot="redundant-spatial",
    ),
    SeedExample(
        id="redundant-C-singular-x",
        seed=SEED,
        section="sec. V-C, Fig. 10",
        quantity="x of b1 where the rigidity matrix loses rank (grid -3..10, step 0.1)",
        published=[3.5],
        compute=_c_singular_x,
        tolerance=1e-12,
        robot="redundant-planar-binary",
    ),
    SeedExample(
        id="redundant-C-false-negative",
        seed=SEED,
        section="sec. V-C",
        quantity="x = 3.5 singular (rigidity) while 1/kappa(J) of eq. (41) is not zero",
        published=True,
        compute=lambda: _verdict("redundant-planar-binary", R.example_c_path([3.5])[1][0], "false_negative"),
        tolerance=0.0,
        robot="redundant-planar-binary",
    ),
]

for _example in EXAMPLES:
    register(_example)
