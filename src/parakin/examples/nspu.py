"""Thesis 000 ch. 5-6 (the under-actuated 3-nSPU): the numbers of sec. 5.3 and sec. 6.3.

Sec. 5.3 prints the example geometry (the table under Fig. 5.4: ``a_i``, ``r_i``,
``b_i^e``, ``w4_i^e`` of the three legs, triangle circumradii 39.7 and 11.76 aul)
and claims that the Fig. 5.5 sweep (platform at XZX Euler angles (0, 1, 0), ``p``
in ``[-50, 50]^3``) shows "a wide free-from-singularity region that is also
globally controllable". Sec. 6.3 plans the motion from ``p0 = (0, 0, 25)``,
``RPY(0, 0, -pi/6)`` to ``pd = (-0.4, -0.2, 35)``, ``RPY(0, 0, -pi/2)`` with
``h = 2`` harmonics, ``T = 1`` and the text's initial coefficients, stopping at
``E < 1e-3``. Every value is computed through the public API
(:mod:`parakin.robots.nspu` via the catalog robot ``3nspu``,
:func:`parakin.analysis.controllability.controllability_sweep`,
:func:`parakin.planning.endogenous.nspu_plan`).

How the printed table was read (``tests/examples/test_nspu_examples.py`` checks each
statement): the text defines the geometry (equilateral triangles of circumradius
39.7 and 11.76, ``A_3``, ``B_3`` on the negative x axis, and unit vectors ``r_i =
w4_i^e`` at 45 degrees, radially outward); the catalog builds it exactly. The
printed unit vectors are *truncated* to three decimals, not rounded (0.353 for
sqrt(2)/4 = 0.35355, 0.612 for 0.61237, 0.707 for 0.70711; their norms are 0.9995
to 0.9998),
so their tolerance is one unit of the last digit. ``a_1``'s x is printed 19.84
where the mirror point ``a_2`` has 19.85 = 39.7 cos 60 deg; and the printed
``b_1``, ``b_2`` (5.883, -10.19), (5.884, 10.19) lie 11.766 and 11.767 from P,
not 11.76 (as ``b_3`` does): they are not the text's triangle, whatever the
rounding. Those two rows are known discrepancies.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np

from parakin.analysis.controllability import controllability_sweep
from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.geometry import euler_to_matrix
from parakin.planning.endogenous import FourierControls, PlanResult, nspu_plan, thesis_example
from parakin.robots import load_robot

SEED = SEEDS["thesis"]
ROBOT = "3nspu"

#: The table under Fig. 5.4 as printed, rows = legs 1-3 (sec. 5.3).
TABLE = {
    "a": [[19.84, -34.38, 0.0], [19.85, 34.38, 0.0], [-39.70, 0.0, 0.0]],
    "r": [[0.353, -0.612, 0.707], [0.353, 0.612, 0.707], [-0.707, 0.0, 0.707]],
    "b": [[5.883, -10.19, 0.0], [5.884, 10.19, 0.0], [-11.76, 0.0, 0.0]],
    "w4": [[0.353, -0.612, 0.707], [0.353, 0.612, 0.707], [-0.707, 0.0, 0.707]],
}
#: Fig. 5.5: the platform orientation, XZX Euler angles (rad), and the swept box half-width (aul).
FIG55_EULER = (0.0, 1.0, 0.0)
FIG55_HALF_WIDTH = 50.0
#: Grid points per axis of the registry's Fig. 5.5 sweep (15^3 poses, a fraction of a second; the
#: region's share of the box is 0.26 on 15^3, 21^3 and 31^3 grids alike).
FIG55_GRID = 15
#: "Wide": the largest connected good region must cover at least this share of the box.
WIDE_SHARE = 0.1


def table_rows(robot: Any) -> dict[str, np.ndarray]:
    """A robot's ``a_i``, ``r_i``, ``b_i^e``, ``w4_i^e`` (rows = legs), keyed like :data:`TABLE`."""
    return {"a": robot.base_points, "r": robot.roller_normals, "b": robot.platform_points,
            "w4": robot.platform_axes}


def circumradii(robot: Any) -> list[float]:
    """Mean distance of the ``A_i`` from O and of the ``B_i`` from P (thesis sec. 5.3: 39.7 and 11.76 aul)."""
    return [float(np.mean(np.linalg.norm(robot.base_points, axis=-1))),
            float(np.mean(np.linalg.norm(robot.platform_points, axis=-1)))]


def fig55_sweep(robot: Any, grid: int = FIG55_GRID) -> dict[str, Any]:
    """The Fig. 5.5 analog: det M and det L~ on ``grid^3`` poses of ``[-50, 50]^3`` at XZX (0, 1, 0)."""
    R = euler_to_matrix(np.array(FIG55_EULER), "XZX")
    axis = np.linspace(-FIG55_HALF_WIDTH, FIG55_HALF_WIDTH, grid)
    return controllability_sweep(robot, R, axis)


def wide_good_region(robot: Any, grid: int = FIG55_GRID) -> bool:
    """Sec. 5.3's claim: the box holds a wide connected region, non-singular and controllable.

    The region is :func:`controllability_sweep`'s largest connected set of grid poses where the
    normalised det M (5.26) and det L~ (5.35) are both non-zero and keep one sign (no zero surface of
    either crosses it); "wide" is read as at least :data:`WIDE_SHARE` of the box.
    """
    sweep = fig55_sweep(robot, grid)
    return bool(sweep["region"].any() and sweep["region_fraction"] >= WIDE_SHARE)


@cache
def thesis_plan() -> PlanResult:
    """The sec. 6.3 plan on the catalog ``3nspu`` (damped Newton form of (6.17), gamma from 1; no replay)."""
    ex = thesis_example()
    return nspu_plan(load_robot(ROBOT), ex["start"], ex["goal"], harmonics=ex["harmonics"], horizon=ex["horizon"],
                     gamma=1.0, adaptive=True, initial=ex["initial"], tol=ex["tol"], replay=False)


def _plan_error() -> float:
    res = thesis_plan()
    return res.error if res.converged else float("inf")


_TRUNCATED = ("The printed unit vectors are truncated to three decimals, not rounded: 0.353 for sqrt(2)/4 = "
              "0.35355 (rounding gives 0.354), 0.612 for 0.61237, 0.707 for 0.70711 (norms 0.9995-0.9998); the "
              "tolerance "
              "is one unit of the last digit. The catalog holds the exact unit vectors (45 degrees, radially out).")

EXAMPLES = [
    SeedExample(
        id="thesis-5.3-circumradii", seed=SEED, section="5.3",
        quantity="circumradii of the base and platform triangles (aul)",
        published=[39.7, 11.76], compute=lambda: circumradii(load_robot(ROBOT)), tolerance=5e-3, robot=ROBOT,
    ),
    SeedExample(
        id="thesis-5.3-table-a", seed=SEED, section="5.3 (table under Fig. 5.4)",
        quantity="a_i, the sphere centres in the frame (rows = legs 1-3, aul)",
        published=TABLE["a"], compute=lambda: table_rows(load_robot(ROBOT))["a"], tolerance=5e-3, robot=ROBOT,
        known_discrepancy=True,
        note="Every entry agrees to half a unit of its last digit except a_1's x, printed 19.84 where the "
        "mirror point a_2 has 19.85 = 39.7 cos 60 deg (the text: an equilateral triangle of circumradius 39.7); "
        "a one-unit slip of the table. parakin: 19.85.",
    ),
    SeedExample(
        id="thesis-5.3-table-r", seed=SEED, section="5.3 (table under Fig. 5.4)",
        quantity="r_i, the roller-plane normals in the frame (unit vectors)",
        published=TABLE["r"], compute=lambda: table_rows(load_robot(ROBOT))["r"], tolerance=1e-3, robot=ROBOT,
        note=_TRUNCATED,
    ),
    SeedExample(
        id="thesis-5.3-table-b", seed=SEED, section="5.3 (table under Fig. 5.4)",
        quantity="b_i^e, the U-joint centres in the platform frame (aul)",
        published=TABLE["b"], compute=lambda: table_rows(load_robot(ROBOT))["b"], tolerance=5e-3, robot=ROBOT,
        known_discrepancy=True,
        note="The printed b_1, b_2 = (5.883, -10.19), (5.884, 10.19) lie 11.766 and 11.767 aul from P, not "
        "11.76 as the text says and as b_3 = (-11.76, 0, 0) does, and they are not mirror images: no rounding "
        "or truncation of the text's triangle gives them (it has (5.880, -+10.1845)). The catalog follows the "
        "text (circumradius 11.76); the difference is 5e-4 relative. b_3 and the z entries agree.",
    ),
    SeedExample(
        id="thesis-5.3-table-w4", seed=SEED, section="5.3 (table under Fig. 5.4)",
        quantity="w4_i^e, the platform-side U axes in the platform frame (unit vectors)",
        published=TABLE["w4"], compute=lambda: table_rows(load_robot(ROBOT))["w4"], tolerance=1e-3, robot=ROBOT,
        note=_TRUNCATED,
    ),
    SeedExample(
        id="thesis-5.3-fig5.5-wide-region", seed=SEED, section="5.3 (Fig. 5.5)",
        quantity="[-50, 50]^3 at XZX (0, 1, 0) holds a wide connected region free of singularities (5.26) "
        "and controllable (5.35)",
        published=True, compute=lambda: wide_good_region(load_robot(ROBOT)), tolerance=0.0, robot=ROBOT,
        note="Stated without a number; 'wide' is read as at least 10% of the box. The zero sets of det M and "
        "det L~ are surfaces (no volume), so the region is the largest connected set of grid poses where both "
        "keep one non-zero sign (controllability_sweep): 26% of the box on a 15^3 grid (also on 21^3 and "
        "31^3); 82-84% of the grid poses are non-singular and controllable.",
    ),
    SeedExample(
        id="thesis-6.3-coefficients", seed=SEED, section="6.3, eq. (6.15)",
        quantity="number of control coefficients 6h + 3 for h = 2 harmonics (three controls)",
        published=15, compute=lambda: FourierControls(3, thesis_example()["harmonics"], 1.0).n_coefficients,
        tolerance=0.0, robot=ROBOT,
    ),
    SeedExample(
        id="thesis-6.3-plan-error", seed=SEED, section="6.3",
        quantity="end-point error E of the plan (h = 2, T = 1, the text's initial coefficients; stop at E < 1e-3)",
        published=0.0, compute=_plan_error, tolerance=1e-3, robot=ROBOT,
        note="Printed as the stopping rule E < 1e-3 (published 0 within 1e-3). The text does not give its "
        "step gamma; parakin uses the damped Newton form of (6.17) (gamma from 1, as `parakin plan 3nspu`), "
        "13 iterations, E ~ 1e-6 on the 200-step path. The converged path crosses det M = 0 (type II) twice, "
        "so the physical system (6.3) driven open loop does not follow it (tests/planning/test_endogenous.py).",
    ),
]

for _example in EXAMPLES:
    register(_example)
