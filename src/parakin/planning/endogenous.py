"""Endogenous configuration space motion planning for driftless systems on SE(3) and SO(3) (thesis ch. 6).

A driftless system is given by its twist fields: on SE(3) ``(p_dot, omega) =
F(p, q) v`` with ``F`` of shape (..., 6, m), on SO(3) ``omega = F(q) v`` with
``F`` (..., 3, m); ``omega`` is the angular velocity in the fixed frame
(``R_dot = [omega]x R``) and ``q`` the unit quaternion (scalar first) of ``R``.
A system that offers quaternion fields ``q_dot = G(q) u`` instead (the
nS-2UPS of ch. 7-8) is adapted by :func:`system_from_quaternion_fields`.

The controls are truncated Fourier series (6.15), ``v(t) = P(t) Lambda``. The
planner is the Euler scheme (6.17) of the endogenous configuration space
method: ``Lambda <- Lambda - gamma J^# e`` with the error
``e = (p_T - p_d, r_T)``, ``[r_T]x = log(R_T R_d^T)`` (6.8), and the Jacobian
``J = int_0^T Phi(T, t) B(t) P(t) dt`` (6.12)-(6.16). ``J`` is the derivative
of the end point ``(w_T, s_T)`` (6.10) with respect to ``Lambda``; here the
variational equation (6.11) is discretised by the same RK4 step as the nominal
trajectory (:func:`_state_variation`): its matrices ``A = df/dy`` and ``B =
df/dv`` are taken (by the complex-step method, or central differences for
fields that are not complex-analytic) at every stored RK4 stage state in one
batched call, the one-step fundamental matrices ``Phi_k`` of (6.12) are formed
for all steps at once, and only their product is sequential. ``J`` is thus the
exact Jacobian of the discretised end-point map (as a complex step through the
whole integration would give it, at the cost of one real trajectory). The
same state variation gives, by the chain rule, the derivatives of a
singularity measure along the path, which the singularity-avoiding variant
uses. In the damped scheme the trial steps ``gamma, gamma/4, gamma/16`` are
integrated as one batch, so a rejected step costs no extra pass.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from parakin.geometry import matrix_to_quat, quat_to_matrix, so3_log

Array = NDArray[Any]

__all__ = [
    "FourierControls",
    "DriftlessSystem",
    "system_from_quaternion_fields",
    "system_from_rotation_fields",
    "simulate",
    "AvoidanceOptions",
    "PlanResult",
    "plan_endogenous",
    "thesis_example",
    "nspu_plan",
    "replay_open_loop",
    "plan_to_json",
]


# ---------------------------------------------------------------- quaternions
# The quaternion maps are bilinear (quadratic) in their arguments, so each is one product of the
# outer product of the arguments with a constant matrix: a handful of numpy calls per evaluation,
# which matters because the planner calls them thousands of times on tiny batches.
def _bilinear_table(fn: Callable[[Array, Array], Array], na: int, nb: int) -> Array:
    """``C`` with ``fn(a, b) = (a outer b).reshape(na * nb) @ C`` for a bilinear ``fn``."""
    ea, eb = np.eye(na), np.eye(nb)
    return np.stack([fn(ea[i], eb[j]) for i in range(na) for j in range(nb)])


def _qmul_reference(a: Array, b: Array) -> Array:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


_QMUL = _bilinear_table(_qmul_reference, 4, 4)
#: ``1/2 (0, omega) q`` as a bilinear map of ``(omega, q)``.
_QDOT = _bilinear_table(lambda w, q: 0.5 * _qmul_reference(np.r_[0.0, w], q), 3, 4)
#: ``R(q) - I`` of a unit quaternion as a quadratic form of ``q`` (same formula as before, so that
#: RK4 stage states, which are unit only to O(dt^2), map to the same matrices).
_Q2M = _bilinear_table(lambda a, b: np.array([
    [-(a[2] * b[2] + a[3] * b[3]), a[1] * b[2] - a[0] * b[3], a[1] * b[3] + a[0] * b[2]],
    [a[1] * b[2] + a[0] * b[3], -(a[1] * b[1] + a[3] * b[3]), a[2] * b[3] - a[0] * b[1]],
    [a[1] * b[3] - a[0] * b[2], a[2] * b[3] + a[0] * b[1], -(a[1] * b[1] + a[2] * b[2])]]).ravel() * 2.0,
    4, 4)


def _outer(a: Array, b: Array) -> Array:
    """``a_i b_j`` flattened over ``(i, j)`` (leading axes broadcast)."""
    o = a[..., :, None] * b[..., None, :]
    return o.reshape(o.shape[:-2] + (-1,))


def _qmul(a: Array, b: Array) -> Array:
    """Hamilton product (complex-analytic)."""
    return _outer(a, b) @ _QMUL


def _qconj(q: Array) -> Array:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _q2m(q: Array) -> Array:
    """Rotation matrix of a unit quaternion (complex-analytic)."""
    R = _outer(q, q) @ _Q2M
    R[..., ::4] += 1.0
    return R.reshape(q.shape[:-1] + (3, 3))


def _qdot(q: Array, omega: Array) -> Array:
    """``q_dot = 1/2 (0, omega) q`` for the fixed-frame angular velocity ``omega``."""
    return _outer(omega, q) @ _QDOT


def _normalize(q: Array) -> Array:
    return q / np.sqrt(np.sum(q * q, axis=-1, keepdims=True))


# ------------------------------------------------------------------- controls
@dataclass(frozen=True)
class FourierControls:
    """Truncated Fourier controls (thesis eq. (6.15)).

    ``v_i(t) = lambda_i0 + sum_k (lambda_i,2k-1 sin(2 pi k t / T) + lambda_i,2k cos(2 pi k t / T))``,
    ``Lambda = (lambda_1,0 .. lambda_1,2h, ..., lambda_m,0 .. lambda_m,2h)``.
    """

    n_controls: int
    harmonics: int
    horizon: float

    def __post_init__(self) -> None:
        if self.n_controls < 1:
            raise ValueError(f"n_controls must be >= 1, got {self.n_controls}")
        if self.harmonics < 0:
            raise ValueError(f"harmonics must be >= 0, got {self.harmonics}")
        if not self.horizon > 0:
            raise ValueError(f"horizon must be positive, got {self.horizon}")

    @property
    def n_coefficients(self) -> int:
        return self.n_controls * (2 * self.harmonics + 1)

    def index(self, control: int, term: int) -> int:
        """Position of ``lambda_{control, term}`` (both 1-based control, 0-based term as in the thesis)."""
        return (control - 1) * (2 * self.harmonics + 1) + term

    def scalar_basis(self, t: ArrayLike) -> Array:
        """``(1, sin w t, cos w t, sin 2 w t, ...)``, shape (..., 2h + 1)."""
        t = np.asarray(t, dtype=float)
        terms = [np.ones_like(t)]
        for k in range(1, self.harmonics + 1):
            a = 2.0 * np.pi * k * t / self.horizon
            terms += [np.sin(a), np.cos(a)]
        return np.stack(terms, axis=-1)

    def controls(self, coefficients: ArrayLike, t: ArrayLike) -> Array:
        """``v(t)`` for coefficients (..., n_coefficients) and times t (nt,): (..., nt, m)."""
        lam = np.asarray(coefficients)
        lam = lam.reshape(lam.shape[:-1] + (self.n_controls, 2 * self.harmonics + 1))
        return np.einsum("...ij,tj->...ti", lam, self.scalar_basis(t))


# -------------------------------------------------------------------- systems
@dataclass(frozen=True)
class DriftlessSystem:
    """A driftless system by its twist fields; ``space`` is "SE3" or "SO3" (see module docstring)."""

    space: str
    n_controls: int
    twist_fields: Callable[..., Array]
    complex_safe: bool = True

    def __post_init__(self) -> None:
        if self.space not in ("SE3", "SO3"):
            raise ValueError(f"space must be 'SE3' or 'SO3', got {self.space!r}")

    @property
    def dimension(self) -> int:
        return 6 if self.space == "SE3" else 3

    def state_rate(self, y: Array, v: Array) -> Array:
        """Time derivative of the state ``(p, q)`` (SE3) or ``q`` (SO3) under control ``v`` (..., m)."""
        if self.space == "SE3":
            F = self.twist_fields(y[..., :3], y[..., 3:])
            tw = (F @ v[..., None])[..., 0]
            return np.concatenate([tw[..., :3], _qdot(y[..., 3:], tw[..., 3:])], -1)
        F = self.twist_fields(y)
        return _qdot(y, (F @ v[..., None])[..., 0])


def system_from_quaternion_fields(fields: Callable[[Array], Array], n_controls: int,
                                  complex_safe: bool = False) -> DriftlessSystem:
    """Adapt ``q_dot = G(q) u`` (G of shape (..., 4, m)) on unit quaternions to an SO(3) system.

    ``omega = 2 vec(q_dot q*)`` for each column. ``complex_safe`` says whether
    ``fields`` accepts complex quaternions (else the planner differentiates by
    central differences).
    """
    def twist(q: Array) -> Array:
        G = np.asarray(fields(q))
        cols = [2.0 * _qmul(G[..., :, c], _qconj(q))[..., 1:] for c in range(G.shape[-1])]
        return np.stack(cols, axis=-1)

    return DriftlessSystem("SO3", n_controls, twist, complex_safe)


def system_from_rotation_fields(fields: Callable[[Array, Array], Array], n_controls: int) -> DriftlessSystem:
    """Adapt twist fields written on ``(p, R)`` (e.g. the 3-nSPU) to the quaternion state."""
    return DriftlessSystem("SE3", n_controls, lambda p, q: fields(p, _q2m(q)))


def _initial_state(system: DriftlessSystem, pose: Any) -> Array:
    if system.space == "SE3":
        p, R = pose
        return np.concatenate([np.asarray(p, float), matrix_to_quat(np.asarray(R, float))])
    return matrix_to_quat(np.asarray(pose, float))


@dataclass(frozen=True)
class _Stages:
    """What the RK4 pass of :func:`_rk4` keeps for the discrete variational equation: the stage
    states ``y, y + dt/2 k1, y + dt/2 k2, y + dt k3`` (..., steps, 4, n), their controls
    (..., steps, 4, m) and the quaternion norms before each re-normalisation (..., steps, 1)."""

    y: Array
    v: Array
    norms: Array


def _guarded_rate(system: DriftlessSystem) -> Callable[[Array, Array], Array]:
    """:meth:`DriftlessSystem.state_rate`, except that a batch row whose fields hit an exactly singular
    matrix (a diverged path: ``numpy.linalg.LinAlgError``) gets a NaN rate instead of failing the
    whole batch; a single path raises as before."""
    def rate(y: Array, v: Array) -> Array:
        try:
            return system.state_rate(y, v)
        except np.linalg.LinAlgError:
            if y.ndim < 2:
                raise
            shape = np.broadcast_shapes(y.shape[:-1], v.shape[:-1])
            yf = np.broadcast_to(y, shape + y.shape[-1:]).reshape(-1, y.shape[-1])
            vf = np.broadcast_to(v, shape + v.shape[-1:]).reshape(-1, v.shape[-1])
            out = np.full(yf.shape, np.nan, dtype=np.result_type(yf, vf))
            for i in range(yf.shape[0]):
                try:
                    out[i] = system.state_rate(yf[i], vf[i])
                except np.linalg.LinAlgError:
                    pass
            return out.reshape(shape + y.shape[-1:])

    return rate


def _rk4(system: DriftlessSystem, controls: FourierControls, coefficients: ArrayLike, y0: ArrayLike, steps: int,
         keep_stages: bool = False) -> tuple[Array, Array, _Stages | None]:
    """Fixed-step RK4 under ``v(t) = P(t) Lambda`` (batched over coefficient rows), quaternion re-normalised."""
    lam = np.asarray(coefficients)
    T = controls.horizon
    dt = T / steps
    t = np.linspace(0.0, T, steps + 1)
    half = controls.controls(lam, t[:-1] + 0.5 * dt)
    full = controls.controls(lam, t)
    y = np.broadcast_to(np.asarray(y0), lam.shape[:-1] + (np.shape(y0)[-1],)).astype(lam.dtype)
    out = [y]
    r0 = 3 if system.space == "SE3" else 0
    stage_y: list[Array] = []
    norms: list[Array] = []
    rate = _guarded_rate(system)
    for k in range(steps):
        vk, vh, v1 = full[..., k, :], half[..., k, :], full[..., k + 1, :]
        k1 = rate(y, vk)
        y2 = y + 0.5 * dt * k1
        k2 = rate(y2, vh)
        y3 = y + 0.5 * dt * k2
        k3 = rate(y3, vh)
        y4 = y + dt * k3
        k4 = rate(y4, v1)
        if keep_stages:
            stage_y += [y, y2, y3, y4]
        y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        q = y[..., r0:r0 + 4]
        nq = np.sqrt(np.sum(q * q, axis=-1, keepdims=True))
        y = np.concatenate([y[..., :r0], q / nq], -1) if r0 else q / nq
        if keep_stages:
            norms.append(nq)
        out.append(y)
    states = np.stack(out, axis=-2)
    if not keep_stages:
        return t, states, None
    v_st = np.stack([full[..., :-1, :], half, half, full[..., 1:, :]], axis=-2)
    ys = np.stack(stage_y, axis=-2)
    ys = ys.reshape(ys.shape[:-2] + (steps, 4, ys.shape[-1]))
    return t, states, _Stages(ys, v_st, np.stack(norms, axis=-2))


def simulate(system: DriftlessSystem, controls: FourierControls, coefficients: ArrayLike, y0: ArrayLike,
             steps: int = 200) -> tuple[Array, Array]:
    """Integrate the system with RK4 under ``v(t) = P(t) Lambda`` (batched over coefficient rows).

    Returns the times (steps + 1,) and the states (..., steps + 1, 7 or 4);
    the quaternion is re-normalised after each step.
    """
    t, states, _ = _rk4(system, controls, coefficients, y0, steps)
    return t, states


def _rate_derivatives(system: DriftlessSystem, y: Array, v: Array, method: str) -> tuple[Array, Array]:
    """``A = df/dy`` (..., n, n) and ``B = df/dv`` (..., n, m) of ``f(y, v)`` = :meth:`DriftlessSystem.state_rate`.

    All points are one batch (one call of the fields). ``f`` is linear in ``v``, so ``B``'s columns are
    ``f(y, e_j)`` (a complex step along ``v`` gives them exactly); ``A`` is taken by the complex step
    (exact to rounding) or by central differences with the step ``1e-6 (1 + |y_j|)``.
    """
    n, m = y.shape[-1], v.shape[-1]
    if method == "complex":
        h = 1e-30
        Y = np.repeat(y[..., None, :].astype(complex), n + m, axis=-2)
        V = np.repeat(v[..., None, :].astype(complex), n + m, axis=-2)
        Y[..., :n, :] += 1j * h * np.eye(n)
        V[..., n:, :] += 1j * h * np.eye(m)
        D = np.imag(system.state_rate(Y, V)) / h
        return np.swapaxes(D[..., :n, :], -1, -2), np.swapaxes(D[..., n:, :], -1, -2)
    eps = 1e-6 * (1.0 + np.abs(y))
    Y = np.repeat(y[..., None, :], 2 * n + m, axis=-2)
    V = np.repeat(v[..., None, :], 2 * n + m, axis=-2)
    Y[..., :n, :] += eps[..., None, :] * np.eye(n)
    Y[..., n:2 * n, :] -= eps[..., None, :] * np.eye(n)
    V[..., 2 * n:, :] = np.eye(m)
    f = system.state_rate(Y, V)
    A = (f[..., :n, :] - f[..., n:2 * n, :]) / (2.0 * eps[..., :, None])
    return np.swapaxes(A, -1, -2), np.swapaxes(f[..., 2 * n:, :], -1, -2)


def _state_variation(system: DriftlessSystem, controls: FourierControls, t: Array, states: Array,
                     stages: _Stages, method: str) -> Array:
    """``dy_k / dLambda`` at every sample, (steps + 1, n, n_coefficients): the discrete form of (6.11)-(6.12).

    The variational equation (6.11) ``d(dy)/dt = A(t) dy + B(t) P(t)`` is discretised by the same RK4
    step (and the same re-normalisation) as the trajectory, with ``A``, ``B`` taken at the stored
    stage states (:func:`_rate_derivatives`, one batched call for all steps and stages). Each step is
    then ``dy_{k+1} = Phi_k dy_k + Gamma_k``: ``Phi_k`` is the one-step fundamental matrix of (6.12)
    and ``Gamma_k`` the step's ``int Phi B P dt``, both computed for all steps at once, so only the
    product with ``dy`` is sequential. The result is the exact derivative of the discretised end-point
    map (the derivative of the RK4 recursion), equal to a complex step through the whole integration.
    """
    steps = t.size - 1
    dt = t[1] - t[0]
    n = states.shape[-1]
    A, B = _rate_derivatives(system, stages.y, stages.v, method)  # (steps, 4, n, n), (steps, 4, n, m)
    ts = t[:-1, None] + dt * np.array([0.0, 0.5, 0.5, 1.0])
    basis = controls.scalar_basis(ts)  # (steps, 4, 2h + 1)
    BP = (B[..., :, :, None] * basis[..., None, None, :]).reshape(B.shape[:-1] + (-1,))
    eye = np.eye(n)
    E, G = A[:, 0], BP[:, 0]
    Es, Gs = E, G
    for s, c in ((1, 0.5), (2, 0.5), (3, 1.0)):
        E = A[:, s] @ (eye + c * dt * E)
        G = A[:, s] @ (c * dt * G) + BP[:, s]
        w = 1.0 if s == 3 else 2.0
        Es, Gs = Es + w * E, Gs + w * G
    Phi = eye + dt / 6.0 * Es
    Gam = dt / 6.0 * Gs
    # d(q / |q|) = (I - qn qn^T) dq / |q| with qn the re-normalised quaternion.
    r0 = 3 if system.space == "SE3" else 0
    qn = states[1:, r0:r0 + 4]
    N = np.broadcast_to(eye, (steps, n, n)).copy()
    N[:, r0:r0 + 4, r0:r0 + 4] = (np.eye(4) - qn[:, :, None] * qn[:, None, :]) / stages.norms[:, :, None]
    Phi = N @ Phi
    Gam = N @ Gam
    dY = np.zeros((steps + 1, n, Gam.shape[-1]))
    for k in range(steps):
        dY[k + 1] = Phi[k] @ dY[k] + Gam[k]
    return dY


# -------------------------------------------------------------------- planner
@dataclass(frozen=True)
class AvoidanceOptions:
    """Keep a singularity measure ``m`` (signed, e.g. the normalised det M) away from zero.

    Each step is ``delta = -gamma J^# e + (I - J^# J) z`` with ``z`` the
    steepest descent of the penalty ``sum_k max(0, floor - sigma m(t_k))^2``
    (``sigma`` the sign of ``m`` at the start), scaled by ``weight``: the
    error decays as in (6.17) while the null space of ``J`` pushes the path
    away from ``m = 0``. ``floor`` is in the units of ``m``.
    """

    floor: float = 1e-3
    weight: float = 1.0


@dataclass
class PlanResult:
    """Outcome of :func:`plan_endogenous`; never silent: ``converged`` and ``error`` say how it went."""

    converged: bool
    status: str
    iterations: int
    error: float
    coefficients: Array
    controls: FourierControls
    t: Array
    states: Array
    errors: list[float] = field(default_factory=list)
    measure: Array | None = None
    crossings: list[float] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)


def _end_error(system: DriftlessSystem, yT: Array, goal_p: Array | None, Rd: Array) -> Array:
    RT = quat_to_matrix(np.real(yT[..., -4:]))
    r = so3_log(RT @ Rd.T)
    if system.space == "SE3":
        return np.concatenate([np.real(yT[..., :3]) - goal_p, r], -1)
    return r


def _end_variation(system: DriftlessSystem, dyT: Array, qT: Array) -> Array:
    """``(w_T, s_T)`` of (6.10) from the variation of the state (..., 7 or 4)."""
    s = 2.0 * _qmul(dyT[..., -4:], _qconj(qT))[..., 1:]
    if system.space == "SE3":
        return np.concatenate([dyT[..., :3], s], -1)
    return s


def _sign_crossings(t: Array, m: Array) -> list[float]:
    """Times where ``m`` changes sign between samples (linear interpolation)."""
    idx = np.nonzero(np.sign(m[:-1]) * np.sign(m[1:]) < 0)[0]
    return [float(t[i] - m[i] * (t[i + 1] - t[i]) / (m[i + 1] - m[i])) for i in idx]


def plan_endogenous(system: DriftlessSystem, start: Any, goal: Any, harmonics: int = 2, horizon: float = 1.0,
                    gamma: float = 0.5, initial: ArrayLike | None = None, tol: float = 1e-3,
                    max_iter: int = 300, steps: int = 200, adaptive: bool = False,
                    measure: Callable[[Array], Array] | None = None,
                    avoid: AvoidanceOptions | None = None, derivative: str = "auto",
                    sample_steps: int | None = None) -> PlanResult:
    """Solve the motion planning problem by the Euler scheme (6.17) of the endogenous method.

    Parameters
    ----------
    system : DriftlessSystem
    start, goal : (p, R) pairs for SE3, rotation matrices for SO3.
    harmonics, horizon : h and T of (6.15).
    gamma : step of (6.17) (decay rate of (6.9)), in (0, 1].
    initial : initial coefficients (default zeros).
    tol : stop when ``E = sqrt(|p_T - p_d|^2 + |r_T|^2) < tol``.
    max_iter : iterations of (6.17) (rejected trial steps count).
    steps : RK4 steps on [0, T] while iterating.
    adaptive : False is the thesis scheme (fixed ``gamma``). True starts at
        ``gamma`` and accepts a step only if it lowers the error (the
        merit ``E + weight |violations| / floor``, with ``avoid``), doubling ``gamma`` up to 1 after a success
        and dividing it by 4 after a failure (a damped Newton method).
    measure : optional ``m(states)`` (..., N + 1, 7) -> (..., N + 1), a signed
        singularity measure evaluated along the path; complex-analytic if
        ``avoid`` is used with complex derivatives.
    avoid : optional :class:`AvoidanceOptions` (needs ``measure``).
    derivative : how ``df/dy`` of the fields is taken for ``J`` (and the measure's gradient):
        "complex", "central" or "auto" (complex if the system is complex-safe).
    sample_steps : resolution of the returned path (default ``steps``); if
        finer, the plan is re-checked (and polished by further iterations) at
        that resolution, so the reported error is that of the returned path.

    Returns
    -------
    PlanResult
        ``status`` is "converged", "max_iterations" or "diverged" (non-finite
        trajectory); ``crossings`` are the times where ``measure`` changes sign.
    """
    if not 0 < gamma <= 1:
        raise ValueError(f"gamma must be in (0, 1], got {gamma}")
    if avoid is not None and measure is None:
        raise ValueError("avoid needs a measure")
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps}")
    ctrl = FourierControls(system.n_controls, harmonics, horizon)
    nc = ctrl.n_coefficients
    lam = np.zeros(nc) if initial is None else np.array(initial, dtype=float)
    if lam.shape != (nc,):
        raise ValueError(f"initial must have {nc} coefficients (m (2h + 1)), got shape {lam.shape}")
    y0 = _initial_state(system, start)
    if system.space == "SE3":
        goal_p, Rd = np.asarray(goal[0], float), np.asarray(goal[1], float)
    else:
        goal_p, Rd = None, np.asarray(goal, float)
    method = derivative if derivative != "auto" else ("complex" if system.complex_safe else "central")
    if method not in ("complex", "central"):
        raise ValueError(f"derivative must be 'complex', 'central' or 'auto', got {derivative!r}")
    sigma: list[float] = []

    def trajectories(lams: Array, n: int) -> list[dict[str, Any] | None]:
        """Nominal RK4 paths of candidate coefficient rows (K, nc), one batch; None where non-finite."""
        with np.errstate(all="ignore"):  # a diverging trajectory is reported, not warned about
            try:
                t, Y, stages = _rk4(system, ctrl, lams, y0, n, keep_stages=True)
            except np.linalg.LinAlgError:  # a single path that hit an exactly singular matrix
                return [None]
            finite = np.all(np.isfinite(Y), axis=(-2, -1))
            m_all = None
            if avoid is not None and np.any(finite):
                m_all = np.full(Y.shape[:-1], np.nan)
                m_all[finite] = np.real(measure(Y[finite]))
        out: list[dict[str, Any] | None] = []
        for k in range(lams.shape[0]):
            nominal = Y[k]
            if not finite[k]:
                out.append(None)
                continue
            e = _end_error(system, nominal[-1], goal_p, Rd)
            ev = {"t": t, "nominal": nominal, "e": e, "err": float(np.linalg.norm(e)), "penalty": 0.0,
                  "stages": _Stages(stages.y[k], stages.v[k], stages.norms[k])}
            if m_all is not None:
                m = m_all[k]
                if not sigma:
                    sigma.append(1.0 if m[0] > 0 else -1.0)
                ev["viol"] = np.maximum(0.0, avoid.floor - sigma[0] * m)
                ev["penalty"] = float(np.sum(ev["viol"] ** 2))
            out.append(ev)
        return out

    def linearise(ev: dict[str, Any]) -> bool:
        """Add the Jacobian ``J`` of (6.16) (and the penalty gradient) to ``ev``; False if not finite."""
        with np.errstate(all="ignore"):
            dY = _state_variation(system, ctrl, ev["t"], ev["nominal"], ev["stages"], method)
            ev["J"] = _end_variation(system, dY[-1].T, ev["nominal"][-1, -4:]).T
            finite = bool(np.all(np.isfinite(dY)))
            if avoid is not None:
                dm = _measure_variation(measure, ev["nominal"], dY, method)  # (nc, N + 1)
                ev["grad"] = -2.0 * sigma[0] * dm @ ev["viol"]
                finite = finite and bool(np.all(np.isfinite(ev["grad"])))
        return finite

    def merit(ev: dict[str, Any]) -> float:
        # Error plus the root-sum-square of the floor violations in units of the floor.
        if avoid is None:
            return ev["err"]
        return ev["err"] + avoid.weight * np.sqrt(ev["penalty"]) / avoid.floor

    errors: list[float] = []
    status = "max_iterations"
    it = 0
    g = gamma
    resolutions = [steps] if sample_steps is None or sample_steps == steps else [steps, sample_steps]
    cur: dict[str, Any] | None = None
    for n in resolutions:
        cur = trajectories(lam[None], n)[0]
        if cur is None:
            status = "diverged"
            break
        errors.append(cur["err"])
        while True:
            if cur["err"] < tol:
                status = "converged"
                break
            if it >= max_iter:
                status = "max_iterations"
                break
            if "J" not in cur and not linearise(cur):
                status = "diverged"
                break
            J = cur["J"]
            Jp = np.linalg.pinv(J)
            newton = -Jp @ cur["e"]
            null = np.zeros(nc)
            if avoid is not None and cur["penalty"] > 0.0:
                z = -avoid.weight * cur["grad"] / max(avoid.floor, 1e-300)
                null = z - Jp @ (J @ z)
            # The damped scheme tries gamma, gamma/4, ... in turn; the trial paths are independent, so a
            # few of them are integrated as one batch (a rejected step then costs no extra integration).
            # Iteration counts, accepted steps and statuses are those of trying them one by one.
            gs = [g]
            if adaptive:
                while len(gs) < min(3, max_iter - it) and gs[-1] / 4.0 >= 1e-6:
                    gs.append(gs[-1] / 4.0)
            trials = trajectories(lam + np.array(gs)[:, None] * newton + null, n)
            accepted = None
            for gk, trial in zip(gs, trials):
                it += 1
                if adaptive and (trial is None or merit(trial) >= merit(cur)):
                    g = gk / 4.0
                    if g < 1e-6:
                        status = "stalled"
                        break
                    continue
                accepted = (gk, trial)
                break
            if status == "stalled":
                break
            if accepted is None:
                continue
            gk, trial = accepted
            delta = gk * newton + null
            if trial is None:
                status = "diverged"
                lam = lam + delta
                break
            if adaptive:
                g = min(1.0, 2.0 * gk)
            lam, cur = lam + delta, trial
            errors.append(cur["err"])
        if status != "converged":
            break
    if cur is None or status == "diverged":
        if cur is None:  # a batch of one: a path that hits an exactly singular matrix turns NaN, not raises
            with np.errstate(all="ignore"):
                ctrl_t, paths = simulate(system, ctrl, lam[None], y0, resolutions[-1])
            nominal = paths[0]
        else:
            ctrl_t, nominal = cur["t"], cur["nominal"]
        return PlanResult(False, "diverged", it, float("nan"), lam, ctrl, ctrl_t, nominal, errors)
    t, nominal = cur["t"], cur["nominal"]
    m_nom = None if measure is None else np.real(measure(nominal))
    crossings = [] if m_nom is None else _sign_crossings(t, m_nom)
    return PlanResult(status == "converged", status, it, cur["err"], lam, ctrl, t, nominal, errors, m_nom,
                      crossings)


def _measure_variation(measure: Callable[[Array], Array], states: Array, dY: Array, method: str) -> Array:
    """``dm(y_k) / dLambda`` (n_coefficients, N + 1) from the state variation ``dY`` (N + 1, n, nc).

    The gradient of ``m`` in the state is taken at all samples in one batch (complex step or central
    differences, as for the fields), then contracted with ``dY`` (chain rule).
    """
    n = states.shape[-1]
    if method == "complex":
        h = 1e-30
        grad = np.imag(measure(states[None] + 1j * h * np.eye(n)[:, None, :])) / h  # (n, N + 1)
    else:
        eps = 1e-6 * (1.0 + np.abs(states))  # (N + 1, n)
        step = eps[None] * np.eye(n)[:, None, :]
        both = np.real(measure(np.concatenate([states[None] + step, states[None] - step])))
        grad = (both[:n] - both[n:]) / (2.0 * eps.T)
    return np.einsum("jk,kjc->ck", grad, dY)


# --------------------------------------------------------------- the 3-nSPU
def _rpy(roll: float, pitch: float, yaw: float) -> Array:
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


def thesis_example() -> dict[str, Any]:
    """The planning example of thesis sec. 6.3: poses, h = 2, T = 1, initial coefficients, tolerance.

    ``R = RPY(roll, pitch, yaw) = Rz(yaw) Ry(pitch) Rx(roll)``; initial
    coefficients zero except ``lambda_11 = lambda_21 = lambda_32 = 0.5`` and
    ``lambda_30 = 1``.
    """
    ctrl = FourierControls(3, 2, 1.0)
    lam = np.zeros(ctrl.n_coefficients)
    for (i, j), val in {(1, 1): 0.5, (2, 1): 0.5, (3, 2): 0.5, (3, 0): 1.0}.items():
        lam[ctrl.index(i, j)] = val
    return {
        "start": (np.array([0.0, 0.0, 25.0]), _rpy(0.0, 0.0, -np.pi / 6)),
        "goal": (np.array([-0.4, -0.2, 35.0]), _rpy(0.0, 0.0, -np.pi / 2)),
        "harmonics": 2,
        "horizon": 1.0,
        "initial": lam,
        "tol": 1e-3,
    }


def _nspu_measure(robot: Any) -> Callable[[Array], Array]:
    def measure(states: Array) -> Array:
        return robot.singularity_measures(states[..., :3], _q2m(states[..., 3:7]))["normalised"]

    return measure


def nspu_plan(robot: Any, start: Any, goal: Any, harmonics: int = 2, horizon: float = 1.0, gamma: float = 0.5,
              initial: ArrayLike | None = None, tol: float = 1e-3, max_iter: int = 300, steps: int = 50,
              sample_steps: int = 200, adaptive: bool = False, avoid_singularities: bool = False,
              floor: float | None = None, weight: float = 1.0, replay: bool = True) -> PlanResult:
    """Plan the 3-nSPU with the feedback-transformed system (6.6)-(6.7), then replay it open loop on (6.3).

    ``avoid_singularities`` switches on :class:`AvoidanceOptions` on the
    normalised det M with ``floor`` (default: half the smaller of |m| at the
    start and at the goal). The replay (``extra["replay"]``) drives the
    physical system with the plan's leg rates (see :func:`replay_open_loop`).
    """
    system = system_from_rotation_fields(robot.feedback_vector_fields, 3)
    measure = _nspu_measure(robot)
    avoid = None
    if avoid_singularities:
        if floor is None:
            m0 = robot.singularity_measures(start[0], start[1])["normalised"]
            md = robot.singularity_measures(goal[0], goal[1])["normalised"]
            floor = 0.5 * float(min(abs(m0), abs(md)))
        avoid = AvoidanceOptions(floor=floor, weight=weight)
    res = plan_endogenous(system, start, goal, harmonics, horizon, gamma, initial, tol, max_iter, steps,
                          adaptive=adaptive, measure=measure, avoid=avoid, sample_steps=sample_steps)
    res.extra["avoid_floor"] = None if avoid is None else avoid.floor
    if res.status == "diverged":
        return res
    P, Q = res.states[..., :3], res.states[..., 3:7]
    R = _q2m(Q)
    v = res.controls.controls(res.coefficients, res.t)
    res.extra["leg_lengths"] = robot.actuator_coordinates(P, R)
    res.extra["leg_rates"] = np.einsum("...ij,...j->...i", robot.feedback_matrix(P, R), v)
    res.extra["det_S_min"] = float(np.min(np.abs(robot.singularity_measures(P, R)["det_S"])))
    if replay:
        res.extra["replay"] = replay_open_loop(robot, res, goal)
    return res


def replay_open_loop(robot: Any, plan: PlanResult, goal: Any, rtol: float = 1e-10, atol: float = 1e-10,
                     verify_tol: float = 1e-2) -> dict:
    """Drive the physical system (6.3) open loop with the plan's leg rates ``u(t)`` (DOP853).

    ``u(t) = G S^-1 (J - S G^-1 K) v(t)`` (6.6) evaluated on the planned path,
    itself re-integrated with DOP853 (dense output), so ``u`` is exact to the
    tolerance at every time the integrator asks for. Then
    ``(p_dot, omega) = M^-1 (u, 0)``. At a type-II singularity of the planned
    path ``M`` is singular and the physical system cannot follow the plan.

    Returns
    -------
    dict
        ``pose`` (position, quaternion at the last integrated time), ``error``
        (``E`` of sec. 6.3 w.r.t. the goal), ``deviation`` (max position /
        orientation departure from the planned path at the samples up to
        ``t_end``), ``status`` and ``message`` of the integrator, ``t_end``
        (< T when the integrator stalled), and ``verified`` (reached T with
        ``error < verify_tol``).
    """
    ctrl = plan.controls
    lam = plan.coefficients

    def v_of(t: float) -> Array:
        return ctrl.controls(lam, np.array([t]))[0]

    def plan_rhs(t: float, y: Array) -> Array:
        F = robot.feedback_vector_fields(y[:3], _q2m(y[3:] / np.linalg.norm(y[3:])))
        tw = F @ v_of(t)
        return np.concatenate([tw[:3], _qdot(y[3:], tw[3:])])

    y0 = plan.states[0]
    T = ctrl.horizon
    sol_plan = solve_ivp(plan_rhs, (0.0, T), y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)

    def u_of(t: float) -> Array:
        y = sol_plan.sol(t)
        return robot.feedback_matrix(y[:3], _q2m(y[3:] / np.linalg.norm(y[3:]))) @ v_of(t)

    def phys_rhs(t: float, y: Array) -> Array:
        tw = robot.control_vector_fields(y[:3], _q2m(y[3:] / np.linalg.norm(y[3:]))) @ u_of(t)
        return np.concatenate([tw[:3], _qdot(y[3:], tw[3:])])

    with np.errstate(all="ignore"):
        sol = solve_ivp(phys_rhs, (0.0, T), y0, method="DOP853", rtol=rtol, atol=atol, dense_output=True)
    yT = sol.y[:, -1]
    q = yT[3:] / np.linalg.norm(yT[3:])
    e = np.concatenate([yT[:3] - goal[0], so3_log(quat_to_matrix(q) @ np.asarray(goal[1]).T)])
    ts = plan.t[plan.t <= sol.t[-1]]
    ys = sol.sol(ts).T
    dp = np.linalg.norm(ys[:, :3] - plan.states[: len(ts), :3], axis=-1)
    qd = np.abs(np.sum(_normalize(ys[:, 3:]) * plan.states[: len(ts), 3:], axis=-1))
    dang = 2 * np.arccos(np.clip(qd, -1, 1))
    return {
        "pose": {"position": yT[:3].tolist(), "quaternion": (q if q[0] >= 0 else -q).tolist()},
        "error": float(np.linalg.norm(e)) if np.all(np.isfinite(e)) else float("inf"),
        "deviation": {"position": float(dp.max()), "angle": float(dang.max())},
        "status": int(sol.status),
        "message": str(sol.message),
        "t_end": float(sol.t[-1]),
        "verified": bool(sol.status == 0 and np.linalg.norm(e) < verify_tol),
    }


def plan_to_json(plan: PlanResult) -> dict[str, Any]:
    """JSON of a 3-nSPU plan (the CLI contract of issue #5, deliverable 7)."""
    qT = plan.states[-1, 3:7]
    qT = qT if qT[0] >= 0 else -qT
    out = {
        "status": plan.status,
        "iterations": int(plan.iterations),
        "error": float(plan.error),
        "reached": {"position": plan.states[-1, :3].tolist(), "quaternion": qT.tolist()},
        "replay": plan.extra.get("replay"),
        "singularity_crossings": list(plan.crossings),
        "min_singularity_measure": None if plan.measure is None else float(np.min(np.abs(plan.measure))),
        "coefficients": plan.coefficients.tolist(),
        "harmonics": plan.controls.harmonics,
        "horizon": plan.controls.horizon,
        "error_history": list(plan.errors),
        "samples": {
            "t": plan.t.tolist(),
            "position": plan.states[:, :3].tolist(),
            "quaternion": plan.states[:, 3:7].tolist(),
            "leg_lengths": np.asarray(plan.extra.get("leg_lengths")).tolist(),
            "leg_rates": np.asarray(plan.extra.get("leg_rates")).tolist(),
        },
    }
    if plan.measure is not None:
        out["samples"]["singularity_measure"] = plan.measure.tolist()
    return out
