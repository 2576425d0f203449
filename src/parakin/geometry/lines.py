"""Plucker lines, line-line distance and segment-segment distance.

A line through the point ``p`` with direction ``d`` has the Plucker
coordinates ``L = (d, m)`` with moment ``m = p x d`` (stored as one array of
shape (..., 6), direction first). Any point of the line gives the same
moment, and ``d . m = 0``. With a unit direction the coordinates are
*normalised* and ``|m|`` is the distance of the line from the origin.

The reciprocal product ``L1 * L2 = d1 . m2 + d2 . m1`` vanishes exactly when
the lines are coplanar (intersect or are parallel); for non-parallel lines
``dist = |L1 * L2| / |d1 x d2|`` (Pottmann & Wallner, "Computational Line
Geometry", 2001, sec. 2.1).

:func:`segment_segment_distance` is the distance between two segments (used
for leg-leg clearance: a leg is a capsule, and two capsules collide when the
distance between their axes is below the sum of their radii). It minimises the
convex quadratic ``|P(s) - Q(t)|^2`` over the unit square ``[0, 1]^2``; its
minimum is either the interior critical point or lies on one of the four
edges, and each edge minimum is a point-segment projection. All five
candidates are evaluated and the smallest kept, which handles parallel,
nearly parallel and degenerate (zero-length) segments without special
branching.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.geometry.rotations import _vectors

__all__ = [
    "plucker_from_points",
    "plucker_from_point_direction",
    "plucker_to_point_direction",
    "reciprocal_product",
    "LineClosestPoints",
    "line_closest_points",
    "line_distance",
    "SegmentClosestPoints",
    "segment_segment_closest_points",
    "segment_segment_distance",
]

FloatArray = NDArray[np.float64]


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.sum(a * b, axis=-1)


def plucker_from_point_direction(p: ArrayLike, d: ArrayLike, normalize: bool = True) -> FloatArray:
    """Plucker coordinates ``(d, p x d)`` of the line through ``p`` along ``d``.

    Parameters
    ----------
    p : array_like, shape (..., 3)
        A point of the line.
    d : array_like, shape (..., 3)
        Direction (non-zero); batch shapes broadcast.
    normalize : bool
        If True (default) the direction is scaled to unit length first.

    Returns
    -------
    ndarray, shape (..., 6)
        ``[d, m]`` with ``m = p x d``.

    Examples
    --------
    >>> print(plucker_from_point_direction([0.0, 1.0, 0.0], [2.0, 0.0, 0.0]))
    [ 1.  0.  0.  0.  0. -1.]
    """
    p = _vectors(p, "p", 3)
    d = _vectors(d, "d", 3)
    n = np.linalg.norm(d, axis=-1, keepdims=True)
    if np.any(n == 0.0):
        raise ValueError("d contains a zero vector, which defines no line direction")
    if normalize:
        d = d / n
    p, d = np.broadcast_arrays(p, d)
    return np.concatenate([d, np.cross(p, d)], axis=-1)


def plucker_from_points(p: ArrayLike, q: ArrayLike, normalize: bool = True) -> FloatArray:
    """Plucker coordinates of the line through the points ``p`` and ``q``.

    The direction is ``q - p`` (unit if ``normalize``), the moment ``p x d``.

    Parameters
    ----------
    p, q : array_like, shape (..., 3)
        Two distinct points of the line.
    normalize : bool
        If True (default) the direction is a unit vector.

    Returns
    -------
    ndarray, shape (..., 6)

    Raises
    ------
    ValueError
        If ``p`` and ``q`` coincide for some line.

    Examples
    --------
    >>> print(plucker_from_points([0.0, 0.0, 1.0], [0.0, 3.0, 1.0]))
    [ 0.  1.  0. -1.  0.  0.]
    """
    p = _vectors(p, "p", 3)
    q = _vectors(q, "q", 3)
    d = q - p
    if np.any(np.linalg.norm(d, axis=-1) == 0.0):
        raise ValueError("p and q coincide for some line: no direction is defined")
    return plucker_from_point_direction(p, d, normalize=normalize)


def _lines(line: ArrayLike, name: str) -> tuple[FloatArray, FloatArray]:
    line = _vectors(line, name, 6)
    d = line[..., :3]
    if np.any(np.linalg.norm(d, axis=-1) == 0.0):
        raise ValueError(f"{name} contains a line with zero direction")
    return d, line[..., 3:]


def plucker_to_point_direction(line: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Point closest to the origin and unit direction of Plucker lines.

    ``p0 = d x m / |d|^2``, ``u = d / |d|``.

    Parameters
    ----------
    line : array_like, shape (..., 6)

    Returns
    -------
    p0 : ndarray, shape (..., 3)
    u : ndarray, shape (..., 3)

    Examples
    --------
    >>> p0, u = plucker_to_point_direction(plucker_from_points([1.0, 2.0, 0.0], [1.0, 2.0, 5.0]))
    >>> bool(np.allclose(p0, [1.0, 2.0, 0.0])), bool(np.allclose(u, [0.0, 0.0, 1.0]))
    (True, True)
    """
    return _point_direction(line, "line")


def _point_direction(line: ArrayLike, name: str) -> tuple[FloatArray, FloatArray]:
    d, m = _lines(line, name)
    n2 = _dot(d, d)[..., None]
    return np.cross(d, m) / n2, d / np.sqrt(n2)


def reciprocal_product(line1: ArrayLike, line2: ArrayLike) -> FloatArray:
    """Reciprocal product ``d1 . m2 + d2 . m1`` of two Plucker lines.

    Zero iff the lines are coplanar. For normalised lines it equals
    ``-dist * sin(angle)`` up to sign (Pottmann & Wallner 2001, sec. 2.1).

    Parameters
    ----------
    line1, line2 : array_like, shape (..., 6)

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> x_axis = plucker_from_point_direction([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    >>> y_shifted = plucker_from_point_direction([0.0, 0.0, 2.0], [0.0, 1.0, 0.0])
    >>> float(reciprocal_product(x_axis, y_shifted))
    -2.0
    """
    l1 = _vectors(line1, "line1", 6)
    l2 = _vectors(line2, "line2", 6)
    return _dot(l1[..., :3], l2[..., 3:]) + _dot(l2[..., :3], l1[..., 3:])


class LineClosestPoints(NamedTuple):
    """Closest points of two lines; arrays of the broadcast batch shape."""

    distance: FloatArray
    """Distance between the lines, shape (...)."""
    point1: FloatArray
    """Closest point on line 1, shape (..., 3)."""
    point2: FloatArray
    """Closest point on line 2, shape (..., 3)."""
    parallel: NDArray[np.bool_]
    """True where the lines were treated as parallel, shape (...)."""


def line_closest_points(line1: ArrayLike, line2: ArrayLike, parallel_tol: float = 1e-10) -> LineClosestPoints:
    """Closest points and distance of two Plucker lines.

    Non-parallel lines: with ``u1, u2`` the unit directions, ``p1, p2`` the
    points closest to the origin, ``w = p2 - p1`` and ``n = u1 x u2``,
    the closest points are ``p1 + s u1`` and ``p2 + t u2`` with
    ``s = (w x u2) . n / |n|^2`` and ``t = (w x u1) . n / |n|^2``, and the
    distance is ``|L1 * L2| / |n|`` (reciprocal product). Parallel lines
    (``|n| <= parallel_tol``): the closest points are not unique; ``point1``
    is the point of line 1 closest to the origin and ``point2`` its
    projection on line 2. Near-parallel lines are ill-conditioned (the
    closest points move by ``~1/|n|`` per unit perturbation).

    Parameters
    ----------
    line1, line2 : array_like, shape (..., 6)
        Plucker lines (directions need not be unit).
    parallel_tol : float
        Threshold on the sine of the angle between the lines.

    Returns
    -------
    LineClosestPoints

    Examples
    --------
    >>> x_axis = plucker_from_point_direction([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    >>> y_shifted = plucker_from_point_direction([5.0, 0.0, 2.0], [0.0, 1.0, 0.0])
    >>> res = line_closest_points(x_axis, y_shifted)
    >>> float(res.distance), res.point1, res.point2
    (2.0, array([5., 0., 0.]), array([5., 0., 2.]))
    """
    if not parallel_tol >= 0.0:
        raise ValueError(f"parallel_tol must be non-negative, got {parallel_tol}")
    p1, u1 = _point_direction(line1, "line1")
    p2, u2 = _point_direction(line2, "line2")
    p1, u1, p2, u2 = np.broadcast_arrays(p1, u1, p2, u2)
    w = p2 - p1
    n = np.cross(u1, u2)
    sin_angle = np.linalg.norm(n, axis=-1)
    parallel = sin_angle <= parallel_tol
    n2 = np.where(parallel, 1.0, sin_angle**2)
    s = np.where(parallel, 0.0, _dot(np.cross(w, u2), n) / n2)
    t = np.where(parallel, -_dot(w, u2), _dot(np.cross(w, u1), n) / n2)
    point1 = p1 + s[..., None] * u1
    point2 = p2 + t[..., None] * u2
    # Reciprocal product of the normalised lines is (p1 - p2) . n.
    dist_skew = np.abs(_dot(w, n)) / np.where(parallel, 1.0, sin_angle)
    w_perp = w - _dot(w, u1)[..., None] * u1
    distance = np.where(parallel, np.linalg.norm(w_perp, axis=-1), dist_skew)
    return LineClosestPoints(distance, point1, point2, parallel)


def line_distance(line1: ArrayLike, line2: ArrayLike, parallel_tol: float = 1e-10) -> FloatArray:
    """Distance between two Plucker lines, shape (...).

    See :func:`line_closest_points` for the formulas and the parallel case.

    Examples
    --------
    >>> a = plucker_from_points([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    >>> b = plucker_from_points([0.0, 3.0, 0.0], [-2.0, 3.0, 0.0])  # parallel
    >>> float(line_distance(a, b))
    3.0
    """
    return line_closest_points(line1, line2, parallel_tol).distance


class SegmentClosestPoints(NamedTuple):
    """Closest points of segments ``P(s) = p0 + s (p1 - p0)`` and ``Q(t)``."""

    distance: FloatArray
    """Minimum distance, shape (...)."""
    s: FloatArray
    """Parameter in [0, 1] of the closest point on segment P, shape (...)."""
    t: FloatArray
    """Parameter in [0, 1] of the closest point on segment Q, shape (...)."""
    point_p: FloatArray
    """Closest point on segment P, shape (..., 3)."""
    point_q: FloatArray
    """Closest point on segment Q, shape (..., 3)."""


def _project_on_segment(x: FloatArray, a: FloatArray, d: FloatArray, dd: FloatArray) -> FloatArray:
    """Parameter in [0, 1] of the point of segment ``a + u d`` closest to ``x``."""
    zero = dd == 0.0
    u = _dot(x - a, d) / np.where(zero, 1.0, dd)
    return np.where(zero, 0.0, np.clip(u, 0.0, 1.0))


def segment_segment_closest_points(
    p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike
) -> SegmentClosestPoints:
    """Closest points of the segments ``[p0, p1]`` and ``[q0, q1]`` (batched).

    Minimises ``f(s, t) = |p0 + s d1 - q0 - t d2|^2`` over ``[0, 1]^2``
    (``d1 = p1 - p0``, ``d2 = q1 - q0``). Candidates: the interior critical
    point ``s = (w x d2) . n / |n|^2``, ``t = (w x d1) . n / |n|^2`` with
    ``w = q0 - p0``, ``n = d1 x d2`` (when it exists and lies in the square),
    and the four edge minima ``s in {0, 1}`` (project ``p0``/``p1`` on Q) and
    ``t in {0, 1}`` (project ``q0``/``q1`` on P). Every candidate is a pair
    of actual points of the segments, so rounding in the ill-conditioned
    interior formula (nearly parallel segments) can only lose to an edge
    candidate, never give a too-small distance. Zero-length segments are
    points.

    Parameters
    ----------
    p0, p1 : array_like, shape (..., 3)
        End points of the first segments.
    q0, q1 : array_like, shape (..., 3)
        End points of the second segments; all batch shapes broadcast.

    Returns
    -------
    SegmentClosestPoints
        ``distance``, ``s``, ``t``, ``point_p``, ``point_q``. When the
        closest points are not unique (parallel overlapping segments) one
        minimising pair is returned, deterministically.

    Examples
    --------
    >>> res = segment_segment_closest_points([0, 0, 0], [2, 0, 0], [1, -1, 1], [1, 1, 1])
    >>> float(res.distance), float(res.s), float(res.t)
    (1.0, 0.5, 0.5)
    """
    p0 = _vectors(p0, "p0", 3)
    p1 = _vectors(p1, "p1", 3)
    q0 = _vectors(q0, "q0", 3)
    q1 = _vectors(q1, "q1", 3)
    p0, p1, q0, q1 = np.broadcast_arrays(p0, p1, q0, q1)
    d1 = p1 - p0
    d2 = q1 - q0
    a = _dot(d1, d1)
    e = _dot(d2, d2)
    w = q0 - p0

    n = np.cross(d1, d2)
    n2 = _dot(n, n)
    has_interior = n2 > 0.0
    with np.errstate(all="ignore"):
        # Only overflow of a meaningless candidate can happen here; such
        # candidates are discarded by the finiteness/range test below.
        n2_safe = np.where(has_interior, n2, 1.0)
        s_int = _dot(np.cross(w, d2), n) / n2_safe
        t_int = _dot(np.cross(w, d1), n) / n2_safe
    inside = has_interior & (s_int >= 0.0) & (s_int <= 1.0) & (t_int >= 0.0) & (t_int <= 1.0)
    s_int = np.where(inside, s_int, 0.0)
    t_int = np.where(inside, t_int, 0.0)

    zeros = np.zeros_like(a)
    ones = np.ones_like(a)
    s_cand = np.stack(
        [
            s_int,
            zeros,
            ones,
            _project_on_segment(q0, p0, d1, a),
            _project_on_segment(q1, p0, d1, a),
        ],
        axis=-1,
    )
    t_cand = np.stack(
        [
            t_int,
            _project_on_segment(p0, q0, d2, e),
            _project_on_segment(p1, q0, d2, e),
            zeros,
            ones,
        ],
        axis=-1,
    )
    # P(s) - Q(t) = -w + s d1 - t d2 for all five candidates at once.
    diff = -w[..., None, :] + s_cand[..., None] * d1[..., None, :] - t_cand[..., None] * d2[..., None, :]
    dist = np.linalg.norm(diff, axis=-1)
    dist[..., 0] = np.where(inside, dist[..., 0], np.inf)
    best = np.argmin(dist, axis=-1)[..., None]
    s = np.take_along_axis(s_cand, best, axis=-1)[..., 0]
    t = np.take_along_axis(t_cand, best, axis=-1)[..., 0]
    distance = np.take_along_axis(dist, best, axis=-1)[..., 0]
    point_p = p0 + s[..., None] * d1
    point_q = q0 + t[..., None] * d2
    return SegmentClosestPoints(distance, s, t, point_p, point_q)


def segment_segment_distance(p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike) -> FloatArray:
    """Minimum distance between the segments ``[p0, p1]`` and ``[q0, q1]``.

    Batched over broadcast leading axes; robust for parallel, collinear and
    zero-length segments. See :func:`segment_segment_closest_points`.

    Parameters
    ----------
    p0, p1, q0, q1 : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    Two parallel segments side by side, and two collinear ones with a gap:

    >>> d = segment_segment_distance([[0, 0, 0], [0, 0, 0]], [[1, 0, 0], [1, 0, 0]],
    ...                              [[0.5, 2, 0], [3, 0, 0]], [[4, 2, 0], [5, 0, 0]])
    >>> print(d)
    [2. 2.]
    """
    return segment_segment_closest_points(p0, p1, q0, q1).distance
