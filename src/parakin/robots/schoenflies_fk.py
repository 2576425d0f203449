"""Forward kinematics of the four-rod Schoenflies robots (H4, I4, Par4).

All assembly modes by reduction to a univariate polynomial (seed 002
sec. 3.2) solved with certified roots (python-flint), and Newton from a guess.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.robots.schoenflies import (
    SchoenfliesRobot,
    _g,
    _solve,
    actuator_points,
    as_pose_array,
    platform_point_derivatives,
    platform_points,
    rod_residuals,
    theta_from_internal,
)

__all__ = ["AllSolutions", "NewtonSolution", "fk_all_json", "fk_newton_json", "fk_polynomial",
           "forward_kinematics_all", "forward_kinematics_newton"]


_N_SAMPLES = 16  # FFT interpolation points, exact for eliminants of degree < 16


@dataclass(frozen=True)
class NewtonSolution:
    """Forward kinematics from a guess: ``pose`` (..., 4), ``converged``, ``residual`` (m), ``iterations``."""

    pose: NDArray[np.float64]
    converged: NDArray[np.bool_]
    residual: NDArray[np.float64]
    iterations: NDArray[np.int_]


@dataclass(frozen=True)
class AllSolutions:
    """All assembly modes for a batch of joint vectors (padded to ``slots``).

    ``poses`` (..., S, 4) complex (real part is the pose for real solutions),
    ``valid``/``real`` (..., S) flags, ``residual`` (..., S) rod-length error (m),
    ``T`` (..., S) the eliminant variable of each solution, ``count`` and
    ``real_count`` (...), ``polynomial`` (..., 9) coefficients of the
    univariate eliminant (low to high degree) in ``T`` (``tan((tau - shift)/2)``
    for a circular plate, ``tau / scale`` for a linear one), ``shift`` (...).
    Real solutions come first, then complex ones by increasing imaginary part.
    """

    poses: NDArray[np.complex128]
    valid: NDArray[np.bool_]
    real: NDArray[np.bool_]
    residual: NDArray[np.float64]
    T: NDArray[np.complex128]
    count: NDArray[np.int_]
    real_count: NDArray[np.int_]
    polynomial: NDArray[np.float64]
    shift: NDArray[np.float64]
    degree: NDArray[np.int_]


def _dot(a: NDArray, b: NDArray) -> NDArray:
    """Bilinear (non-conjugating) dot product over the last axis, valid for complex points."""
    return np.sum(a * b, axis=-1)


def _g_of_parameter(robot: SchoenfliesRobot, t: NDArray, shift: NDArray, scale: float) -> NDArray:
    """``g`` as a function of the eliminant variable (complex allowed), (..., 3)."""
    zero = np.zeros_like(t)
    if robot.platform == "circular":
        w = 1 + t * t
        c0, s0 = (1 - t * t) / w, 2 * t / w
        cs, ss = np.cos(shift), np.sin(shift)
        return np.stack([cs * c0 - ss * s0, ss * c0 + cs * s0, zero], -1)
    return (scale * t)[..., None] * robot.internal_direction + zero[..., None]


def _reduced_system(robot: SchoenfliesRobot, c: NDArray, g: NDArray):
    """Differences of the rod equations: ``k_i . X = r_i`` (i = 2, 3, 4), and ``v_1``.

    With ``v_i = sigma_i g + c_i`` (``c_i = b_i - A_i``) the rod equations are
    ``|X + v_i|^2 = M_i^2``; subtracting the first one removes ``|X|^2`` (the
    step of seed 002 eqs. (17)-(21)) and leaves equations linear in ``X``
    whose coefficients are affine in ``g``.
    """
    M2 = robot.rod_lengths**2
    v = robot.lever[:, None] * g[..., None, :] + c
    vv = _dot(v, v)
    k = v[..., 1:, :] - v[..., :1, :]
    r = -0.5 * (vv[..., 1:] - vv[..., :1] - M2[1:] + M2[0])
    return k, r, v[..., 0, :]


def _cramer(k: NDArray, r: NDArray) -> tuple[NDArray, NDArray]:
    """``Delta = det k`` and ``N = adj(k) r`` so that ``X = N / Delta``; Delta is affine in g."""
    c34 = np.cross(k[..., 1, :], k[..., 2, :])
    c42 = np.cross(k[..., 2, :], k[..., 0, :])
    c23 = np.cross(k[..., 0, :], k[..., 1, :])
    delta = _dot(k[..., 0, :], c34)
    N = r[..., 0, None] * c34 + r[..., 1, None] * c42 + r[..., 2, None] * c23
    return delta, N


def fk_polynomial(robot: SchoenfliesRobot, q: NDArray, shift: NDArray | float | None = None):
    """Univariate eliminant of the forward kinematics (seed 002 sec. 3.2.1).

    ``X = N(g)/Delta(g)`` from the three differenced rod equations, substituted
    in the first: ``E = N.N + 2 Delta N.v_1 + Delta^2 (v_1.v_1 - M_1^2) = 0``.
    ``Delta`` is affine and ``N`` quadratic in ``g`` (the terms with ``g``
    twice vanish in the cross products), so ``E`` is of degree 4 in
    ``(cos tau, sin tau)``: with ``T = tan((tau - shift)/2)`` and
    ``E (1 + T^2)^4`` it is a polynomial of degree **8** in ``T``.  The 16th
    degree of the seed comes from squaring its eq. (29) to remove a square
    root, which adds spurious roots.  For a linear plate (I4) the same
    construction gives degree <= 6 in ``tau``, and 4 when the levers are
    symmetric (``sigma_1 = -sigma_3``, our I4), the ``tau^2`` terms cancelling.  Coefficients are obtained
    exactly (to rounding) by evaluating at 16 points of a circle and an FFT.

    Returns
    -------
    coeffs : (..., 9) real, low to high degree.
    shift : (...) the shift used (circular), zeros for linear plates.
    scale : float, ``tau = scale * T`` for linear plates (1 for circular).
    """
    q = as_pose_array(q, "q")
    c = (robot.offsets - actuator_points(robot, q))[..., None, :, :]
    shift = np.broadcast_to(np.asarray(robot.tau0 if shift is None else shift, dtype=float), q.shape[:-1])
    scale = 1.0 if robot.platform == "circular" else float(np.max(np.abs(robot.lever)) or 1.0)
    n = np.arange(_N_SAMPLES)
    z = np.exp(2j * np.pi * (n + 0.5) / _N_SAMPLES)
    g = _g_of_parameter(robot, np.broadcast_to(z, q.shape[:-1] + z.shape), shift[..., None], scale)
    k, r, v1 = _reduced_system(robot, c, g)
    delta, N = _cramer(k, r)
    E = _dot(N, N) + 2 * delta * _dot(N, v1) + delta**2 * (_dot(v1, v1) - robot.rod_lengths[0] ** 2)
    if robot.platform == "circular":
        E = E * (1 + z * z) ** 4
    coeffs = np.fft.fft(E, axis=-1) / _N_SAMPLES * np.exp(-1j * np.pi * n / _N_SAMPLES)
    return coeffs[..., :9].real.copy(), np.array(shift, dtype=float), scale


def _certified_roots(coeffs: NDArray) -> list[complex]:
    """Roots of a float polynomial (exact rational copy) by flint's certified isolation."""
    import flint

    a = np.asarray(coeffs, dtype=float)
    big = np.max(np.abs(a))
    if not big > 0:
        return []
    nz = np.nonzero(np.abs(a) > 1e-11 * big)[0]
    a = a[: nz[-1] + 1] / big
    if a.size < 2:
        return []
    poly = flint.fmpq_poly([flint.fmpq(*float(x).as_integer_ratio()) for x in a])
    roots: list[complex] = []
    for z, mult in poly.complex_roots():
        roots.extend([complex(float(z.real.mid()), float(z.imag.mid()))] * int(mult))
    return roots


def _newton_complex(robot: SchoenfliesRobot, c: NDArray, y: NDArray, iters: int = 12) -> tuple[NDArray, NDArray]:
    """Polish complex solutions ``y = (x, y, z, tau)`` of ``|X + sigma_i g(tau) + c_i|^2 = M_i^2``."""
    M = robot.rod_lengths
    for _ in range(iters):
        g, dg, _ = _g(robot, y[..., 3])
        L = y[..., None, :3] + robot.lever[:, None] * g[..., None, :] + c
        F = _dot(L, L) - M**2
        J = np.concatenate([2 * L, (2 * robot.lever * _dot(L, dg[..., None, :]))[..., None]], -1)
        step = _solve(J, F)
        y = y - np.where(np.isfinite(step), step, 0)
    g, _, _ = _g(robot, y[..., 3])
    L = y[..., None, :3] + robot.lever[:, None] * g[..., None, :] + c
    res = np.max(np.abs(_dot(L, L) - M**2) / (2 * M), axis=-1)
    return y, np.where(np.all(np.isfinite(y), axis=-1), res, np.inf)


def forward_kinematics_all(robot: SchoenfliesRobot, q: NDArray, *, tol: float = 1e-9,
                           slots: int = 16) -> AllSolutions:
    """All assembly modes (complex and real) for joints ``q`` (..., 4).

    Seed 002 sec. 3.2: eliminant of :func:`fk_polynomial`, certified complex
    roots (python-flint), back-substitution ``X = N/Delta`` (or, where the
    differenced system is rank deficient, e.g. all A_i at one height, the
    line of its solutions cut by the first rod sphere), Newton polishing on
    the original four rod equations and removal of duplicates.  ``tol`` is
    the relative rod-length residual accepted for a solution.

    Generic joint values give 8 finite solutions for H4 and Par4 (degree of
    the eliminant).  Near symmetric configurations (all ``A_i`` at one height
    and a symmetric plate, e.g. the home pose of ``h4-symmetric`` or ``par4``)
    four complex solutions escape to infinity (their size grows like the
    inverse of the distance to symmetry) and only the finite ones are counted.
    """
    q = as_pose_array(q, "q")
    with np.errstate(all="ignore"):  # diverging candidates are rejected by their residual
        return _forward_kinematics_all(robot, q, tol, slots)


def _forward_kinematics_all(robot: SchoenfliesRobot, q: NDArray, tol: float, slots: int) -> AllSolutions:
    batch = q.shape[:-1]
    qf = q.reshape(-1, 4)
    nb = qf.shape[0]
    coeffs, shift, scale = fk_polynomial(robot, qf)
    if robot.platform == "circular":
        # A tiny leading coefficient means a root near tau = shift + pi: move it.
        lead = np.abs(coeffs[:, 8]) < 1e-7 * np.max(np.abs(coeffs), axis=-1)
        if np.any(lead):
            shift = np.where(lead, shift + 1.0, shift)
            coeffs, shift, _ = fk_polynomial(robot, qf, shift)
    owner, roots = [], []
    degree = np.zeros(nb, int)
    for b in range(nb):
        rts = _certified_roots(coeffs[b])
        degree[b] = len(rts)
        owner.extend([b] * len(rts))
        roots.extend(rts)
    owner = np.asarray(owner, dtype=int)
    t = np.asarray(roots, dtype=complex)
    c = robot.offsets - actuator_points(robot, qf[owner])
    g = _g_of_parameter(robot, t, shift[owner], scale)
    k, r, v1 = _reduced_system(robot, c, g)
    delta, N = _cramer(k, r)
    tau = shift[owner] + 2 * np.arctan(t) if robot.platform == "circular" else scale * t
    X = N / delta[..., None]
    cand = [np.concatenate([X, tau[..., None]], -1)]
    cand_owner = [owner]
    # Rank-deficient differenced system: solutions on a line X_p + lam n.
    sv = np.linalg.svd(k, compute_uv=False) if k.size else np.zeros((0, 3))
    weak = sv[:, -1] < 1e-6 * sv[:, 0] if k.size else np.zeros(0, bool)
    if np.any(weak):
        kw, rw, vw = k[weak], r[weak], v1[weak]
        _, _, vh = np.linalg.svd(kw)
        nvec = vh[:, -1, :].conj()
        Xp = np.einsum("bij,bj->bi", np.linalg.pinv(kw), rw)
        Y = Xp + vw
        a2, a1, a0 = _dot(nvec, nvec), 2 * _dot(nvec, Y), _dot(Y, Y) - robot.rod_lengths[0] ** 2
        disc = np.sqrt(a1 * a1 - 4 * a2 * a0 + 0j)
        for sgn in (1, -1):
            lam = (-a1 + sgn * disc) / (2 * np.where(np.abs(a2) > 0, a2, 1))
            cand.append(np.concatenate([Xp + lam[:, None] * nvec, tau[weak][:, None]], -1))
            cand_owner.append(owner[weak])
    y0 = np.concatenate(cand, 0)
    own = np.concatenate(cand_owner, 0)
    y0 = np.where(np.isfinite(y0), y0, 0)
    y, res = _newton_complex(robot, robot.offsets - actuator_points(robot, qf[own]), y0)
    Mref = float(np.max(robot.rod_lengths))
    ok = res < tol * Mref
    if robot.platform == "circular":
        gk, _, _ = _g(robot, y[:, 3])
        key = np.concatenate([y[:, :3], Mref * gk[:, :2]], -1)
    else:
        key = y
    imag = np.max(np.abs(y.imag), axis=-1)
    is_real = imag < 1e-7 * Mref

    poses = np.zeros((nb, slots, 4), complex)
    valid = np.zeros((nb, slots), bool)
    real = np.zeros((nb, slots), bool)
    resid = np.full((nb, slots), np.nan)
    T = np.full((nb, slots), np.nan + 0j)
    count = np.zeros(nb, int)
    for b in range(nb):
        idx = np.nonzero((own == b) & ok)[0]
        idx = idx[np.lexsort((res[idx], imag[idx]))]
        kept: list[int] = []
        for i in idx:
            if all(np.max(np.abs(key[i] - key[j])) > 1e-6 * Mref for j in kept):
                kept.append(i)
        count[b] = len(kept)
        for s, i in enumerate(kept[:slots]):
            yi = y[i].real.astype(complex) if is_real[i] else y[i]
            theta = theta_from_internal(robot, yi[3].real if is_real[i] else yi[3])
            poses[b, s] = np.concatenate([yi[:3], [theta]])
            valid[b, s], real[b, s], resid[b, s] = True, is_real[i], res[i]
            T[b, s] = np.tan((yi[3] - shift[b]) / 2) if robot.platform == "circular" else yi[3] / scale
    return AllSolutions(
        poses=poses.reshape(batch + (slots, 4)), valid=valid.reshape(batch + (slots,)),
        real=real.reshape(batch + (slots,)), residual=resid.reshape(batch + (slots,)),
        T=T.reshape(batch + (slots,)), count=count.reshape(batch),
        real_count=real.sum(-1).reshape(batch), polynomial=coeffs.reshape(batch + (9,)),
        shift=shift.reshape(batch), degree=degree.reshape(batch))


def forward_kinematics_newton(robot: SchoenfliesRobot, q: NDArray, guess: NDArray, *, tol: float = 1e-12,
                              max_iter: int = 50) -> NewtonSolution:
    """Newton-Raphson on the rod equations from a guess pose (batched; seed 002 sec. 3.4).

    Solves ``|B_i(x) - A_i(q_i)|^2 = M_i^2`` with the Jacobian ``2 J_x``.
    ``residual`` is the largest rod-length error (m); ``converged`` says
    whether it fell below ``tol``; a singular ``J_x`` stops that item.
    """
    q = as_pose_array(q, "q")
    with np.errstate(all="ignore"):  # a diverging item is reported by converged/residual
        return _newton(robot, q, guess, tol, max_iter)


def _newton(robot: SchoenfliesRobot, q: NDArray, guess: NDArray, tol: float, max_iter: int) -> NewtonSolution:
    x = np.array(np.broadcast_to(as_pose_array(guess, "guess"), np.broadcast_shapes(q.shape, np.shape(guess))))
    A = actuator_points(robot, q)
    iters = np.zeros(x.shape[:-1], int)
    active = np.ones(x.shape[:-1], bool)
    for _ in range(max_iter):
        l = platform_points(robot, x) - A
        res = np.max(np.abs(np.linalg.norm(l, axis=-1) - robot.rod_lengths), axis=-1)
        active &= np.isfinite(res) & (res >= tol)
        if not np.any(active):
            break
        dB, _ = platform_point_derivatives(robot, x)
        J = 2 * np.einsum("...ik,...ikj->...ij", l, dB)
        step = _solve(J, _dot(l, l) - robot.rod_lengths**2)
        active &= np.all(np.isfinite(step), axis=-1)
        x = np.where(active[..., None], x - np.where(np.isfinite(step), step, 0), x)
        iters += active
    res = np.max(np.abs(rod_residuals(robot, x, q)), axis=-1)
    return NewtonSolution(pose=x, converged=res < tol, residual=res, iterations=iters)


def _joints(q: NDArray) -> NDArray[np.float64]:
    q = as_pose_array(q, "q")
    if q.shape != (4,):
        raise ValueError(f"q must be a single joint vector of 4 values, got shape {q.shape}")
    return q


def fk_all_json(robot: SchoenfliesRobot, q: NDArray) -> dict[str, Any]:
    """CLI ``fk --all``: every assembly mode of one joint vector.

    ``{"robot", "joints", "solutions": [{"pose": {"position": [x, y, z], "theta"},
    "real", "residual", "imag": [4 imaginary parts], "T"}], "count", "real_count",
    "degree"}``; ``T`` is ``[re, im]`` of the eliminant variable, ``residual``
    the rod-length error (m), ``degree`` that of the eliminant.
    """
    q = _joints(q)
    sol = forward_kinematics_all(robot, q)
    out = []
    for s in range(int(sol.count)):
        p = sol.poses[s]
        out.append({"pose": {"position": [float(v) for v in p[:3].real], "theta": float(p[3].real)},
                    "real": bool(sol.real[s]), "residual": float(sol.residual[s]),
                    "imag": [float(v) for v in p.imag], "T": [float(sol.T[s].real), float(sol.T[s].imag)]})
    return {"robot": robot.name, "joints": [float(v) for v in q], "solutions": out, "count": int(sol.count),
            "real_count": int(sol.real_count), "degree": int(sol.degree)}


def fk_newton_json(robot: SchoenfliesRobot, q: NDArray, guess: NDArray | None = None) -> dict[str, Any]:
    """CLI ``fk`` (from a guess, default the home pose): ``{"pose", "converged", "residual", "iterations"}``."""
    q = _joints(q)
    g = robot.home_pose if guess is None else as_pose_array(guess, "guess")
    r = forward_kinematics_newton(robot, q, g)
    return {"robot": robot.name, "joints": [float(v) for v in q],
            "pose": {"position": [float(v) for v in r.pose[:3]], "theta": float(r.pose[3])},
            "converged": bool(r.converged), "residual": float(r.residual), "iterations": int(r.iterations)}
