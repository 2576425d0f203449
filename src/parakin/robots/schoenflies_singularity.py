"""Complete singularity analysis of the articulated-plate robots (seed 001 eqs. (1)-(16)).

Each chain ``i`` is a spatial parallelogram of two rods ``ij`` (j = 1, 2) from
``A_ij = A_i +- f_i/2`` to ``B_ij = B_i +- f_i/2`` (seed 001 Fig. 5); all eight
rods are parallel to ``l_i = B_i - A_i``.  Equiprojectivity of each rod gives
``J_tp x_dot_I = J_act q_dot`` (eq. (2)).

Plate velocity (eq. (7)): ``x_dot_I = (x_dot, y_dot, z_dot, wx, wy, wz, eps_dot)``
with ``w`` the angular velocity of the half plates (the seed's ``v_int`` of
eq. (12)) and ``eps_dot = tau_dot``, the rate of the internal mobility (the tool
turns at ``theta_dot = ratio * tau_dot``).  Row ``ij``:
``[l_i^T, ((B_ij - X) x l_i)^T, sigma_i l_i . g'(tau)]``.

Summing and differencing the two rows of each pair gives the block form of
eqs. (9)-(10): ``[[J_x, J_x^int], [0, J_int]] [x_dot; v_int] = [J_q q_dot; 0]``
with ``J_int`` rows ``(f_i x l_i)^T`` (eq. (11)).  Internal singularity: rank of
``J_int`` below 3 (eq. (14)), i.e. all four ``D_ijk`` of eq. (16) vanish.

For H4 the two lateral bars are not coupled (each turns about z with its own
rate), so ``v_int = (wx, wy, w1z, w2z)`` and ``J_int`` is 4x4 (the coupling of
eqs. (3)-(4) "is the key difference with H4"): an internal singularity is
``det J_int = 0``, a hypersurface that a workspace can cross.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.robots.schoenflies import (
    SchoenfliesRobot,
    _g,
    actuator_point_derivatives,
    actuator_points,
    as_pose_array,
    internal_coordinate,
    inverse_kinematics,
    platform_points,
)

__all__ = [
    "TRIPLES",
    "block_form",
    "internal_jacobian",
    "internal_singularity_sweep",
    "rod_endpoints",
    "singularity_report",
    "triple_determinants",
    "tp_jacobian",
]

TRIPLES = ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3))  # (1,2,3), (1,2,4), (1,3,4), (2,3,4) of eq. (15)


def _pair_vectors(robot: SchoenfliesRobot) -> NDArray:
    return robot.rod_pair_axes * robot.rod_pair_widths[:, None]


def rod_endpoints(robot: SchoenfliesRobot, pose: NDArray, q: NDArray) -> tuple[NDArray, NDArray]:
    """``A_ij`` and ``B_ij`` of the eight rods, each (..., 4, 2, 3) (seed 001 Fig. 5)."""
    half = 0.5 * _pair_vectors(robot)[:, None, :] * np.array([1.0, -1.0])[:, None]
    A = actuator_points(robot, q)[..., :, None, :] + half
    B = platform_points(robot, pose)[..., :, None, :] + half
    return A, B


def tp_jacobian(robot: SchoenfliesRobot, pose: NDArray, q: NDArray | None = None) -> tuple[NDArray, NDArray]:
    """``J_tp`` (..., 8, 7) and ``J_act`` (..., 8, 4) of seed 001 eqs. (2) and (8).

    Rows are ordered rod 11, 12, 21, ..., 42.  Columns of ``J_tp``:
    ``(x, y, z, wx, wy, wz, eps)`` as in eq. (7) (see the module doc for the
    meaning of ``w`` and ``eps``).  ``J_act[ij, i] = l_i . dA_i/dq_i``: the
    actuator-side bar of a parallelogram stays parallel to the motor axis (or
    translates with the slide), so both rods of a pair see the same actuator
    velocity.  For H4 the matrix is 8x8 with columns
    ``(x, y, z, wx, wy, w1z, w2z, theta)`` (lateral bars turning independently).
    """
    pose = as_pose_array(pose)
    if q is None:
        q, _ = inverse_kinematics(robot, pose)
    A, B = rod_endpoints(robot, pose, q)
    l = B - A
    X = pose[..., None, None, :3]
    g, dg, _ = _g(robot, internal_coordinate(robot, pose[..., 3]))
    internal = robot.lever[:, None] * np.sum(l * dg[..., None, None, :], -1)
    if robot.coupled_halves:
        cols = [l, np.cross(B - X, l), internal[..., None]]
    else:
        # C_k: revolute joint of the lateral bar of chain i on the central bar.
        C = X + (robot.lever[:, None] * g[..., None, :])[..., :, None, :]
        tilt = np.cross(B - X, l)[..., :2]
        spin = np.cross(B - C, l)[..., 2]
        onehot = (robot.halves[:, None] == np.arange(2))[:, None, :]
        cols = [l, tilt, spin[..., None] * onehot, internal[..., None] / robot.ratio]
    Jtp = np.concatenate(cols, -1).reshape(pose.shape[:-1] + (8, -1))
    dA, _ = actuator_point_derivatives(robot, q)
    jq = np.einsum("...ijk,...ik->...ij", l, dA)
    Jact = np.zeros(pose.shape[:-1] + (4, 2, 4))
    Jact[..., np.arange(4), :, np.arange(4)] = np.moveaxis(jq, -2, 0)
    return Jtp, Jact.reshape(pose.shape[:-1] + (8, 4))


def block_form(robot: SchoenfliesRobot, pose: NDArray, q: NDArray | None = None) -> dict[str, NDArray]:
    """Blocks of seed 001 eq. (10) from ``J_tp`` by row and column operations.

    Rows: half-sum and difference of the two rods of each pair.  Columns:
    operational ``(x, y, z, theta)`` first, then ``v_int``.  Returns
    ``J_x`` (..., 4, 4), ``J_x_int``, ``J_int`` (..., 4, 3 or 4), the
    lower-left block ``zero`` (..., 4, 4, which vanishes identically), and
    ``J_q`` (..., 4, 4) diagonal.
    """
    pose = as_pose_array(pose)
    Jtp, Jact = tp_jacobian(robot, pose, q)
    pairs = Jtp.reshape(Jtp.shape[:-2] + (4, 2, -1))
    act = Jact.reshape(Jact.shape[:-2] + (4, 2, 4))
    top, bottom = 0.5 * (pairs[..., 0, :] + pairs[..., 1, :]), pairs[..., 0, :] - pairs[..., 1, :]
    if robot.coupled_halves:
        op = [0, 1, 2, 6]
        scale = np.array([1.0, 1.0, 1.0, 1.0 / robot.ratio])
        rest = [3, 4, 5]
    else:
        op, scale, rest = [0, 1, 2, 7], np.ones(4), [3, 4, 5, 6]
    return {
        "J_x": top[..., op] * scale,
        "J_x_int": top[..., rest],
        "zero": bottom[..., op],
        "J_int": bottom[..., rest],
        "J_q": 0.5 * (act[..., 0, :] + act[..., 1, :]),
    }


def internal_jacobian(robot: SchoenfliesRobot, pose: NDArray, q: NDArray | None = None) -> NDArray:
    """``J_int`` of seed 001 eq. (11): rows ``(f_i x l_i)^T`` (..., 4, 3); (..., 4, 4) for H4."""
    pose = as_pose_array(pose)
    if q is None:
        q, _ = inverse_kinematics(robot, pose)
    return _internal_from_rods(robot, platform_points(robot, pose) - actuator_points(robot, q))


def _internal_from_rods(robot: SchoenfliesRobot, l: NDArray) -> NDArray:
    n = np.cross(_pair_vectors(robot), l)
    if robot.coupled_halves:
        return n
    onehot = (robot.halves[:, None] == np.arange(2)).astype(float)
    return np.concatenate([n[..., :2], n[..., 2:3] * onehot], -1)


def triple_determinants(J_int: NDArray, normalize: bool = True) -> NDArray:
    """``D_ijk = ((n_i x n_j) x ... )`` of seed 001 eq. (16) for the four triples, (..., 4).

    Eq. (16) as printed, ``((n_i x n_j) x n_j) . n_k``, is garbled (it is
    identically zero for a cross product taken twice with the same factor);
    the determinant meant is ``(n_i x n_j) . n_k = det(n_i, n_j, n_k)`` with
    ``n_i = f_i x l_i``.  With ``normalize`` the rows are unit vectors, so
    ``|D| <= 1`` is a scale-free distance to rank deficiency.
    """
    n = J_int
    if normalize:
        norm = np.linalg.norm(n, axis=-1, keepdims=True)
        n = np.divide(n, norm, out=np.zeros_like(n), where=norm > 0)
    return np.stack([np.einsum("...k,...k->...", np.cross(n[..., i, :], n[..., j, :]), n[..., k, :])
                     for i, j, k in TRIPLES], -1)


def _internal_measure(robot: SchoenfliesRobot, J_int: NDArray) -> tuple[NDArray, NDArray]:
    """Scale-free internal-singularity measure and its signed version.

    Coupled halves: ``max |D_ijk|`` of unit rows (0 iff rank < 3).  H4:
    ``det`` of the 4x4 matrix with unit rows (sign change = crossing).
    """
    if robot.coupled_halves:
        D = triple_determinants(J_int)
        return np.max(np.abs(D), -1), D[..., 0]
    norm = np.linalg.norm(J_int, axis=-1, keepdims=True)
    det = np.linalg.det(np.divide(J_int, norm, out=np.zeros_like(J_int), where=norm > 0))
    return np.abs(det), det


def internal_singularity_sweep(robot: SchoenfliesRobot, poses: NDArray, chunk: int = 200_000) -> dict[str, NDArray]:
    """Batched internal, under- and over-mobility measures over many poses.

    Returns ``reachable`` (...), ``internal`` (the measure of
    :func:`_internal_measure`, NaN where unreachable), ``internal_signed``,
    ``det_Jx`` and ``det_Jq`` (seed 001 eq. (1): over-mobility where
    ``det J_x = 0``, under-mobility where ``det J_q = 0``; ``J_x`` rows
    normalised by ``|l_i|`` and the rotation column by the characteristic
    length, ``J_q`` by ``|l_i||dA_i/dq_i|``).  Works in chunks to bound memory.
    """
    poses = as_pose_array(poses, "poses")
    flat = poses.reshape(-1, 4)
    keys = ("reachable", "internal", "internal_signed", "det_Jx", "det_Jq")
    out = {k: np.empty(flat.shape[0], bool if k == "reachable" else float) for k in keys}
    for s in range(0, flat.shape[0], chunk):
        p = flat[s:s + chunk]
        q, ok = inverse_kinematics(robot, p)
        qs = np.where(np.isfinite(q), q, 0.0)
        # One evaluation of the rod vectors feeds J_int, J_x and J_q (speed of 1e6-pose sweeps).
        l = platform_points(robot, p) - actuator_points(robot, qs)
        m, signed = _internal_measure(robot, _internal_from_rods(robot, l))
        _, dg, _ = _g(robot, internal_coordinate(robot, p[..., 3]))
        ln = np.linalg.norm(l, axis=-1)
        rot = robot.lever * np.sum(l * dg[..., None, :], -1) / (robot.ratio * robot.characteristic_length)
        Jx = np.concatenate([l, rot[..., None]], -1) / ln[..., None]
        dA, _ = actuator_point_derivatives(robot, qs)
        Jq = np.sum(l * dA, -1) / (ln * np.linalg.norm(dA, axis=-1))
        out["reachable"][s:s + chunk] = ok
        out["internal"][s:s + chunk] = np.where(ok, m, np.nan)
        out["internal_signed"][s:s + chunk] = np.where(ok, signed, np.nan)
        out["det_Jx"][s:s + chunk] = np.where(ok, np.linalg.det(Jx), np.nan)
        out["det_Jq"][s:s + chunk] = np.where(ok, np.prod(Jq, -1), np.nan)
    return {k: v.reshape(poses.shape[:-1]) for k, v in out.items()}


def singularity_report(robot: SchoenfliesRobot, pose: NDArray, tol: float = 1e-9) -> dict[str, Any]:
    """JSON-ready singularity analysis of one pose (for the CLI ``singularity`` command).

    Keys: ``reachable``, ``det_Jx`` / ``det_Jq`` (normalised, see
    :func:`internal_singularity_sweep`), ``over_mobility`` / ``under_mobility``,
    ``internal``: ``{"rank", "D", "measure", "singular", "size"}`` with
    ``D`` the four ``D_ijk`` (unit rows, triples 123, 124, 134, 234) for the
    coupled plates and ``[det]`` of the 4x4 matrix for H4.
    """
    pose = as_pose_array(pose)
    if pose.shape != (4,):
        raise ValueError(f"singularity_report needs a single pose, got shape {pose.shape}")
    sweep = internal_singularity_sweep(robot, pose[None])
    if not sweep["reachable"][0]:
        return {"robot": robot.name, "pose": pose.tolist(), "reachable": False}
    J = internal_jacobian(robot, pose)
    norm = np.linalg.norm(J, axis=-1, keepdims=True)
    sv = np.linalg.svd(J / np.where(norm > 0, norm, 1), compute_uv=False)
    rank = int(np.sum(sv > tol * max(sv[0], 1e-300)))
    D = triple_determinants(J) if robot.coupled_halves else np.array([sweep["internal_signed"][0]])
    full = J.shape[-1]
    return {
        "robot": robot.name,
        "pose": pose.tolist(),
        "reachable": True,
        "det_Jx": float(sweep["det_Jx"][0]),
        "det_Jq": float(sweep["det_Jq"][0]),
        "over_mobility": bool(abs(sweep["det_Jx"][0]) < tol),
        "under_mobility": bool(abs(sweep["det_Jq"][0]) < tol),
        "internal": {"rank": rank, "size": list(J.shape), "D": [float(v) for v in D],
                     "measure": float(sweep["internal"][0]), "singular": rank < full,
                     "singular_values": [float(v) for v in sv]},
    }
