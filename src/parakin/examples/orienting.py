"""Thesis 000 ch. 8 (the nS-2UPS orienting robot): the numbers of sec. 8.2 and sec. 8.6.

Every value is computed through the public API (:mod:`parakin.planning.orienting`
on the catalog robots ``ns2ups-bilinear`` and ``ns2ups``). The printed values
carry the 4-digit rounding of the printed input quaternions, hence tolerances of
a few units of the fourth digit; the detailed checks (composition of the moves,
independent integration) are in ``tests/planning/test_orienting.py``.
"""

from __future__ import annotations

import numpy as np

from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.geometry import quat_conjugate
from parakin.planning import orienting as o
from parakin.robots import load_robot

SEED = SEEDS["thesis"]
#: Sec. 8.2: the printed quaternions are states of the bilinear model; the platform is at their conjugate
#: (docs/robots/ns2ups.md, "the conjugate").
P_I = np.array([0.9537, 0.2300, -0.1835, 0.0624])
P_F = np.array([0.9537, 0.1835, -0.2300, -0.0624])
#: Sec. 8.6: platform orientations.
Q_I = np.array([0.9355, 0.0233, -0.2188, 0.2765])
Q_F = np.array([0.9664, 0.2543, 0.0335, -0.0188])


def _bilinear_plan():
    return o.plan_maneuver(load_robot("ns2ups-bilinear"), quat_conjugate(P_I), quat_conjugate(P_F),
                           "three-move-bilinear")


def _two_move_first():
    """The first move as (axis angle in [0, pi), rotation): a turn by theta about the horizontal axis
    n(alpha) = (sin alpha, cos alpha, 0) is the turn by -theta about n(alpha + pi) = -n(alpha)."""
    alpha, theta = o.two_move_parameters(Q_I, Q_F)
    a, t = float(alpha[0]), float(theta[0])
    k = np.floor(a / np.pi)
    return [a - k * np.pi, t * (-1.0) ** k]


def _one_move():
    s = o.one_move_parameters(Q_I, Q_F)
    return [s["delta"], s["omega"], s["A"], s["omega0"]]


register(SeedExample(
    "thesis-8.2-bilinear-gamma", SEED, "8.2", "three-move on the bilinear model: gamma (7.38)-(7.40)",
    [0.9900, 0.0000, -0.0998, 0.0993],
    lambda: o.three_move_bilinear_parameters(quat_conjugate(P_I), quat_conjugate(P_F))[0], 5e-4,
    robot="ns2ups-bilinear"))
register(SeedExample(
    "thesis-8.2-bilinear-omega", SEED, "8.2", "three-move on the bilinear model: move angles omega",
    [-1.1793, 0.1413, 1.1793], lambda: _bilinear_plan().parameters["omega"], 1e-3,
    note="4-digit inputs: parakin's -1.17957, 0.14118, 1.17957 differ in the fourth digit",
    robot="ns2ups-bilinear"))
register(SeedExample(
    "thesis-8.2-leg-range", SEED, "8.2 (Fig. 8.1)", "leg lengths along the maneuver: min and max",
    [0.6, 1.18], lambda: [float(_bilinear_plan().leg_lengths.min()), float(_bilinear_plan().leg_lengths.max())],
    0.035, note="printed as 'about 0.6 to 1.18', read from Fig. 8.1; parakin: 0.570 to 1.175",
    robot="ns2ups-bilinear"))
register(SeedExample(
    "thesis-8.6-relative-rotation", SEED, "8.6", "q_T = q_F q_I*", [0.8974, 0.2102, 0.3136, -0.2283],
    lambda: o.relative_rotation(Q_I, Q_F), 3e-4, robot="ns2ups"))
register(SeedExample(
    "thesis-8.6.1-three-move", SEED, "8.6.1", "three-move XYX angles (8.8)-(8.10)", [0.8594, 0.7967, -0.3993],
    lambda: o.three_move_parameters(Q_I, Q_F), 5e-4, robot="ns2ups"))
register(SeedExample(
    "thesis-8.6.2-two-move-first", SEED, "8.6.2", "two-move: first move axis angle and rotation",
    [1.7384, 1.1713], _two_move_first, 2e-3,
    note="the text names this axis angle alpha_2 (it swaps alpha_1 and alpha_2; only this naming composes to "
         "q_T) and reports angles modulo 2 pi; the axis angle is given in [0, pi) (a turn about -n is the "
         "opposite turn about n)",
    robot="ns2ups"))
register(SeedExample(
    "thesis-8.6.3-one-move", SEED, "8.6.3", "one-move: delta, omega, A, omega0 (8.16)-(8.31)",
    [4.1578, 3.7496, 1.7965, -0.8945], _one_move, 5e-4, robot="ns2ups"))
