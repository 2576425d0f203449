"""Kinematically redundant parallel robots of seed 003 (Fig. 2) and their singularities.

Three architectures, each configuration given by the joint points the paper
names (all coordinates in metres, in the base frame):

``redundant-planar-ternary`` (Fig. 3)
    points ``p1..p7``; legs P1-P6, P2-P7 (base to platform), P4-P6, P5-P7
    (ternary link P3 P4 P5 to platform); revolute joint to the base at P3.
``redundant-spatial`` (Fig. 4)
    points ``a1_1, a1_2, a2_1, a2_2, a3_1, a3_2, a4, a5, a6, b1, b2, b3,
    s1, s2, s3``; redundant leg i: U joints at A_i1, A_i2 (base axis along
    A_i1 A_i2, second axis normal to the leg plane), prismatic actuators to
    the revolute joint S_i, link S_i B_i (revolute at S_i, spherical at
    B_i); non-redundant UPS legs a4 -> b2, a5 -> b3, a6 -> b1.
``redundant-planar-binary`` (Fig. 5)
    points ``a1, a2, a3, b1..b4, s``; legs A1-B1, A2-B2, S-B3, S-B4;
    binary link A3 S with a revolute joint to the base at A3.

For each: the Jacobian J by elimination exactly as in seed 003 eqs. (14),
(32), (41); the body-and-joint :class:`~parakin.analysis.bodies.Mechanism`
(which gives both the unreduced system and the framework); and
:func:`singularity_report`.

Reference points (the paper does not give them): P_e is the midpoint of
P6 P7 (ternary), P the centroid of b1, b2, b3 (spatial) and of b1..b4
(binary).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, field_validator, model_validator

from parakin.analysis.bodies import Bar, Joint, Mechanism, mechanism_framework
from parakin.analysis.rigidity import DEFAULT_RTOL, Framework, analyze_rigidity
from parakin.analysis.unreduced import unreduced_measures, unreduced_system
from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import so3_exp
from parakin.model import registry
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.model.schema import PoseSpec, RobotFile
from parakin.robots.protocols import ForwardKinematics, InverseKinematics, RobotKind, describe_header, rotational_mask

__all__ = [
    "ACTUATORS",
    "EXAMPLE_C_SINGULAR_X",
    "JACOBIAN_SINGULAR_TOL",
    "RedundantFile",
    "RedundantRobot",
    "ROBOT_NAMES",
    "ROBOT_POINTS",
    "example_a_exact_points",
    "example_a_points",
    "example_b_path",
    "example_c_path",
    "jacobian",
    "jacobian_binary",
    "jacobian_spatial",
    "jacobian_ternary",
    "planar_workspace",
    "jacobian_measures",
    "robot_framework",
    "robot_mechanism",
    "singularity_path_report",
    "singularity_report",
    "validate_points",
]

ROBOT_POINTS: dict[str, tuple[str, ...]] = {
    "redundant-planar-ternary": tuple(f"p{i}" for i in range(1, 8)),
    "redundant-spatial": (
        "a1_1", "a1_2", "a2_1", "a2_2", "a3_1", "a3_2", "a4", "a5", "a6",
        "b1", "b2", "b3", "s1", "s2", "s3",
    ),
    "redundant-planar-binary": ("a1", "a2", "a3", "b1", "b2", "b3", "b4", "s"),
}
ROBOT_NAMES = tuple(ROBOT_POINTS)
_DIMENSION = {"redundant-planar-ternary": 2, "redundant-spatial": 3, "redundant-planar-binary": 2}
# Non-redundant legs of the spatial robot: base point -> platform point.
SPATIAL_UPS_LEGS = (("a4", "b2"), ("a5", "b3"), ("a6", "b1"))

_E = np.array([[0.0, -1.0], [1.0, 0.0]])


def _check_robot(robot_name: str) -> None:
    if robot_name not in ROBOT_POINTS:
        raise ValueError(f"robot_name: unknown robot {robot_name!r}; expected one of {list(ROBOT_NAMES)}")


def validate_points(robot_name: str, points: Mapping[str, Any]) -> dict[str, NDArray[np.float64]]:
    """Check a configuration (joint-point name -> coordinates) and return float arrays.

    Raises ValueError naming missing, extra or malformed point names.
    Coordinates may carry leading batch axes, identical for all points.
    """
    _check_robot(robot_name)
    if not isinstance(points, Mapping):
        raise ValueError(f"points: expected an object mapping point names to coordinates, got {type(points).__name__}")
    expected = ROBOT_POINTS[robot_name]
    missing = [n for n in expected if n not in points]
    extra = sorted(n for n in points if n not in expected)
    if missing or extra:
        msg = []
        if missing:
            msg.append(f"missing point(s) {missing}")
        if extra:
            msg.append(f"unknown point(s) {extra}")
        raise ValueError(f"points for {robot_name}: " + "; ".join(msg) + f" (expected {list(expected)})")
    d = _DIMENSION[robot_name]
    out: dict[str, NDArray[np.float64]] = {}
    shape = None
    for n in expected:
        try:
            a = np.asarray(points[n], dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"points[{n!r}]: expected {d} numbers, got {points[n]!r}") from None
        if a.ndim == 0 or a.shape[-1] != d or not np.all(np.isfinite(a)):
            raise ValueError(f"points[{n!r}]: expected {d} finite coordinates, got {points[n]!r}")
        if shape is None:
            shape = a.shape
        elif a.shape != shape:
            raise ValueError(f"points[{n!r}]: shape {a.shape} differs from the other points' {shape}")
        out[n] = a
    return out


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _dot(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.einsum("...i,...i->...", a, b)


# ---------------------------------------------------------------- Jacobians


def jacobian_ternary(points: Mapping[str, ArrayLike]) -> NDArray[np.float64]:
    """J of the ternary-link planar robot by elimination, seed 003 eq. (14).

    ``J c_dot = K q_dot`` with ``c = (x, y, phi)`` of P_e = midpoint of P6 P7.
    The third row eliminates ``p_dot_{3,5}`` through
    ``N = [p46^T lambda M; p57^T]^{-1}`` (eqs. (9)-(13)), with
    ``lambda M p35 = p34`` (eq. (9)).  Where that 2x2 matrix is singular the
    row is infinite (the false positive of sec. V-A).  Batched over leading
    axes of the coordinates.
    """
    p = validate_points("redundant-planar-ternary", points)
    pe = 0.5 * (p["p6"] + p["p7"])
    p16, p27 = p["p6"] - p["p1"], p["p7"] - p["p2"]
    p6e, p7e = pe - p["p6"], pe - p["p7"]
    p35, p34 = p["p5"] - p["p3"], p["p4"] - p["p3"]
    p46, p57 = p["p6"] - p["p4"], p["p7"] - p["p5"]
    n35 = _dot(p35, p35)
    c = _dot(p35, p34) / n35
    s = (p35[..., 0] * p34[..., 1] - p35[..., 1] * p34[..., 0]) / n35
    lam_m = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # eq. (9)
    ninv = np.stack([np.einsum("...i,...ij->...j", p46, lam_m), p57], -2)
    det = ninv[..., 0, 0] * ninv[..., 1, 1] - ninv[..., 0, 1] * ninv[..., 1, 0]
    adj = np.stack(
        [np.stack([ninv[..., 1, 1], -ninv[..., 0, 1]], -1), np.stack([-ninv[..., 1, 0], ninv[..., 0, 0]], -1)], -2
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        n_mat = adj / det[..., None, None]
        w = np.einsum("...i,...ij->...j", p35, n_mat)  # p35^T N
        row3_xy = w[..., :1] * p46 + w[..., 1:] * p57
        row3_phi = -(w[..., 0] * _dot(p46, p6e @ _E.T) + w[..., 1] * _dot(p57, p7e @ _E.T))
    row1 = np.concatenate([p16, -_dot(p16, p6e @ _E.T)[..., None]], -1)
    row2 = np.concatenate([p27, -_dot(p27, p7e @ _E.T)[..., None]], -1)
    row3 = np.concatenate([row3_xy, row3_phi[..., None]], -1)
    return np.stack([row1, row2, row3], -2)


def jacobian_spatial(points: Mapping[str, ArrayLike]) -> NDArray[np.float64]:
    """J of the spatial redundant robot, seed 003 eq. (32).

    Rows 1-3: ``[(s_i - b_i)^T, ((b_i - p) x (s_i - b_i))^T]`` (eq. (29), the
    H_i^{-1} term orthogonal to s_i - b_i dropped); rows 4-6 the UPS legs
    ``[(b - a)^T, ((b - p) x (b - a))^T]`` for a4 -> b2, a5 -> b3, a6 -> b1.
    ``c_dot = (p_dot, omega)``, p the centroid of b1, b2, b3.
    """
    q = validate_points("redundant-spatial", points)
    p = (q["b1"] + q["b2"] + q["b3"]) / 3.0
    rows = []
    for i in (1, 2, 3):
        g = q[f"s{i}"] - q[f"b{i}"]
        rows.append(np.concatenate([g, np.cross(q[f"b{i}"] - p, g)], -1))
    for a, b in SPATIAL_UPS_LEGS:
        g = q[b] - q[a]
        rows.append(np.concatenate([g, np.cross(q[b] - p, g)], -1))
    return np.stack(rows, -2)


def jacobian_binary(points: Mapping[str, ArrayLike]) -> NDArray[np.float64]:
    """J of the binary-link planar robot, seed 003 eq. (41).

    ``[(b_i - a_i)^T, (b_i - a_i)^T E nu_i]`` for legs 1, 2 (eq. (33)) and
    ``[(s - a3)^T, (s - a3)^T E (s - p)]`` (eqs. (38), (40)); ``nu_i = b_i - p``,
    p the centroid of b1..b4.
    """
    q = validate_points("redundant-planar-binary", points)
    p = (q["b1"] + q["b2"] + q["b3"] + q["b4"]) / 4.0
    rows = []
    for i in (1, 2):
        g = q[f"b{i}"] - q[f"a{i}"]
        rows.append(np.concatenate([g, _dot(g, (q[f"b{i}"] - p) @ _E.T)[..., None]], -1))
    g = q["s"] - q["a3"]
    rows.append(np.concatenate([g, _dot(g, (q["s"] - p) @ _E.T)[..., None]], -1))
    return np.stack(rows, -2)


_JACOBIANS = {
    "redundant-planar-ternary": jacobian_ternary,
    "redundant-spatial": jacobian_spatial,
    "redundant-planar-binary": jacobian_binary,
}


def jacobian(robot_name: str, points: Mapping[str, ArrayLike]) -> NDArray[np.float64]:
    """The eliminated Jacobian J of eqs. (14), (32), (41), shape (..., k, k)."""
    _check_robot(robot_name)
    return _JACOBIANS[robot_name](points)


def jacobian_measures(j: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``1 / kappa_2(J)`` and ``det(J)``, batched; ``(0, nan)`` where J is not finite."""
    j = np.asarray(j, dtype=float)
    finite = np.all(np.isfinite(j), axis=(-2, -1))
    safe = np.where(finite[..., None, None], j, 0.0)
    s = np.linalg.svd(safe, compute_uv=False)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_cond = np.where(s[..., 0] > 0, s[..., -1] / s[..., 0], 0.0)
    det = np.linalg.det(safe)
    return np.where(finite, inv_cond, 0.0), np.where(finite, det, np.nan)


# --------------------------------------------------------------- mechanisms


def _spatial_axes(q: Mapping[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    axes = {}
    for i in (1, 2, 3):
        e = _unit(q[f"a{i}_2"] - q[f"a{i}_1"])
        axes[f"e{i}"] = e
        # Normal of the leg plane (A_i1, A_i2, B_i; S_i lies in it by eq. (18));
        # B_i rather than S_i so that it stays defined when S_i reaches the
        # base line (the singularity of example B).
        axes[f"n{i}"] = _unit(np.cross(e, q[f"b{i}"] - q[f"a{i}_1"]))
    z = np.array([0.0, 0.0, 1.0])
    for a, b in SPATIAL_UPS_LEGS:
        leg = q[b] - q[a]
        u = np.cross(z, leg)
        if np.linalg.norm(u) < 1e-9 * np.linalg.norm(leg):
            u = np.array([1.0, 0.0, 0.0])
        u = _unit(u)
        axes[f"u{a[1]}"] = u
        axes[f"w{a[1]}"] = _unit(np.cross(leg, u))
    return axes


def robot_mechanism(robot_name: str, points: Mapping[str, ArrayLike]) -> Mechanism:
    """Body-and-joint description of a robot at one configuration (actuators locked)."""
    q = validate_points(robot_name, points)
    if next(iter(q.values())).ndim != 1:
        raise ValueError("points: robot_mechanism takes one configuration (no batch axes)")
    if robot_name == "redundant-planar-ternary":
        return Mechanism(
            2,
            q,
            {"base": ("p1", "p2", "p3"), "ternary": ("p3", "p4", "p5"), "platform": ("p6", "p7")},
            joints=(Joint("revolute", "base", "ternary", "p3"),),
            bars=(Bar("p1", "p6"), Bar("p2", "p7"), Bar("p4", "p6"), Bar("p5", "p7")),
            ground="base",
        )
    if robot_name == "redundant-planar-binary":
        return Mechanism(
            2,
            q,
            {"base": ("a1", "a2", "a3"), "link": ("a3", "s"), "platform": ("b1", "b2", "b3", "b4")},
            joints=(Joint("revolute", "base", "link", "a3"),),
            bars=(Bar("a1", "b1"), Bar("a2", "b2"), Bar("s", "b3"), Bar("s", "b4")),
            ground="base",
        )
    bodies: dict[str, tuple[str, ...]] = {
        "base": ("a1_1", "a1_2", "a2_1", "a2_2", "a3_1", "a3_2", "a4", "a5", "a6"),
        "platform": ("b1", "b2", "b3"),
    }
    joints = []
    for i in (1, 2, 3):
        for j in (1, 2):
            bodies[f"leg{i}_{j}"] = ()
            joints.append(Joint("universal", "base", f"leg{i}_{j}", f"a{i}_{j}", (f"e{i}", f"n{i}")))
        bodies[f"link{i}"] = ()
        joints.append(Joint("revolute", f"leg{i}_1", f"leg{i}_2", f"s{i}", (f"n{i}",)))
        joints.append(Joint("revolute", f"leg{i}_1", f"link{i}", f"s{i}", (f"n{i}",)))
        joints.append(Joint("spherical", f"link{i}", "platform", f"b{i}"))
    for a, b in SPATIAL_UPS_LEGS:
        leg = f"leg{a[1]}"
        bodies[leg] = ()
        joints.append(Joint("universal", "base", leg, a, (f"u{a[1]}", f"w{a[1]}")))
        joints.append(Joint("spherical", leg, "platform", b))
    return Mechanism(3, q, bodies, joints=tuple(joints), ground="base", axes=_spatial_axes(q))


def robot_framework(robot_name: str, points: Mapping[str, ArrayLike]) -> tuple[Framework, tuple[str, ...]]:
    """Bar-and-joint framework (and vertex names) of a robot at one configuration.

    Built by :func:`parakin.analysis.bodies.mechanism_framework` with the base
    as a free rigid subgraph, so a regular configuration has rank S(n, d)
    (eq. (2)) and a singular one less.  Vertex counts: 7 (ternary), 8
    (binary); spatial 43 = 18 base points (9 joint centres + 9 U-joint base
    axis vertices) + 1 auxiliary vertex (the base is flat) + 9 U-joint moving
    axis vertices + 6 revolute-axis vertices at S_i + 3 platform vertices +
    6 auxiliary vertices (each redundant leg's body {A, A + h n, S, S + h n}
    is a flat quadrilateral).
    """
    return mechanism_framework(robot_mechanism(robot_name, points))


def singularity_report(
    robot_name: str, points: Mapping[str, Any], *, rtol: float = DEFAULT_RTOL
) -> dict[str, dict[str, Any]]:
    """The three singularity tests of one configuration.

    Returns
    -------
    dict
        ``{"jacobian": {"inverse_condition", "determinant"},
        "unreduced": {"inverse_condition", "min_singular_value"},
        "rigidity": {"rank", "full_rank", "singular", "min_singular_value"}}``.
        ``determinant`` is None where the eliminated Jacobian cannot be formed
        (the matrix inverted in the elimination is singular).  The rigidity
        ``min_singular_value`` is the smallest non-trivial singular value of
        the row-normalised rigidity matrix.
    """
    q = validate_points(robot_name, points)
    inv_c, det = jacobian_measures(jacobian(robot_name, q))
    mech = robot_mechanism(robot_name, q)
    um = unreduced_measures(unreduced_system(mech))
    fw, _ = mechanism_framework(mech)
    rr = analyze_rigidity(fw, rtol=rtol, basis=False)
    det_f = float(det)
    return {
        "jacobian": {
            "inverse_condition": float(inv_c),
            "determinant": det_f if np.isfinite(det_f) else None,
        },
        "unreduced": {"inverse_condition": um.inverse_condition, "min_singular_value": um.min_singular_value},
        "rigidity": {
            "rank": int(rr.rank),
            "full_rank": bool(rr.full_rank),
            "singular": not rr.rigid,
            "min_singular_value": float(rr.min_nontrivial_singular_value),
        },
    }


def singularity_path_report(
    robot_name: str, path: Sequence[Mapping[str, Any]], *, rtol: float = DEFAULT_RTOL
) -> dict[str, list[dict[str, dict[str, Any]]]]:
    """``{"steps": [singularity_report(...) for each configuration]}``."""
    if isinstance(path, Mapping) or not isinstance(path, Sequence):
        raise ValueError("path: expected a list of point objects")
    steps = []
    for k, pts in enumerate(path):
        try:
            steps.append(singularity_report(robot_name, pts, rtol=rtol))
        except ValueError as exc:
            raise ValueError(f"path[{k}]: {exc}") from None
    return {"steps": steps}


# ----------------------------------------------------------------- examples


def example_a_points() -> dict[str, NDArray[np.float64]]:
    """Seed 003 sec. V-A (Fig. 6): the ternary-link robot at the false positive."""
    return {
        "p1": np.array([0.0, 0.0]),
        "p2": np.array([3.0, 0.0]),
        "p3": np.array([2.5, 1.0]),
        "p4": np.array([1.79, 1.71]),
        "p5": np.array([2.5, 2.0]),
        "p6": np.array([1.41, 2.63]),
        "p7": np.array([2.88, 2.92]),
    }


def example_a_exact_points() -> dict[str, NDArray[np.float64]]:
    """Example A with the rounding removed: the exact false positive.

    The printed P4 = (1.79, 1.71) is P3 + (-1, 1)/sqrt(2) (ternary link with
    delta = 45 deg, |P3 P4| = |P3 P5| = 1) rounded to two decimals; with it
    and the printed points the matrix inverted in eq. (11) is only nearly
    singular (sine of the angle between its rows 4e-4), so 1/kappa(J) is
    small but not zero.  Moving P7 by 0.00046 in x (a tenth of the printing
    resolution) makes ``[p46^T lambda M; p57^T]`` exactly singular:
    ``p57`` parallel to ``(lambda M)^T p46``.
    """
    p = example_a_points()
    p["p4"] = p["p3"] + np.array([-1.0, 1.0]) / np.sqrt(2.0)
    # lambda M = rotation by 45 deg (lambda = 1): w = p46^T lambda M.
    c = s = 1.0 / np.sqrt(2.0)
    w = (p["p6"] - p["p4"]) @ np.array([[c, -s], [s, c]])
    p["p7"] = np.array([p["p5"][0] + w[0] * (p["p7"][1] - p["p5"][1]) / w[1], p["p7"][1]])
    return p


EXAMPLE_B_BASE = {
    "a1_1": (-1.4, 0.0, 0.0),
    "a1_2": (-1.0, -0.69, 0.0),
    "a2_1": (0.7, 1.21, 0.0),
    "a2_2": (-0.1, 1.21, 0.0),  # printed "(-0,1, 1.21, 0)"
    "a3_1": (0.7, -1.21, 0.0),
    "a3_2": (1.1, -0.52, 0.0),
    "a4": (-1.5, 0.17, 0.0),
    "a5": (0.9, 1.21, 0.0),
    "a6": (0.6, -1.39, 0.0),
}
EXAMPLE_B_PLATFORM_START = {"b1": (-0.18, -0.43, 1.68), "b2": (-0.18, 0.43, 1.68), "b3": (0.35, 0.0, 1.15)}
EXAMPLE_B_PLATFORM_END = {"b1": (0.33, -1.24, 0.60), "b2": (0.33, -0.38, 0.60), "b3": (0.86, -0.81, 0.07)}
EXAMPLE_B_LINK_LENGTH = 0.1


def _example_b_end_parameter() -> float:
    """Fraction t* of the printed translation at which |B3 M3| = |S3 B3| = 0.1.

    There s3 = b3 + 0.1 (m3 - b3)/|m3 - b3| is exactly the midpoint m3 of
    A31 A32 (the printed final b3 is 0.0976 from m3, a rounding).
    """
    b0 = np.array(EXAMPLE_B_PLATFORM_START["b3"])
    delta = np.array(EXAMPLE_B_PLATFORM_END["b3"]) - b0
    m3 = 0.5 * (np.array(EXAMPLE_B_BASE["a3_1"]) + np.array(EXAMPLE_B_BASE["a3_2"]))
    w = b0 - m3
    a, b, c = delta @ delta, 2.0 * (w @ delta), w @ w - EXAMPLE_B_LINK_LENGTH**2
    return float((-b - np.sqrt(b * b - 4.0 * a * c)) / (2.0 * a))


def example_a_path(n_steps: int = 41) -> tuple[NDArray[np.float64], list[dict[str, NDArray[np.float64]]]]:
    """Seed 003 sec. V-A: from the printed (rounded) points to the exact false positive.

    Only P7 moves, linearly from its printed position (fraction 1 of the rounding
    left) to that of :func:`example_a_exact_points` (fraction 0); the other points
    are the exact ones. Returns the fractions and the point dicts.
    """
    if n_steps < 2:
        raise ValueError(f"n_steps: expected at least 2, got {n_steps}")
    printed, exact = example_a_points(), example_a_exact_points()
    fractions = np.linspace(1.0, 0.0, n_steps)
    path = []
    for s in fractions:
        pts = dict(exact)
        pts["p7"] = exact["p7"] + s * (printed["p7"] - exact["p7"])
        path.append(pts)
    return fractions, path


def example_b_path(n_steps: int = 101) -> list[dict[str, NDArray[np.float64]]]:
    """Seed 003 sec. V-B: the spatial robot's linear trajectory into a singularity.

    The platform translates (the printed start and end platforms differ by
    a translation) along the printed direction, for ``n_steps`` equally
    spaced steps, up to the parameter t* ~= 0.998 where s3 reaches the
    midpoint of A31 A32 exactly (known defect: the printed two decimals miss
    it).  Each S_i lies on the line B_i M_i (M_i the midpoint of A_i1 A_i2)
    at |S_i B_i| = 0.1.  Corrections from the issue: a_{2,2} = (-0.1, 1.21, 0),
    initial b1, b2 have x = -0.18.
    """
    if n_steps < 2:
        raise ValueError(f"n_steps: expected at least 2, got {n_steps}")
    t_end = _example_b_end_parameter()
    base = {k: np.array(v) for k, v in EXAMPLE_B_BASE.items()}
    path = []
    for t in np.linspace(0.0, t_end, n_steps):
        pts = dict(base)
        for i in (1, 2, 3):
            b0 = np.array(EXAMPLE_B_PLATFORM_START[f"b{i}"])
            b = b0 + t * (np.array(EXAMPLE_B_PLATFORM_END[f"b{i}"]) - b0)
            m = 0.5 * (base[f"a{i}_1"] + base[f"a{i}_2"])
            pts[f"b{i}"] = b
            pts[f"s{i}"] = b + EXAMPLE_B_LINK_LENGTH * _unit(m - b)
        if t == t_end:
            # Snap to the exact midpoint: the closed form above is accurate to
            # round-off, and the singularity is the collinearity itself.
            pts["s3"] = 0.5 * (base["a3_1"] + base["a3_2"])
        path.append({k: pts[k] for k in ROBOT_POINTS["redundant-spatial"]})
    return path


EXAMPLE_C_SINGULAR_X = 3.5


def example_c_path(x_values: ArrayLike | None = None) -> tuple[NDArray[np.float64], list[dict[str, NDArray[np.float64]]]]:
    """Seed 003 sec. V-C (Fig. 9): the binary-link robot on a horizontal path.

    The platform translates horizontally from the printed initial pose; the
    x of b1 runs over ``x_values`` (default -3 to 10 in steps of 0.1, which
    contains 3.5 exactly, the pose where S, B3, B4 are collinear).  S stays
    at (0, 2.5).

    Returns
    -------
    x_values : ndarray
    path : list of point dicts
    """
    xs = (np.arange(-30, 101) / 10.0) if x_values is None else np.asarray(x_values, dtype=float).ravel()
    start = {"b1": (-3.0, 10.0), "b2": (-3.0, 7.0), "b3": (-6.5, 7.0), "b4": (-6.5, 10.0)}
    fixed = {"a1": (12.0, 15.0), "a2": (8.0, 0.0), "a3": (-2.0, 1.0), "s": (0.0, 2.5)}
    path = []
    for x in xs:
        pts = {k: np.array(v) for k, v in fixed.items()}
        for k, (bx, by) in start.items():
            # b_i.x = x + (b_i0.x - b_10.x): written so that x = 3.5 gives b3.x = 0 exactly.
            pts[k] = np.array([x + (bx - start["b1"][0]), by])
        path.append({k: pts[k] for k in ROBOT_POINTS["redundant-planar-binary"]})
    return xs, path


# ------------------------------------------------------------ verdicts


JACOBIAN_SINGULAR_TOL = 1e-8
"""``1/kappa(J)`` at or below this counts as the eliminated Jacobian calling the configuration singular."""


def singularity_verdict(report: Mapping[str, Mapping[str, Any]], *, jacobian_tol: float = JACOBIAN_SINGULAR_TOL) -> dict[str, bool]:
    """Compare the Jacobian's verdict with the rigidity matrix's (seed 003 sec. V).

    ``jacobian_singular``: ``1/kappa(J) <= jacobian_tol`` (or J cannot be
    formed); ``rigidity_singular``: the framework flexes (rank below S(n, d),
    sec. II); ``false_positive``: the Jacobian says singular, the rigidity
    matrix does not (sec. V-A); ``false_negative``: the reverse (sec. V-B, V-C).
    """
    jac = report["jacobian"]["inverse_condition"] <= jacobian_tol or report["jacobian"]["determinant"] is None
    rig = bool(report["rigidity"]["singular"])
    return {
        "jacobian_singular": bool(jac),
        "rigidity_singular": rig,
        "false_positive": bool(jac and not rig),
        "false_negative": bool(rig and not jac),
    }


# ------------------------------------------------------------ robots

ACTUATORS: dict[str, tuple[tuple[str, str], ...]] = {
    "redundant-planar-ternary": (("p1", "p6"), ("p2", "p7"), ("p4", "p6"), ("p5", "p7")),
    "redundant-spatial": (
        ("a1_1", "s1"), ("a1_2", "s1"), ("a2_1", "s2"), ("a2_2", "s2"), ("a3_1", "s3"), ("a3_2", "s3"),
        ("a4", "b2"), ("a5", "b3"), ("a6", "b1"),
    ),
    "redundant-planar-binary": (("a1", "b1"), ("a2", "b2"), ("s", "b3"), ("s", "b4")),
}
"""Actuated prismatic joints (point pairs); the joint coordinates are their lengths."""

PLATFORM_POINTS: dict[str, tuple[str, ...]] = {
    "redundant-planar-ternary": ("p6", "p7"),
    "redundant-spatial": ("b1", "b2", "b3"),
    "redundant-planar-binary": ("b1", "b2", "b3", "b4"),
}
_SPATIAL_SLIDERS = ("s1", "s2", "s3")


def reference_point(robot_name: str, points: Mapping[str, NDArray[np.float64]]) -> NDArray[np.float64]:
    """P_e / P of the task coordinates (not given by seed 003; our choice, see the module docstring)."""
    names = PLATFORM_POINTS[robot_name]
    return sum(points[n] for n in names) / len(names)


class RedundantFile(RobotFile):
    """Schema of a ``redundant-*`` robot file: the home configuration by its joint points.

    ``points`` maps the joint-point names of seed 003 (see :data:`ROBOT_POINTS`)
    to coordinates in the file's length unit.  A pose moves the platform
    rigidly from this home (position = the reference point, orientation
    relative to home) with the redundant variable held: the ternary link
    (P4, P5) and the binary link's joint S stay where they are at home; the
    spatial robot's S_i stays on the line from B_i to the midpoint of
    A_i1 A_i2 at its home distance from B_i (the rule of seed 003 sec. V-B).
    """

    points: dict[str, list[float]]
    characteristic_length: float | None = Field(default=None, gt=0.0)
    home: PoseSpec | None = None

    @field_validator("architecture")
    @classmethod
    def _known(cls, value: str) -> str:
        if value not in ROBOT_POINTS:
            raise ValueError(f"expected one of {list(ROBOT_NAMES)}, got {value!r}")
        return value

    @model_validator(mode="after")
    def _points_match(self) -> "RedundantFile":
        validate_points(self.architecture, self.points)
        return self


@dataclass(frozen=True, eq=False)
class RedundantRobot:
    """A kinematically redundant robot of seed 003 Fig. 2 (holonomic, redundant variable held).

    ``inverse_kinematics`` gives the actuator lengths of a pose,
    ``inverse_jacobian`` their rates per platform twist (at the reference
    point) with the redundant variable held; :meth:`singularity_report` adds the
    eliminated Jacobian (eqs. (14), (32), (41)), the unreduced system and the
    rigidity matrix, the three tests of seed 003 sec. V.
    """

    name: str
    architecture: str
    description: str
    reference: str
    home_points: Mapping[str, NDArray[np.float64]]
    characteristic_length: float
    home: Pose
    source: Mapping[str, Any]

    kind = RobotKind.HOLONOMIC

    @property
    def task_space(self) -> TaskSpace:  # type: ignore[override]
        return TaskSpace.SE3 if _DIMENSION[self.architecture] == 3 else TaskSpace.PLANAR

    @property
    def dimension(self) -> int:
        return _DIMENSION[self.architecture]

    @property
    def dof(self) -> int:
        return self.task_space.dimension

    @property
    def n_joints(self) -> int:
        return len(ACTUATORS[self.architecture])

    @property
    def _local(self) -> dict[str, NDArray[np.float64]]:
        """Platform points in the platform frame (home reference point, home orientation)."""
        ref = reference_point(self.architecture, self.home_points)
        return {n: self.home_points[n] - ref for n in PLATFORM_POINTS[self.architecture]}

    def _rotation(self, pose: Pose) -> NDArray[np.float64]:
        rot = pose.rotation
        return rot[..., :2, :2] if self.dimension == 2 else rot

    def configuration(self, pose: Pose) -> dict[str, NDArray[np.float64]]:
        """All joint points at ``pose`` (batched): the map from task pose to seed 003's points."""
        d = self.dimension
        if pose.position is None or pose.position.shape[-1] != d:
            raise ValueError(f"pose: expected a {self.task_space.value} pose")
        rot = self._rotation(pose)
        shape = pose.shape
        out = {n: np.broadcast_to(p, shape + (d,)).copy() for n, p in self.home_points.items()}
        for n, b in self._local.items():
            out[n] = pose.position + np.einsum("...ij,j->...i", rot, b)
        if self.architecture == "redundant-spatial":
            for i in (1, 2, 3):
                b = out[f"b{i}"]
                m = 0.5 * (self.home_points[f"a{i}_1"] + self.home_points[f"a{i}_2"])
                out[f"s{i}"] = b + self._slider_offsets[i - 1] * _unit(m - b)
        return out

    @property
    def _slider_offsets(self) -> tuple[float, float, float]:
        """|S_i B_i| at home (the binary links of the redundant legs)."""
        return tuple(float(np.linalg.norm(self.home_points[f"s{i}"] - self.home_points[f"b{i}"])) for i in (1, 2, 3))

    def inverse_kinematics(self, pose: Pose) -> InverseKinematics:
        """Actuator lengths ``|x - y|`` of the pairs in :data:`ACTUATORS` at ``pose``."""
        pts = self.configuration(pose)
        joints = np.stack([np.linalg.norm(pts[a] - pts[b], axis=-1) for a, b in ACTUATORS[self.architecture]], -1)
        return InverseKinematics(joints=joints, reachable=np.all(joints > 0, axis=-1), details={})

    def _point_rates(self, pose: Pose) -> dict[str, NDArray[np.float64]]:
        """d(point)/d(twist) for every moving point, shape (..., d, dof); absent = fixed."""
        d = self.dimension
        pts = self.configuration(pose)
        rates: dict[str, NDArray[np.float64]] = {}
        for n in PLATFORM_POINTS[self.architecture]:
            r = pts[n] - pose.position
            eye = np.broadcast_to(np.eye(d), r.shape[:-1] + (d, d))
            if d == 2:
                rot_col = (r @ _E.T)[..., None]  # omega E r
            else:
                rot_col = -_cross_matrices(r)  # omega x r = -[r]x omega
            rates[n] = np.concatenate([eye, rot_col], -1)
        if self.architecture == "redundant-spatial":
            for i in (1, 2, 3):
                b = pts[f"b{i}"]
                m = 0.5 * (self.home_points[f"a{i}_1"] + self.home_points[f"a{i}_2"])
                dist = np.linalg.norm(m - b, axis=-1)
                u = (m - b) / dist[..., None]
                # s = b + l u(b): ds/db = I - (l / |m - b|) (I - u u^T).
                proj = np.eye(3) - u[..., :, None] * u[..., None, :]
                ds_db = np.eye(3) - (self._slider_offsets[i - 1] / dist)[..., None, None] * proj
                rates[f"s{i}"] = ds_db @ rates[f"b{i}"]
        return rates

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> NDArray[np.float64]:
        """``q_dot = J t`` with the redundant variable held, shape (..., n_joints, dof).

        Row of actuator (x, y): ``u^T (dx/dt - dy/dt)`` with ``u = (x - y)/|x - y|``;
        ``t = (v, omega)`` at the reference point.  Not the eliminated J of
        eqs. (14), (32), (41), which maps the other way (see :func:`jacobian`).
        """
        pts = self.configuration(pose)
        rates = self._point_rates(pose)
        zero = np.zeros(pose.shape + (self.dimension, self.dof))
        rows = []
        for a, b in ACTUATORS[self.architecture]:
            u = _unit(pts[a] - pts[b])
            rows.append(np.einsum("...i,...ij->...j", u, rates.get(a, zero) - rates.get(b, zero)))
        return np.stack(rows, -2)

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """Damped Gauss-Newton on the pose: minimise ``|q(pose) - joints|^2`` (n_joints >= dof)."""
        target = np.asarray(joints, dtype=float)
        if target.shape[-1:] != (self.n_joints,):
            raise ValueError(f"joints must have shape (..., {self.n_joints}), got {target.shape}")
        shape = target.shape[:-1]
        guess = guess or self.home
        d = self.dimension
        position = np.broadcast_to(guess.position, shape + (d,)).copy()
        rotation = np.broadcast_to(guess.rotation, shape + (3, 3)).copy()
        iterations = np.zeros(shape, dtype=int)
        scale = self.characteristic_length
        mask = rotational_mask(self.task_space)
        colscale = np.where(mask, 1.0 / scale, 1.0)
        for _ in range(max_iter):
            pose = self._pose(position, rotation)
            residual = self.inverse_kinematics(pose).joints - target
            active = np.max(np.abs(residual), axis=-1) > tol * scale
            if not np.any(active):
                break
            jac = self.inverse_jacobian(pose) * colscale
            jt = np.swapaxes(jac, -1, -2)
            normal = jt @ jac + 1e-12 * np.eye(self.dof)
            step = -np.linalg.solve(normal, (jt @ residual[..., None]))[..., 0] * colscale
            step = np.where(active[..., None], step, 0.0)
            iterations += active
            position = position + step[..., :d]
            if d == 2:
                c, s = np.cos(step[..., 2]), np.sin(step[..., 2])
                rz = np.zeros(shape + (3, 3))
                rz[..., 0, 0], rz[..., 0, 1], rz[..., 1, 0], rz[..., 1, 1], rz[..., 2, 2] = c, -s, s, c, 1.0
                rotation = rz @ rotation
            else:
                rotation = so3_exp(step[..., 3:]) @ rotation
        pose = self._pose(position, rotation)
        residual = np.max(np.abs(self.inverse_kinematics(pose).joints - target), axis=-1)
        return ForwardKinematics(pose, residual <= tol * scale, residual, iterations)

    def _pose(self, position: NDArray[np.float64], rotation: NDArray[np.float64]) -> Pose:
        if self.dimension == 2:
            return Pose.planar(position, np.arctan2(rotation[..., 1, 0], rotation[..., 0, 0]))
        return Pose(position, rotation)

    def limit_checks(self, pose: Pose, ik: InverseKinematics | None = None) -> dict[str, NDArray[np.bool_]]:
        """``stroke``: every actuator length is positive (the files give no strokes)."""
        ik = ik or self.inverse_kinematics(pose)
        return {"stroke": np.all(ik.joints > 0, axis=-1)}

    def mechanism(self, pose: Pose) -> Mechanism:
        """Body-and-joint description at one pose (actuators locked)."""
        return robot_mechanism(self.architecture, _single(self.configuration(pose)))

    def framework(self, pose: Pose) -> tuple[Framework, tuple[str, ...]]:
        """Bar-and-joint framework at one pose (seed 003 sec. II) and its vertex names."""
        return robot_framework(self.architecture, _single(self.configuration(pose)))

    def singularity_points_report(self, points: Mapping[str, Any], *, rtol: float = DEFAULT_RTOL) -> dict[str, Any]:
        """:func:`singularity_report` of a configuration given by its joint points, with the verdict."""
        rep: dict[str, Any] = dict(singularity_report(self.architecture, points, rtol=rtol))
        rep["verdict"] = singularity_verdict(rep)
        return rep

    def singularity_report(self, pose: Pose, characteristic_length: float | None = None) -> dict[str, Any]:
        """Payload of ``parakin singularity`` (hook of :mod:`parakin.robots.protocols`).

        ``"configuration"``: the joint points at ``pose``; ``"measures"``: the
        generic keys (``determinant``, ``inverse_condition``,
        ``min_singular_value``, ``characteristic_length``) of the homogenised
        eliminated Jacobian of eqs. (14)/(32)/(41), plus ``"jacobian"``,
        ``"unreduced"``, ``"rigidity"`` and ``"verdict"``
        (:func:`singularity_report`, :func:`singularity_verdict`).
        """
        # Imported here: parakin.analysis.singularity imports parakin.robots (cycle at import time).
        from parakin.analysis.singularity import jacobian_measures as homogenised_measures

        length = self.characteristic_length if characteristic_length is None else float(characteristic_length)
        pts = _single(self.configuration(pose))
        jac = jacobian(self.architecture, pts)
        generic = homogenised_measures(jac, rotational_mask(self.task_space), length).to_json()
        rep = self.singularity_points_report(pts)
        return {"configuration": {k: v.tolist() for k, v in pts.items()}, "measures": {**generic, **rep}}

    def scene(self, frames: int = 21) -> dict[str, Any]:
        """3-D scene hook of the report: the platform translated along x through home (redundant variable held).

        Points are every joint point (z = 0 for the planar robots); segments
        the actuators and the rigid links (base outline, ternary / binary
        link, platform outline, the spatial robot's links S_i B_i).
        """
        n = max(int(frames), 1)
        offsets = np.linspace(-0.2, 0.2, n) * self.characteristic_length if n > 1 else np.zeros(1)
        d = self.dimension
        shift = np.zeros((n, d))
        shift[:, 0] = offsets
        pos = self.home.position + shift
        pose = Pose.planar(pos, np.zeros(n)) if d == 2 else Pose(pos, np.broadcast_to(np.eye(3), (n, 3, 3)))
        pts = self.configuration(pose)

        def lift(a: NDArray[np.float64]) -> NDArray[np.float64]:
            return a if d == 3 else np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], -1)

        names = list(ROBOT_POINTS[self.architecture])
        plat = list(PLATFORM_POINTS[self.architecture])
        links = [(a, b) for a, b in zip(plat, plat[1:] + plat[:1])] if len(plat) > 2 else [tuple(plat)]
        links += {
            "redundant-planar-ternary": [("p3", "p4"), ("p4", "p5"), ("p5", "p3")],
            "redundant-planar-binary": [("a3", "s")],
            "redundant-spatial": [(f"s{i}", f"b{i}") for i in (1, 2, 3)],
        }[self.architecture]
        out = []
        for k in range(n):
            point_arr = np.stack([lift(pts[m][k]) for m in names])
            act = np.stack([[lift(pts[a][k]), lift(pts[b][k])] for a, b in ACTUATORS[self.architecture]])
            body = np.stack([[lift(pts[a][k]), lift(pts[b][k])] for a, b in links])
            out.append({"label": f"dx = {offsets[k]:+.3f} m", "points": {"joint points": point_arr},
                        "segments": {"actuators": act, "links": body}})
        return {"frames": out, "slider": "platform translation along x (redundant variable held)",
                "note": "Joint points of seed 003; the redundant variable is held as in the pose convention."}

    def describe(self) -> dict[str, Any]:
        """What ``parakin show`` prints (SI units)."""
        return {
            **describe_header(self),
            "points": {k: v.tolist() for k, v in self.home_points.items()},
            "actuators": [list(p) for p in ACTUATORS[self.architecture]],
            "platform_point_names": list(PLATFORM_POINTS[self.architecture]),
            "characteristic_length": self.characteristic_length,
            "home": self.home.to_json(),
        }


def _cross_matrices(r: NDArray[np.float64]) -> NDArray[np.float64]:
    """Batched [r]_x."""
    z = np.zeros(r.shape[:-1])
    return np.stack(
        [np.stack([z, -r[..., 2], r[..., 1]], -1), np.stack([r[..., 2], z, -r[..., 0]], -1),
         np.stack([-r[..., 1], r[..., 0], z], -1)], -2
    )


def _single(points: Mapping[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    if next(iter(points.values())).ndim != 1:
        raise ValueError("pose: one pose expected (no batch axes)")
    return dict(points)


def build(desc: RedundantFile) -> RedundantRobot:
    """The robot of a validated ``redundant-*`` file (SI units)."""
    ls, angle = desc.length_scale(), desc.angle_scale()
    pts = {k: np.asarray(v, dtype=float) * ls for k, v in validate_points(desc.architecture, desc.points).items()}
    for v in pts.values():
        v.setflags(write=False)
    arch = desc.architecture
    ref = reference_point(arch, pts)
    if desc.characteristic_length is not None:
        length = desc.characteristic_length * ls
    else:
        length = float(np.sqrt(np.mean([np.sum((pts[n] - ref) ** 2) for n in PLATFORM_POINTS[arch]])))
    task = TaskSpace.SE3 if _DIMENSION[arch] == 3 else TaskSpace.PLANAR
    home_json = {"position": ref.tolist()} if desc.home is None else desc.home.as_json(ls, angle)
    try:
        home = parse_pose(home_json, task, "home")
    except InputError as exc:
        raise ValueError(str(exc)) from None
    return RedundantRobot(
        name=desc.name,
        architecture=arch,
        description=desc.description,
        reference=desc.reference,
        home_points=pts,
        characteristic_length=length,
        home=home,
        source=desc.model_dump(),
    )


for _name, _summary in (
    ("redundant-planar-ternary", "planar kinematically redundant robot with a ternary link (seed 003 Fig. 3)"),
    ("redundant-spatial", "spatial redundant robot, three redundant and three UPS legs (seed 003 Fig. 4)"),
    ("redundant-planar-binary", "planar kinematically redundant robot with a binary link (seed 003 Fig. 5)"),
):
    registry.register(_name, RedundantFile, build, _summary)


def planar_workspace(robot: RedundantRobot, request: Any) -> dict[str, Any]:
    """Workspace sweep of the planar redundant robots (a ``register_workspace`` hook).

    A constant-orientation x-y grid (``request.resolution`` per axis, home
    +- 2 characteristic lengths, phi of the home pose or ``options["pose"]``)
    with the redundant variable held; constraints ``reachable``, ``stroke``
    (positive actuator lengths) and ``singularity`` (inverse condition of the
    homogenised actuator Jacobian, redundant variable held, at least
    ``request.singularity_threshold``).  Batched over the grid.  Returns
    ``{"summary": ...}`` with the keys of ``parakin workspace``.
    """
    from datetime import datetime, timezone

    from parakin import __version__
    from parakin.analysis.singularity import singularity_measures

    if robot.dimension != 2:
        raise InputError(f"{robot.name}: the planar sweep is for the planar robots")
    options = dict(getattr(request, "options", {}) or {})
    phi = 0.0 if robot.home.phi is None else float(robot.home.phi)
    if options.get("pose"):
        phi = float(parse_pose(options["pose"], TaskSpace.PLANAR, "--pose").phi)
    n = int(request.resolution)
    half = 2.0 * robot.characteristic_length
    cx, cy = robot.home.position
    ax = np.linspace(cx - half, cx + half, n)
    ay = np.linspace(cy - half, cy + half, n)
    gx, gy = np.meshgrid(ax, ay, indexing="ij")
    pose = Pose.planar(np.stack([gx, gy], -1), np.full(gx.shape, phi))
    ik = robot.inverse_kinematics(pose)
    checks = {"reachable": ik.reachable, **robot.limit_checks(pose, ik)}
    checks["singularity"] = singularity_measures(robot, pose).inverse_condition >= request.singularity_threshold
    feasible = np.logical_and.reduce(list(checks.values()))
    cell = (ax[1] - ax[0]) * (ay[1] - ay[0]) if n > 1 else 0.0
    summary = {
        "robot": robot.name,
        "sweep": "constant-orientation",
        "grid": {k: {"min": float(a[0]), "max": float(a[-1]), "count": int(a.size)} for k, a in (("x", ax), ("y", ay))},
        "points": int(feasible.size),
        "satisfied": {k: int(np.count_nonzero(v)) for k, v in checks.items()},
        "feasible": int(np.count_nonzero(feasible)),
        "feasible_fraction": float(np.count_nonzero(feasible) / feasible.size),
        "feasible_measure": float(np.count_nonzero(feasible) * cell),
        "measure_unit": "m^2",
        "parameters": {"phi": phi, "singularity_threshold": float(request.singularity_threshold),
                       "characteristic_length": robot.characteristic_length},
        "parakin_version": __version__,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
    }
    return {"summary": summary}
