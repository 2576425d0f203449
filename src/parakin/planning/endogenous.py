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
of the end point ``(w_T, s_T)`` (6.10) with respect to ``Lambda``; here it is
obtained by integrating the system once per coefficient with a complex
perturbation of that coefficient (the complex-step method), which integrates
the variational equation (6.11) with the same RK4 scheme as the nominal
trajectory, so ``J`` is the exact Jacobian of the discretised end-point map.
The same complex trajectories give the derivatives of a singularity measure
along the path, which the singularity-avoiding variant uses.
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
def _qmul(a: Array, b: Array) -> Array:
    """Hamilton product (complex-analytic)."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def _qconj(q: Array) -> Array:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _q2m(q: Array) -> Array:
    """Rotation matrix of a unit quaternion (complex-analytic)."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def _qdot(q: Array, omega: Array) -> Array:
    """``q_dot = 1/2 (0, omega) q`` for the fixed-frame angular velocity ``omega``."""
    return 0.5 * _qmul(np.concatenate([np.zeros_like(omega[..., :1]), omega], -1), q)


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
            tw = np.einsum("...ij,...j->...i", F, v)
            return np.concatenate([tw[..., :3], _qdot(y[..., 3:], tw[..., 3:])], -1)
        F = self.twist_fields(y)
        return _qdot(y, np.einsum("...ij,...j->...i", F, v))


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


def simulate(system: DriftlessSystem, controls: FourierControls, coefficients: ArrayLike, y0: ArrayLike,
             steps: int = 200) -> tuple[Array, Array]:
    """Integrate the system with RK4 under ``v(t) = P(t) Lambda`` (batched over coefficient rows).

    Returns the times (steps + 1,) and the states (..., steps + 1, 7 or 4);
    the quaternion is re-normalised after each step.
    """
    lam = np.asarray(coefficients)
    T = controls.horizon
    dt = T / steps
    t = np.linspace(0.0, T, steps + 1)
    half = controls.controls(lam, t[:-1] + 0.5 * dt)
    full = controls.controls(lam, t)
    y = np.broadcast_to(np.asarray(y0), lam.shape[:-1] + (np.shape(y0)[-1],)).astype(lam.dtype)
    out = [y]
    rot = slice(3, 7) if system.space == "SE3" else slice(0, 4)
    for k in range(steps):
        k1 = system.state_rate(y, full[..., k, :])
        k2 = system.state_rate(y + 0.5 * dt * k1, half[..., k, :])
        k3 = system.state_rate(y + 0.5 * dt * k2, half[..., k, :])
        k4 = system.state_rate(y + dt * k3, full[..., k + 1, :])
        y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        y = np.concatenate([y[..., : rot.start], _normalize(y[..., rot])], -1)
        out.append(y)
    return t, np.stack(out, axis=-2)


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


def _perturbed(lam: Array, h: float, method: str) -> Array:
    eye = np.eye(lam.size)
    if method == "complex":
        return lam + 1j * h * eye
    return np.concatenate([lam[None], lam + h * eye, lam - h * eye])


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
    derivative : "complex", "central" or "auto" (complex if the system is complex-safe).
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
    h = 1e-30 if method == "complex" else 1e-6
    sigma: list[float] = []

    def evaluate(lam: Array, n: int) -> dict[str, Any] | None:
        with np.errstate(all="ignore"):  # a diverging trajectory is reported, not warned about
            t, Y = simulate(system, ctrl, _perturbed(lam, h, method), y0, n)
        if method == "complex":
            nominal, dY = np.real(Y[0]), np.imag(Y) / h
        else:
            nominal, dY = Y[0], (Y[1:nc + 1] - Y[nc + 1:]) / (2 * h)
        if not (np.all(np.isfinite(nominal)) and np.all(np.isfinite(dY))):
            return None
        e = _end_error(system, nominal[-1], goal_p, Rd)
        out = {"t": t, "nominal": nominal, "e": e, "err": float(np.linalg.norm(e)),
               "J": _end_variation(system, dY[:, -1], nominal[-1, -4:]).T, "penalty": 0.0}
        if avoid is not None:
            if method == "complex":
                m_all = measure(Y)
                m, dm = np.real(m_all[0]), np.imag(m_all) / h
            else:
                m_all = np.real(measure(Y))
                m, dm = m_all[0], (m_all[1:nc + 1] - m_all[nc + 1:]) / (2 * h)
            if not sigma:
                sigma.append(1.0 if m[0] > 0 else -1.0)
            viol = np.maximum(0.0, avoid.floor - sigma[0] * m)
            out["penalty"] = float(np.sum(viol**2))
            out["grad"] = -2.0 * sigma[0] * dm @ viol
        return out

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
    cur = evaluate(lam, resolutions[0])
    for level, n in enumerate(resolutions):
        if level > 0:
            cur = evaluate(lam, n)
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
            it += 1
            J = cur["J"]
            Jp = np.linalg.pinv(J)
            delta = -g * Jp @ cur["e"]
            if avoid is not None and cur["penalty"] > 0.0:
                z = -avoid.weight * cur["grad"] / max(avoid.floor, 1e-300)
                delta = delta + z - Jp @ (J @ z)
            trial = evaluate(lam + delta, n)
            if adaptive:
                if trial is None or merit(trial) >= merit(cur):
                    g = g / 4.0
                    if g < 1e-6:
                        status = "stalled"
                        break
                    continue
                g = min(1.0, 2.0 * g)
            if trial is None:
                status = "diverged"
                lam = lam + delta
                break
            lam, cur = lam + delta, trial
            errors.append(cur["err"])
        if status != "converged":
            break
    if cur is None or status == "diverged":
        ctrl_t, nominal = simulate(system, ctrl, lam, y0, resolutions[-1]) if cur is None else (cur["t"], cur["nominal"])
        return PlanResult(False, "diverged", it, float("nan"), lam, ctrl, ctrl_t, nominal, errors)
    t, nominal = cur["t"], cur["nominal"]
    m_nom = None if measure is None else np.real(measure(nominal))
    crossings = [] if m_nom is None else _sign_crossings(t, m_nom)
    return PlanResult(status == "converged", status, it, cur["err"], lam, ctrl, t, nominal, errors, m_nom,
                      crossings)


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
