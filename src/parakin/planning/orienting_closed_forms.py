"""Closed-form maneuvers of the nS-2UPS orienting robot (thesis ch. 8), batched over leading axes.

A maneuver drives the platform from ``q_I`` to ``q_F`` with a spatial angular
velocity that always lies in the plane normal to ``r_hat`` (eq. (7.2)). This
module holds the mathematics only -- the parameters of each maneuver and the
rotation they compose to; :mod:`parakin.planning.orienting_plans` turns them
into time-sampled, independently verified plans.

* ``three-move-bilinear``: ``exp(w3 A) exp(w2 B) exp(w1 A)`` on the bilinear
  model (sec. 8.2, eqs. (8.3)-(8.5), (7.38)-(7.40)); only for the arrangement of
  sec. 7.3. The bilinear state is the conjugate ``p = q*`` of the platform
  quaternion (see :mod:`parakin.robots.ns2ups_bilinear` for this and the errata).
* ``three-move``: rotations about the x, y, x axes of a frame whose z axis is
  ``r_hat`` (sec. 8.3, eqs. (8.6)-(8.10), with the change of reference of sec. 8.3).
* ``two-move``: two rotations about axes ``(sin a_i, cos a_i, 0)`` of that frame
  (sec. 8.4, eqs. (8.11)-(8.15)), the free first move minimising
  ``theta_1^2 + theta_2^2`` in closed form (the cost has exactly two basins, centred
  by symmetry; proof in :func:`two_move_parameters`).
* ``one-move``: the continuous maneuver ``q(t) = q(w t, r) q(delta t, p) q_I`` of
  sec. 8.5 (eqs. (8.16)-(8.31)), all roots of (8.28) in ``|w| <= 2 pi`` (a
  complete bracket: ``|w| <= delta <= 2 pi``) for both signs of ``q_T``, the one
  of smallest total rotation ``A`` selected (:func:`one_move_parameters`; the
  plans also offer the smallest leg stroke).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.geometry import quat_conjugate, quat_distance, quat_from_axis_angle, quat_multiply, quat_normalize
from parakin.robots import ns2ups_bilinear as bl

FloatArray = NDArray[np.float64]

__all__ = [
    "METHODS",
    "unit_quaternions",
    "aligning_rotation",
    "relative_rotation",
    "three_move_bilinear_parameters",
    "three_move_parameters",
    "compose_three_move",
    "two_move_parameters",
    "two_move_from_free_angle",
    "compose_two_move",
    "one_move_residual",
    "one_move_candidates",
    "one_move_parameters",
    "compose_one_move",
]

METHODS = ("three-move-bilinear", "three-move", "two-move", "one-move")

_Z = np.array([0.0, 0.0, 1.0])


def unit_quaternions(x: ArrayLike, name: str) -> FloatArray:
    """``x`` as normalised scalar-first quaternions, shape (..., 4); ``name`` names it in the error."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim < 1 or arr.shape[-1] != 4:
        raise ValueError(f"{name} must have shape (..., 4) (scalar-first quaternions), got shape {arr.shape}")
    return quat_normalize(arr)


def aligning_rotation(r_hat: ArrayLike) -> FloatArray:
    """Unit quaternion ``Q`` with ``Q z Q* = r_hat`` (the change of reference of sec. 8.3).

    The smallest rotation taking ``z`` to ``r_hat`` (half-turn about ``x`` if
    ``r_hat = -z``). The frame's x and y axes ``Q x``, ``Q y`` span the plane of
    allowed angular velocities.
    """
    r = np.asarray(r_hat, dtype=float)
    if r.shape != (3,) or np.linalg.norm(r) < 1e-12:
        raise ValueError(f"r_hat must be a non-zero 3-vector, got {r_hat!r}")
    r = r / np.linalg.norm(r)
    axis = np.cross(_Z, r)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        return np.array([1.0, 0, 0, 0]) if r[2] > 0 else np.array([0.0, 1, 0, 0])
    return quat_from_axis_angle(axis, np.arctan2(s, r[2]))


def relative_rotation(q_start: ArrayLike, q_target: ArrayLike, r_hat: ArrayLike = _Z) -> FloatArray:
    """``q_T = q_F q_I*`` (eq. (8.6)) expressed in the frame whose z axis is ``r_hat``: ``Q* q_T Q``."""
    Q = aligning_rotation(r_hat)
    q_start, q_target = unit_quaternions(q_start, "q_start"), unit_quaternions(q_target, "q_target")
    qT = quat_multiply(q_target, quat_conjugate(q_start))
    return quat_multiply(quat_multiply(quat_conjugate(Q), qT), Q)


def _wrap(x: FloatArray) -> FloatArray:
    return (x + np.pi) % (2.0 * np.pi) - np.pi


# --------------------------------------------------------------- three-move
def three_move_bilinear_parameters(q_start: ArrayLike, q_target: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """``(gamma, omega)`` of the bilinear three-move maneuver (sec. 8.2), shapes (..., 4) and (..., 3).

    The bilinear states are ``p = q*`` (see :mod:`parakin.robots.ns2ups_bilinear`):
    ``gamma`` solves (8.4) for ``p_I -> p_F`` and ``omega`` follows from
    (7.38)-(7.40); ``exp(w3 A) exp(w2 B) exp(w1 A) p_I = p_F``.
    """
    pI = bl.bilinear_state(unit_quaternions(q_start, "q_start"))
    pF = bl.bilinear_state(unit_quaternions(q_target, "q_target"))
    gamma = bl.gamma_between(pI, pF)
    return gamma, bl.three_move_angles(gamma)


def three_move_parameters(q_start: ArrayLike, q_target: ArrayLike, r_hat: ArrayLike = _Z) -> FloatArray:
    """``(theta_1, theta_2, theta_3)`` of the XYX maneuver ``q_T = q3 q2 q1``, eqs. (8.8)-(8.10), shape (..., 3).

    With ``q_T = (a, b, c, d)`` in the aligned frame, ``q3 q2 q1 = (c2 cos s,
    c2 sin s, s2 cos e, s2 sin e)`` for ``s = (theta_1 + theta_3)/2``,
    ``e = (theta_3 - theta_1)/2``: ``theta_1 = s - e``, ``theta_3 = s + e`` with
    ``s = atan2(b, a)``, ``e = atan2(d, c)`` (the printed (8.8), (8.10) in a form
    valid also when ``c = d = 0``), ``theta_2 = 2 atan2(|(c, d)|, |(a, b)|)``
    (equal to (8.9), ``arccos(a^2 + b^2 - c^2 - d^2)``). Angles wrapped to [-pi, pi).
    """
    a, b, c, d = np.moveaxis(relative_rotation(q_start, q_target, r_hat), -1, 0)
    s = np.arctan2(b, a)
    e = np.arctan2(d, c)
    return np.stack([_wrap(s - e), 2.0 * np.arctan2(np.hypot(c, d), np.hypot(a, b)), _wrap(s + e)], axis=-1)


def compose_three_move(theta: ArrayLike) -> FloatArray:
    """``q3 q2 q1`` of eq. (8.6) for rotations about x, y, x of the aligned frame, shape (..., 4)."""
    t = np.asarray(theta, dtype=float)
    x, y = np.array([1.0, 0, 0]), np.array([0.0, 1, 0])
    q1, q2, q3 = (quat_from_axis_angle(ax, t[..., i]) for i, ax in enumerate((x, y, x)))
    return quat_multiply(q3, quat_multiply(q2, q1))


# ------------------------------------------------------------------ two-move
def _two_move_axis(alpha: FloatArray) -> FloatArray:
    return np.stack([np.sin(alpha), np.cos(alpha), np.zeros_like(alpha)], axis=-1)


def _second_move(qT: FloatArray, a1: FloatArray, th1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(alpha, theta)`` given the first move: ``q2 = q_T q1*`` with ``w_2 >= 0``, (8.14)-(8.15) as atan2."""
    q1 = np.concatenate([np.cos(th1 / 2)[..., None], np.sin(th1 / 2)[..., None] * _two_move_axis(a1)], axis=-1)
    q2 = quat_multiply(qT, quat_conjugate(q1))
    q2 = np.where(q2[..., :1] < 0.0, -q2, q2)
    th2 = 2.0 * np.arctan2(np.hypot(q2[..., 1], q2[..., 2]), q2[..., 0])
    a2 = np.arctan2(q2[..., 1], q2[..., 2])
    return np.stack([a1, a2], axis=-1), np.stack([th1, th2], axis=-1)


def two_move_from_free_angle(q_rel: ArrayLike, alpha1: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """``(alpha, theta)`` of the two-move maneuver for a given free angle ``alpha_1``, eqs. (8.13)-(8.15).

    ``q_rel`` is ``q_T`` in the aligned frame (:func:`relative_rotation`).
    ``theta_1 = 2 atan(d / (b cos a1 - c sin a1))`` in (-pi, pi) (8.13); then
    ``q2 = q_T q1*`` (whose z component vanishes by construction) gives
    ``alpha_2 = atan2(x_2, y_2)`` (8.14) and ``theta_2 = 2 atan2(|(x_2, y_2)|, w_2)``
    in [0, pi] (8.15), after choosing the sign of ``q2`` with ``w_2 >= 0``
    (the composition is then ``+-q_T``, the same rotation). Shapes (..., 2).
    At ``d = 0`` this parametrisation misses the optimal decomposition (see
    :func:`two_move_parameters`, which does not use it).
    """
    qT = np.asarray(q_rel, dtype=float)
    a1 = np.broadcast_to(np.asarray(alpha1, dtype=float), qT.shape[:-1])
    a, b, c, d = np.moveaxis(qT, -1, 0)
    den = b * np.cos(a1) - c * np.sin(a1)
    sgn = np.where(den >= 0.0, 1.0, -1.0)
    th1 = 2.0 * np.arctan2(d * sgn, np.abs(den))
    return _second_move(qT, a1, th1)


def two_move_parameters(q_start: ArrayLike, q_target: ArrayLike,
                        r_hat: ArrayLike = _Z) -> tuple[FloatArray, FloatArray]:
    r"""Two-move maneuver of least ``theta_1^2 + theta_2^2`` (seed 000 sec. 8.4, eqs. (8.11)-(8.15); sec. 8.6.2).

    The global minimum is found in closed form, with no search, by the argument below.

    **Reduction to a great circle.** Let ``q = (a, b, c, d)`` be ``q_T`` in the aligned
    frame (:func:`relative_rotation`), with its sign chosen so that ``a >= 0`` (``q`` and
    ``-q`` are the same rotation). A decomposition ``q = q2 q1`` (8.11) is a horizontal
    unit quaternion ``q1 = (w, x, y, 0)`` for which ``q2 = q q1*`` is horizontal too. The
    z part of ``q q1*`` is ``d w + c x - b y`` (the fourth equation of sec. 8.4), so ``q1``
    ranges over the great circle ``C = S^3 cap P`` with ``P = {(w, x, y, 0): d w + c x - b y = 0}``,
    ``+-q1`` being one rotation. Since ``|theta_i|/2`` is the angle between ``+-q_i`` and
    ``1``, and ``Re(q q1*) = <q, q1>``, the cost is
    ``J = 4 [arccos^2 |<q1, 1>| + arccos^2 |<q1, q>|]``, and only the orthogonal projections
    ``1_P``, ``q_P`` of ``1`` and ``q`` onto ``P`` matter. With the normal
    ``m = (d, c, -b)``, ``|m|^2 = 1 - a^2``, both projections have length
    ``r = rho / sqrt(rho^2 + d^2)`` (``rho = hypot(b, c)``), and ``<1_P, q_P> = a r^2``, so
    they make the angle ``Delta`` with ``cos Delta = a``, in ``(0, pi/2]`` for ``q != 1``.
    Writing ``q1 = cos(phi) u + sin(phi) v`` with ``u = 1_P / r`` gives
    ``J(phi) / 4 = g(phi) + g(phi - Delta)``, ``g(s) = arccos^2(r |cos s|)``, period ``pi``.

    **Exactly two basins, both centred.** On ``|s| < pi/2``, ``g = h^2`` with
    ``h = arccos(r cos s) > 0`` and ``h'' = r (1 - r^2) cos(s) (1 - r^2 cos^2 s)^{-3/2} >= 0``,
    so ``g'' = 2 h'^2 + 2 h h'' > 0`` for ``0 < r <= 1`` (``r = 1`` is ``g = s^2``): ``g``
    is strictly convex between its kinks at ``s = pi/2 (mod pi)``, where its one-sided
    slopes are ``+pi r`` and ``-pi r`` (a concave kink, never a minimum). So ``J`` is
    strictly convex on each of the two open arcs into which the kinks ``phi = pi/2`` and
    ``phi = Delta + pi/2`` cut the circle, and it has exactly two local minima, one per arc.
    The reflection ``phi -> Delta - phi`` leaves ``J`` unchanged and maps each arc onto
    itself, so each minimum is the arc's centre: ``phi = Delta/2`` (the bisector of ``1_P``
    and ``q_P``) with ``J = 8 arccos^2(r cos(Delta/2))``, and ``phi = Delta/2 + pi/2`` (the
    bisector of ``1_P`` and ``-q_P``) with ``J = 8 arccos^2(r sin(Delta/2))``. Because
    ``Delta <= pi/2``, the global minimum is the first (the two tie when ``a = 0``).

    **Closed form.** ``(1 - a)(1_P + q_P)`` is ``(rho^2, b(1-a) - c d, c(1-a) + b d, 0)``. Dividing it by ``rho``,
    ``q1`` is proportional to ``(rho, b^ (1-a) - c^ d, c^ (1-a) + b^ d, 0)`` with ``(b^, c^) = (b, c)/rho`` and
    ``1 - a = (b^2 + c^2 + d^2)/(1 + a)`` (free of cancellation near ``q = 1``). So
    ``alpha_1 = atan2(x, y)``, ``theta_1 = 2 atan2(hypot(x, y), w)``, and
    ``|theta_1| = |theta_2| = 2 arccos(rho / sqrt(2 (1 - a)))``: the minimum splits the turn
    equally. Then ``q2 = q q1*`` with ``w_2 >= 0`` gives ``alpha_2``, ``theta_2`` as in
    (8.14)-(8.15). Degenerate cases: ``rho = 0`` (``q_T`` is a turn about ``r_hat``,
    ``r = 0``) makes ``J`` the constant ``2 pi^2`` on ``C``, so every decomposition is
    optimal and ``(b^, c^) = (1, 0)`` picks two half-turns; ``q = 1`` gives ``theta = 0``.

    **Why not a grid over alpha_1.** The seed parametrises ``C`` by ``alpha_1``
    (8.13) and scans it (sec. 8.6.2). For ``d != 0`` that is a homeomorphism of ``C/+-``
    (``1`` is not in ``P``, so ``P`` projects injectively onto the (x, y) plane), and
    ``J(alpha_1)`` also has exactly two basins. But near ``b cos(alpha_1) - c sin(alpha_1) = 0``
    their width in ``alpha_1`` is ``O(|d| / rho)``, so a fixed grid misses the minimum for
    small ``|d|``. At ``d = 0``, (8.13) gives ``theta_1 = 0`` for every ``alpha_1`` except
    the 0/0 direction, where the optimal split (two equal turns about the axis of ``q_T``)
    lies.

    Returns
    -------
    alpha, theta : ndarray, shape (..., 2)
        Axes ``(sin a_i, cos a_i, 0)`` of the aligned frame and angles of the first
        and second move. ``theta_i`` is in ``[0, pi]`` and ``alpha_i`` in ``(-pi, pi]``.
        The composition ``compose_two_move(alpha, theta)`` is ``+-q_T`` (one rotation).
    """
    qT = relative_rotation(q_start, q_target, r_hat)
    q = np.where(qT[..., :1] < 0.0, -qT, qT)
    a, b, c, d = np.moveaxis(q, -1, 0)
    rho = np.hypot(b, c)
    pos = rho > 0.0
    safe = np.where(pos, rho, 1.0)
    bh, ch = np.where(pos, b / safe, 1.0), np.where(pos, c / safe, 0.0)
    om = (b * b + c * c + d * d) / (1.0 + a)  # 1 - a for unit q, accurate near q = 1
    x1, y1 = bh * om - ch * d, ch * om + bh * d
    a1 = np.arctan2(x1, y1)
    th1 = 2.0 * np.arctan2(np.hypot(x1, y1), rho)
    return _second_move(q, a1, th1)


def compose_two_move(alpha: ArrayLike, theta: ArrayLike) -> FloatArray:
    """``q2 q1`` of eq. (8.11) for axes ``(sin a_i, cos a_i, 0)`` of the aligned frame, shape (..., 4)."""
    al = np.asarray(alpha, dtype=float)
    th = np.asarray(theta, dtype=float)
    q1 = quat_from_axis_angle(_two_move_axis(al[..., 0]), th[..., 0])
    q2 = quat_from_axis_angle(_two_move_axis(al[..., 1]), th[..., 1])
    return quat_multiply(q2, q1)


# ------------------------------------------------------------------ one-move
def _primed(q: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Components of ``q(w, z)* q_T`` (sec. 8.5, the expressions before (8.22))."""
    a, b, c, d = (q[..., i] for i in range(4))
    cw, sw = np.cos(w / 2), np.sin(w / 2)
    return a * cw + d * sw, b * cw + c * sw, c * cw - b * sw, d * cw - a * sw


def one_move_residual(q_rel: ArrayLike, omega: ArrayLike) -> FloatArray:
    """Left side of the transcendental equation (8.28), ``2 d' arccos(a') + w sqrt(1 - a'^2)``.

    Written as ``2 d' atan2(|v'|, a') + w |v'|`` with ``v' = (b', c', d')``
    (equal for unit ``q_T``, accurate near ``a' = +-1``). ``q_rel`` (..., 4)
    broadcasts against ``omega``'s batch shape when given as ``q_rel[..., None, :]``.
    """
    ap, bp, cp, dp = _primed(np.asarray(q_rel, dtype=float), np.asarray(omega, dtype=float))
    v = np.sqrt(bp * bp + cp * cp + dp * dp)
    return 2.0 * dp * np.arctan2(v, ap) + np.asarray(omega) * v


def _itp(q: FloatArray, lo: FloatArray, hi: FloatArray, flo: FloatArray, fhi: FloatArray, h0: float,
         n_iter: int, n_all: int = 16) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Refine brackets ``[lo, hi]`` (``flo fhi < 0``, width ``h0``) of (8.28) by the ITP method.

    ITP (Oliveira & Takahashi, ACM TOMS 47 (2021) 5) with ``kappa1 = 0.2 / h0``,
    ``kappa2 = 2``, ``n0 = 1``: regula falsi, truncated towards the midpoint and
    projected so that after ``n_iter`` steps every bracket is at most
    ``h0 / 2^(n_iter - 1)`` wide (bisection's worst case), superlinear where (8.28)
    is smooth. After ``n_all`` steps only the brackets still moving are iterated
    (those neither ``2 eps`` wide nor stalled on an endpoint, where the regula falsi
    step is below one ulp); these are the kinks of (8.28) at ``v' = 0``.
    """
    kappa1, eps = 0.2 / h0, h0 / 2.0 ** n_iter
    s_hi = -np.sign(flo)
    l, h, fl, fh, qq, s, sub = lo, hi, flo, fhi, q, s_hi, None
    with np.errstate(invalid="ignore", divide="ignore"):
        for j in range(n_iter):
            if j == n_all > 0:
                sub = np.nonzero(moving)[0]
                lo, hi, flo, fhi = l, h, fl, fh
                if sub.size == 0:
                    return lo, hi, flo, fhi
                l, h, fl, fh, qq, s = l[sub], h[sub], fl[sub], fh[sub], q[sub], s_hi[sub]
            width, mid = h - l, 0.5 * (l + h)
            gap = mid - (fh * l - fl * h) / (fh - fl)  # from the regula falsi point
            r = np.maximum(eps * 2.0 ** (n_iter - j) - 0.5 * width, 0.0)
            x = mid - np.sign(gap) * np.minimum(np.maximum(np.abs(gap) - kappa1 * width * width, 0.0), r)
            moving = (width > 2.0 * eps) & (x != l) & (x != h)
            fx = one_move_residual(qq, x)
            up = fx * s >= 0.0
            l, fl, h, fh = np.where(up, l, x), np.where(up, fl, fx), np.where(up, x, h), np.where(up, fx, fh)
    if sub is None:
        return l, h, fl, fh
    lo[sub], hi[sub], flo[sub], fhi[sub] = l, h, fl, fh
    return lo, hi, flo, fhi


def one_move_candidates(q_rel: ArrayLike, n_grid: int = 64, n_iter: int = 45) -> dict[str, FloatArray]:
    """All roots of (8.28) in ``|w| <= 2 pi`` for ``q_T`` and ``-q_T``, batched.

    Each root ``w`` gives ``q' = q(w, z)* q_T = (a', v')`` and ``delta = 2 atan2(|v'|, a')``
    (8.22), (8.26); the bracket is complete because ``|w| = delta |p_z| <= delta <= 2 pi``.
    Sign changes of (8.28) on a grid of ``n_grid`` points per sign are refined by ``n_iter``
    ITP steps (:func:`_itp`; plain regula falsi, e.g. Illinois, converges only linearly at
    the kink (8.28) has where ``v' = 0``).

    The rates ``(A cos(w t + w0), A sin(w t + w0), 0)`` (8.18) define the maneuver, and
    ``delta`` is reported as ``sqrt(w^2 + A^2)`` (8.20), so the reported maneuver has no rate
    about ``r_hat`` by construction. ``w0 = atan2(c', b')`` (8.30) in every quadrant; ``A``
    from whichever of two equivalent forms is well conditioned at the root:

    * ``A = sqrt(delta^2 - w^2)`` (8.29), which keeps ``p_z = -w/delta`` (8.19) exact. The
      left side of (8.28) is ``f = |v'| (w + delta p_z)`` with ``p`` the axis of ``q'``, so at
      an inexact root this ``p_z`` is off by ``f / (|v'| delta)`` and the end, ``q'`` scaled
      by ``sin(delta/2) = |v'|``, misses by about ``|f| / A``. It is the only form on the
      degenerate family ``v' = 0, a' = -1`` (``q_T`` a rotation about ``r_hat``): there
      ``q' = -1`` for *every* axis, ``delta = 2 pi``, ``p_z = -w / (2 pi)``,
      ``A = sqrt(4 pi^2 - w^2)`` and ``w0`` is free (0 is reported). Near it ``|v'|`` is
      small and the axis of ``q'`` (below) carries errors ``~ 1e-16 / |v'|``.
    * ``A = delta |(b', c')| / |v'|`` (the axis ``p = v'/|v'|`` of ``q'``), whose end misses
      by about ``|f| / |v'|``; used where ``A <= |v'|`` (near rest, ``A -> 0``), where the
      square root above loses accuracy.

    Returns
    -------
    dict
        ``omega, delta, A, omega0, sign`` of shape (..., 2 * (n_grid - 1)) with NaN where a
        grid interval holds no root; ``target_error``, the geodesic distance (rad) from the
        end of the reported maneuver (:func:`compose_one_move`) to ``sign * q_T``; and
        ``constraint_residual`` ``|w + delta p_z|``, the reported maneuver's rate about
        ``r_hat`` (rounding level).
    """
    qT = np.asarray(q_rel, dtype=float)
    batch = qT.shape[:-1]
    qs = np.stack([qT, -qT], axis=-2)  # (..., 2, 4)
    grid = np.linspace(-2.0 * np.pi, 2.0 * np.pi, n_grid)
    a, b, c, d = (qs[..., i, None] for i in range(4))
    cw, sw = np.cos(grid / 2), np.sin(grid / 2)
    ap, bp, cp, dp = a * cw + d * sw, b * cw + c * sw, c * cw - b * sw, d * cw - a * sw
    v = np.sqrt(bp * bp + cp * cp + dp * dp)
    f = 2.0 * dp * np.arctan2(v, ap) + grid * v  # (8.28) on the grid, (..., 2, G)
    lo_f = f[..., :-1]
    has = (np.sign(lo_f) != np.sign(f[..., 1:])) | (lo_f == 0.0)
    idx = np.nonzero(has)
    ql = np.broadcast_to(qs[..., None, :], has.shape + (4,))[idx]
    k = idx[-1]
    lo, hi, flo, fhi = grid[k], grid[k + 1], lo_f[idx], f[..., 1:][idx]
    on_grid = flo == 0.0  # a root on the grid point: w is set to it below
    flo, fhi = np.where(on_grid, -1.0, flo), np.where(on_grid, 1.0, fhi)
    lo, hi, flo, fhi = _itp(ql, lo, hi, flo, fhi, grid[1] - grid[0], n_iter)
    w = np.where(np.abs(flo) <= np.abs(fhi), lo, hi)
    w = np.where(on_grid, grid[k], w)
    ap, bp, cp, dp = _primed(ql, w)
    v = np.sqrt(bp * bp + cp * cp + dp * dp)
    delta = 2.0 * np.arctan2(v, ap)
    with np.errstate(invalid="ignore", divide="ignore"):
        A_axis = np.where(v > 0.0, np.hypot(bp, cp) * delta / v, 0.0)
    A_root = np.sqrt(np.maximum(delta * delta - w * w, 0.0))
    A = np.where(A_root > v, A_root, A_axis)
    w0 = np.arctan2(cp, bp)
    delta = np.hypot(w, A)
    with np.errstate(invalid="ignore", divide="ignore"):
        p_z = np.where(delta > 0.0, -w / np.hypot(A, w), 0.0)  # as compose_one_move normalises p
    out = {key: np.full(has.shape, np.nan)
           for key in ("omega", "delta", "A", "omega0", "sign", "target_error", "constraint_residual")}
    out["omega"][idx] = w
    out["delta"][idx] = delta
    out["A"][idx] = A
    out["omega0"][idx] = w0
    out["sign"][idx] = np.where(idx[-2] == 0, 1.0, -1.0)
    out["target_error"][idx] = quat_distance(compose_one_move(w, delta, A, w0), ql)
    out["constraint_residual"][idx] = np.abs(w + delta * p_z)
    return {key: val.reshape(batch + (-1,)) for key, val in out.items()}


def one_move_parameters(q_start: ArrayLike, q_target: ArrayLike, r_hat: ArrayLike = _Z,
                        n_grid: int = 64, reach_tol: float = 1e-9) -> dict[str, FloatArray]:
    """The one-move maneuver of smallest total rotation ``A`` (sec. 8.5), batched.

    ``A`` is the constant speed ``|omega(t)|`` over the unit duration, i.e. the
    total rotation angle of the path. A root of (8.28) is kept when its maneuver
    reaches ``sign * q_T`` to ``reach_tol`` rad (``target_error``); this drops the
    points where (8.28) vanishes without a maneuver: ``q' = +1`` (``delta = 0``)
    at ``w != 0``, which would need ``|w| <= delta``. Ties of ``A`` go to the
    smallest ``delta``: for ``q_T = +-1`` (8.28) vanishes for every ``w``, each root
    a rest ``A = 0`` written as ``q(w, z) q(|w|, -+z) = 1``. Returns ``omega, delta,
    A, omega0, sign`` (``sign`` of ``q_T`` used: the maneuver reaches ``sign * q_T``,
    the same rotation), ``target_error``, ``constraint_residual`` and ``converged``
    (a root was kept), each of the batch shape.
    """
    qT = relative_rotation(q_start, q_target, r_hat)
    cand = one_move_candidates(qT, n_grid=n_grid)
    A = np.where(cand["target_error"] <= reach_tol, cand["A"], np.inf)
    tied = A == np.min(A, axis=-1, keepdims=True)
    best = np.argmin(np.where(tied, cand["delta"], np.inf), axis=-1)[..., None]
    out = {key: np.take_along_axis(val, best, axis=-1)[..., 0] for key, val in cand.items()}
    out["converged"] = np.isfinite(np.take_along_axis(A, best, axis=-1)[..., 0])
    return out


def compose_one_move(omega: ArrayLike, delta: ArrayLike, A: ArrayLike, omega0: ArrayLike) -> FloatArray:
    """``q(w, z) q(delta, p)`` with ``p = (A cos w0, A sin w0, -w)/delta`` (eqs. (8.19)-(8.21)), shape (..., 4)."""
    w, dl, amp, w0 = (np.asarray(x, dtype=float) for x in (omega, delta, A, omega0))
    p = np.stack([amp * np.cos(w0), amp * np.sin(w0), -w], axis=-1)
    n = np.linalg.norm(p, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(n > 0, p / n, np.array([1.0, 0.0, 0.0]))
    qd = np.concatenate([np.cos(dl / 2)[..., None], np.sin(dl / 2)[..., None] * p], axis=-1)
    return quat_multiply(quat_from_axis_angle(_Z, w), qd)

