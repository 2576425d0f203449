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
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.analysis.bodies import Bar, Joint, Mechanism, mechanism_framework
from parakin.analysis.rigidity import DEFAULT_RTOL, Framework, analyze_rigidity
from parakin.analysis.unreduced import unreduced_measures, unreduced_system

__all__ = [
    "EXAMPLE_C_SINGULAR_X",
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
    rr = analyze_rigidity(fw, rtol=rtol)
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
