"""Plans of the nS-2UPS orienting robot (thesis ch. 8): sampled maneuvers, verified independently.

The closed forms of :mod:`parakin.planning.orienting_closed_forms` give the
parameters of a maneuver; here they become a sequence of :class:`Move` objects,
sampled in time into a :class:`Plan` (orientation, angular velocity, leg lengths
and leg rates) and *verified* without the closed form: the planned leg rates
drive ``q_dot = (1/2)(0, omega) q`` with ``omega = J(q)^{-1} (l_dot, 0)``
(eq. (7.3)), integrated from ``q_I``, and the end is compared with ``q_F``.
Strokes, joint cones and the distance to singularities are checked along the
samples; every problem is named in :attr:`Plan.issues`.

At a singularity the leg rates no longer determine the motion (``J`` is not
invertible), so the verification stops there (:func:`build_plan`,
``stop_inverse_condition``) and the plan is reported ``not-reached``: the sec.
8.6 example of the thesis is such a case (all three of its maneuvers cross
``det J = 0``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from parakin import __version__
from parakin.geometry import quat_distance, quat_from_axis_angle, quat_multiply, quat_rotate, slerp
from parakin.planning.orienting_closed_forms import (
    METHODS,
    aligning_rotation,
    one_move_candidates,
    one_move_parameters,
    relative_rotation,
    three_move_bilinear_parameters,
    three_move_parameters,
    two_move_parameters,
    unit_quaternions,
)
from parakin.robots import ns2ups_bilinear as bl
from parakin.robots.ns2ups import NS2UPSRobot

FloatArray = NDArray[np.float64]
MovesAndParameters = tuple[list["Move"], dict[str, Any], bool]

__all__ = [
    "Move",
    "Plan",
    "build_plan",
    "moves_three_move_bilinear",
    "moves_three_move",
    "moves_two_move",
    "moves_one_move",
    "plan_maneuver",
    "plan_with_intermediate_poses",
    "plan_within_strokes",
    "plan_to_json",
]

_Z = np.array([0.0, 0.0, 1.0])
_q = unit_quaternions

@dataclass(frozen=True)
class Move:
    """One move of a maneuver, of duration ``duration`` (s), starting from the orientation ``q0``.

    ``kind`` is ``"constant"`` (rotation by ``angle`` about the fixed ``axis``),
    ``"bilinear"`` (``p = exp(w tau X) p0`` with ``X = generator`` in A, B,
    eq. (8.5); physically a constant rotation by ``-2 w`` about ``U_A`` or ``z``)
    or ``"continuous"`` (``q(w tau, r) q(delta tau, p) q0``, eq. (8.31), with
    ``tau = t / duration``).
    """

    kind: str
    duration: float
    q0: FloatArray
    axis: FloatArray = field(default_factory=lambda: np.zeros(3))
    angle: float = 0.0
    generator: str = "A"
    r_hat: FloatArray = field(default_factory=lambda: _Z.copy())
    delta: float = 0.0
    p: FloatArray = field(default_factory=lambda: np.zeros(3))

    def orientation(self, t: ArrayLike) -> FloatArray:
        """Platform orientation at times ``t`` in [0, duration] since the move began, shape (..., 4)."""
        tau = np.asarray(t, dtype=float) / self.duration
        if self.kind == "constant":
            return quat_multiply(quat_from_axis_angle(self.axis, self.angle * tau), self.q0)
        if self.kind == "bilinear":
            E = bl.bilinear_exp(self.angle * tau, self.generator)
            return bl.platform_orientation(np.einsum("...ij,j->...i", E, bl.bilinear_state(self.q0)))
        qz = quat_from_axis_angle(self.r_hat, self.angle * tau)
        qp = quat_from_axis_angle(self.p, self.delta * tau) if self.delta != 0 else quat_from_axis_angle(_Z, 0 * tau)
        return quat_multiply(qz, quat_multiply(qp, self.q0))

    def angular_velocity(self, t: ArrayLike) -> FloatArray:
        """Spatial angular velocity at times ``t`` since the move began, shape (..., 3)."""
        tau = np.asarray(t, dtype=float) / self.duration
        ones = np.ones(tau.shape + (1,))
        if self.kind == "constant":
            return ones * (self.angle / self.duration) * self.axis
        if self.kind == "bilinear":
            axis = bl.U_A if self.generator == "A" else _Z
            return ones * (-2.0 * self.angle / self.duration) * axis
        # d/dt [q(w tau, r) q(delta tau, p)]: w r + Rot(w tau, r)(delta p), per unit time.
        rot = quat_from_axis_angle(self.r_hat, self.angle * tau)
        return (self.angle * self.r_hat + quat_rotate(rot, self.delta * self.p)) / self.duration

    def end(self) -> FloatArray:
        return self.orientation(self.duration)


@dataclass(frozen=True)
class Plan:
    """A verified maneuver: samples, parameters and verification results.

    ``t`` (N,), ``quaternion`` (N, 4), ``angular_velocity`` (N, 3),
    ``leg_lengths`` (N, 2) and ``leg_rates`` (N, 2) sample the closed form.
    ``reached`` is the final orientation of the independent integration of
    ``q_dot = (1/2)(0, J(q)^{-1} (l_dot(t), 0)) q`` (eq. (7.3)) driven by the
    planned leg rates; ``orientation_error`` its geodesic distance (rad) to
    ``target`` and ``closed_form_error`` that of the closed form's end.
    ``status`` is ``"ok"`` or the first of ``issues`` (``no-solution``,
    ``not-reached``, ``near-singularity``, ``stroke-violation``, ``cone-violation``).
    ``integrated_until`` is the time the verification reached (the plan's
    duration unless it stopped at a singularity or failed).
    """

    method: str
    robot: str
    t: FloatArray
    quaternion: FloatArray
    angular_velocity: FloatArray
    leg_lengths: FloatArray
    leg_rates: FloatArray
    start: FloatArray
    target: FloatArray
    reached: FloatArray
    orientation_error: float
    closed_form_error: float
    max_constraint_rate: float
    min_inverse_condition: float
    max_cone_angle: float
    parameters: dict[str, Any]
    status: str
    issues: tuple[str, ...]
    moves: tuple[Move, ...]
    integrated_until: float = float("nan")

    @property
    def switch_times(self) -> FloatArray:
        return np.cumsum([0.0] + [m.duration for m in self.moves])


def _moves_at(moves: Sequence[Move], t: FloatArray) -> tuple[FloatArray, FloatArray]:
    ends = np.cumsum([m.duration for m in moves])
    which = np.minimum(np.searchsorted(ends, t, side="right"), len(moves) - 1)
    q = np.empty(t.shape + (4,))
    w = np.empty(t.shape + (3,))
    starts = ends - np.array([m.duration for m in moves])
    for i, m in enumerate(moves):
        sel = which == i
        q[sel] = m.orientation(t[sel] - starts[i])
        w[sel] = m.angular_velocity(t[sel] - starts[i])
    return q, w


def _integrate(robot: NS2UPSRobot, moves: Sequence[Move], rtol: float, atol: float,
               stop_inverse_condition: float) -> tuple[FloatArray, bool, float]:
    """Integrate the non-holonomic kinematics with the planned leg rates, move by move.

    Returns the final orientation, whether the integration ran to the end, and
    the time it reached. It stops (terminal event) where the inverse condition
    number of ``J`` at the integrated state falls to ``stop_inverse_condition``:
    there ``J^{-1}`` amplifies every error without bound, the leg rates no longer
    determine the motion, and an adaptive integrator would crawl.
    """
    q = moves[0].q0.copy()
    elapsed = 0.0

    def conditioning(t: float, y: FloatArray) -> float:
        return float(robot.singularity_measures(y / np.linalg.norm(y)).inverse_condition) - stop_inverse_condition

    conditioning.terminal = True  # type: ignore[attr-defined]
    conditioning.direction = -1  # type: ignore[attr-defined]
    for m in moves:
        if conditioning(0.0, q) <= 0.0:
            return q, False, elapsed

        def rhs(t: float, y: FloatArray, m: Move = m) -> FloatArray:
            rates = robot.leg_rates(m.orientation(t), m.angular_velocity(t), atol=1e-6)
            w = robot.angular_velocity(y / np.linalg.norm(y), rates)
            return 0.5 * quat_multiply(np.concatenate([[0.0], w]), y)

        sol = solve_ivp(rhs, (0.0, m.duration), q, method="DOP853", rtol=rtol, atol=atol, events=conditioning)
        end = sol.y[:, -1]
        if not np.all(np.isfinite(end)):
            return q, False, elapsed
        q = end / np.linalg.norm(end)
        elapsed += float(sol.t[-1])
        if sol.status != 0:
            return q, False, elapsed
    return q, True, elapsed


def build_plan(robot: NS2UPSRobot, method: str, q_start: FloatArray, q_target: FloatArray,
               moves: Sequence[Move], parameters: dict[str, Any], n_samples: int = 301,
               singularity_threshold: float = 0.01, reach_tol: float = 1e-8, verify: bool = True,
               solved: bool = True, rtol: float = 1e-12, atol: float = 1e-13,
               stop_inverse_condition: float = 1e-4) -> Plan:
    """Sample, check and verify a sequence of moves (used by every ``plan_*`` function).

    ``near-singularity`` is reported where the inverse condition number of
    ``J`` (homogenised, see :meth:`NS2UPSRobot.singularity_measures`) drops
    below ``singularity_threshold`` along the samples. The verification
    integrates the leg rates through ``J^{-1}`` (eq. (7.3)) to the DOP853
    tolerances ``rtol``, ``atol`` and stops where the integrated state's inverse
    condition number reaches ``stop_inverse_condition`` (then ``not-reached``);
    ``verify=False`` skips it (``reached`` is then the closed form's end).
    """
    if not 0.0 <= stop_inverse_condition < 1.0:
        raise ValueError(f"stop_inverse_condition must be in [0, 1), got {stop_inverse_condition!r}")
    if n_samples < 2:
        raise ValueError(f"n_samples must be >= 2, got {n_samples}")
    total = float(sum(m.duration for m in moves))
    t = np.linspace(0.0, total, n_samples)
    q, w = _moves_at(moves, t)
    legs = robot.leg_lengths(q)
    rates = np.einsum("...ij,...j->...i", robot.jacobian(q)[..., :2, :], w)
    measures = robot.singularity_measures(q)
    cones = robot.joint_cone_angles(q)
    end = moves[-1].end()
    closed_err = float(quat_distance(end, q_target))
    if verify:
        reached, ok, until = _integrate(robot, moves, rtol, atol, stop_inverse_condition)
    else:
        reached, ok, until = end, True, total
    err = float(quat_distance(reached, q_target))
    issues = []
    if not solved:
        issues.append("no-solution")
    if not ok or err > reach_tol or closed_err > reach_tol:
        issues.append("not-reached")
    if np.min(measures.inverse_condition) < singularity_threshold:
        issues.append("near-singularity")
    if np.any(legs < robot.strokes[:, 0]) or np.any(legs > robot.strokes[:, 1]):
        issues.append("stroke-violation")
    if np.any(cones > robot.cone_half_angle):
        issues.append("cone-violation")
    return Plan(method=method, robot=robot.name, t=t, quaternion=q, angular_velocity=w, leg_lengths=legs,
                leg_rates=rates, start=q_start, target=q_target, reached=reached, orientation_error=err,
                closed_form_error=closed_err, max_constraint_rate=float(np.max(np.abs(w @ robot.r_hat))),
                min_inverse_condition=float(np.min(measures.inverse_condition)),
                max_cone_angle=float(np.max(cones)), parameters=parameters,
                status=issues[0] if issues else "ok", issues=tuple(issues), moves=tuple(moves),
                integrated_until=until)


def _frame(r_hat: FloatArray) -> FloatArray:
    Q = aligning_rotation(r_hat)
    return quat_rotate(Q, np.eye(3))  # rows: e1, e2, r_hat


def moves_three_move_bilinear(q_start: FloatArray, q_target: FloatArray, duration: float = 1.0) -> MovesAndParameters:
    """Moves of the bilinear three-move maneuver (sec. 8.2, eq. (8.5)) and its ``gamma``, ``omega``."""
    gamma, omega = three_move_bilinear_parameters(q_start, q_target)
    moves, q = [], q_start
    for gen, w in zip("ABA", omega):
        m = Move("bilinear", duration, q, angle=float(w), generator=gen)
        moves.append(m)
        q = m.end()
    return moves, {"gamma": gamma.tolist(), "omega": omega.tolist()}, True


def moves_three_move(q_start: FloatArray, q_target: FloatArray, r_hat: FloatArray,
                     duration: float = 1.0) -> MovesAndParameters:
    """Moves of the XYX three-move maneuver (sec. 8.3, eqs. (8.6)-(8.10)) and its ``theta``."""
    theta = three_move_parameters(q_start, q_target, r_hat)
    F = _frame(r_hat)
    moves, q = [], q_start
    for ax, th in zip((F[0], F[1], F[0]), theta):
        m = Move("constant", duration, q, axis=ax, angle=float(th))
        moves.append(m)
        q = m.end()
    return moves, {"theta": theta.tolist()}, True


def moves_two_move(q_start: FloatArray, q_target: FloatArray, r_hat: FloatArray,
                   duration: float = 1.0) -> MovesAndParameters:
    """Moves of the two-move maneuver (sec. 8.4, eqs. (8.11)-(8.15)) and its ``alpha``, ``theta``."""
    alpha, theta = two_move_parameters(q_start, q_target, r_hat)
    F = _frame(r_hat)
    moves, q = [], q_start
    for al, th in zip(alpha, theta):
        m = Move("constant", duration, q, axis=np.sin(al) * F[0] + np.cos(al) * F[1], angle=float(th))
        moves.append(m)
        q = m.end()
    return moves, {"alpha": alpha.tolist(), "theta": theta.tolist()}, True


def moves_one_move(q_start: FloatArray, q_target: FloatArray, r_hat: FloatArray, duration: float = 1.0,
                   candidate: dict[str, float] | None = None) -> MovesAndParameters:
    """The continuous one-move maneuver (sec. 8.5, eq. (8.31)) and its ``omega, delta, A, omega0``.

    ``candidate`` is one root of (8.28) (a dict of floats as in
    :func:`one_move_candidates`); by default the one of smallest total rotation.
    The last element of the result is False when (8.28) has no root.
    """
    if candidate is None:
        sol = one_move_parameters(q_start, q_target, r_hat)
        candidate = {k: float(v) for k, v in sol.items()}
    F = _frame(r_hat)
    c = candidate
    if not np.isfinite(c["A"]):
        return [Move("constant", duration, q_start, axis=F[0], angle=0.0)], {}, False
    p = (c["A"] * np.cos(c["omega0"]) * F[0] + c["A"] * np.sin(c["omega0"]) * F[1] - c["omega"] * F[2])
    n = np.linalg.norm(p)
    m = Move("continuous", duration, q_start, r_hat=F[2], angle=c["omega"], delta=c["delta"] if n > 0 else 0.0,
             p=p / n if n > 0 else F[0])
    params = {key: c[key] for key in ("omega", "delta", "A", "omega0")}
    params["constraint_residual"] = c["constraint_residual"]
    return [m], params, True


def _moves_for(robot: NS2UPSRobot, method: str, q_start: FloatArray, q_target: FloatArray,
               duration: float) -> MovesAndParameters:
    if method == "three-move-bilinear":
        if not bl.is_bilinear_arrangement(robot):
            raise ValueError(f"method 'three-move-bilinear' needs the arrangement of thesis sec. 7.3; robot "
                             f"{robot.name!r} does not have it (use 'three-move')")
        return moves_three_move_bilinear(q_start, q_target, duration)
    if method == "three-move":
        return moves_three_move(q_start, q_target, robot.r_hat, duration)
    if method == "two-move":
        return moves_two_move(q_start, q_target, robot.r_hat, duration)
    if method == "one-move":
        return moves_one_move(q_start, q_target, robot.r_hat, duration)
    raise ValueError(f"method must be one of {METHODS}, got {method!r}")


def plan_maneuver(robot: NS2UPSRobot, q_start: ArrayLike, q_target: ArrayLike, method: str = "two-move",
                  move_duration: float = 1.0, criterion: str = "min-rotation", **kwargs: Any) -> Plan:
    """Plan and verify one maneuver ``q_start -> q_target`` with ``method`` in :data:`METHODS`.

    Each move lasts ``move_duration`` seconds (the one-move maneuver one
    ``move_duration`` in all). For ``one-move`` the root of (8.28) is chosen by
    ``criterion``: ``"min-rotation"`` (smallest total rotation ``A``) or
    ``"min-stroke"`` (smallest largest leg-length excursion ``max_t l_i - min_t l_i``).
    Further keyword arguments go to :func:`build_plan`.
    """
    if not np.isfinite(move_duration) or move_duration <= 0:
        raise ValueError(f"move_duration must be positive, got {move_duration!r}")
    qs, qt = _q(q_start, "q_start"), _q(q_target, "q_target")
    if qs.shape != (4,) or qt.shape != (4,):
        raise ValueError("q_start and q_target must be single quaternions of shape (4,)")
    if method == "one-move" and criterion != "min-rotation":
        if criterion != "min-stroke":
            raise ValueError(f"criterion must be 'min-rotation' or 'min-stroke', got {criterion!r}")
        cand = one_move_candidates(relative_rotation(qs, qt, robot.r_hat))
        best, best_cost = None, np.inf
        for i in np.nonzero(np.isfinite(cand["A"]))[0]:
            c = {k: float(v[i]) for k, v in cand.items()}
            moves, _, _ = moves_one_move(qs, qt, robot.r_hat, move_duration, c)
            legs = robot.leg_lengths(moves[0].orientation(np.linspace(0, move_duration, 201)))
            cost = float(np.max(legs.max(axis=0) - legs.min(axis=0)))
            if cost < best_cost:
                best, best_cost = c, cost
        moves, params, solved = moves_one_move(qs, qt, robot.r_hat, move_duration,
                                               best if best is not None else {"A": np.nan})
    else:
        moves, params, solved = _moves_for(robot, method, qs, qt, move_duration)
    params = dict(params, criterion=criterion) if method == "one-move" else params
    return build_plan(robot, method, qs, qt, moves, params, solved=solved, **kwargs)


def plan_with_intermediate_poses(robot: NS2UPSRobot, q_start: ArrayLike, q_target: ArrayLike, n_via: int,
                                 method: str = "two-move", via: ArrayLike | None = None,
                                 move_duration: float = 1.0, **kwargs: Any) -> Plan:
    """Chain maneuvers through intermediate poses (thesis sec. 8.6.4, Fig. 8.7).

    The via poses are ``via`` (shape (n_via, 4)) or, by default, the slerp of
    ``q_start -> q_target`` at ``k / (n_via + 1)``. Splitting a maneuver this
    way reduces the leg excursions when the direct one exceeds the strokes.
    ``parameters`` holds the per-leg parameters as lists and the via poses.
    """
    if int(n_via) != n_via or n_via < 0:
        raise ValueError(f"n_via must be a non-negative integer, got {n_via!r}")
    qs, qt = _q(q_start, "q_start"), _q(q_target, "q_target")
    if via is None:
        frac = np.arange(1, n_via + 1) / (n_via + 1)
        via_q = slerp(qs, qt, frac) if n_via else np.zeros((0, 4))
    else:
        via_q = _q(via, "via").reshape(-1, 4)
        if len(via_q) != n_via:
            raise ValueError(f"via has {len(via_q)} poses, n_via is {n_via}")
    points = [qs, *via_q, qt]
    moves: list[Move] = []
    legs: list[dict[str, Any]] = []
    solved = True
    for a, b in zip(points[:-1], points[1:]):
        start = moves[-1].end() if moves else a
        m, p, ok = _moves_for(robot, method, start, b, move_duration)
        moves.extend(m)
        legs.append(p)
        solved &= ok
    if n_via == 0:
        params = legs[0]
    else:
        params = {key: [p.get(key) for p in legs] for key in legs[0]}
        params["via"] = via_q.tolist()
    return build_plan(robot, method, qs, qt, moves, params, solved=solved, **kwargs)


def plan_within_strokes(robot: NS2UPSRobot, q_start: ArrayLike, q_target: ArrayLike, method: str = "two-move",
                        max_via: int = 8, **kwargs: Any) -> Plan:
    """The plan with the fewest slerp via poses (0..max_via) whose legs stay within their strokes.

    If none does, the plan of smallest stroke overshoot is returned (its
    status says ``stroke-violation``).
    """
    best, best_over = None, np.inf
    for n in range(max_via + 1):
        plan = plan_with_intermediate_poses(robot, q_start, q_target, n, method, **kwargs)
        over = float(np.max(np.maximum(robot.strokes[:, 0] - plan.leg_lengths, 0.0)
                            + np.maximum(plan.leg_lengths - robot.strokes[:, 1], 0.0)))
        if over == 0.0:
            return plan
        if over < best_over:
            best, best_over = plan, over
    return best


def plan_to_json(plan: Plan, robot: NS2UPSRobot, max_samples: int | None = None) -> dict[str, Any]:
    """JSON-ready description of a plan (the keys of ``parakin plan ... --json``, issue #4).

    ``leg_lengths`` holds ``min`` and ``max`` per leg (lists of 2), ``samples``
    the closed-form samples (all of them unless ``max_samples``, never fewer than 100).
    """
    n = len(plan.t)
    step = 1 if max_samples is None else max(1, n // max(max_samples, 100))
    sel = slice(None, None, step)
    return {
        "tool": f"parakin {__version__}",
        "robot": robot.name,
        "method": plan.method,
        "status": plan.status,
        "issues": list(plan.issues),
        "start": {"quaternion": plan.start.tolist()},
        "target": {"quaternion": plan.target.tolist()},
        "reached": {"quaternion": plan.reached.tolist()},
        "orientation_error": plan.orientation_error,
        "closed_form_error": plan.closed_form_error,
        "max_constraint_rate": plan.max_constraint_rate,
        "min_inverse_condition": plan.min_inverse_condition,
        "max_joint_cone_angle": plan.max_cone_angle,
        "duration": float(plan.t[-1]),
        "integrated_until": plan.integrated_until,
        "parameters": plan.parameters,
        "leg_lengths": {"min": plan.leg_lengths.min(axis=0).tolist(), "max": plan.leg_lengths.max(axis=0).tolist(),
                        "strokes": robot.strokes.tolist()},
        "samples": {"t": plan.t[sel].tolist(), "quaternion": plan.quaternion[sel].tolist(),
                    "leg_lengths": plan.leg_lengths[sel].tolist(), "leg_rates": plan.leg_rates[sel].tolist()},
    }
