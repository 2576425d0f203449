"""``parakin plan`` for the 3-nSPU: the endogenous configuration space planner behind the CLI (issue #5, item 7).

Importing this module registers :func:`plan_3nspu` for the ``3-nspu``
architecture with :func:`parakin.planning.registry.register_planner` (method
``endogenous``). A plan succeeds (exit 0) only if the planner converges *and*
the open-loop replay of the physical system (6.3) with the plan's leg rates
reaches the goal: a plan that crosses a type-II singularity converges in the
planner's feedback-transformed model (6.7) but cannot be executed.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.fileio import atomic_path
from parakin.geometry.pose import TaskSpace
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.planning.endogenous import FourierControls, PlanResult, nspu_plan, plan_to_json
from parakin.planning.registry import PlanOutcome, PlanRequest, register_planner

__all__ = ["initial_coefficients", "plan_3nspu", "PLOT_SUFFIXES"]

PLOT_SUFFIXES = (".png", ".pdf", ".svg")
_OPTIONS = ("harmonics", "horizon", "gamma", "avoid_singularities")
_MAX_HARMONICS = 20
_TOL = 1e-3  # thesis sec. 6.3: stop at E < 1e-3


def initial_coefficients(harmonics: int, horizon: float) -> NDArray[np.float64]:
    """The thesis's initial guess (sec. 6.3) for any ``h`` and ``T``: zeros except
    ``lambda_11 = lambda_21 = lambda_32 = 0.5`` and ``lambda_30 = 1 / T``.

    Ordering of (6.15): ``Lambda = (lambda_1,0 .. lambda_1,2h, ..., lambda_3,0 .. lambda_3,2h)``,
    ``lambda_i,2k-1`` multiplying ``sin(2 pi k t / T)`` and ``lambda_i,2k`` ``cos(2 pi k t / T)``.

    Why ``1 / T``: the planner drives the feedback system (6.7), in which the
    platform's angular velocity is ``omega = -v``. The constant term of the
    third control therefore turns the platform about ``z`` by
    ``-lambda_30 T`` over the horizon, while the oscillating terms have zero
    mean and only excite the brackets. The thesis's ``lambda_30 = 1`` at
    ``T = 1`` is a net turn of -1 rad, close to the yaw change -pi/3 of its
    example (from -pi/6 to -pi/2); ``lambda_30 = 1 / T`` keeps that net turn
    for every horizon (it equals the thesis value at ``T = 1``), instead of
    a guess whose yaw grows with ``T``. The oscillation amplitudes 0.5 are
    kept. With ``h = 0`` only ``lambda_30`` exists.
    """
    if harmonics < 0:
        raise ValueError(f"harmonics must be >= 0, got {harmonics}")
    if not (horizon > 0 and math.isfinite(horizon)):
        raise ValueError(f"horizon must be positive and finite, got {horizon}")
    ctrl = FourierControls(3, harmonics, horizon)
    lam = np.zeros(ctrl.n_coefficients)
    lam[ctrl.index(3, 0)] = 1.0 / horizon
    if harmonics >= 1:
        for control, term in ((1, 1), (2, 1), (3, 2)):
            lam[ctrl.index(control, term)] = 0.5
    return lam


def _options(request: PlanRequest) -> tuple[int, float, float | None, bool]:
    unknown = sorted(set(request.options) - set(_OPTIONS))
    if unknown:
        names = ", ".join(f"--{k.replace('_', '-')}" for k in unknown)
        raise InputError(f"{names}: not used by the endogenous planner (it takes --harmonics, --horizon, --gamma, "
                         "--avoid-singularities)")
    if request.animate is not None:
        raise InputError("--animate: the endogenous planner has no animation; use --plot")
    if request.method not in (None, "endogenous"):
        raise InputError(f"--method {request.method!r}: the 3-nSPU planner is 'endogenous'")
    harmonics = request.options.get("harmonics", 2)
    if isinstance(harmonics, bool) or not isinstance(harmonics, int) or not 0 <= harmonics <= _MAX_HARMONICS:
        raise InputError(f"--harmonics must be an integer in [0, {_MAX_HARMONICS}], got {harmonics!r}")
    horizon = float(request.options.get("horizon", 1.0))
    if not (horizon > 0 and math.isfinite(horizon)):
        raise InputError(f"--horizon must be positive and finite, got {horizon!r}")
    gamma = request.options.get("gamma")
    if gamma is not None:
        gamma = float(gamma)
        if not 0 < gamma <= 1:
            raise InputError(f"--gamma must be in (0, 1] (the step of (6.17)), got {gamma!r}")
    return harmonics, horizon, gamma, bool(request.options.get("avoid_singularities", False))


def _status(res: PlanResult, replay: dict[str, Any] | None) -> tuple[str, bool]:
    """The overall status (``"ok"`` or what failed and why) and whether the plan is executable."""
    if not res.converged:
        return f"{res.status}: planner error E = {res.error:.3g} after {res.iterations} iterations", False
    if replay is None or not replay["verified"]:
        where = ""
        if res.crossings:
            where = "; the path crosses det M = 0 (type II) at t = " + ", ".join(f"{t:.4g}" for t in res.crossings)
        if replay is None:
            return "not verified: no open-loop replay" + where, False
        return (f"not verified: converged in the planner's model (E = {res.error:.3g}) but the open-loop replay "
                f"of (6.3) ends at E = {replay['error']:.3g} (t = {replay['t_end']:.4g} of "
                f"{res.controls.horizon:g}){where}"), False
    return "ok", True


def plan_3nspu(robot: Any, request: PlanRequest) -> PlanOutcome:
    """Plan a 3-nSPU motion by the endogenous configuration space method (thesis ch. 6) and verify it.

    ``request.start`` / ``request.goal`` are SE(3) poses (JSON); options
    ``harmonics`` (h of (6.15), default 2), ``horizon`` (T, default 1),
    ``gamma`` (a fixed step of the Euler scheme (6.17); without it, the
    adaptive damped-Newton scheme starting at 1.0) and
    ``avoid_singularities`` (null-space penalty keeping the normalised det M
    above half the smaller of its start and goal values). The initial
    coefficients are :func:`initial_coefficients`. The plan is replayed open
    loop on (6.3) (DOP853); ``request.plot`` receives the Figs. 6.1/6.2
    analog (PNG, PDF or SVG by extension).

    Returns
    -------
    PlanOutcome
        ``payload``: :func:`parakin.planning.endogenous.plan_to_json` keys
        (``iterations``, ``error``, ``reached``, ``replay``,
        ``singularity_crossings``, ``min_singularity_measure``,
        ``coefficients``, ``samples`` ...) with ``status`` replaced by the
        overall verdict (``"ok"`` or the reason), ``planner_status`` the
        planner's own (``converged``, ``max_iterations``, ``stalled``,
        ``diverged``), ``verified``, ``start``, ``goal``, ``options`` and,
        when a plot was written, ``files``. ``ok`` = converged and replay
        verified.
    """
    harmonics, horizon, gamma, avoid = _options(request)
    if request.plot is not None and request.plot.suffix.lower() not in PLOT_SUFFIXES:
        raise InputError(f"--plot {request.plot}: the extension must be one of {', '.join(PLOT_SUFFIXES)}")
    start = parse_pose(request.start, TaskSpace.SE3, "from")
    goal = parse_pose(request.goal, TaskSpace.SE3, "to")
    start_pr = (start.position, start.rotation)
    goal_pr = (goal.position, goal.rotation)
    res = nspu_plan(robot, start_pr, goal_pr, harmonics=harmonics, horizon=horizon,
                    gamma=1.0 if gamma is None else gamma, adaptive=gamma is None,
                    initial=initial_coefficients(harmonics, horizon), avoid_singularities=avoid, tol=_TOL, replay=True)
    replay = res.extra.get("replay")
    status, ok = _status(res, replay)
    if res.status == "diverged":
        payload: dict[str, Any] = {"status": status, "iterations": int(res.iterations), "error": None,
                                   "reached": None, "replay": None, "singularity_crossings": [],
                                   "min_singularity_measure": None, "coefficients": res.coefficients.tolist(),
                                   "samples": None}
    else:
        payload = plan_to_json(res)
    payload["status"] = status
    payload["planner_status"] = res.status
    payload["verified"] = ok
    payload["start"] = start.to_json()
    payload["goal"] = goal.to_json()
    payload["options"] = {"method": "endogenous", "harmonics": harmonics, "horizon": horizon,
                          "gamma": gamma, "adaptive": gamma is None, "avoid_singularities": avoid,
                          "avoid_floor": res.extra.get("avoid_floor"), "tol": _TOL}
    if res.extra.get("det_S_min") is not None:
        payload["det_S_min"] = res.extra["det_S_min"]
    if request.plot is not None and res.status != "diverged":
        from parakin.viz.nspu_figures import plot_plan

        with atomic_path(request.plot) as tmp:
            plot_plan(res, goal_pr, tmp, title=f"{robot.name}, endogenous (h = {harmonics}, T = {horizon:g})")
        payload["files"] = {"plot": str(request.plot)}
    return PlanOutcome(payload=payload, ok=ok)


register_planner("3-nspu", ("endogenous",), plan_3nspu)
