"""Seeds 002 (H4 kinematics) and 001 (Par4): their numeric examples and claims.

Seed 002 sec. 3.2.2-3.6 works one H4 (``h4-example``: h = d = 6, Qz = 42 mm,
the geometry reconstructed from the garbled text, see the catalog file): the
inverse kinematics of the pose (5, -5, -30 mm, pi/6), the forward kinematics
of those joints (two real roots of the polynomial in T = tan(theta/2)), the
inverse Jacobian and the condition number at the origin pose, and an
acceleration example.  Seed 001 gives claims rather than numbers: rho = 4 maps
the plate range +-pi/4 to +-pi, no internal singularity for Par4 with the
actuators at 90 degrees while the symmetric H4 has some, 13 G, and the
measured cycle times of sec. V.  Every value is computed through the public
API; where a printed value is not reproducible, ``note`` says why and the
example is a ``known_discrepancy``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from parakin.examples.registry import SEEDS, SeedExample, register
from parakin.planning.pick_and_place import cycle_profile
from parakin.robots import load_robot
from parakin.robots import schoenflies as S
from parakin.robots import schoenflies_fk as F
from parakin.robots import schoenflies_singularity as G

H4, PAR4 = SEEDS["h4"], SEEDS["par4"]
MM = 1e-3
SEED_POSE = (5.0, -5.0, -30.0, np.pi / 6)  # seed 002 sec. 3.2.2, mm and rad
SEED_JOINTS = (13.021, -7.488, 9.679, 15.770)  # seed 002 eq. (33), mm


def _geometry(name: str) -> S.SchoenfliesRobot:
    return load_robot(name).geometry


def _seed_pose() -> np.ndarray:
    return np.array([SEED_POSE[0] * MM, SEED_POSE[1] * MM, SEED_POSE[2] * MM, SEED_POSE[3]])


def _ik_mm() -> np.ndarray:
    q, _ = S.inverse_kinematics(_geometry("h4-example"), _seed_pose())
    return q / MM


@lru_cache(maxsize=1)
def _fk_seed() -> F.AllSolutions:
    return F.forward_kinematics_all(_geometry("h4-example"), np.array(SEED_JOINTS) * MM)


def _real_modes() -> np.ndarray:
    """The real assembly modes of eq. (33)'s joints, sorted by theta (the second one, then the pose)."""
    sol = _fk_seed()
    real = sol.poses[sol.real].real
    return real[np.argsort(real[:, 3])]


def _real_T() -> list[float]:
    return sorted(np.tan(_real_modes()[:, 3] / 2).tolist())


def _mode_mm(k: int) -> list[float]:
    p = _real_modes()[k]
    return [p[0] / MM, p[1] / MM, p[2] / MM, p[3]]


def _inverse_jacobian_mm() -> np.ndarray:
    """J^-1 at the origin pose with the rotation column in mm/rad (the paper's units)."""
    return S.inverse_jacobian(_geometry("h4-example"), np.zeros(4)) / np.array([1, 1, 1, MM])


def _rest_acceleration() -> list[float]:
    """|x_ddot| (m/s^2) and theta_ddot (rad/s^2) for q_ddot = (10, -10, 10, 10) m/s^2 at rest, origin pose."""
    a = S.pose_acceleration(_geometry("h4-example"), np.zeros(4), np.zeros(4), np.array([10.0, -10, 10, 10]))
    return [float(np.linalg.norm(a[:3])), float(a[3])]


def _sweep_poses(robot: S.SchoenfliesRobot, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    ws = robot.workspace
    p = np.stack([rng.uniform(*ws["x"], 3 * n), rng.uniform(*ws["y"], 3 * n), rng.uniform(*ws["z"], 3 * n),
                  rng.uniform(*robot.theta_range, 3 * n)], -1)
    return p[S.inverse_kinematics(robot, p)[1]][:n]


def _never_internally_singular(name: str) -> bool:
    """Eq. (15) over 20 000 reachable poses of the documented workspace: some D_ijk stays away from 0."""
    robot = _geometry(name)
    sw = G.internal_singularity_sweep(robot, _sweep_poses(robot, 20_000, seed=1))
    return bool(np.min(sw["internal"]) > 1e-3)


def _h4_central_poses(n: int, seed: int) -> np.ndarray:
    """Random poses of the central H4 workspace: |x|, |y| <= 5 mm, z in [-40, -10] mm, |theta| <= pi/4."""
    rng = np.random.default_rng(seed)
    r = 5 * MM
    return np.stack([rng.uniform(-r, r, n), rng.uniform(-r, r, n), rng.uniform(-40 * MM, -10 * MM, n),
                     rng.uniform(-np.pi / 4, np.pi / 4, n)], -1)


def _h4_internal_sign_change(name: str) -> bool:
    """Whether the internal determinant of the 4x4 H4 matrix changes sign (or vanishes) over the central
    workspace (20 000 random poses): an internal singular surface crosses it."""
    sw = G.internal_singularity_sweep(_geometry(name), _h4_central_poses(20_000, seed=2))
    d = sw["internal_signed"][sw["reachable"]]
    return bool(np.min(d) <= 0 < np.max(d) or np.min(np.abs(d)) < 1e-9)


def _ideal_cycle(vmax: float, amax: float) -> float:
    return float(cycle_profile(vmax, amax).cycle_time)


def _peak_g() -> float:
    prof = cycle_profile(3.8, 130.0, n_samples=2001)
    return float(np.max(np.linalg.norm(prof.acceleration, axis=-1)) / 9.81)


_CYCLE_NOTE = ("measured on the prototype with a P/PI joint controller; parakin computes the ideal "
               "time-optimal law (12.5 mm corner blends, limits on the path norms). The measured time adds "
               "the tracking lag and settling of the controller and depends on its corner blending and limit "
               "definition: at (2.5, 100) the stop-and-go ideal is 0.420 s and the blended one 0.374 s, both "
               "below 0.45 s; at (3.8, 130) the stop-and-go ideal (0.330 s) exceeds the measured 0.28 s, so "
               "the prototype blended its corners (25 mm arcs give 0.267 s). Not the same quantity.")

EXAMPLES = [
    SeedExample(
        id="h4-ik-seed-pose", seed=H4, section="sec. 3.2.2, eq. (33)",
        quantity="joints q (mm) of H4 at (x, y, z, theta) = (5, -5, -30 mm, pi/6)",
        published=list(SEED_JOINTS), compute=_ik_mm, tolerance=5e-4, robot="h4-example",
    ),
    SeedExample(
        id="h4-fk-real-roots", seed=H4, section="sec. 3.2.2",
        quantity="real roots T = tan(theta/2) of the FK polynomial for the joints of eq. (33)",
        published=[-2.882, 0.268], compute=_real_T, tolerance=5e-4, robot="h4-example",
    ),
    SeedExample(
        id="h4-fk-expected-mode", seed=H4, section="sec. 3.2.2",
        quantity="assembly mode of T = 0.268: (x, y, z mm, theta rad)",
        published=[5.0, -5.0, -30.0, 0.524], compute=lambda: _mode_mm(1), tolerance=5e-3,
        robot="h4-example",
        note="the pose is recovered from joints printed to 1 um, hence the 5e-3 tolerance.",
    ),
    SeedExample(
        id="h4-fk-second-mode", seed=H4, section="sec. 3.2.2",
        quantity="assembly mode of T = -2.882: (x, y, z mm, theta rad)",
        published=[3.0, -7.95, -14.58, -2.47], compute=lambda: _mode_mm(0), tolerance=6e-3,
        robot="h4-example",
        note="x = 3 is printed with one digit (computed 3.004); the others to half a unit of the last digit.",
    ),
    SeedExample(
        id="h4-fk-real-count", seed=H4, section="sec. 3.2.2",
        quantity="number of real assembly modes for the joints of eq. (33)",
        published=2, compute=lambda: int(_fk_seed().real_count), tolerance=0.0, robot="h4-example",
    ),
    SeedExample(
        id="h4-fk-complex-count", seed=H4, section="sec. 3.2.1-3.2.2",
        quantity="number of (complex) assembly modes for the joints of eq. (33)",
        published=12, compute=lambda: int(_fk_seed().count), tolerance=0.0, robot="h4-example",
        known_discrepancy=True,
        note="the text squares eq. (29) to reach a 16th-degree polynomial and reports 'twelve solutions' "
             "with 'several repeated roots'. The exact eliminant (affine in one unknown, quadratic in "
             "(cos, sin)) has degree 8 in T; its 8 roots are 8 distinct assembly modes (residual < 1e-12, "
             "confirmed by complex Newton from 400 starts, tests/robots/test_h4.py). 8 is right.",
    ),
    SeedExample(
        id="h4-inverse-jacobian-origin", seed=H4, section="sec. 3.3, eq. (35)",
        quantity="inverse Jacobian at the origin pose (rows; rotation column in mm/rad)",
        published=[[-1, -1, 1, 6], [-1, 1, 1, -6], [0, 1, 1, 6], [1, 0, 1, 0]],
        compute=_inverse_jacobian_mm, tolerance=1e-9, robot="h4-example",
        note="the extraction kept only the digits (rows '6110', '6111', '61111'); the signs and the zero "
             "entries are those of eq. (35) for this geometry (row i: l_i^T / l_i.z and the lever of B_i).",
    ),
    SeedExample(
        id="h4-condition-origin", seed=H4, section="sec. 3.6.2",
        quantity="condition number of H4 at the origin pose ('about 8.56')",
        published=8.56, compute=lambda: float(S.condition_number(_geometry("h4-example"), np.zeros(4), 1e-3)),
        tolerance=5e-3, robot="h4-example",
        note="2-norm condition number of the unscaled J^-1 in the paper's millimetres (rotation column "
             "divided by 1 mm); with the lever h = 6 mm as length it is 2.12.",
    ),
    SeedExample(
        id="h4-acceleration-example", seed=H4, section="sec. 3.5",
        quantity="|x_ddot| (m/s^2) and theta_ddot (rad/s^2) for q_ddot = (10, -10, 10, 10) m/s^2",
        published=[23.0, 2.5], compute=_rest_acceleration, tolerance=0.05, robot="h4-example",
        known_discrepancy=True,
        note="not reproducible from the printed data: the example gives no velocities, which the "
             "derivative term of eqs. (39)-(41) needs; at rest that term vanishes and x_ddot = J q_ddot = "
             "(5, -2.5, 5) m/s^2 (norm 7.5) and theta_ddot = 1250 rad/s^2 (1.25 if the joint values in m/s^2 "
             "are mixed with the Jacobian in mm, half the printed 2.5). The acceleration relation is tested "
             "against finite differences instead.",
    ),
    SeedExample(
        id="par4-amplification", seed=PAR4, section="sec. II",
        quantity="tool rotation range (rad) of the +-pi/4 plate parallelogram through rho = 4",
        published=float(np.pi),
        compute=lambda: float(S.theta_from_internal(_geometry("par4"), np.pi / 4)), tolerance=1e-12,
        robot="par4",
    ),
    SeedExample(
        id="par4-no-internal-singularity", seed=PAR4, section="sec. III-B, eqs. (14)-(16)",
        quantity="Par4 with actuators at 90 degrees: rank(J_int) = 3 (some D_ijk != 0) over the workspace",
        published=True, compute=lambda: _never_internally_singular("par4"), tolerance=0.0, robot="par4",
        note="20 000 random reachable poses of the documented workspace box, theta over +-pi; the "
             "dimensions are ours (the seed gives none).",
    ),
    SeedExample(
        id="h4-symmetric-internal-singularity", seed=PAR4, section="sec. III-B",
        quantity="H4 with the actuators at 90 degrees: internal singularities cross the central workspace",
        published=True, compute=lambda: _h4_internal_sign_change("h4-symmetric"), tolerance=0.0,
        robot="h4-symmetric",
    ),
    SeedExample(
        id="h4-nonsymmetric-no-internal-singularity", seed=PAR4, section="sec. III-B",
        quantity="the non-symmetric H4 arrangement (seed 002's robot): none in the central workspace",
        published=False, compute=lambda: _h4_internal_sign_change("h4-example"), tolerance=0.0,
        robot="h4-example",
        note="central workspace |x|, |y| <= 5 mm, z in [-40, -10] mm, |theta| <= pi/4; the singular "
             "surface of this small example robot still crosses its reachable set 10-13 mm off the axis.",
    ),
    SeedExample(
        id="par4-peak-acceleration", seed=PAR4, section="Abstract, sec. V",
        quantity="peak acceleration of the (3.8 m/s, 130 m/s^2) cycle, in G",
        published=13.0, compute=_peak_g, tolerance=0.5,
        note="'13 G' is 130 m/s^2 rounded (13.25 G with g = 9.81); the time law reaches the limit.",
    ),
    SeedExample(
        id="par4-cycle-2.5-100", seed=PAR4, section="sec. V, Fig. 8",
        quantity="Adept cycle time (s, round trip) at v = 2.5 m/s, a = 100 m/s^2",
        published=0.45, compute=lambda: _ideal_cycle(2.5, 100.0), tolerance=0.005, known_discrepancy=True,
        note=_CYCLE_NOTE,
    ),
    SeedExample(
        id="par4-cycle-3.8-130", seed=PAR4, section="sec. V, Fig. 9",
        quantity="Adept cycle time (s, round trip) at v = 3.8 m/s, a = 130 m/s^2",
        published=0.28, compute=lambda: _ideal_cycle(3.8, 130.0), tolerance=0.005, known_discrepancy=True,
        note=_CYCLE_NOTE,
    ),
]

for _example in EXAMPLES:
    register(_example)
