"""``parakin plan`` for the nS-2UPS orienting robot (architecture ``ns2ups``, thesis ch. 8).

Importing this module registers :func:`plan_orienting` with
:func:`parakin.planning.registry.register_planner` for the methods
``three-move-bilinear``, ``three-move``, ``two-move`` (the default) and
``one-move`` (see :mod:`parakin.planning.orienting`).

Quaternions on the command line, in the JSON and everywhere in parakin are
*platform* orientations ``q`` (scalar first, ``R = quat_to_matrix(q)`` maps
platform to base coordinates, eq. (7.9)). The bilinear model of sec. 7.3 has as
its state the conjugate ``p = q*``: its generators act by right products,
``A p = p * (0, u_A)``, which are body-frame rotations, while the disk fixes the
*spatial* angular velocity normal to ``r_hat``. So the printed quaternions of the
sec. 8.2 example are bilinear states; the platform moves from ``q_I = p_I*`` to
``q_F = p_F*``, and ``parameters.gamma`` / ``parameters.omega`` of
``three-move-bilinear`` are those of the bilinear states (the printed
``gamma = (0.9900, 0, -0.0998, 0.0993)``, ``omega = (-1.1793, 0.1413, 1.1793)``
come out when ``--from`` / ``--to`` are the conjugates of the printed
quaternions). Errata of the printed model (7.10)-(7.14), (7.31) and (7.40):
:mod:`parakin.robots.ns2ups_bilinear` and ``docs/robots/ns2ups.md``.

Payload (issue #4): ``"status"`` (``"ok"`` or the first issue: ``no-solution``,
``not-reached``, ``near-singularity``, ``stroke-violation``, ``cone-violation``),
``"issues"``, ``"method"``, ``"start"``, ``"target"``, ``"reached"`` (poses:
``{"quaternion": [w, x, y, z]}``; ``reached`` is the end of the independent
integration of the planned leg rates), ``"orientation_error"`` (rad),
``"parameters"`` (per method, lists per segment with ``--via``),
``"leg_lengths"`` (``"min"``, ``"max"`` per leg), ``"samples"`` (``"t"``,
``"quaternion"``, ``"leg_lengths"``, ``"leg_rates"``; 301 samples) and, when
``--plot`` / ``--animate`` were given, ``"files"``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from parakin.geometry.pose import TaskSpace
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.planning.orienting_closed_forms import METHODS
from parakin.planning.orienting_plans import Plan, plan_maneuver, plan_to_json, plan_with_intermediate_poses
from parakin.planning.registry import PlanOutcome, PlanRequest, register_planner
from parakin.robots.ns2ups import NS2UPSRobot
from parakin.robots.ns2ups_bilinear import is_bilinear_arrangement

__all__ = ["DEFAULT_METHOD", "plan_orienting", "write_plan_files"]

DEFAULT_METHOD = "two-move"
#: Samples of every plan (the CLI contract asks for at least 100).
N_SAMPLES = 301


def _check_outputs(plot: Path | None, animate: Path | None) -> None:
    if plot is not None:
        from matplotlib.figure import Figure

        formats = Figure().canvas.get_supported_filetypes()
        if plot.suffix.lstrip(".").lower() not in formats:
            raise InputError(f"--plot {plot}: the extension picks the format, one of {', '.join(sorted(formats))}")
    if animate is not None and animate.suffix.lower() not in (".html", ".htm"):
        raise InputError(f"--animate {animate}: an animation is an HTML page (.html)")


def write_plan_files(plan: Plan, robot: NS2UPSRobot, plot: Path | None, animate: Path | None) -> dict[str, str]:
    """Write the figure (orientation and leg lengths vs time, like Fig. 8.6) and the HTML animation asked for."""
    from parakin.viz.orienting_figures import animate_plan_html, plot_plans_png

    files: dict[str, str] = {}
    if plot is not None:
        files["plot"] = str(plot_plans_png([plan], plot, robot))
    if animate is not None:
        files["animation"] = str(animate_plan_html(plan, robot, animate))
    return files


def plan_orienting(robot: NS2UPSRobot, request: PlanRequest) -> PlanOutcome:
    """Plan ``request.start -> request.goal`` for an nS-2UPS robot (the ``parakin plan`` planner of ``ns2ups``).

    ``request.method`` is one of :data:`parakin.planning.orienting.METHODS`
    (default ``two-move``); ``request.options["via"]`` the number of slerp
    intermediate poses (sec. 8.6.4, Fig. 8.7; default 0). The outcome is ok
    when the plan's status is ``"ok"``.

    Raises
    ------
    InputError
        For a malformed pose, an unknown method, a negative ``via``, a plot
        extension matplotlib cannot write, an animation that is not ``.html``,
        or ``three-move-bilinear`` on a robot without the arrangement of sec. 7.3.
    """
    q_start = parse_pose(request.start, TaskSpace.SO3, "from").quaternion
    q_goal = parse_pose(request.goal, TaskSpace.SO3, "to").quaternion
    method = request.method or DEFAULT_METHOD
    if method not in METHODS:
        raise InputError(f"--method must be one of {', '.join(METHODS)}, got {method!r}")
    if method == "three-move-bilinear" and not is_bilinear_arrangement(robot):
        raise InputError(f"--method three-move-bilinear needs the arrangement of thesis sec. 7.3 (a_i along x and "
                         f"y, b_i^e = k a_i, r_hat = (1, 1, 0)/sqrt2); {robot.name} does not have it: use three-move")
    _check_outputs(request.plot, request.animate)
    via = request.options.get("via")
    if via is not None and (isinstance(via, bool) or not isinstance(via, int) or via < 0):
        raise InputError(f"--via must be a non-negative integer, got {via!r}")
    if via:
        plan = plan_with_intermediate_poses(robot, q_start, q_goal, via, method, n_samples=N_SAMPLES)
    else:
        plan = plan_maneuver(robot, q_start, q_goal, method, n_samples=N_SAMPLES)
    payload: dict[str, Any] = plan_to_json(plan, robot)
    payload["via"] = int(via or 0)
    files = write_plan_files(plan, robot, request.plot, request.animate)
    if files:
        payload["files"] = files
    return PlanOutcome(payload=payload, ok=plan.status == "ok")


register_planner("ns2ups", METHODS, plan_orienting)
