"""Euler angles (all 12 sequences, intrinsic and extrinsic) and roll-pitch-yaw.

Conventions
-----------
A sequence is three upper-case axis letters, e.g. ``"ZYX"`` or ``"ZXZ"``
(Tait-Bryan: XYZ, XZY, YXZ, YZX, ZXY, ZYX; proper Euler: XYX, XZX, YXY, YZY,
ZXZ, ZYZ). Whether the rotations are about the moving axes is stated by the
``intrinsic`` argument, never by the letter case:

* intrinsic ``"ijk"``, angles ``(a, b, c)``: ``R = R_i(a) R_j(b) R_k(c)``;
* extrinsic ``"ijk"``, angles ``(a, b, c)``: ``R = R_k(c) R_j(b) R_i(a)``.

(scipy writes intrinsic ``"XYZ"`` and extrinsic ``"xyz"``; lower-case letters
are rejected here so that the two cannot be confused.)

:func:`matrix_to_euler` returns the middle angle in [-pi/2, pi/2]
(Tait-Bryan) or [0, pi] (proper Euler), the others in [-pi, pi]. At gimbal
lock (middle angle at the boundary, within ``gimbal_tol``) only the sum or
difference of the first and last angles is defined; the last *returned* angle
is then set to 0 (as scipy does) and the first one carries the rotation.

Roll-pitch-yaw: ``rpy = (roll, pitch, yaw)`` and ``R = Rz(yaw) Ry(pitch)
Rx(roll)``, i.e. extrinsic ``"XYZ"`` (= intrinsic ``"ZYX"`` with the angles
reversed). At gimbal lock ``yaw = 0``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.geometry.rotations import _matrices, _vectors, rot_x, rot_y, rot_z

__all__ = [
    "EULER_SEQUENCES",
    "euler_to_matrix",
    "matrix_to_euler",
    "rpy_to_matrix",
    "matrix_to_rpy",
]

FloatArray = NDArray[np.float64]

EULER_SEQUENCES: tuple[str, ...] = (
    "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
    "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ",
)  # fmt: skip

_AXIS = {"X": 0, "Y": 1, "Z": 2}
_ELEMENTARY = (rot_x, rot_y, rot_z)

# cos(middle) (Tait-Bryan) or sin(middle) (proper) below which the sequence is
# declared locked. Above it the decomposition below stays accurate (the last
# angle is solved from the residual rotation), so the threshold only decides
# where the deterministic choice "last angle = 0" starts; the reconstruction
# error it introduces is at most ~2 * gimbal_tol.
_GIMBAL_TOL = 1e-12


def _parse_sequence(sequence: str) -> tuple[int, int, int]:
    if not isinstance(sequence, str) or sequence not in EULER_SEQUENCES:
        hint = ""
        if isinstance(sequence, str) and sequence.upper() in EULER_SEQUENCES:
            hint = " (use upper-case letters; choose extrinsic with intrinsic=False)"
        raise ValueError(
            f"sequence must be one of {', '.join(EULER_SEQUENCES)}, got {sequence!r}{hint}"
        )
    i, j, k = (_AXIS[ch] for ch in sequence)
    return i, j, k


def euler_to_matrix(angles: ArrayLike, sequence: str = "XYZ", intrinsic: bool = True) -> FloatArray:
    """Rotation matrices of Euler angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles (rad), in the order of ``sequence``.
    sequence : str
        One of :data:`EULER_SEQUENCES`, e.g. ``"ZYX"``.
    intrinsic : bool
        True: rotations about the moving axes, ``R = R_i(a) R_j(b) R_k(c)``.
        False: about the fixed axes, ``R = R_k(c) R_j(b) R_i(a)``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> a = [0.1, 0.2, 0.3]
    >>> R = euler_to_matrix(a, "ZYX")
    >>> bool(np.allclose(R, rot_z(0.1) @ rot_y(0.2) @ rot_x(0.3)))
    True
    >>> bool(np.allclose(euler_to_matrix(a, "ZYX", intrinsic=False),
    ...                  rot_x(0.3) @ rot_y(0.2) @ rot_z(0.1)))
    True
    """
    axes = _parse_sequence(sequence)
    angles = _vectors(angles, "angles", 3)
    R1, R2, R3 = (_ELEMENTARY[ax](angles[..., n]) for n, ax in enumerate(axes))
    if intrinsic:
        return R1 @ R2 @ R3
    return R3 @ R2 @ R1


def _intrinsic_angles(R: FloatArray, i: int, j: int, k: int, zero_last: bool, tol: float) -> FloatArray:
    """Angles ``(a, b, c)`` with ``R = R_i(a) R_j(b) R_t(c)``, t = k or i.

    ``k`` is the third sequence axis; the sequence is proper Euler when
    ``k == i``. At gimbal lock ``c = 0`` if ``zero_last`` else ``a = 0``.
    """
    proper = k == i
    if proper:
        o = 3 - i - j  # the axis that does not appear in the sequence
    else:
        o = k
    # sign = +1 if (i, j, o) is a cyclic permutation of (0, 1, 2): then
    # e_i x e_j = sign e_o.
    sign = 1.0 if (j - i) % 3 == 1 else -1.0

    Rii, Rij, Rio = R[..., i, i], R[..., i, j], R[..., i, o]
    Rjj, Rjo, Rji = R[..., j, j], R[..., j, o], R[..., j, i]
    Roj, Roo, Roi = R[..., o, j], R[..., o, o], R[..., o, i]

    if proper:
        # R[i, i] = cos b; the rest of row i has norm sin b >= 0.
        sb = np.hypot(Rij, Rio)
        b = np.arctan2(sb, Rii)
        locked = sb <= tol
        # Column i of R: cos b e_i + sin b sin a e_j - sign sin b cos a e_o.
        a_free = np.arctan2(Rji, -sign * Roi)
    else:
        # R[i, o] = sign sin b; the rest of row i has norm cos b >= 0.
        cb = np.hypot(Rii, Rij)
        b = np.arctan2(sign * Rio, cb)
        locked = cb <= tol
        a_free = np.arctan2(-sign * Rjo, Roo)

    # With c = 0, R e_j = R_i(a) e_j = cos a e_j + sign sin a e_o for any b.
    a_locked = np.arctan2(sign * Roj, Rjj) if zero_last else np.zeros_like(b)
    a = np.where(locked, a_locked, a_free)

    # Solve c from the residual N = R_i(a)^T R = R_j(b) R_t(c): row j of N is
    # row j of R_t(c), and that row is cos a R[j, :] + sign sin a R[o, :].
    # Using the residual (rather than a second direct formula) keeps
    # R(a, b, c) accurate near gimbal lock where a itself is ill-conditioned.
    ca, sa = np.cos(a), np.sin(a)
    Njj = ca * Rjj + sign * sa * Roj
    if proper:
        # Row j of R_i(c): cos c e_j - sign sin c e_o.
        Njo = ca * Rjo + sign * sa * Roo
        c_free = np.arctan2(-sign * Njo, Njj)
    else:
        # Row j of R_k(c): cos c e_j + sign sin c e_i.
        Nji = ca * Rji + sign * sa * Roi
        c_free = np.arctan2(sign * Nji, Njj)
    c = np.where(locked & zero_last, 0.0, c_free)
    return np.stack([a, b, c], axis=-1)


def matrix_to_euler(
    R: ArrayLike,
    sequence: str = "XYZ",
    intrinsic: bool = True,
    gimbal_tol: float = _GIMBAL_TOL,
) -> FloatArray:
    """Euler angles of rotation matrices (inverse of :func:`euler_to_matrix`).

    The middle angle is computed with ``atan2`` from an entry and the norm of
    the two others of the same row (accurate everywhere), the first from two
    entries of a column, and the last from the residual rotation
    ``R_i(a)^T R`` so that the returned angles reproduce ``R`` to rounding
    error even close to gimbal lock. A sequence is locked when the cosine
    (Tait-Bryan) or sine (proper Euler) of the middle angle is at most
    ``gimbal_tol``; then the last returned angle is 0.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    sequence : str
        One of :data:`EULER_SEQUENCES`.
    intrinsic : bool
        See :func:`euler_to_matrix`.
    gimbal_tol : float
        Lock threshold (dimensionless), default 1e-12.

    Returns
    -------
    ndarray, shape (..., 3)
        Angles in the order of ``sequence``: middle one in [-pi/2, pi/2]
        (Tait-Bryan) or [0, pi] (proper), others in [-pi, pi].

    Examples
    --------
    >>> R = euler_to_matrix([0.1, -0.2, 0.3], "ZYX", intrinsic=False)
    >>> print(np.round(matrix_to_euler(R, "ZYX", intrinsic=False), 12))
    [ 0.1 -0.2  0.3]

    The middle angle of a proper Euler sequence is returned in [0, pi], so
    the equivalent triple with a positive middle angle comes back:

    >>> R = euler_to_matrix([0.1, -0.2, 0.3], "ZXZ")
    >>> a = matrix_to_euler(R, "ZXZ")
    >>> print(np.round(a, 12))
    [-3.04159265  0.2        -2.84159265]
    >>> bool(np.allclose(euler_to_matrix(a, "ZXZ"), R))
    True
    """
    i, j, k = _parse_sequence(sequence)
    R = _matrices(R, "R")
    if not gimbal_tol >= 0.0:
        raise ValueError(f"gimbal_tol must be non-negative, got {gimbal_tol}")
    if intrinsic:
        return _intrinsic_angles(R, i, j, k, zero_last=True, tol=gimbal_tol)
    # Extrinsic (i, j, k) with (a, b, c) is intrinsic (k, j, i) with (c, b, a);
    # the last returned angle is the first intrinsic one.
    rev = _intrinsic_angles(R, k, j, i, zero_last=False, tol=gimbal_tol)
    return rev[..., ::-1]


def rpy_to_matrix(rpy: ArrayLike) -> FloatArray:
    """Rotation matrices of roll-pitch-yaw angles, ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        ``(roll, pitch, yaw)`` in rad.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> R = rpy_to_matrix([0.1, 0.2, 0.3])
    >>> bool(np.allclose(R, rot_z(0.3) @ rot_y(0.2) @ rot_x(0.1)))
    True
    """
    rpy = _vectors(rpy, "rpy", 3)
    c, s = np.cos(rpy), np.sin(rpy)
    cr, cp, cy = c[..., 0], c[..., 1], c[..., 2]
    sr, sp, sy = s[..., 0], s[..., 1], s[..., 2]
    # The product Rz Ry Rx written out (one array instead of two batched 3x3 products).
    out = np.empty(rpy.shape[:-1] + (3, 3))
    out[..., 0, 0] = cy * cp
    out[..., 0, 1] = cy * sp * sr - sy * cr
    out[..., 0, 2] = cy * sp * cr + sy * sr
    out[..., 1, 0] = sy * cp
    out[..., 1, 1] = sy * sp * sr + cy * cr
    out[..., 1, 2] = sy * sp * cr - cy * sr
    out[..., 2, 0] = -sp
    out[..., 2, 1] = cp * sr
    out[..., 2, 2] = cp * cr
    return out


def matrix_to_rpy(R: ArrayLike, gimbal_tol: float = _GIMBAL_TOL) -> FloatArray:
    """Roll-pitch-yaw angles of rotation matrices (inverse of :func:`rpy_to_matrix`).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    gimbal_tol : float
        Lock threshold on ``cos(pitch)``; at lock ``yaw = 0`` and the roll
        carries the rotation about the (then common) x/z axis.

    Returns
    -------
    ndarray, shape (..., 3)
        ``(roll, pitch, yaw)``, pitch in [-pi/2, pi/2], roll and yaw in
        [-pi, pi].

    Examples
    --------
    >>> print(np.round(matrix_to_rpy(rpy_to_matrix([0.1, 0.2, 0.3])), 12))
    [0.1 0.2 0.3]
    >>> # gimbal lock: only roll - yaw is defined; yaw is set to 0
    >>> print(np.round(matrix_to_rpy(rpy_to_matrix([0.1, np.pi / 2, 0.3])), 12))
    [-0.2         1.57079633  0.        ]
    """
    return matrix_to_euler(R, "XYZ", intrinsic=False, gimbal_tol=gimbal_tol)
