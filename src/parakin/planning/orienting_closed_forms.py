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
  (sec. 8.4, eqs. (8.11)-(8.15)), the free angle ``a_1`` minimising
  ``theta_1^2 + theta_2^2``.
* ``one-move``: the continuous maneuver ``q(t) = q(w t, r) q(delta t, p) q_I`` of
  sec. 8.5 (eqs. (8.16)-(8.31)), all roots of (8.28) in ``|w| <= 2 pi`` (a
  complete bracket: ``|w| <= delta <= 2 pi``) for both signs of ``q_T``, the one
  of smallest total rotation ``A`` selected (:func:`one_move_parameters`; the
  plans also offer the smallest leg stroke).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.geometry import quat_conjugate, quat_from_axis_angle, quat_multiply, quat_normalize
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


def two_move_from_free_angle(q_rel: ArrayLike, alpha1: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """``(alpha, theta)`` of the two-move maneuver for a given free angle ``alpha_1``, eqs. (8.13)-(8.15).

    ``q_rel`` is ``q_T`` in the aligned frame (:func:`relative_rotation`).
    ``theta_1 = 2 atan(d / (b cos a1 - c sin a1))`` in (-pi, pi) (8.13); then
    ``q2 = q_T q1*`` (whose z component vanishes by construction) gives
    ``alpha_2 = atan2(x_2, y_2)`` (8.14) and ``theta_2 = 2 atan2(|(x_2, y_2)|, w_2)``
    in [0, pi] (8.15), after choosing the sign of ``q2`` with ``w_2 >= 0``
    (the composition is then ``+-q_T``, the same rotation). Shapes (..., 2).
    """
    qT = np.asarray(q_rel, dtype=float)
    a1 = np.broadcast_to(np.asarray(alpha1, dtype=float), qT.shape[:-1])
    a, b, c, d = np.moveaxis(qT, -1, 0)
    den = b * np.cos(a1) - c * np.sin(a1)
    sgn = np.where(den >= 0.0, 1.0, -1.0)
    th1 = 2.0 * np.arctan2(d * sgn, np.abs(den))
    q1 = np.concatenate([np.cos(th1 / 2)[..., None], np.sin(th1 / 2)[..., None] * _two_move_axis(a1)], axis=-1)
    q2 = quat_multiply(qT, quat_conjugate(q1))
    q2 = np.where(q2[..., :1] < 0.0, -q2, q2)
    th2 = 2.0 * np.arctan2(np.hypot(q2[..., 1], q2[..., 2]), q2[..., 0])
    a2 = np.arctan2(q2[..., 1], q2[..., 2])
    return np.stack([a1, a2], axis=-1), np.stack([th1, th2], axis=-1)


def _two_move_cost(a: FloatArray, d: FloatArray, rho: FloatArray, cb: FloatArray, sb: FloatArray) -> FloatArray:
    """``theta_1^2 + theta_2^2`` with ``cb, sb = cos, sin`` of ``beta = alpha_1 + atan2(c, b)`` (period pi).

    With ``den = rho cos(beta)``, (8.13) gives ``cos(theta_1/2), sin(theta_1/2)
    = (|den|, sgn(den) d) / hypot(den, d)``; then ``cos(theta_2/2)`` is the
    scalar part of ``q_T q1*`` (first equation of sec. 8.4).
    """
    den = rho * cb
    sgn = np.where(den >= 0.0, 1.0, -1.0)
    n = np.hypot(den, d)
    with np.errstate(invalid="ignore", divide="ignore"):
        w2 = np.where(n > 0.0, np.abs(a * np.abs(den) + rho * sb * sgn * d) / n, np.abs(a))
    h1 = np.arctan2(sgn * d, np.abs(den))
    h2 = np.arccos(np.clip(w2, -1.0, 1.0))
    return 4.0 * (h1 * h1 + h2 * h2)


def two_move_parameters(q_start: ArrayLike, q_target: ArrayLike, r_hat: ArrayLike = _Z,
                        n_grid: int = 64, n_golden: int = 28) -> tuple[FloatArray, FloatArray]:
    """Two-move maneuver minimising ``theta_1^2 + theta_2^2`` over the free angle (sec. 8.4, 8.6.2).

    The cost depends on ``alpha_1`` through ``beta = alpha_1 + atan2(c, b)``
    only and has period pi in it (``alpha_1 + pi`` with ``-theta_1`` is the same
    move). A grid of ``n_grid`` values of ``beta`` in [-pi/2, pi/2) locates the
    global minimum, golden-section search refines it (to ~1e-6 rad in the
    angle, ~1e-12 in the cost, which is flat there).

    Returns
    -------
    alpha, theta : ndarray, shape (..., 2)
        Axes ``(sin a_i, cos a_i, 0)`` of the aligned frame and angles of the
        first and second move.
    """
    qT = relative_rotation(q_start, q_target, r_hat)
    a, b, c, d = (x[..., None] for x in np.moveaxis(qT, -1, 0))
    rho = np.hypot(b, c)
    psi = np.arctan2(c, b)
    grid = -0.5 * np.pi + np.pi * np.arange(n_grid) / n_grid
    cost = _two_move_cost(a, d, rho, np.cos(grid), np.sin(grid))
    best = grid[np.argmin(cost, axis=-1)][..., None]
    h = np.pi / n_grid
    lo, hi = best - h, best + h
    g = 0.5 * (np.sqrt(5.0) - 1.0)

    def cost_at(x: FloatArray) -> FloatArray:
        return _two_move_cost(a, d, rho, np.cos(x), np.sin(x))

    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = cost_at(x1), cost_at(x2)
    for _ in range(n_golden):
        left = f1 < f2  # the minimum lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        x1, x2, f1, f2 = (np.where(left, hi - g * (hi - lo), x2), np.where(left, x1, lo + g * (hi - lo)),
                          np.where(left, np.nan, f2), np.where(left, f1, np.nan))
        fx = cost_at(np.where(left, x1, x2))
        f1 = np.where(left, fx, f1)
        f2 = np.where(left, f2, fx)
    beta = 0.5 * (lo + hi)[..., 0]
    return two_move_from_free_angle(qT, _wrap(beta - psi[..., 0]))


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


def one_move_candidates(q_rel: ArrayLike, n_grid: int = 64, n_iter: int = 45) -> dict[str, FloatArray]:
    """All roots of (8.28) in ``|w| <= 2 pi`` for ``q_T`` and ``-q_T``, batched.

    Every root gives a maneuver: ``delta = 2 atan2(|v'|, a')`` (8.26),
    ``p = v'/|v'|``, ``A cos w0 = delta p_x``, ``A sin w0 = delta p_y``
    ((8.29)-(8.30) in a form valid in every quadrant). The bracket is complete
    because ``|w| = delta |p_z| <= delta <= 2 pi``. Sign changes of (8.28) on a
    grid of ``n_grid`` points per sign are refined by the Illinois method.

    Returns
    -------
    dict
        ``omega, delta, A, omega0, sign`` of shape (..., 2 * (n_grid - 1)) with
        NaN where a grid interval holds no root, and ``constraint_residual``
        ``|w + delta p_z|`` (the rate about ``r_hat``, zero for an exact root).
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
    l, h, fl, fh = grid[k], grid[k + 1], lo_f[idx], f[..., 1:][idx]
    # Illinois (modified regula falsi) keeps a bracket and converges superlinearly.
    for _ in range(n_iter):
        with np.errstate(invalid="ignore", divide="ignore"):
            m = h - fh * (h - l) / (fh - fl)
        m = np.where(np.isfinite(m) & (m > np.minimum(l, h)) & (m < np.maximum(l, h)), m, 0.5 * (l + h))
        fm = one_move_residual(ql, m)
        keep = np.sign(fm) == np.sign(fh)
        l, fl = np.where(keep, l, h), np.where(keep, 0.5 * fl, fh)
        h, fh = m, fm
    w = np.where(lo_f[idx] == 0.0, grid[k], h)
    ap, bp, cp, dp = _primed(ql, w)
    v = np.sqrt(bp * bp + cp * cp + dp * dp)
    delta = 2.0 * np.arctan2(v, ap)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(v > 0.0, delta / v, 0.0)
    out = {key: np.full(has.shape, np.nan) for key in ("omega", "delta", "A", "omega0", "sign", "constraint_residual")}
    out["omega"][idx] = w
    out["delta"][idx] = delta
    out["A"][idx] = np.hypot(bp, cp) * scale
    out["omega0"][idx] = np.arctan2(cp, bp)
    out["sign"][idx] = np.where(idx[-2] == 0, 1.0, -1.0)
    out["constraint_residual"][idx] = np.abs(w + dp * scale)
    return {key: val.reshape(batch + (-1,)) for key, val in out.items()}


def one_move_parameters(q_start: ArrayLike, q_target: ArrayLike, r_hat: ArrayLike = _Z,
                        n_grid: int = 64) -> dict[str, FloatArray]:
    """The one-move maneuver of smallest total rotation ``A`` (sec. 8.5), batched.

    ``A`` is the constant speed ``|omega(t)|`` over the unit duration, i.e. the
    total rotation angle of the path. Returns ``omega, delta, A, omega0, sign``
    (``sign`` of ``q_T`` used: the maneuver reaches ``sign * q_T``, the same
    rotation), ``constraint_residual`` and ``converged`` (a root was found), each
    of the batch shape.
    """
    qT = relative_rotation(q_start, q_target, r_hat)
    cand = one_move_candidates(qT, n_grid=n_grid)
    # A candidate whose rate about r_hat is not zero is not a maneuver: the degenerate
    # "full turn" root of q_T = -1 (delta = 2 pi about an undefined axis, A = 0) is one.
    valid = ~np.isnan(cand["A"]) & (cand["constraint_residual"] <= 1e-9 * np.maximum(1.0, cand["delta"]))
    A = np.where(valid, cand["A"], np.inf)
    best = np.argmin(A, axis=-1)[..., None]
    out = {key: np.take_along_axis(val, best, axis=-1)[..., 0] for key, val in cand.items()}
    out["converged"] = np.isfinite(out["A"])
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

