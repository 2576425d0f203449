"""Rotations: skew matrices, elementary rotations, unit quaternions, exp/log maps.

Conventions
-----------
* Quaternions are scalar-first ``[w, x, y, z]``; the rotation of a unit
  quaternion ``q = (cos(a/2), sin(a/2) n)`` is the rotation by the angle ``a``
  about the unit axis ``n`` (active, right-handed), so
  ``quat_to_matrix(q) @ v == quat_rotate(q, v)``.
* The Hamilton product is used: ``quat_to_matrix(quat_multiply(p, q)) ==
  quat_to_matrix(p) @ quat_to_matrix(q)``.
* Everything is batched over leading axes. An input of batch shape ``()``
  gives an output of batch shape ``()``; batch shapes broadcast like numpy.
* Canonical quaternions (those returned by :func:`matrix_to_quat` and
  :func:`rotvec_to_quat` of an angle in [0, pi]) have ``w >= 0``.

The exponential maps are (Sola, "Quaternion kinematics for the error-state
Kalman filter", 2017, eqs. (101), (77)-(78)):

* ``quat_exp(u) = (cos|u|, sin|u| u/|u|)``, a rotation by ``2|u|``;
* ``so3_exp(phi) = I + sin(t)/t [phi]x + (1 - cos t)/t^2 [phi]x^2`` with
  ``t = |phi|`` (Rodrigues).

Near angle 0 the ratios are evaluated by Taylor series; near pi the SO(3)
logarithm uses the symmetric part of ``R`` (the antisymmetric part vanishes
there and carries no direction information).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "rotate_points",
    "skew",
    "unskew",
    "rot_x",
    "rot_y",
    "rot_z",
    "quat_identity",
    "quat_multiply",
    "quat_conjugate",
    "quat_inverse",
    "quat_normalize",
    "quat_rotate",
    "quat_from_axis_angle",
    "quat_to_matrix",
    "matrix_to_quat",
    "quat_exp",
    "quat_log",
    "rotvec_to_quat",
    "quat_to_rotvec",
    "so3_exp",
    "so3_log",
    "slerp",
    "quat_distance",
    "is_rotation_matrix",
]

FloatArray = NDArray[np.float64]

# Below this angle the ratios sin(t)/t etc. are replaced by their Taylor
# series; at 1e-4 the first omitted term is ~1e-17 relative, below double eps.
_SERIES_THRESHOLD = 1e-4


def _vectors(x: ArrayLike, name: str, n: int) -> FloatArray:
    """Return ``x`` as a float array of shape (..., n), or raise ValueError."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim < 1 or arr.shape[-1] != n:
        raise ValueError(f"{name} must have shape (..., {n}), got shape {arr.shape}")
    return arr


def _matrices(x: ArrayLike, name: str) -> FloatArray:
    """Return ``x`` as a float array of shape (..., 3, 3), or raise ValueError."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim < 2 or arr.shape[-2:] != (3, 3):
        raise ValueError(f"{name} must have shape (..., 3, 3), got shape {arr.shape}")
    return arr


def _sinc(t: FloatArray) -> FloatArray:
    """``sin(t)/t`` accurate near 0 (t >= 0)."""
    small = t < _SERIES_THRESHOLD
    t_safe = np.where(small, 1.0, t)
    t2 = t * t
    return np.where(small, 1.0 - t2 / 6.0 + t2 * t2 / 120.0, np.sin(t_safe) / t_safe)


def _canonical(q: FloatArray) -> FloatArray:
    """Flip quaternions with ``w < 0`` so that ``w >= 0`` (same rotation)."""
    return np.where(q[..., :1] < 0.0, -q, q)


def skew(v: ArrayLike) -> FloatArray:
    """Skew-symmetric cross-product matrix.

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``S`` with ``S @ w == np.cross(v, w)``.

    Examples
    --------
    >>> print(skew([1.0, 2.0, 3.0]))
    [[ 0. -3.  2.]
     [ 3.  0. -1.]
     [-2.  1.  0.]]
    """
    v = _vectors(v, "v", 3)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    zero = np.zeros_like(x)
    return np.stack(
        [
            np.stack([zero, -z, y], axis=-1),
            np.stack([z, zero, -x], axis=-1),
            np.stack([-y, x, zero], axis=-1),
        ],
        axis=-2,
    )


def unskew(S: ArrayLike) -> FloatArray:
    """Inverse of :func:`skew` (the "vee" map).

    Only the antisymmetric part ``(S - S^T)/2`` is used, so a slightly
    non-skew input gives the nearest skew matrix's vector.

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> print(unskew(skew([1.0, 2.0, 3.0])))
    [1. 2. 3.]
    """
    S = _matrices(S, "S")
    return 0.5 * np.stack(
        [
            S[..., 2, 1] - S[..., 1, 2],
            S[..., 0, 2] - S[..., 2, 0],
            S[..., 1, 0] - S[..., 0, 1],
        ],
        axis=-1,
    )


def _elementary(angle: ArrayLike, axis: int) -> FloatArray:
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    R = np.zeros(a.shape + (3, 3))
    i, j = (axis + 1) % 3, (axis + 2) % 3
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def rot_x(angle: ArrayLike) -> FloatArray:
    """Rotation matrix about the x axis by ``angle`` (rad), shape (..., 3, 3).

    Examples
    --------
    >>> print(np.round(rot_x(np.pi / 2) @ [0.0, 1.0, 0.0], 12))
    [0. 0. 1.]
    """
    return _elementary(angle, 0)


def rot_y(angle: ArrayLike) -> FloatArray:
    """Rotation matrix about the y axis by ``angle`` (rad), shape (..., 3, 3).

    Examples
    --------
    >>> print(np.round(rot_y(np.pi / 2) @ [0.0, 0.0, 1.0], 12))
    [1. 0. 0.]
    """
    return _elementary(angle, 1)


def rot_z(angle: ArrayLike) -> FloatArray:
    """Rotation matrix about the z axis by ``angle`` (rad), shape (..., 3, 3).

    Examples
    --------
    >>> print(np.round(rot_z(np.pi / 2) @ [1.0, 0.0, 0.0], 12))
    [0. 1. 0.]
    """
    return _elementary(angle, 2)


def rotate_points(R: ArrayLike, points: ArrayLike) -> NDArray:
    """Rows ``R p_k`` of fixed body-frame points ``p_k`` (k, 3) for rotations ``R`` (..., 3, 3): (..., k, 3).

    One batched matmul (``points @ R^T``), about 4x faster on large batches than the
    equivalent ``einsum("...ij,kj->...ki")``; complex ``R`` (homotopy poses) work too.

    Examples
    --------
    >>> bool(np.allclose(rotate_points(rot_z(np.pi / 2), [[1.0, 0.0, 0.0]]), [[0.0, 1.0, 0.0]]))
    True
    """
    return np.asarray(points) @ np.swapaxes(np.asarray(R), -1, -2)


def quat_identity(shape: int | tuple[int, ...] = ()) -> FloatArray:
    """Identity quaternions ``[1, 0, 0, 0]`` of batch shape ``shape``.

    Examples
    --------
    >>> quat_identity((2,)).shape
    (2, 4)
    """
    shape = (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)
    q = np.zeros(shape + (4,))
    q[..., 0] = 1.0
    return q


def quat_multiply(p: ArrayLike, q: ArrayLike) -> FloatArray:
    """Hamilton product ``p * q`` (batch shapes broadcast).

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Scalar-first quaternions.

    Returns
    -------
    ndarray, shape (..., 4)
        The product; as rotations, apply ``q`` first, then ``p``.

    Examples
    --------
    >>> i, j = [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]
    >>> print(quat_multiply(i, j))  # i j = k
    [0. 0. 0. 1.]
    """
    p = _vectors(p, "p", 4)
    q = _vectors(q, "q", 4)
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def quat_conjugate(q: ArrayLike) -> FloatArray:
    """Quaternion conjugate ``[w, -x, -y, -z]``, shape (..., 4).

    Examples
    --------
    >>> print(quat_conjugate([1.0, 2.0, 3.0, 4.0]))
    [ 1. -2. -3. -4.]
    """
    q = _vectors(q, "q", 4)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_inverse(q: ArrayLike) -> FloatArray:
    """Multiplicative inverse ``conj(q) / |q|^2`` (the conjugate for unit ``q``).

    Raises
    ------
    ValueError
        If some quaternion of ``q`` is zero.

    Examples
    --------
    >>> print(quat_inverse([2.0, 0.0, 0.0, 0.0]))
    [ 0.5 -0.  -0.  -0. ]
    """
    q = _vectors(q, "q", 4)
    n2 = np.sum(q * q, axis=-1, keepdims=True)
    if np.any(n2 == 0.0):
        raise ValueError("q contains a zero quaternion, which has no inverse")
    return quat_conjugate(q) / n2


def quat_normalize(q: ArrayLike) -> FloatArray:
    """Scale quaternions to unit norm, shape (..., 4).

    Raises
    ------
    ValueError
        If some quaternion of ``q`` is zero (or not finite).

    Examples
    --------
    >>> print(quat_normalize([2.0, 0.0, 0.0, 0.0]))
    [1. 0. 0. 0.]
    """
    q = _vectors(q, "q", 4)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if not np.all(np.isfinite(n)) or np.any(n == 0.0):
        raise ValueError("q contains a zero or non-finite quaternion, cannot normalize")
    return q / n


def quat_rotate(q: ArrayLike, v: ArrayLike) -> FloatArray:
    """Rotate vectors ``v`` by unit quaternions ``q`` (``q v q*``).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions (not renormalised).
    v : array_like, shape (..., 3)
        Vectors; batch shapes of ``q`` and ``v`` broadcast.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> q = quat_from_axis_angle([0.0, 0.0, 1.0], np.pi / 2)
    >>> print(np.round(quat_rotate(q, [1.0, 0.0, 0.0]), 12))
    [0. 1. 0.]
    """
    q = _vectors(q, "q", 4)
    v = _vectors(v, "v", 3)
    w = q[..., :1]
    u = q[..., 1:]
    # v' = v + 2 w (u x v) + 2 u x (u x v), valid for |q| = 1.
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def quat_from_axis_angle(axis: ArrayLike, angle: ArrayLike) -> FloatArray:
    """Quaternion of the rotation by ``angle`` (rad) about ``axis``.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes; normalised here, must be non-zero.
    angle : array_like, shape (...)
        Angles; broadcasts with the batch shape of ``axis``.

    Returns
    -------
    ndarray, shape (..., 4)
        ``[cos(angle/2), sin(angle/2) * axis/|axis|]`` (not canonicalised:
        an angle in (pi, 2 pi) gives ``w < 0``).

    Examples
    --------
    >>> print(np.round(quat_from_axis_angle([0.0, 0.0, 2.0], np.pi), 12))
    [0. 0. 0. 1.]
    """
    axis = _vectors(axis, "axis", 3)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    if np.any(n == 0.0):
        raise ValueError("axis contains a zero vector, which defines no rotation axis")
    half = 0.5 * np.asarray(angle, dtype=float)[..., None]
    unit = axis / n
    unit, half = np.broadcast_arrays(unit, half)
    return np.concatenate([np.cos(half[..., :1]), np.sin(half) * unit], axis=-1)


def quat_to_matrix(q: ArrayLike) -> FloatArray:
    """Rotation matrices of quaternions, shape (..., 3, 3).

    A non-unit quaternion gives the rotation of its normalisation (the
    formula divides by ``|q|^2``).

    Raises
    ------
    ValueError
        If some quaternion is zero.

    Examples
    --------
    >>> q = quat_from_axis_angle([1.0, 0.0, 0.0], 0.3)
    >>> bool(np.allclose(quat_to_matrix(q), rot_x(0.3)))
    True
    """
    q = _vectors(q, "q", 4)
    n2 = np.sum(q * q, axis=-1)
    if np.any(n2 == 0.0):
        raise ValueError("q contains a zero quaternion, which is no rotation")
    s = 2.0 / n2
    w, x, y, z = np.moveaxis(q, -1, 0)
    xx, yy, zz = x * x * s, y * y * s, z * z * s
    xy, xz, yz = x * y * s, x * z * s, y * z * s
    wx, wy, wz = w * x * s, w * y * s, w * z * s
    return np.stack(
        [
            np.stack([1.0 - yy - zz, xy - wz, xz + wy], axis=-1),
            np.stack([xy + wz, 1.0 - xx - zz, yz - wx], axis=-1),
            np.stack([xz - wy, yz + wx, 1.0 - xx - yy], axis=-1),
        ],
        axis=-2,
    )


def matrix_to_quat(R: ArrayLike) -> FloatArray:
    """Canonical unit quaternion (``w >= 0``) of rotation matrices.

    Shepperd's method: of the four expressions ``4 w^2 = 1 + tr R``,
    ``4 x^2 = 1 + 2 R00 - tr R`` etc. the largest is used to obtain one
    component, and the others follow from off-diagonal sums/differences, so
    no division by a small number occurs (Shepperd, J. Guidance Control 1(3),
    1978).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (a slightly non-orthogonal input gives the
        quaternion of a nearby rotation).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> print(np.round(matrix_to_quat(rot_z(np.pi / 2)), 12))
    [0.70710678 0.         0.         0.70710678]
    """
    R = _matrices(R, "R")
    r00, r11, r22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    tr = r00 + r11 + r22
    # Differences (4 w x, 4 w y, 4 w z) and sums (4 x y, 4 x z, 4 y z) of
    # symmetric off-diagonal pairs.
    dx, dy, dz = R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]
    sxy, sxz, syz = R[..., 0, 1] + R[..., 1, 0], R[..., 0, 2] + R[..., 2, 0], R[..., 1, 2] + R[..., 2, 1]
    # Row n is 4 q_n q: the quaternion times its n-th component.
    rows = [
        [1.0 + tr, dx, dy, dz],
        [dx, 1.0 + 2.0 * r00 - tr, sxy, sxz],
        [dy, sxy, 1.0 + 2.0 * r11 - tr, syz],
        [dz, sxz, syz, 1.0 + 2.0 * r22 - tr],
    ]
    cand = np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)
    key = np.stack([tr, r00, r11, r22], axis=-1)
    best = np.argmax(key, axis=-1)[..., None, None]
    q = np.take_along_axis(cand, best, axis=-2)[..., 0, :]
    # The chosen candidate has its pivot component >= 1, so the norm is > 0.
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return _canonical(q)


def quat_exp(u: ArrayLike) -> FloatArray:
    """Exponential of pure quaternions ``(0, u)``: ``(cos|u|, sin|u| u/|u|)``.

    This is the rotation by ``2|u|`` about ``u`` (Sola 2017, eq. (101)).
    Series are used for small ``|u|``.

    Parameters
    ----------
    u : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions.

    Examples
    --------
    >>> print(np.round(quat_exp([0.0, 0.0, np.pi / 4]), 12))
    [0.70710678 0.         0.         0.70710678]
    """
    u = _vectors(u, "u", 3)
    t = np.linalg.norm(u, axis=-1)
    return np.concatenate([np.cos(t)[..., None], _sinc(t)[..., None] * u], axis=-1)


def quat_log(q: ArrayLike) -> FloatArray:
    """Logarithm of unit quaternions, inverse of :func:`quat_exp`.

    Returns ``u = atan2(|v|, w) v/|v|`` for ``q = (w, v)``, hence
    ``|u|`` in [0, pi] (``|u| > pi/2`` when ``w < 0``; ``q`` is not
    canonicalised, so ``quat_exp(quat_log(q)) == q``). The quaternion is
    implicitly normalised (only the direction of ``q`` matters). For
    ``q = (-1, 0, 0, 0)`` the direction is undefined and ``(pi, 0, 0)`` is
    returned.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> print(np.round(quat_log(quat_exp([0.1, -0.2, 0.3])), 12))
    [ 0.1 -0.2  0.3]
    """
    q = _vectors(q, "q", 4)
    w = q[..., 0]
    v = q[..., 1:]
    nv = np.linalg.norm(v, axis=-1)
    norm = np.sqrt(w * w + nv * nv)
    if np.any(norm == 0.0):
        raise ValueError("q contains a zero quaternion, which has no logarithm")
    # atan2(nv, w)/nv; for nv << w the series of atan(x)/x in x = nv/w, scaled
    # by 1/w. For w <= 0 the ratio is >= (pi/2)/nv and nv is not small unless
    # q ~ -1, where only nv == 0 is singular.
    small = (nv < _SERIES_THRESHOLD * norm) & (w > 0.0)
    w_safe = np.where(small, w, 1.0)
    x2 = (nv / w_safe) ** 2
    series = (1.0 - x2 / 3.0 + x2 * x2 / 5.0) / w_safe
    nv_safe = np.where(nv > 0.0, nv, 1.0)
    ratio = np.where(small, series, np.arctan2(nv, w) / nv_safe)
    u = ratio[..., None] * v
    minus_one = (nv == 0.0) & (w < 0.0)
    if np.any(minus_one):
        u = np.where(minus_one[..., None], np.array([np.pi, 0.0, 0.0]), u)
    return u


def rotvec_to_quat(phi: ArrayLike) -> FloatArray:
    """Quaternion of the rotation by ``|phi|`` about ``phi/|phi|``.

    Equal to ``quat_exp(phi / 2)``; canonical (``w >= 0``) for
    ``|phi| <= pi``.

    Parameters
    ----------
    phi : array_like, shape (..., 3)
        Rotation vectors (rad).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> print(np.round(rotvec_to_quat([0.0, np.pi, 0.0]), 12))
    [0. 0. 1. 0.]
    """
    phi = _vectors(phi, "phi", 3)
    return quat_exp(0.5 * phi)


def quat_to_rotvec(q: ArrayLike) -> FloatArray:
    """Rotation vector of quaternions, with angle ``|phi|`` in [0, pi].

    ``q`` and ``-q`` give the same result (the quaternion is canonicalised
    to ``w >= 0`` first).

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> q = quat_from_axis_angle([0.0, 0.0, 1.0], 0.5)
    >>> print(np.round(quat_to_rotvec(-q), 12))
    [0.  0.  0.5]
    """
    q = _vectors(q, "q", 4)
    return 2.0 * quat_log(_canonical(q))


def so3_exp(phi: ArrayLike) -> FloatArray:
    """Rotation matrix of rotation vectors (Rodrigues' formula).

    ``R = I + sin(t)/t [phi]x + (1 - cos t)/t^2 [phi]x^2``, ``t = |phi|``
    (Sola 2017, eq. (77)); ``(1 - cos t)/t^2`` is evaluated as
    ``(sin(t/2)/(t/2))^2 / 2`` to avoid cancellation.

    Parameters
    ----------
    phi : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> bool(np.allclose(so3_exp([0.0, 0.0, 0.4]), rot_z(0.4)))
    True
    """
    phi = _vectors(phi, "phi", 3)
    t = np.linalg.norm(phi, axis=-1)
    a = _sinc(t)
    b = 0.5 * _sinc(0.5 * t) ** 2
    S = skew(phi)
    S2 = S @ S
    return np.eye(3) + a[..., None, None] * S + b[..., None, None] * S2


def so3_log(R: ArrayLike) -> FloatArray:
    """Rotation vector of rotation matrices, inverse of :func:`so3_exp`.

    The angle is ``t = atan2(|vee(R - R^T)|/2, (tr R - 1)/2)`` in [0, pi].
    For ``cos t >= 0`` the axis comes from the antisymmetric part,
    ``phi = t/(2 sin t) vee(R - R^T)`` (series near 0). For ``cos t < 0`` the
    axis comes from the symmetric part, ``n n^T = (R + R^T - 2 cos t I) /
    (2 (1 - cos t))``, whose column with the largest diagonal entry is the
    best-conditioned; its sign is fixed by ``n . vee(R - R^T) >= 0``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    ndarray, shape (..., 3)
        Rotation vectors with ``|phi| <= pi``. At exactly ``pi`` the sign of
        the axis is that of the largest component of the axis (positive).

    Examples
    --------
    >>> print(np.round(so3_log(rot_y(0.7)), 12))
    [0.  0.7 0. ]
    """
    R = _matrices(R, "R")
    tr = R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2]
    vee = 2.0 * unskew(R)  # = 2 sin(t) n
    s = 0.5 * np.linalg.norm(vee, axis=-1)
    c = 0.5 * (tr - 1.0)
    t = np.arctan2(s, c)

    # Small/moderate angles: phi = t / sin(t) * vee / 2.
    big = c < 0.0
    ratio = 1.0 / np.where(big, 1.0, _sinc(t))
    phi_anti = 0.5 * ratio[..., None] * vee

    # Large angles: axis from the symmetric part.
    if not np.any(big):
        return phi_anti
    sym = 0.5 * (R + np.swapaxes(R, -1, -2)) - c[..., None, None] * np.eye(3)
    # sym = (1 - c) n n^T; pick the column with the largest diagonal entry.
    diag = np.diagonal(sym, axis1=-2, axis2=-1)
    k = np.argmax(diag, axis=-1)
    col = np.take_along_axis(sym, k[..., None, None], axis=-1)[..., 0]
    col_norm = np.linalg.norm(col, axis=-1, keepdims=True)
    # For c < 0 the pivot diagonal is >= (1 - c)/3 > 1/3, so col_norm > 0;
    # guard anyway where this branch is not selected.
    col_norm = np.where(big[..., None], col_norm, 1.0)
    n = col / col_norm
    sign = np.where(np.sum(n * vee, axis=-1) < 0.0, -1.0, 1.0)
    phi_sym = (sign * t)[..., None] * n
    return np.where(big[..., None], phi_sym, phi_anti)


def slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike, shortest: bool = True) -> FloatArray:
    """Spherical linear interpolation of unit quaternions.

    ``slerp(q0, q1, t) = q0 * exp(t log(q0^* q1))``: constant angular speed
    along the geodesic, ``q0`` at ``t = 0`` and ``q1`` at ``t = 1``
    (Shoemake, SIGGRAPH 1985).

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions.
    t : array_like, shape (...)
        Interpolation parameters; broadcasts with the batch shape of
        ``q0``/``q1`` (use ``t[:, None]`` to get every ``t`` for every pair).
    shortest : bool
        If True (default) and ``q0 . q1 < 0``, ``-q1`` is used so that the
        path is the shorter arc; then the value at ``t = 1`` is ``-q1``
        (the same rotation).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> q1 = quat_from_axis_angle([0.0, 0.0, 1.0], 1.0)
    >>> q = slerp(quat_identity(), q1, [0.0, 0.5, 1.0])
    >>> print(np.round(2 * np.arccos(q[:, 0]), 12))
    [0.  0.5 1. ]
    """
    q0 = _vectors(q0, "q0", 4)
    q1 = _vectors(q1, "q1", 4)
    t = np.asarray(t, dtype=float)
    d = quat_multiply(quat_conjugate(q0), q1)
    if shortest:
        d = _canonical(d)
    u = quat_log(d)
    return quat_multiply(q0, quat_exp(t[..., None] * u))


def quat_distance(q0: ArrayLike, q1: ArrayLike) -> FloatArray:
    """Geodesic angle (rad, in [0, pi]) between the rotations of ``q0`` and ``q1``.

    ``2 atan2(|vec(d)|, |w(d)|)`` with ``d = q0^* q1``: invariant to the sign
    of either quaternion and accurate for small and large angles.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> q = quat_from_axis_angle([1.0, 0.0, 0.0], 0.25)
    >>> round(float(quat_distance(q, -quat_identity())), 12)
    0.25
    """
    q0 = _vectors(q0, "q0", 4)
    q1 = _vectors(q1, "q1", 4)
    d = quat_multiply(quat_conjugate(q0), q1)
    return 2.0 * np.arctan2(np.linalg.norm(d[..., 1:], axis=-1), np.abs(d[..., 0]))


def is_rotation_matrix(R: ArrayLike, atol: float = 1e-9) -> NDArray[np.bool_]:
    """Whether ``R^T R = I`` and ``det R = 1`` within ``atol`` (entrywise).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float
        Absolute tolerance on the entries of ``R^T R - I`` and on ``det R - 1``.

    Returns
    -------
    ndarray of bool, shape (...)

    Examples
    --------
    >>> bool(is_rotation_matrix(rot_x(0.2))), bool(is_rotation_matrix(-np.eye(3)))
    (True, False)
    """
    R = _matrices(R, "R")
    if not atol >= 0:
        raise ValueError(f"atol must be non-negative, got {atol}")
    finite = np.all(np.isfinite(R), axis=(-2, -1))
    R = np.where(finite[..., None, None], R, 0.0)
    gram = np.swapaxes(R, -1, -2) @ R
    orth = np.all(np.abs(gram - np.eye(3)) <= atol, axis=(-2, -1))
    det_ok = np.abs(np.linalg.det(R) - 1.0) <= atol
    return orth & det_ok & finite
