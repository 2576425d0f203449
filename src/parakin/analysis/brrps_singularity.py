"""Singularities of the 2RS-2US structure of a 4-bRRPS mode (thesis sec. 3.2).

With the leg lengths fixed and the clutches of legs 1, 2 engaged, legs 1, 2 are
RS chains (``P_1``, ``P_2`` on circles about the revolute axes ``u_1``, ``u_2``)
and legs 3, 4 are US chains (``P_3``, ``P_4`` on spheres). The thesis
parametrises the structure by the angles ``theta_1``, ``theta_2`` of legs 1, 2
in their planes and the rotation ``theta_3`` of the platform about the line
``P_1 P_2`` (eqs. (3.4)-(3.9)); its closure equations are (3.1)-(3.3). Here
``v_i = z`` and ``h_i = u_i x v_i`` for the locked legs, ``u_i = w_1i``.

A mode with locked legs ``(i, j)`` and released ``(k, l)`` (0-based, increasing)
maps to the thesis numbering 1, 2, 3, 4 = i, j, k, l. The index ``k1`` depends
on which locked leg is called 1 (the RSSR loop is parametrised by ``theta_1``);
we follow the thesis and take the lower-numbered one.

The independent check is :func:`unreduced_singular_values`: the rank of the
unreduced loop-closure system (pose and every passive revolute angle as
unknowns) by finite differences.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_exp
from parakin.robots.brrps import NBRRPS, BRRPSMode, axis_direction

FloatArray = NDArray[np.float64]
_Z = np.array([0.0, 0.0, 1.0])


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.einsum("...k,...k->...", a, b)


def _unit(a: FloatArray) -> FloatArray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


@dataclass(frozen=True)
class RSRSStructure:
    """Platform constants of a 2RS-2US structure, thesis Fig. 3.2.

    ``order`` = legs (1, 2, 3, 4) of the thesis as 0-based robot legs;
    ``a = |P_2 - P_1|``, ``b_j = (B_j - P_1) . u_3`` and ``r_j = |P_j - B_j|``
    (j = 3, 4), ``phi34`` the angle from ``P_3 - B_3`` to ``P_4 - B_4`` about ``u_3``
    (eqs. (3.6)-(3.9)).
    """

    order: tuple[int, int, int, int]
    a: float
    b3: float
    r3: float
    b4: float
    r4: float
    phi34: float


def rsrs_structure(robot: NBRRPS, locked: tuple[int, int]) -> RSRSStructure:
    """The constants of eqs. (3.6)-(3.9) for the mode with ``locked`` legs engaged."""
    if robot.n_legs != 4 or len(locked) != 2:
        raise ValueError(f"the 2RS-2US analysis needs a 4-leg robot and two locked legs, got {locked}")
    released = tuple(i for i in range(4) if i not in locked)
    order = (min(locked), max(locked)) + released
    b = robot.platform_points[list(order)]
    axis = b[1] - b[0]
    a = float(np.linalg.norm(axis))
    u = axis / a
    offsets = []
    for j in (2, 3):
        along = float((b[j] - b[0]) @ u)
        offsets.append((along, b[j] - b[0] - along * u))
    (b3, d3), (b4, d4) = offsets
    r3, r4 = float(np.linalg.norm(d3)), float(np.linalg.norm(d4))
    phi34 = float(np.arctan2(np.cross(d3, d4) @ u, d3 @ d4))
    return RSRSStructure(order, a, b3, r3, b4, r4, phi34)  # type: ignore[arg-type]


def _frames(robot: NBRRPS, s: RSRSStructure, locked_angles: FloatArray):
    """Base data of the locked legs: ``a_1, a_2`` and ``u_i, v_i, h_i`` (batched over the angles)."""
    i1, i2 = s.order[:2]
    u1, u2 = axis_direction(locked_angles[..., 0]), axis_direction(locked_angles[..., 1])
    return robot.base_points[i1], robot.base_points[i2], u1, u2, np.cross(u1, _Z), np.cross(u2, _Z)


def _platform_frame(p1: FloatArray, p2: FloatArray, a2: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``u_3``, ``v_3 = q x u_3 / |q x u_3|``, ``h_3 = u_3 x v_3`` with ``q`` the unit ``p_1 - a_2``."""
    u3 = _unit(p2 - p1)
    q = _unit(p1 - a2)
    v3 = _unit(np.cross(q, u3))
    return u3, v3, np.cross(u3, v3)


def rsrs_points(
    robot: NBRRPS, s: RSRSStructure, theta: NDArray, lengths: NDArray, locked_angles: NDArray
) -> FloatArray:
    """Centres ``p_1 .. p_4`` of the spherical pairs from ``(theta_1, theta_2, theta_3)``, eqs. (3.4)-(3.9).

    ``lengths`` are the robot's leg lengths (robot order), ``locked_angles``
    the ``phi`` of thesis legs 1, 2. Returns (..., 4, 3) in thesis order.
    """
    theta = np.asarray(theta, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    locked_angles = np.asarray(locked_angles, dtype=float)
    a1, a2, _, _, h1, h2 = _frames(robot, s, locked_angles)
    l1, l2 = lengths[..., s.order[0]], lengths[..., s.order[1]]
    c, sn = np.cos(theta), np.sin(theta)
    p1 = a1 + l1[..., None] * (c[..., 0, None] * _Z + sn[..., 0, None] * h1)  # (3.4)
    p2 = a2 + l2[..., None] * (c[..., 1, None] * _Z + sn[..., 1, None] * h2)  # (3.5)
    u3, v3, h3 = _platform_frame(p1, p2, a2)
    c3, s3 = c[..., 2, None], sn[..., 2, None]
    c4 = c3 * np.cos(s.phi34) - s3 * np.sin(s.phi34)  # (3.8)
    s4 = c3 * np.sin(s.phi34) + s3 * np.cos(s.phi34)  # (3.9)
    p3 = p1 + s.b3 * u3 + s.r3 * (c3 * v3 + s3 * h3)  # (3.6)
    p4 = p1 + s.b4 * u3 + s.r4 * (c4 * v3 + s4 * h3)  # (3.7)
    return np.stack([p1, p2, p3, p4], axis=-2)


def rsrs_closure(
    robot: NBRRPS, s: RSRSStructure, theta: NDArray, lengths: NDArray, locked_angles: NDArray
) -> FloatArray:
    """Residuals of the 2RS-2US closure equations (3.1)-(3.3), (..., 3), in m^2."""
    p = rsrs_points(robot, s, theta, lengths, locked_angles)
    lengths = np.asarray(lengths, dtype=float)
    d12 = p[..., 1, :] - p[..., 0, :]
    d3 = p[..., 2, :] - robot.base_points[s.order[2]]
    d4 = p[..., 3, :] - robot.base_points[s.order[3]]
    return np.stack(
        [
            _dot(d12, d12) - s.a**2,  # (3.1)
            _dot(d3, d3) - lengths[..., s.order[2]] ** 2,  # (3.2)
            _dot(d4, d4) - lengths[..., s.order[3]] ** 2,  # (3.3)
        ],
        axis=-1,
    )


def rsrs_angles(mode: BRRPSMode, pose: Pose) -> FloatArray:
    """``(theta_1, theta_2, theta_3)`` of a pose on the mode's manifold, (..., 3)."""
    robot = mode.robot
    s = rsrs_structure(robot, mode.locked)
    angles = _thesis_locked_angles(mode, s)
    a1, a2, _, _, h1, h2 = _frames(robot, s, angles)
    world = robot.legs(pose)[3][..., list(s.order), :]
    g1, g2 = world[..., 0, :] - a1, world[..., 1, :] - a2
    th1 = np.arctan2(_dot(g1, h1), g1[..., 2])
    th2 = np.arctan2(_dot(g2, h2), g2[..., 2])
    u3, v3, h3 = _platform_frame(world[..., 0, :], world[..., 1, :], a2)
    d3 = world[..., 2, :] - world[..., 0, :] - s.b3 * u3
    th3 = np.arctan2(_dot(d3, h3), _dot(d3, v3))
    return np.stack([th1, th2, th3], axis=-1)


def _thesis_locked_angles(mode: BRRPSMode, s: RSRSStructure) -> FloatArray:
    angles = np.asarray(mode.locked_angles, dtype=float)
    return angles if mode.locked[0] == s.order[0] else angles[..., ::-1]


def pose_from_points(platform_points: FloatArray, world: FloatArray) -> Pose:
    """Least-squares rigid pose taking platform-frame points to world points (Kabsch), batched."""
    cb = platform_points.mean(axis=0)
    cw = world.mean(axis=-2)
    h = np.einsum("ni,...nj->...ij", platform_points - cb, world - cw[..., None, :])
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(np.swapaxes(vt, -1, -2) @ np.swapaxes(u, -1, -2)))
    fix = np.ones(d.shape + (3,))
    fix[..., 2] = d
    rotation = np.swapaxes(vt, -1, -2) @ (fix[..., :, None] * np.swapaxes(u, -1, -2))
    return Pose(cw - np.einsum("...ij,j->...i", rotation, cb), rotation)


@dataclass(frozen=True)
class RSRSForwardKinematics:
    """Newton on (3.1)-(3.3) in ``theta``: the pose, the angles and a converged flag."""

    pose: Pose
    theta: FloatArray
    converged: NDArray[np.bool_]
    residual: FloatArray


def rsrs_forward_kinematics(
    mode: BRRPSMode, lengths: NDArray, theta_guess: NDArray, *, tol: float = 1e-13, max_iter: int = 50
) -> RSRSForwardKinematics:
    """Forward kinematics of the 2RS-2US structure by Newton on eqs. (3.1)-(3.3) (sec. 3.2.1).

    The 3x3 Jacobian is taken by central differences; converged when the max
    residual (m^2) is below ``tol``. A second method beside
    :meth:`BRRPSMode.forward_kinematics` (Newton on the pose).
    """
    robot = mode.robot
    s = rsrs_structure(robot, mode.locked)
    angles = _thesis_locked_angles(mode, s)
    theta = np.array(theta_guess, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    eps = 1e-7
    for _ in range(max_iter):
        res = rsrs_closure(robot, s, theta, lengths, angles)
        if np.all(np.max(np.abs(res), axis=-1) < tol):
            break
        cols = []
        for k in range(3):
            d = np.zeros(3)
            d[k] = eps
            cols.append((rsrs_closure(robot, s, theta + d, lengths, angles)
                         - rsrs_closure(robot, s, theta - d, lengths, angles)) / (2 * eps))
        jac = np.stack(cols, axis=-1)
        theta = theta - np.linalg.solve(jac, res[..., None])[..., 0]
    res = np.max(np.abs(rsrs_closure(robot, s, theta, lengths, angles)), axis=-1)
    world = rsrs_points(robot, s, theta, lengths, angles)
    pose = pose_from_points(robot.platform_points[list(s.order)], world)
    return RSRSForwardKinematics(pose, theta, res < tol, res)


@dataclass(frozen=True)
class RSRSIndices:
    """Singularity measures of a 2RS-2US structure (thesis sec. 3.2.2), batched.

    ``matrix``: ``M`` of (3.22), (..., 2, 2); ``determinant``: (3.23);
    ``rssr``: ``|u_3 . u_2 x g_2|``, zero at a singularity of the RSSR loop
    ((3.21) undefined); ``ratio``: ``theta_2_dot / theta_1_dot`` of (3.21);
    ``k1``, ``k2``: (3.24); ``objective``: ``n`` of (3.25) (0 at a singularity,
    larger is farther).
    """

    matrix: FloatArray
    determinant: FloatArray
    rssr: FloatArray
    ratio: FloatArray
    k1: FloatArray
    k2: FloatArray
    objective: FloatArray


def objective_from_k(k1: NDArray, k2: NDArray) -> FloatArray:
    """``n = k1 / (k1 - 1)^4 + (k2 - 1)``, thesis eq. (3.25) (inf at k1 = 1 or k2 = inf)."""
    k1 = np.asarray(k1, dtype=float)
    k2 = np.asarray(k2, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        first = np.where(np.isfinite(k1), k1 / (k1 - 1.0) ** 4, 0.0)
    return first + (k2 - 1.0)


def rsrs_indices(mode: BRRPSMode, pose: Pose) -> RSRSIndices:
    """``M`` of (3.22) from the velocity equations (3.10)-(3.21), and k1, k2 (3.24), n (3.25).

    Column 1 of ``M`` holds ``p_3_dot . g_3`` and ``p_4_dot . g_4`` (eqs. (3.11),
    (3.12)) for ``theta_1_dot = 1``, ``theta_2_dot`` from (3.21) and
    ``theta_3_dot = 0``, using (3.13)-(3.20); column 2 the same for
    ``theta_3_dot = 1`` alone. The pose must lie on the mode's manifold.
    """
    robot = mode.robot
    s = rsrs_structure(robot, mode.locked)
    angles = _thesis_locked_angles(mode, s)
    a1, a2, u1, u2, _, _ = _frames(robot, s, angles)
    lengths, unit, _, world = robot.legs(pose)
    o = list(s.order)
    p = world[..., o, :]
    g = unit[..., o, :]
    l1, l2 = lengths[..., o[0], None], lengths[..., o[1], None]
    p1 = p[..., 0, :]
    u3, v3, h3 = _platform_frame(p1, p[..., 1, :], a2)
    n1 = l1 * np.cross(u1, g[..., 0, :])  # (3.13) per unit rate
    n2 = l2 * np.cross(u2, g[..., 1, :])  # (3.14)
    rssr = np.abs(_dot(u3, np.cross(u2, g[..., 1, :])))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = _dot(u3, n1) / _dot(u3, n2)  # (3.21)
    p1d = n1
    p2d = ratio[..., None] * n2
    u3d = (p2d - p1d) / s.a  # (3.17)
    q_vec = p1 - a2
    q_len = np.linalg.norm(q_vec, axis=-1, keepdims=True)
    q = q_vec / q_len
    qd = (n1 - _dot(q, n1)[..., None] * q) / q_len  # (3.18)
    x = np.cross(qd, u3) + np.cross(q, u3d)
    v3d = (x - _dot(v3, x)[..., None] * v3) / np.linalg.norm(np.cross(q, u3), axis=-1, keepdims=True)  # (3.19)
    h3d = np.cross(u3d, v3) + np.cross(u3, v3d)  # (3.20)
    rows_1, rows_2 = [], []
    for j, b_j, r_j, extra in ((2, s.b3, s.r3, 0.0), (3, s.b4, s.r4, s.phi34)):
        arm = p[..., j, :] - p1 - b_j * u3  # p_j - B_j
        cj = _dot(arm, v3)[..., None] / r_j
        sj = _dot(arm, h3)[..., None] / r_j
        pjd = p1d + b_j * u3d + r_j * (cj * v3d + sj * h3d)  # (3.15)/(3.16) with theta_3_dot = 0
        rows_1.append(_dot(pjd, g[..., j, :]))
        rows_2.append(_dot(np.cross(u3, arm), g[..., j, :]))
    matrix = np.stack([np.stack(rows_1, axis=-1), np.stack(rows_2, axis=-1)], axis=-1)
    m1, m2 = matrix[..., :, 0], matrix[..., :, 1]
    n_m1, n_m2 = np.linalg.norm(m1, axis=-1), np.linalg.norm(m2, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        k1 = n_m1 / n_m2
        k2 = n_m1 * n_m2 / np.abs(_dot(m1, m2))
    k1 = np.where(np.isfinite(k1), k1, np.inf)
    k2 = np.where(np.isnan(k2), 1.0, k2)
    determinant = matrix[..., 0, 0] * matrix[..., 1, 1] - matrix[..., 0, 1] * matrix[..., 1, 0]
    return RSRSIndices(matrix, determinant, rssr, ratio, k1, k2, objective_from_k(k1, k2))


def unreduced_closure(
    robot: NBRRPS, locked: tuple[int, ...], locked_angles: NDArray, lengths: NDArray, variables: NDArray,
    reference: Pose,
) -> FloatArray:
    """Loop closure with every passive variable kept: ``p + R b_i - a_i - l_i g(phi_i, psi_i) = 0``.

    ``variables`` = [dp (3), rotation vector (3) applied as ``exp(w) R_ref``,
    then ``phi_k`` of each released leg, then ``psi_i`` (tilt in the leg plane) of
    every leg]; ``g = cos(psi) z + sin(psi) (w_1(phi) x z)``. Returns (4 * 3,).
    """
    variables = np.asarray(variables, dtype=float)
    n = robot.n_legs
    released = [i for i in range(n) if i not in locked]
    position = reference.position + variables[:3]
    rotation = so3_exp(variables[3:6]) @ reference.rotation
    phi = np.empty(n)
    phi[list(locked)] = locked_angles
    phi[released] = variables[6 : 6 + len(released)]
    psi = variables[6 + len(released) :]
    w = axis_direction(phi)
    g = np.cos(psi)[:, None] * _Z + np.sin(psi)[:, None] * np.cross(w, _Z)
    world = position + robot.platform_points @ rotation.T
    return (world - robot.base_points - np.asarray(lengths)[:, None] * g).ravel()


def unreduced_singular_values(mode: BRRPSMode, pose: Pose, step: float = 1e-6) -> FloatArray:
    """Singular values (descending, normalised by the largest) of the unreduced closure Jacobian.

    Finite differences (central, ``step``) of :func:`unreduced_closure` at a
    single pose of the mode, rotation columns scaled by the characteristic
    length. The structure with locked actuators is singular iff the smallest is 0.
    """
    if pose.shape != ():
        raise ValueError(f"unreduced_singular_values needs a single pose, got batch shape {pose.shape}")
    robot = mode.robot
    config = robot.configuration(pose)
    released = [i for i in range(robot.n_legs) if i not in mode.locked]
    x0 = np.concatenate([np.zeros(6), config.angles[released], config.tilt])
    angles = np.asarray(mode.locked_angles, dtype=float)
    cols = []
    for k in range(len(x0)):
        d = np.zeros_like(x0)
        d[k] = step
        f = unreduced_closure(robot, mode.locked, angles, config.lengths, x0 + d, pose)
        b = unreduced_closure(robot, mode.locked, angles, config.lengths, x0 - d, pose)
        cols.append((f - b) / (2 * step))
    jac = np.stack(cols, axis=-1)
    jac[:, 3:6] /= robot.characteristic_length
    jac[:, 6:] /= robot.characteristic_length
    sv = np.linalg.svd(jac, compute_uv=False)
    return sv / sv[0]
