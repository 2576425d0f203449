"""Polynomial homotopy continuation, vectorised across paths.

A homotopy is a family of square systems ``H(x, t) = 0``, ``x`` in ``C^n`` and
``t`` in ``[0, 1]``, whose solutions at ``t = 0`` are known. :func:`track_paths`
follows every solution path from ``t = 0`` to ``t = 1`` at once: all paths are
stored in one ``(npaths, n)`` array and advanced together, each with its own
``t`` and its own adaptive step, so there is no Python loop over paths (only
over steps). The homotopy is given by one callable evaluating, batched over
paths, the values, the Jacobian in ``x`` and the derivative in ``t``::

    evaluate(x, t, paths) -> (H, H_x, H_t)   # (m, n), (m, n, n), (m, n)

with ``x`` of shape ``(m, n)`` complex, ``t`` of shape ``(m,)`` real and
``paths`` the ``(m,)`` indices of these paths in the tracked batch, so that a
homotopy may carry parameters per path (several instances tracked at once).

Each step is an RK4 predictor on the Davidenko equation
``H_x dx/dt = -H_t`` followed by a Newton corrector at the new ``t``
(Allgower and Georg, *Introduction to Numerical Continuation Methods*, ch. 2;
Sommese and Wampler, *The Numerical Solution of Systems of Polynomials*,
ch. 2). A step is accepted when Newton converges within a few contracting
iterations, which keeps a path in the quadratic basin of its own solution and
guards against path jumping; the step then grows, and it is halved on
rejection. At ``t = 1`` Newton refines each endpoint to machine precision
(the endgame of a regular endpoint) and endpoints are classified as
regular, singular (ill-conditioned Jacobian), at infinity (diverging norm) or
failed (step underflow, non-finite values).

A homotopy that knows more than its values can replace the RK4 predictor
(:class:`PathPredictor`): for a polynomial homotopy the Taylor coefficients of
a path are exact products with the inverse Jacobian, which the corrector's
last Newton iteration computes anyway, so a step costs two evaluations
instead of seven. The prediction is the Pade approximant of the series (as in
HomotopyContinuation.jl: Timme, "Mixed precision path tracking for polynomial
homotopy continuation", Adv. Comput. Math. 47, 2021), and the growth of the
coefficients estimates the distance to the nearest singularity, which bounds
the step.

Two homotopies are provided. :class:`QuadraticParameterHomotopy` is a
parameter homotopy for quadratic systems whose coefficients are polynomial in
the homotopy parameter ``s`` (Morgan and Sommese's coefficient-parameter
continuation): it tracks only the generic number of paths from stored
solutions of a random complex instance, along the complex arc
``s(t) = gamma t / (1 + (gamma - 1) t)`` of the gamma trick, so that for all
but finitely many ``gamma`` on the unit circle no path meets a singularity
before ``t = 1``. :func:`total_degree_homotopy` builds the classical
``(1 - t) gamma G(x) + t F(x)`` homotopy with ``G_i = x_i^{d_i} - 1`` for any
polynomial system given as callables.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np
from numpy.typing import NDArray

try:  # the LAPACK gufuncs behind np.linalg.inv / solve, without their per-call checks
    from numpy.linalg import _umath_linalg as _lapack
except ImportError:  # pragma: no cover - other numpy layouts
    _lapack = None

ComplexArray = NDArray[np.complex128]
FloatArray = NDArray[np.float64]
EvaluateFn = Callable[[ComplexArray, FloatArray, NDArray[np.int64]], tuple[ComplexArray, ComplexArray, ComplexArray]]
SystemFn = Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]]


class PathPredictor(Protocol):
    """What :func:`track_paths` needs of a homotopy to use its own high-order predictor.

    ``order``
        Order of the prediction (its error is ``O(h^(order + 1))``), for the step control.
    ``predict(x, t, paths, Hx_inv) -> (radius, extrapolate)``
        From points ``x`` (m, n) of the paths at ``t`` and the inverse Jacobians
        ``Hx_inv`` (m, n, n) there: ``radius`` (m,), an estimate of the distance in
        ``t`` to the nearest singularity of each path (``inf`` if unknown), and
        ``extrapolate(t_new) -> x_new``, e.g. the Taylor or Pade series of the
        path (its coefficients are products with ``Hx_inv``: no evaluation).
    ``system(x, t, paths) -> (H, H_x)``
        The homotopy without ``H_t`` (the corrector does not need it).
    ``values(x, t, paths) -> H``
        Its values only (chord Newton iterations).
    """

    order: int

    def predict(
        self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64], Hx_inv: ComplexArray
    ) -> tuple[FloatArray, Callable[[FloatArray], ComplexArray]]: ...

    def system(self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64]) -> tuple[ComplexArray, ComplexArray]: ...

    def values(self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64]) -> ComplexArray: ...


#: Endpoint status codes of :class:`TrackResult`.
REGULAR = 0
SINGULAR = 1
AT_INFINITY = 2
FAILED = 3
_RUNNING = -1
STATUS_NAMES = {REGULAR: "regular", SINGULAR: "singular", AT_INFINITY: "at_infinity", FAILED: "failed"}


@dataclass(frozen=True)
class TrackerOptions:
    """Settings of the path tracker (all relative to ``1 + |x|``).

    Attributes
    ----------
    initial_step, min_step, max_step : float
        Step bounds in ``t``.
    corrector_tol : float
        Relative size of the last Newton correction that accepts a step.
    max_corrector_iterations : int
        Newton iterations allowed per step.
    contraction : float
        Each Newton correction must be at most this fraction of the previous one.
    max_predictor_error : float
        Rejects a step whose first correction (the predictor error) is larger.
    predictor_target : float
        Predictor error the step size is adapted to (RK4: error ~ h^5).
    series_predictor_target : float
        The same for a :class:`PathPredictor` (Pade/Taylor series of the path).
    radius_fraction : float
        With a :class:`PathPredictor`: largest step as a fraction of the estimated
        distance (in ``t``) to the nearest singularity of the path (the radius of
        convergence of its series), so that a path approaching a nearly singular
        point shortens its steps before they fail.
    max_steps : int
        Iterations of the step loop (each advances every running path once).
    divergence_norm : float
        ``|x|`` above which a path is declared at infinity.
    endgame_iterations : int
        Newton iterations at ``t = 1``.
    endgame_tol : float
        Last relative Newton correction at ``t = 1`` above which an endpoint is singular.
    singular_condition : float
        Condition number of ``H_x`` at ``t = 1`` above which an endpoint is singular.
    """

    initial_step: float = 0.05
    min_step: float = 1e-9
    max_step: float = 0.5
    corrector_tol: float = 1e-5
    max_corrector_iterations: int = 3
    contraction: float = 0.25
    max_predictor_error: float = 3e-2
    predictor_target: float = 1e-3
    series_predictor_target: float = 2e-3
    radius_fraction: float = 0.85
    max_steps: int = 5000
    divergence_norm: float = 1e8
    endgame_iterations: int = 6
    endgame_tol: float = 1e-8
    singular_condition: float = 1e8


@dataclass
class TrackResult:
    """Endpoints of tracked paths.

    Attributes
    ----------
    x : ndarray, shape (m, n), complex
        Endpoints (or last point reached for failed paths).
    t : ndarray, shape (m,)
        Value of ``t`` reached.
    status : ndarray, shape (m,), int
        :data:`REGULAR`, :data:`SINGULAR`, :data:`AT_INFINITY` or :data:`FAILED`.
    residual : ndarray, shape (m,)
        ``|H(x, t1)|`` (max norm) at the endpoint.
    condition : ndarray, shape (m,)
        2-norm condition number of ``H_x`` at the endpoint.
    steps : ndarray, shape (m,), int
        Accepted steps per path.
    """

    x: ComplexArray
    t: FloatArray
    status: NDArray[np.int64]
    residual: FloatArray
    condition: FloatArray
    steps: NDArray[np.int64]

    @property
    def regular(self) -> NDArray[np.bool_]:
        """Mask of paths that reached ``t = 1`` at a regular solution."""
        return self.status == REGULAR


def batched_solve(A: ComplexArray, b: ComplexArray) -> ComplexArray:
    """Batched ``A^{-1} b`` for ``A`` (m, n, n), ``b`` (m, n); a singular ``A`` gives a NaN row."""
    try:
        return np.linalg.solve(A, b[..., None])[..., 0]
    except np.linalg.LinAlgError:
        # Rare: an exactly singular pivot in the batch. Those paths get NaN (and fail).
        out = np.full(b.shape, np.nan + 0j)
        finite = np.all(np.isfinite(A), axis=(-2, -1))
        sv = np.linalg.svd(np.where(finite[:, None, None], A, 0.0), compute_uv=False)
        ok = finite & (sv[:, -1] > 1e-14 * sv[:, 0])
        if np.any(ok):
            out[ok] = (np.linalg.pinv(A[ok]) @ b[ok][..., None])[..., 0]
        return out


def batched_inv(A: ComplexArray) -> ComplexArray:
    """Batched ``A^{-1}`` for ``A`` (m, n, n); a singular or non-finite ``A`` gives a NaN matrix."""
    try:
        return np.linalg.inv(A)
    except np.linalg.LinAlgError:
        # Rare: an exactly singular pivot in the batch. Those paths get NaN (and fail).
        out = np.full(A.shape, np.nan + 0j)
        finite = np.all(np.isfinite(A), axis=(-2, -1))
        sv = np.linalg.svd(np.where(finite[:, None, None], A, 0.0), compute_uv=False)
        ok = finite & (sv[:, -1] > 1e-14 * sv[:, 0])
        if np.any(ok):
            out[ok] = np.linalg.pinv(A[ok])
        return out


def _norm(v: ComplexArray) -> FloatArray:
    return np.sqrt(np.sum(v.real**2 + v.imag**2, axis=-1))


def _norm_rows(v: ComplexArray) -> FloatArray:
    """:func:`_norm` of the rows of a C-contiguous (m, n) complex array, in one reduction."""
    r = np.ascontiguousarray(v).view(np.float64)
    return np.sqrt(np.einsum("ij,ij->i", r, r))


def newton(
    evaluate: EvaluateFn,
    x: ComplexArray,
    t: FloatArray,
    iterations: int,
    paths: NDArray[np.int64] | None = None,
    stop: float = 0.0,
) -> tuple[ComplexArray, FloatArray, FloatArray]:
    """Run Newton's method on ``H(., t)`` for a batch of points.

    Returns the points, the size of the last correction relative to
    ``1 + |x|`` and the ratio of the last two corrections (contraction).
    With ``stop > 0`` the iterations end early once every last correction
    is below ``stop`` (rounding level: further ones would change nothing).
    """
    x = np.array(x, dtype=complex)
    paths = np.arange(x.shape[0]) if paths is None else paths
    last = np.full(x.shape[0], np.inf)
    ratio = np.zeros(x.shape[0])
    for k in range(iterations):
        H, Hx, _ = evaluate(x, t, paths)
        dx = batched_solve(Hx, H)
        x = x - dx
        size = _norm(dx) / (1.0 + _norm(x))
        if k > 0:
            ratio = np.where(last > 0, size / np.where(last > 0, last, 1.0), 0.0)
        last = size
        if stop > 0 and k > 0 and np.all(last < stop):
            break
    return x, last, ratio


def _inv_nan(A: ComplexArray) -> ComplexArray:
    """:func:`batched_inv` for the tracker's loop: a singular matrix gives NaN (no exception).

    Call under ``np.errstate(invalid="ignore")``.
    """
    if _lapack is None:
        return batched_inv(A)
    return _lapack.inv(A, signature="D->D")


def _solve_nan(A: ComplexArray, b: ComplexArray) -> ComplexArray:
    """:func:`batched_solve` for the tracker's loop (NaN for a singular matrix, no exception)."""
    if _lapack is None:
        return batched_solve(A, b)
    return _lapack.solve1(A, b, signature="DD->D")


def _matvec(A: ComplexArray, v: ComplexArray) -> ComplexArray:
    """Batched ``A v`` for ``A`` (m, n, n), ``v`` (m, n)."""
    return np.matmul(A, v[:, :, None])[:, :, 0]


def track_paths(
    evaluate: EvaluateFn,
    x0: ComplexArray,
    options: TrackerOptions | None = None,
    predictor: PathPredictor | None = None,
) -> TrackResult:
    """Track solution paths of ``H(x, t) = 0`` from ``t = 0`` to ``t = 1``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(x, t, paths) -> (H, H_x, H_t)`` batched over paths, see module docstring.
    x0 : array_like, shape (m, n)
        Solutions of ``H(x, 0) = 0``.
    options : TrackerOptions, optional
        Tracker settings.
    predictor : PathPredictor, optional
        A high-order predictor of the same homotopy (:class:`PathPredictor`, e.g.
        :class:`parakin.solvers.study.StudyHomotopy`): each step then costs two
        evaluations of ``predictor.system`` and no extra evaluation for the
        prediction. Without it, the RK4 predictor on the Davidenko equation
        (four evaluations of ``evaluate`` per step plus the corrector's).

    Returns
    -------
    TrackResult
        Endpoints at ``t = 1`` with their classification.
    """
    opt = options or TrackerOptions()
    x = np.array(x0, dtype=complex)
    if x.ndim != 2:
        raise ValueError(f"x0 must have shape (npaths, n), got {x.shape}")
    with np.errstate(all="ignore"):
        if predictor is None:
            t, status, steps = _track_rk4(evaluate, x, opt)
        else:
            t, status, steps = _track_predicted(predictor, x, opt)
        # The series tracker's endpoints are Newton-converged already: stop once every correction is
        # below 0.05 / singular_condition (5e-10), which leaves the classification unchanged (_endgame).
        residual, condition = _endgame(evaluate, x, status, opt, 0.0 if predictor is None else 0.05 / opt.singular_condition)
    return TrackResult(x=x, t=t, status=status, residual=residual, condition=condition, steps=steps)


def _track_rk4(evaluate: EvaluateFn, x: ComplexArray, opt: TrackerOptions) -> tuple[FloatArray, NDArray[np.int64], NDArray[np.int64]]:
    """RK4 predictor on the Davidenko equation and Newton corrector (module docstring); updates ``x`` in place."""
    m = x.shape[0]
    t = np.zeros(m)
    h = np.full(m, opt.initial_step)
    status = np.full(m, _RUNNING, dtype=np.int64)
    steps = np.zeros(m, dtype=np.int64)
    successes = np.zeros(m, dtype=np.int64)

    def velocity(xa: ComplexArray, ta: FloatArray, pa: NDArray[np.int64]) -> ComplexArray:
        _, Hx, Ht = evaluate(xa, ta, pa)
        return -batched_solve(Hx, Ht)

    for _ in range(opt.max_steps):
        act = np.flatnonzero(status == _RUNNING)
        if act.size == 0:
            break
        xa, ta = x[act], t[act]
        ha = np.minimum(h[act], 1.0 - ta)
        hc = ha[:, None]
        k1 = velocity(xa, ta, act)
        k2 = velocity(xa + 0.5 * hc * k1, ta + 0.5 * ha, act)
        k3 = velocity(xa + 0.5 * hc * k2, ta + 0.5 * ha, act)
        k4 = velocity(xa + hc * k3, ta + ha, act)
        xp = xa + hc / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        tn = np.where(ha >= 1.0 - ta - 1e-13, 1.0, ta + ha)
        scale = 1.0 + _norm(xp)
        # Newton, with the first correction kept as the predictor error.
        xc = xp
        first = np.zeros(act.size)
        last = np.full(act.size, np.inf)
        good = np.ones(act.size, dtype=bool)
        for k in range(opt.max_corrector_iterations):
            H, Hx, _ = evaluate(xc, tn, act)
            dx = batched_solve(Hx, H)
            xc = xc - dx
            size = _norm(dx) / scale
            if k == 0:
                first = size
            else:
                # Below the tolerance the corrections are rounding noise, not a contraction test.
                good &= (size <= opt.contraction * last) | (last < opt.corrector_tol)
            last = size
            if np.all(last < opt.corrector_tol):
                break
        ok = good & (last < opt.corrector_tol) & (first < opt.max_predictor_error)
        ok &= np.all(np.isfinite(xc), axis=1)
        acc, rej = act[ok], act[~ok]
        x[acc] = xc[ok]
        t[acc] = tn[ok]
        steps[acc] += 1
        successes[acc] += 1
        # RK4 error ~ h^5: grow towards the predictor error that Newton handles easily.
        grow = np.clip(0.8 * (opt.predictor_target / np.maximum(first[ok], 1e-300)) ** 0.2, 1.0, 2.0)
        grow = np.where(successes[acc] >= 2, grow, 1.0)
        h[acc] = np.minimum(ha[ok] * grow, opt.max_step)
        successes[rej] = 0
        h[rej] = 0.5 * ha[~ok]
        status[acc[t[acc] >= 1.0]] = REGULAR  # provisional, classified by the endgame
        status[rej[h[rej] < opt.min_step]] = FAILED
        big = act[_norm(x[act]) > opt.divergence_norm]
        status[big] = AT_INFINITY
    status[status == _RUNNING] = FAILED
    return t, status, steps


def _track_predicted(
    predictor: PathPredictor, x: ComplexArray, opt: TrackerOptions
) -> tuple[FloatArray, NDArray[np.int64], NDArray[np.int64]]:
    """Steps with the homotopy's own predictor (:class:`PathPredictor`); updates ``x`` in place.

    Each step: ``predictor.predict`` from the current point with the inverse
    Jacobian kept there, then Newton at the new ``t``: one batched solve for
    the first correction (the predictor error), one batched inverse for the
    second, and chord iterations with that inverse (``predictor.values`` only)
    for the paths that need a third (at least two iterations whatever
    ``max_corrector_iterations``). That inverse, taken one small correction
    away from the accepted point, is the one the next prediction uses: two
    evaluations of ``predictor.system`` and two factorisations per step. The
    acceptance test is the RK4 tracker's. The step adapts to
    :attr:`TrackerOptions.series_predictor_target` with the predictor's order,
    may shrink (down to half) after an accepted step whose error exceeded the
    target, which saves the rejection that would follow, and stays below
    ``radius_fraction`` times the predictor's estimate of the distance to the
    nearest singularity (paths ending near a double root then approach
    ``t = 1`` geometrically instead of failing every other step).
    """
    m = x.shape[0]
    system, values, predict = predictor.system, predictor.values, predictor.predict
    expo = 1.0 / (float(predictor.order) + 1.0)
    t = np.zeros(m)
    h = np.full(m, opt.initial_step)
    status = np.full(m, _RUNNING, dtype=np.int64)
    steps = np.zeros(m, dtype=np.int64)
    successes = np.zeros(m, dtype=np.int64)
    _, Hx = system(x, t, np.arange(m))
    Ji = batched_inv(Hx)
    tol = opt.corrector_tol
    for _ in range(opt.max_steps):
        act = np.flatnonzero(status == _RUNNING)
        if act.size == 0:
            break
        xa, ta, Ja = x.take(act, axis=0), t.take(act), Ji.take(act, axis=0)
        radius, extrapolate = predict(xa, ta, act, Ja)
        # Steps stay within a fraction of the estimated distance to the nearest singularity
        # (never below min_step: a path cannot stall on a vanishing estimate).
        bound = np.maximum(opt.radius_fraction * np.where(np.isnan(radius), np.inf, radius), opt.min_step)
        ha = np.minimum(np.minimum(h.take(act), bound), 1.0 - ta)
        tn = np.where(ha >= 1.0 - ta - 1e-13, 1.0, ta + ha)
        xp = extrapolate(tn)
        inv_scale = 1.0 / (1.0 + _norm_rows(xp))
        # Newton at tn; the first correction is the predictor error.
        H, Hx = system(xp, tn, act)
        dx = _solve_nan(Hx, H)
        xc = xp - dx
        first = _norm_rows(dx) * inv_scale
        H, Hx = system(xc, tn, act)
        Jc = _inv_nan(Hx)
        dx = _matvec(Jc, H)
        xc -= dx
        last = _norm_rows(dx) * inv_scale
        # Below the tolerance the corrections are rounding noise, not a contraction test.
        good = (last <= opt.contraction * first) | (first < tol)
        sub = np.flatnonzero(good & (last >= tol) & (first < opt.max_predictor_error))
        for _k in range(2, opt.max_corrector_iterations):
            if sub.size == 0:
                break
            # Chord iterations: the inverse at the previous iterate is accurate enough here.
            dx = _matvec(Jc.take(sub, axis=0), values(xc.take(sub, axis=0), tn.take(sub), act.take(sub)))
            xc[sub] -= dx
            size = _norm_rows(dx) * inv_scale.take(sub)
            prev = last.take(sub)
            good[sub] &= (size <= opt.contraction * prev) | (prev < tol)
            last[sub] = size
            sub = sub[good.take(sub) & (size >= tol)]
        nx = _norm_rows(xc)
        ok = good & (last < tol) & (first < opt.max_predictor_error) & np.isfinite(nx)
        acc = act.compress(ok)
        x[acc] = xc.compress(ok, axis=0)
        t[acc] = tn.compress(ok)
        Ji[acc] = Jc.compress(ok, axis=0)
        # Predictor error ~ h^(order + 1): aim at the target error (growth not right after a
        # rejection); a rejected step is halved.
        succ = successes.take(act)
        grow = np.clip(0.8 * (opt.series_predictor_target / np.maximum(first, 1e-300)) ** expo, 0.5, 2.0)
        grow = np.where(succ >= 1, grow, np.minimum(grow, 1.0))
        hn = np.where(ok, np.minimum(ha * grow, opt.max_step), 0.5 * ha)
        h[act] = hn
        successes[act] = np.where(ok, succ + 1, 0)
        steps[act] += ok
        status[act] = np.where(
            ok,
            np.where(nx > opt.divergence_norm, AT_INFINITY, np.where(tn >= 1.0, REGULAR, _RUNNING)),
            np.where(hn < opt.min_step, FAILED, _RUNNING),
        )  # REGULAR is provisional, classified by the endgame
    status[status == _RUNNING] = FAILED
    return t, status, steps


def _endgame(
    evaluate: EvaluateFn, x: ComplexArray, status: NDArray[np.int64], opt: TrackerOptions, stop: float = 0.0
) -> tuple[FloatArray, FloatArray]:
    """Newton refinement and classification of the endpoints at ``t = 1``; updates ``x`` and ``status``."""
    m = x.shape[0]
    residual = np.full(m, np.inf)
    condition = np.full(m, np.inf)
    done = np.flatnonzero(status == REGULAR)
    if done.size:
        # Early stop (stop > 0, all corrections below it) does not change the classification below:
        # last < stop << endgame_tol, and cond * last > 0.05 would need cond > singular_condition.
        xd, last, _ = newton(evaluate, x[done], np.ones(done.size), opt.endgame_iterations, done, stop)
        H, Hx, _ = evaluate(xd, np.ones(done.size), done)
        finite = np.all(np.isfinite(xd), axis=1)
        x[done[finite]] = xd[finite]
        residual[done] = np.max(np.abs(H), axis=1)
        sv = np.linalg.svd(np.where(np.isfinite(Hx), Hx, 0.0), compute_uv=False)
        cond = sv[:, 0] / np.maximum(sv[:, -1], 1e-300)
        condition[done] = np.where(finite, cond, np.inf)
        status[done[~finite]] = FAILED
        # Newton converges only linearly to a singular root: its last correction e is far above
        # rounding, and cond ~ 1/e. At a regular root the correction is rounding, ~ cond eps,
        # so cond * e ~ cond^2 eps stays small unless the root is numerically singular anyway.
        singular = (cond > opt.singular_condition) | ~(last < opt.endgame_tol) | (cond * last > 0.05)
        status[done[finite & singular]] = SINGULAR
        status[done[finite & (_norm(xd) > opt.divergence_norm)]] = AT_INFINITY
    return residual, condition


def gamma_arc(t: FloatArray, gamma: complex) -> tuple[ComplexArray, ComplexArray]:
    """The gamma-trick reparametrisation ``s(t) = gamma t / (1 + (gamma - 1) t)``.

    ``s(0) = 0`` and ``s(1) = 1``; for ``gamma`` off the real axis, ``s`` runs
    along a circular arc of the complex plane, which for all but finitely many
    ``gamma`` avoids the finitely many singular parameter values of a complex
    line of instances (Sommese and Wampler 2005, sec. 7.3).

    Returns
    -------
    s, ds_dt : ndarray, complex
    """
    den = 1.0 + (gamma - 1.0) * t
    return gamma * t / den, gamma / den**2


class QuadraticParameterHomotopy:
    """Parameter homotopy of a quadratic system with coefficients polynomial in ``s``.

    The system is ``F_k(x; s) = z^T Q_k(s) z`` with ``z = (x, 1)`` and
    ``Q_k(s) = sum_j s^j Q[j, k]``: every polynomial system of degree <= 2
    whose coefficients depend polynomially on one parameter has this form. The
    homotopy ``H(x, t) = F(x; s(t))`` follows :func:`gamma_arc`.

    Parameters
    ----------
    Q : array_like, shape (d + 1, neq, n + 1, n + 1)
        Coefficient matrices (symmetrised here), ``neq == n``.
    gamma : complex
        Gamma-trick constant (``1`` gives the straight segment ``s = t``).
    """

    def __init__(self, Q: ComplexArray, gamma: complex = 1.0) -> None:
        Q = np.asarray(Q, dtype=complex)
        if Q.ndim != 4 or Q.shape[2] != Q.shape[3] or Q.shape[1] != Q.shape[2] - 1:
            raise ValueError(f"Q must have shape (d+1, n, n+1, n+1), got {Q.shape}")
        Q = 0.5 * (Q + np.swapaxes(Q, 2, 3))
        self.degree = Q.shape[0] - 1
        self.n = Q.shape[1]
        self.gamma = complex(gamma)
        # One matrix product gives every Q[j, k] z for the whole batch.
        # Stored as ((d+1) n (n+1), n+1): this operand order keeps OpenBLAS single-threaded,
        # which for matrices this small is several times faster than its threaded path.
        self._MT = np.ascontiguousarray(Q.transpose(0, 1, 2, 3).reshape(-1, self.n + 1))

    def evaluate(
        self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64] | None = None
    ) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
        """Return ``H``, ``H_x`` and ``H_t`` at ``(x, t)`` for a batch of paths (``paths`` unused)."""
        m, n = x.shape
        z = np.empty((m, n + 1), dtype=complex)
        z[:, :n] = x
        z[:, n] = 1.0
        Qz = np.dot(self._MT, z.T).T.reshape(m, self.degree + 1, n, n + 1)
        s, ds = gamma_arc(np.asarray(t, dtype=float), self.gamma)
        sc = s[:, None, None]
        # Horner in s for Q(s) z and its derivative dQ/ds z.
        Qs = Qz[:, self.degree]
        dQs = np.zeros_like(Qs)
        for j in range(self.degree - 1, -1, -1):
            dQs = dQs * sc + Qs
            Qs = Qs * sc + Qz[:, j]
        zc = z[:, :, None]
        H = (Qs @ zc)[..., 0]
        Ht = ds[:, None] * (dQs @ zc)[..., 0]
        Hx = 2.0 * Qs[..., :n]
        return H, Hx, Ht


def total_degree_start(degrees: list[int] | tuple[int, ...]) -> ComplexArray:
    """All ``prod(degrees)`` solutions of ``x_i^{d_i} = 1``, shape (N, n)."""
    roots = [np.exp(2j * np.pi * np.arange(d) / d) for d in degrees]
    grids = np.meshgrid(*roots, indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)


def total_degree_homotopy(
    system: SystemFn, degrees: list[int] | tuple[int, ...], gamma: complex
) -> EvaluateFn:
    """The total-degree homotopy ``H = (1 - t) gamma G(x) + t F(x)``.

    ``G_i(x) = x_i^{d_i} - 1`` with ``d_i`` the degree of ``F_i``; by Bezout's
    theorem and the gamma trick every isolated solution of ``F`` is the end of
    one of the ``prod(d_i)`` paths started at :func:`total_degree_start`
    (Sommese and Wampler 2005, sec. 8.4).

    Parameters
    ----------
    system : callable
        ``x (m, n) -> (F (m, n), F_x (m, n, n))``.
    degrees : sequence of int
        Degree of each equation.
    gamma : complex
        Random complex constant of the gamma trick.
    """
    d = np.asarray(degrees)

    def evaluate(
        x: ComplexArray, t: FloatArray, paths: NDArray[np.int64] | None = None
    ) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
        F, Fx = system(x)
        G = x**d - 1.0
        Gx = np.einsum("mi,ij->mij", d * x ** (d - 1), np.eye(len(d)))
        tc = np.asarray(t)[:, None]
        H = (1.0 - tc) * gamma * G + tc * F
        Hx = (1.0 - tc[..., None]) * gamma * Gx + tc[..., None] * Fx
        return H, Hx, F - gamma * G

    return evaluate


def distinct_points(x: ComplexArray, tol: float) -> NDArray[np.int64]:
    """Indices of a maximal subset of rows of ``x`` pairwise farther than ``tol``.

    Distances are relative to ``1 + |x|``; the first row of each cluster is kept.
    """
    x = np.asarray(x, dtype=complex)
    if x.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    diff = x[:, None, :] - x[None, :, :]
    dist = _norm(diff) / (1.0 + np.maximum(_norm(x)[:, None], _norm(x)[None, :]))
    close = np.triu(dist < tol, k=1)
    # A row is a duplicate when an earlier row is close to it.
    dup = np.any(close, axis=0)
    return np.flatnonzero(~dup)
