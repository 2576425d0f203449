"""Lie-bracket controllability of driftless systems ``x_dot = sum_i v_i(x) u_i`` (thesis sec. 5.2.4).

Generic part: a system is a batched callable ``fields(x) -> (..., n, m)`` on
local coordinates ``x`` of shape (..., n) whose columns are the vector fields.
Directional derivatives are taken by the complex-step method (exact to
rounding; the callable must be complex-analytic) or by central differences;
brackets follow the convention of thesis eq. (5.34),
``[f, g] = (dg/dx) f - (df/dx) g``, for which the four-step maneuver
``f, g, -f, -g`` (each for a time ``eps``) ends at ``x0 + eps^2 [f, g] + O(eps^3)``
(eq. (5.33)).

3-nSPU part: local coordinates ``x = (p, eta)`` with ``R = exp([eta]x) R_ref``,
so ``omega = H(eta) eta_dot`` with ``H`` the left Jacobian of SO(3) (eq. (5.29))
and ``H(0) = I``: at ``eta = 0`` every vector is expressed in the physical
twist coordinates ``(p_dot, omega)``. The fields of (5.30)-(5.31) are
``V = diag(I, H^-1) M^-1``; since ``M^-1 = adj(M) / det M`` they are
``v_i = v~_i / det M`` with smooth ``v~_i``, and
``det L = det L~ / (det M)^9`` (the bracket terms along ``v~_i`` drop out of
the determinant). The smooth ``det L~`` is what locates the non-controllable
set; ``det L`` itself changes sign through infinity at ``det M = 0``.

CLI hook: families register their one-pose report with
:func:`register_controllability`; :func:`controllability_for` returns it for a
robot (``parakin controllability`` dispatches there). The 3-nSPU registers
:func:`nspu_controllability` at import. The registry lives here rather than as
a method of the robot because the report is an analysis (Lie brackets of the
robot's fields): the robot layer stays free of imports from the layer above.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage

from parakin.geometry.pose import Pose

Array = NDArray[Any]
Fields = Callable[[Array], Array]

__all__ = [
    "directional_derivative",
    "lie_bracket",
    "bracket_pairs",
    "bracket_matrix",
    "depth2_brackets",
    "distribution_rank",
    "four_step_maneuver",
    "nspu_local_fields",
    "nspu_bracket_matrices",
    "controllability_report",
    "controllability_sweep",
    "nspu_controllability",
    "register_controllability",
    "controllability_for",
]

_COMPLEX_STEP = 1e-30


def directional_derivative(func: Callable[[Array], Array], x: ArrayLike, direction: ArrayLike,
                           method: str = "complex", step: float | None = None) -> Array:
    """``d/ds func(x + s direction)`` at ``s = 0`` (a Jacobian-vector product).

    Parameters
    ----------
    func : callable
        Batched map of ``x`` (..., n); any output shape with the same leading axes.
    x, direction : array_like, shape (..., n)
    method : {"complex", "central"}
        Complex step ``Im f(x + i h d) / h`` (one evaluation, no cancellation
        error; ``func`` must be complex-analytic) or central differences with
        a step ``step`` (default ``1e-6 (1 + |x|) / |d|``).
    """
    x = np.asarray(x, dtype=float)
    d = np.asarray(direction, dtype=float)
    if method == "complex":
        h = _COMPLEX_STEP if step is None else step
        return np.imag(func(x + 1j * h * d)) / h
    if method == "central":
        if step is None:
            dn = np.linalg.norm(d, axis=-1, keepdims=True)
            xn = np.linalg.norm(x, axis=-1, keepdims=True)
            eps = 1e-6 * (1.0 + xn) / np.where(dn > 0, dn, 1.0)
        else:
            eps = np.full(x.shape[:-1] + (1,), float(step))
        fp = np.asarray(func(x + eps * d))
        fm = np.asarray(func(x - eps * d))
        e = eps.reshape(eps.shape[:-1] + (1,) * (fp.ndim - eps.ndim + 1))
        return np.real(fp - fm) / (2.0 * e)
    raise ValueError(f"method must be 'complex' or 'central', got {method!r}")


def lie_bracket(f: Callable[[Array], Array], g: Callable[[Array], Array], x: ArrayLike,
                method: str = "complex") -> Array:
    """``[f, g](x) = Dg(x) f(x) - Df(x) g(x)`` (thesis eq. (5.34)), shape (..., n)."""
    x = np.asarray(x, dtype=float)
    fx = np.real(f(x))
    gx = np.real(g(x))
    return directional_derivative(g, x, fx, method) - directional_derivative(f, x, gx, method)


def bracket_pairs(m: int) -> list[tuple[int, int]]:
    """Pairs ``(i, j)`` of the first-order brackets; for m = 3 the order (12), (23), (31) of eq. (5.36)."""
    if m == 3:
        return [(0, 1), (1, 2), (2, 0)]
    return [(i, j) for i in range(m) for j in range(i + 1, m)]


def _field_jvps(fields: Fields, x: Array, directions: Array, method: str) -> Array:
    """``D V(x)[d_k]`` for each column ``d_k`` of ``directions`` (..., n, q): (..., q, n, m).

    The direction axis is put first while evaluating, so that closures holding
    per-pose data of batch shape (...) broadcast against it.
    """
    q = directions.shape[-1]
    xb = np.broadcast_to(x, (q,) + x.shape)
    db = np.moveaxis(directions, -1, 0)
    return np.moveaxis(directional_derivative(fields, xb, db, method), 0, -3)


def bracket_matrix(fields: Fields, x: ArrayLike, method: str = "complex") -> Array:
    """``L = [v_1..v_m, [v_i, v_j]...]`` (thesis eq. (5.36) for m = 3), shape (..., n, m + m(m-1)/2)."""
    x = np.asarray(x, dtype=float)
    V = np.real(fields(x))
    m = V.shape[-1]
    DV = _field_jvps(fields, x, V, method)  # DV[..., k, :, j] = D v_j [v_k]
    cols = [V[..., :, c] for c in range(m)]
    for i, j in bracket_pairs(m):
        cols.append(DV[..., i, :, j] - DV[..., j, :, i])
    return np.stack(cols, axis=-1)


def depth2_brackets(fields: Fields, x: ArrayLike, method: str = "complex") -> Array:
    """All ``[v_k, [v_i, v_j]]`` (k over fields, (i, j) over :func:`bracket_pairs`), (..., n, m * pairs).

    The inner bracket is a function computed by ``method``; its derivative
    along ``v_k`` is taken by central differences (a complex step cannot be
    nested), with a relative step of 1e-5 (truncation ~1e-10 relative).
    """
    x = np.asarray(x, dtype=float)
    V = np.real(fields(x))
    m = V.shape[-1]
    pairs = bracket_pairs(m)

    def first_order(y: Array) -> Array:
        return bracket_matrix(fields, y, method)[..., m:]

    B = first_order(x)
    out = []
    for k in range(m):
        vk = V[..., :, k]
        scale = np.linalg.norm(vk, axis=-1, keepdims=True)
        eps = 1e-5 * (1.0 + np.linalg.norm(x, axis=-1, keepdims=True)) / np.where(scale > 0, scale, 1.0)
        dB = (first_order(x + eps * vk) - first_order(x - eps * vk)) / (2.0 * eps[..., None])
        DVb = _field_jvps(fields, x, B, method)  # (..., pairs, n, m): D v [b_p]
        for p in range(len(pairs)):
            out.append(dB[..., :, p] - DVb[..., p, :, k])
    return np.stack(out, axis=-1)


def distribution_rank(matrix: ArrayLike, tol: float = 1e-7, row_scale: ArrayLike | None = None) -> Array:
    """Numerical rank of the span of the columns of ``matrix`` (..., n, q).

    Rows are first multiplied by ``row_scale`` (to make mixed units
    commensurate), columns normalised to unit length; the rank counts singular
    values above ``tol`` times the largest.
    """
    A = np.asarray(matrix, dtype=float)
    if row_scale is not None:
        A = A * np.asarray(row_scale, dtype=float)[..., :, None]
    norms = np.linalg.norm(A, axis=-2, keepdims=True)
    A = A / np.where(norms > 0, norms, 1.0)
    sv = np.linalg.svd(A, compute_uv=False)
    return np.sum(sv > tol * sv[..., :1], axis=-1)


def _rk4_flow(field: Callable[[Array], Array], x: Array, duration: float, steps: int) -> Array:
    dt = duration / steps
    for _ in range(steps):
        k1 = field(x)
        k2 = field(x + 0.5 * dt * k1)
        k3 = field(x + 0.5 * dt * k2)
        k4 = field(x + dt * k3)
        x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def four_step_maneuver(fields: Fields, x0: ArrayLike, i: int, j: int, eps: float, steps: int = 50) -> Array:
    """End point of the maneuver ``v_i, v_j, -v_i, -v_j`` each for time ``eps`` (thesis eq. (5.33)).

    Integrated with RK4 (``steps`` per leg); ``(x(4 eps) - x0) / eps^2 -> [v_i, v_j](x0)`` as ``eps -> 0``.
    """
    x = np.asarray(x0, dtype=float)
    for c, sign in ((i, 1.0), (j, 1.0), (i, -1.0), (j, -1.0)):
        x = _rk4_flow(lambda y, c=c, sign=sign: sign * np.real(fields(y))[..., :, c], x, eps, steps)
    return x


# --------------------------------------------------------------------- 3-nSPU
def _so3_coefficients(t2: Array) -> tuple[Array, Array, Array]:
    """``sin t / t``, ``(1 - cos t)/t^2``, ``(t - sin t)/t^3`` as functions of ``t^2`` (complex-safe)."""
    small = np.abs(t2) < 1e-6
    t2s = np.where(small, 1.0, t2)
    t = np.sqrt(t2s)
    a = np.where(small, 1 - t2 / 6 + t2 * t2 / 120, np.sin(t) / t)
    b = np.where(small, 0.5 - t2 / 24 + t2 * t2 / 720, (1 - np.cos(t)) / t2s)
    c = np.where(small, 1 / 6 - t2 / 120 + t2 * t2 / 5040, (t - np.sin(t)) / (t2s * t))
    return a, b, c


def _skew(v: Array) -> Array:
    z = np.zeros_like(v[..., 0])
    x, y, w = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def _exp_and_left_jacobian(eta: Array) -> tuple[Array, Array]:
    """``exp([eta]x)`` (Rodrigues) and the left Jacobian ``H`` with ``omega = H eta_dot``."""
    t2 = np.sum(eta * eta, axis=-1)
    a, b, c = _so3_coefficients(t2)
    E = _skew(eta)
    E2 = E @ E
    eye = np.eye(3)
    R = eye + a[..., None, None] * E + b[..., None, None] * E2
    H = eye + b[..., None, None] * E + c[..., None, None] * E2
    return R, H


def _solve_or_nan(M: Array, rhs: Array) -> Array:
    """``M^-1 rhs`` batched; rows whose ``M`` is exactly singular give NaN instead of failing the batch."""
    try:
        return np.linalg.solve(M, rhs)
    except np.linalg.LinAlgError:
        singular = np.linalg.matrix_rank(M.real if np.iscomplexobj(M) else M) < M.shape[-1]
        safe = np.where(singular[..., None, None], np.eye(M.shape[-1]), M)
        out = np.linalg.solve(safe, rhs)
        return np.where(singular[..., None, None], np.nan, out)


def nspu_local_fields(robot: Any, R_ref: ArrayLike, smooth: bool = False) -> Fields:
    """The fields ``v_1, v_2, v_3`` of thesis eqs. (5.30)-(5.31) on ``x = (p, eta)``, ``R = exp(eta) R_ref``.

    ``smooth=True`` gives ``v~_i = det(M) v_i`` (the adjugate, finite at
    ``det M = 0``). The returned callable maps (..., 6) to (..., 6, 3) and is
    complex-analytic.
    """
    R_ref = np.asarray(R_ref, dtype=float)

    def fields(x: Array) -> Array:
        x = np.asarray(x)
        R_exp, H = _exp_and_left_jacobian(x[..., 3:])
        R = R_exp @ R_ref
        M = robot.kinematic_matrix(x[..., :3], R)
        rhs = np.zeros(M.shape[:-2] + (6, 3), dtype=M.dtype)
        rhs[..., :3, :] = np.eye(3)
        twist = _solve_or_nan(M, rhs)
        if smooth:
            # adj(M) = det(M) M^-1, exact and analytic wherever M is invertible.
            twist = np.linalg.det(M)[..., None, None] * twist
        eta_dot = np.linalg.solve(H, twist[..., 3:, :])
        return np.concatenate([twist[..., :3, :], eta_dot], axis=-2)

    return fields


def nspu_bracket_matrices(robot: Any, p: ArrayLike, R: ArrayLike, depth: int = 1) -> dict[str, Array]:
    """Smooth ``L~`` (..., 6, 6) at the poses, ``det M``, and (``depth=2``) the depth-2 brackets (..., 6, 9)."""
    p = np.asarray(p, dtype=float)
    R = np.asarray(R, dtype=float)
    p, R = np.broadcast_arrays(p[..., None, :], R)
    p = p[..., 0, :]
    x = np.concatenate([p, np.zeros_like(p)], axis=-1)
    out: dict[str, Array] = {"det_M": np.linalg.det(robot.kinematic_matrix(p, R))}
    # The fields depend on the pose only through R_ref at eta = 0, so one
    # closure per batch is built with R_ref broadcast against x.
    fields = nspu_local_fields(robot, R, smooth=True)
    out["L_smooth"] = bracket_matrix(fields, x)
    if depth >= 2:
        out["depth2"] = depth2_brackets(fields, x)
    return out


def controllability_report(robot: Any, p: ArrayLike, R: ArrayLike, singular_tol: float = 1e-9,
                           rank_tol: float = 1e-7) -> dict[str, Any]:
    """Local controllability of the 3-nSPU at one pose (thesis eqs. (5.35)-(5.36)).

    Returns
    -------
    dict
        ``det_L`` (= ``det_L_smooth / det_M^9``, infinite at ``det M = 0``),
        ``det_L_smooth`` (``det L~`` of the smooth fields), ``det_M``,
        ``det_L_normalised`` (Hadamard ratio of ``L~`` with position rows
        divided by the characteristic length, in [-1, 1]), ``rank`` (of
        ``L~``), ``rank_depth2`` (with the nine depth-2 brackets added; only
        computed where ``rank < 6``, else equal to ``rank``),
        ``type_II_singular`` and ``locally_controllable`` (rank 6 at depth <= 2
        and not singular), plus ``reason``.
    """
    p = np.asarray(p, dtype=float)
    R = np.asarray(R, dtype=float)
    if p.shape != (3,) or R.shape != (3, 3):
        raise ValueError(f"controllability_report takes one pose: p (3,), R (3, 3); got {p.shape}, {R.shape}")
    mats = nspu_bracket_matrices(robot, p, R, depth=1)
    L = mats["L_smooth"]
    det_M = float(mats["det_M"])
    det_Ls = float(np.linalg.det(L))
    scale = np.r_[np.full(3, 1.0 / robot.characteristic_length), np.ones(3)]
    Ln = L * scale[:, None]
    det_norm = float(np.linalg.det(Ln) / np.prod(np.linalg.norm(Ln, axis=0)))
    rank = int(distribution_rank(L, rank_tol, scale))
    rank2 = rank
    if rank < 6:
        d2 = nspu_bracket_matrices(robot, p, R, depth=2)["depth2"]
        rank2 = int(distribution_rank(np.concatenate([L, d2], axis=-1), rank_tol, scale))
    normalised = float(robot.singularity_measures(p, R)["normalised"])
    singular = abs(normalised) < singular_tol
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        det_L = det_Ls / det_M**9 if det_M != 0.0 else float("inf")
    if singular:
        reason = "type-II singular (det M = 0): the fields v_i are not defined"
    elif rank == 6:
        reason = "rank 6 at depth 1"
    elif rank2 == 6:
        reason = "rank deficient at depth 1, rank 6 at depth 2"
    else:
        reason = f"rank {rank2} < 6 up to depth 2"
    return {
        "det_M": det_M,
        "det_L": float(det_L),
        "det_L_smooth": det_Ls,
        "det_L_normalised": det_norm,
        "rank": rank,
        "rank_depth2": rank2,
        "type_II_singular": bool(singular),
        "locally_controllable": bool((not singular) and rank2 == 6),
        "reason": reason,
    }


def controllability_sweep(robot: Any, R: ArrayLike, axis: ArrayLike, chunk: int = 8192,
                          singular_tol: float = 1e-4, controllable_tol: float = 1e-8) -> dict[str, Any]:
    """Fig. 5.5 analog: ``det M`` and ``det L~`` on the grid ``axis^3`` at fixed orientation ``R``.

    The zero sets of both measures are surfaces (codimension 1), so their
    volume fraction is zero; what the sweep measures is (a) the fractions of
    grid points whose normalised measures exceed the tolerances, and (b) the
    largest connected region of points where both are non-zero *and of
    constant sign* (grid neighbours of different sign are separated by a zero
    surface), found with :func:`scipy.ndimage.label` per sign pattern.
    The default tolerances: 1e-4 on the normalised det M (an inverse
    Hadamard ratio; the sec. 6.3 goal pose has 3e-3) and 1e-8 on the
    normalised det L~ (its rounding floor with complex-step brackets is
    ~1e-15; the distribution of |det L~| is very wide, median ~1e-5).

    Returns
    -------
    dict
        ``axis``; ``det_M``, ``normalised_M``, ``det_L_smooth``,
        ``normalised_L`` of shape (n, n, n) indexed ``[ix, iy, iz]``;
        ``fraction_nonsingular``, ``fraction_controllable``, ``fraction_both``;
        ``region`` (bool mask of the largest connected good region),
        ``region_fraction``, ``region_signs`` (signs of det M and det L~ there).
    """
    axis = np.asarray(axis, dtype=float)
    R = np.asarray(R, dtype=float)
    n = axis.size
    P = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    L_c = robot.characteristic_length
    scale = np.r_[np.full(3, 1.0 / L_c), np.ones(3)]
    det_M, nM, det_L, nL = (np.empty(P.shape[0]) for _ in range(4))
    for start in range(0, P.shape[0], chunk):
        sl = slice(start, start + chunk)
        p = P[sl]
        Rb = np.broadcast_to(R, p.shape[:-1] + (3, 3))
        mats = nspu_bracket_matrices(robot, p, Rb)
        L = mats["L_smooth"]
        det_M[sl] = mats["det_M"]
        nM[sl] = robot.singularity_measures(p, Rb)["normalised"]
        det_L[sl] = np.linalg.det(L)
        Ln = L * scale[:, None]
        nL[sl] = np.linalg.det(Ln) / np.prod(np.linalg.norm(Ln, axis=-2), axis=-1)
    shape = (n, n, n)
    det_M, nM, det_L, nL = (a.reshape(shape) for a in (det_M, nM, det_L, nL))
    good_M = np.abs(nM) > singular_tol
    good_L = np.abs(nL) > controllable_tol
    both = good_M & good_L
    best = np.zeros(shape, dtype=bool)
    best_signs = (0, 0)
    for sm in (-1, 1):
        for sl_ in (-1, 1):
            mask = both & (np.sign(det_M) == sm) & (np.sign(det_L) == sl_)
            labels, count = ndimage.label(mask)
            if count == 0:
                continue
            sizes = np.bincount(labels.ravel())[1:]
            k = int(np.argmax(sizes))
            if sizes[k] > best.sum():
                best = labels == k + 1
                best_signs = (sm, sl_)
    total = float(n**3)
    return {
        "axis": axis,
        "det_M": det_M,
        "normalised_M": nM,
        "det_L_smooth": det_L,
        "normalised_L": nL,
        "fraction_nonsingular": float(good_M.sum() / total),
        "fraction_controllable": float(good_L.sum() / total),
        "fraction_both": float(both.sum() / total),
        "region": best,
        "region_fraction": float(best.sum() / total),
        "region_signs": best_signs,
        "singular_tol": singular_tol,
        "controllable_tol": controllable_tol,
    }


# ------------------------------------------------------------------- CLI hook
ControllabilityHook = Callable[[Any, Pose], dict[str, Any]]
_HOOKS: dict[str, ControllabilityHook] = {}


def register_controllability(architecture: str, report: ControllabilityHook) -> None:
    """Register ``report(robot, pose) -> dict``, the ``parakin controllability`` payload of an architecture.

    The payload must hold ``det_L``, ``det_L_smooth``, ``rank``, ``rank_depth2``
    and ``locally_controllable`` (issue #5, deliverable 7); it is JSON-ready
    (non-finite floats are allowed: the CLI prints them as ``null``).
    """
    if not callable(report):
        raise ValueError(f"report must be callable, got {report!r}")
    _HOOKS[architecture] = report


def controllability_for(robot: Any) -> Callable[[Pose], dict[str, Any]] | None:
    """The one-pose controllability report of ``robot``, or None if its family has none.

    Looks up the architecture in the registry first; a robot that itself
    defines ``controllability_report(pose)`` (the optional hook documented in
    :mod:`parakin.robots.protocols`) is honoured as well.
    """
    hook = _HOOKS.get(getattr(robot, "architecture", None))
    if hook is not None:
        return lambda pose: hook(robot, pose)
    method = getattr(robot, "controllability_report", None)
    return method if callable(method) else None


def nspu_controllability(robot: Any, pose: Pose) -> dict[str, Any]:
    """The CLI payload of the 3-nSPU at one pose: :func:`controllability_report` plus ``pose``.

    Keys ``pose``, ``det_M``, ``det_L`` (infinite, printed ``null``, at
    ``det M = 0``), ``det_L_smooth``, ``det_L_normalised``, ``rank``,
    ``rank_depth2``, ``type_II_singular``, ``locally_controllable``, ``reason``
    (thesis eqs. (5.35)-(5.36)).
    """
    if pose.position is None or pose.shape != ():
        raise ValueError(f"pose must be one SE(3) pose with a position, got batch shape {pose.shape}")
    return {"pose": pose.to_json(), **controllability_report(robot, pose.position, pose.rotation)}


register_controllability("3-nspu", nspu_controllability)
