"""``parakin plan`` for nbRRPS robots: best maneuver (Alg. 3.1) or roadmap query (Alg. 3.2), then re-simulation.

Importing this module registers :func:`plan_nbrrps` for the ``nbrrps``
architecture (methods ``maneuver`` and ``roadmap``). A plan succeeds (exit 0)
only if its actuator program, re-simulated independently by FK tracking with
clutches engaged at the angles the legs have when each motion starts
(:func:`parakin.planning.roadmap.execute_steps`), reaches the goal within
``1e-6 L`` in position and ``1e-6`` rad in orientation.

Methods: ``maneuver`` tries one BestViaPose maneuver from start to goal.
``roadmap`` queries a roadmap: the one in ``options["roadmap"]`` (an ``.npz``
written by :meth:`parakin.planning.roadmap.Roadmap.save`) or, without it, one
built for the call with ``options["samples"]`` (default 12) samples and
``options["seed"]`` (default 0). Without ``--method``: the direct maneuver
first, the roadmap when it fails.

Outputs: ``--plot`` a figure of the re-simulated program (PNG, PDF or SVG),
``--animate`` a plotly HTML page of it (:func:`parakin.viz.brrps_animation.animate_execution_html`:
base, legs and platform with the engaged clutches highlighted, leg lengths,
play/pause and a slider); both are written whenever a program was found, and
named in ``"files"`` (``"plot"``, ``"animation"``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from parakin.fileio import atomic_path
from parakin.geometry.pose import TaskSpace
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.parallel import Executor
from parakin.planning.maneuvers import REASONS, best_via_pose
from parakin.planning.registry import PlanOutcome, PlanRequest, register_planner
from parakin.planning.roadmap import (
    TABLE_3_2, Leg, Roadmap, build_roadmap, executor_for_workers, execute_steps, pose_errors, program, query, rates,
)

__all__ = ["plan_nbrrps", "roadmap_payload", "METHODS", "PLOT_SUFFIXES", "ANIMATION_SUFFIXES"]

METHODS = ("maneuver", "roadmap")
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
ANIMATION_SUFFIXES = (".html", ".htm")
_OPTIONS = ("roadmap", "samples", "seed")
_DEFAULT_SAMPLES = 12
_MAX_SAMPLES = 2000
_TOL = 1e-6


def _options(request: PlanRequest) -> tuple[str | None, Path | None, int, int]:
    unknown = sorted(set(request.options) - set(_OPTIONS))
    if unknown:
        names = ", ".join(f"--{k.replace('_', '-')}" for k in unknown)
        raise InputError(f"{names}: not used by the nbRRPS planner (it takes --method maneuver|roadmap, "
                         "--roadmap FILE, --samples N, --seed S)")
    if request.method not in (None, *METHODS):
        raise InputError(f"--method {request.method!r}: the nbRRPS planner methods are {', '.join(METHODS)}")
    if request.animate is not None and request.animate.suffix.lower() not in ANIMATION_SUFFIXES:
        raise InputError(f"--animate {request.animate}: an animation is an HTML page "
                         f"(extension {' or '.join(ANIMATION_SUFFIXES)})")
    if request.plot is not None and request.plot.suffix.lower() not in PLOT_SUFFIXES:
        raise InputError(f"--plot {request.plot}: the extension must be one of {', '.join(PLOT_SUFFIXES)}")
    roadmap = request.options.get("roadmap")
    roadmap = None if roadmap is None else Path(roadmap)
    if roadmap is not None and not roadmap.is_file():
        raise InputError(f"--roadmap {roadmap}: no such file")
    samples = request.options.get("samples", _DEFAULT_SAMPLES)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 2 <= samples <= _MAX_SAMPLES:
        raise InputError(f"--samples must be an integer in [2, {_MAX_SAMPLES}], got {samples!r}")
    seed = request.options.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {seed!r}")
    return request.method, roadmap, samples, seed


def _maneuver_json(leg: Leg) -> dict[str, Any]:
    return {
        "from": leg.start.to_json(),
        "via": leg.via.to_json(),
        "to": leg.end.to_json(),
        "locked_first": [i + 1 for i in leg.first],
        "locked_second": [i + 1 for i in leg.second],
        "cost": leg.cost,
    }


def load_roadmap_option(robot: Any, path: Path, option: str) -> Roadmap:
    """The roadmap file given to ``option`` (``--roadmap``, ``--resume``); ``InputError`` naming the
    option when it is missing, not a roadmap, or one of another robot."""
    if not path.is_file():
        raise InputError(f"{option} {path}: no such file")
    try:
        roadmap = Roadmap.load(path)
    except ValueError as exc:
        raise InputError(f"{option} {path}: {exc}") from exc
    if roadmap.robot_name != robot.name:
        raise InputError(f"{option} {path}: a roadmap of {roadmap.robot_name}, not {robot.name}")
    return roadmap


def plan_nbrrps(robot: Any, request: PlanRequest) -> PlanOutcome:
    """Plan an nbRRPS motion from ``request.start`` to ``request.goal`` (SE(3) poses, JSON) and verify it.

    Returns
    -------
    PlanOutcome
        ``payload`` keys: ``status`` (``"ok"`` or the reason), ``method``
        (``"maneuver"`` or ``"roadmap"``), ``from``, ``to``, ``maneuvers`` (each
        ``from``, ``via``, ``to`` poses, ``locked_first``, ``locked_second``
        1-based, ``cost``), ``steps`` (each motion: ``locked``, ``released``,
        ``leg_lengths`` ``start``/``end``, ``pose`` its target), ``cost`` (total,
        sum of ``1 / n``), ``leg_lengths`` (leg lengths at the start and after
        every motion), ``reached`` (the re-simulated final pose),
        ``position_error`` (m), ``orientation_error`` (rad), ``verified``,
        ``direct`` (the direct maneuver's status and rejection reasons per
        candidate) and, with the roadmap, ``roadmap`` (``source``, ``statistics``,
        ``path_nodes``, ``query_connections``); ``files`` with ``--plot`` / ``--animate``
        (``plot``, ``animation``: the paths written, when a program was found).
    """
    method, roadmap_file, samples, seed = _options(request)
    start = parse_pose(request.start, TaskSpace.SE3, "from")
    goal = parse_pose(request.goal, TaskSpace.SE3, "to")
    for name, pose in (("from", start), ("to", goal)):
        limits = robot.limit_checks(pose)
        bad = [k for k, ok in limits.items() if not bool(ok)]
        if bad:
            raise InputError(f"{name}: pose violates {', '.join(bad)} of {robot.name}")
    payload: dict[str, Any] = {"method": None, "from": start.to_json(), "to": goal.to_json()}
    legs: list[Leg] = []
    status = "no path"
    if method in (None, "maneuver"):
        m = best_via_pose(robot, start, goal)
        reasons = [None if v else REASONS[int(r)] for v, r in zip(m.batch.valid, m.batch.reason)]
        payload["direct"] = {"status": "ok" if m.found else "no valid maneuver", "reasons": reasons}
        payload["method"] = "maneuver"
        if m.found:
            first, second = m.batch.sequences[m.best]
            legs = [Leg(start, goal, m.via, first, second, m.cost)]
            status = "ok"
        else:
            status = "no valid maneuver: " + ", ".join(sorted({r for r in reasons if r}))
    if not legs and method in (None, "roadmap"):
        payload["method"] = "roadmap"
        if roadmap_file is not None:
            roadmap = load_roadmap_option(robot, roadmap_file, "--roadmap")
            source = str(roadmap_file)
        else:
            roadmap = build_roadmap(robot, samples, seed=seed)
            source = f"built: {samples} samples, seed {seed}"
        path = query(robot, roadmap, start, goal)
        payload["roadmap"] = {"source": source, "statistics": roadmap.statistics(), "path_nodes": path.nodes,
                              "query_connections": path.query_connections}
        legs, status = path.maneuvers, path.status
    steps = program(robot, legs)
    payload["maneuvers"] = [_maneuver_json(leg) for leg in legs]
    payload["steps"] = steps
    payload["cost"] = float(sum(leg.cost for leg in legs)) if legs else None
    ok = False
    if legs:
        run = execute_steps(robot, start, steps)
        pos_err, ori_err = pose_errors(run.reached, goal)
        ok = run.ok and pos_err <= _TOL * robot.characteristic_length and ori_err <= _TOL
        payload["leg_lengths"] = [steps[0]["leg_lengths"]["start"]] + [s["leg_lengths"]["end"] for s in steps]
        payload["reached"] = run.reached.to_json()
        payload["position_error"] = pos_err
        payload["orientation_error"] = ori_err
        if not ok:
            status = (f"not verified: the re-simulated program ends {pos_err:.3g} m / {ori_err:.3g} rad from the goal"
                      + ("" if run.ok else " (tracking failed or jumped branch)"))
        title = f"{robot.name}: {len(legs)} maneuver(s), {payload['method']}"
        files: dict[str, str] = {}
        if request.plot is not None:
            from parakin.viz.brrps_figures import plot_execution

            with atomic_path(request.plot) as tmp:
                plot_execution(robot, run, tmp, title=title)
            files["plot"] = str(request.plot)
        if request.animate is not None:
            from parakin.viz.brrps_animation import animate_execution_html

            files["animation"] = str(animate_execution_html(robot, run, request.animate, title=title))
        if files:
            payload["files"] = files
    else:
        payload.update({"leg_lengths": [], "reached": None, "position_error": None, "orientation_error": None})
    payload["verified"] = bool(ok)
    return PlanOutcome(payload={"status": status, **payload}, ok=bool(ok))


def roadmap_payload(robot: Any, samples: int, seed: int = 0, *, workers: int | None = 1,
                    output: str | Path | None = None, plot: str | Path | None = None,
                    progress: Any = None, executor: Executor | None = None,
                    resume: str | Path | None = None) -> dict[str, Any]:
    """Build a roadmap (Alg. 3.2) and return the payload of a ``parakin roadmap`` command.

    Keys: ``status`` (``"ok"``), ``samples``, ``seed``, ``workers``, ``options`` (the
    build options stored in the file), ``statistics`` (:meth:`Roadmap.statistics`, the
    Table 3.2 rows), ``rates`` (:func:`parakin.planning.roadmap.rates` of ours and of the
    thesis' Table 3.2: ``{"parakin": ..., "thesis": ...}``), ``seconds`` (build time) and,
    when written, ``files`` (``"roadmap"``: the ``.npz``, ``"plot"``: the figure).
    ``output`` is also the checkpoint of the direct stage. ``executor`` (e.g. a
    :class:`parakin.parallel.DaskExecutor`) replaces the one chosen from ``workers``;
    ``resume`` is a roadmap file (a checkpoint) of the same robot and options to
    continue from. ``InputError`` for bad values.
    """
    import time

    if isinstance(samples, bool) or not isinstance(samples, int) or not 2 <= samples <= _MAX_SAMPLES:
        raise InputError(f"--samples must be an integer in [2, {_MAX_SAMPLES}], got {samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {seed!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"--workers must be a positive integer, got {workers!r}")
    if plot is not None and Path(plot).suffix.lower() not in PLOT_SUFFIXES:
        raise InputError(f"--plot {plot}: the extension must be one of {', '.join(PLOT_SUFFIXES)}")
    previous = None if resume is None else load_roadmap_option(robot, Path(resume), "--resume")
    t0 = time.perf_counter()
    try:
        rm = build_roadmap(robot, samples, seed=seed, executor=executor or executor_for_workers(workers),
                           progress=progress, checkpoint=output, resume=previous)
    except ValueError as exc:
        if previous is None:
            raise
        raise InputError(f"--resume {resume}: {exc}") from exc
    seconds = time.perf_counter() - t0
    stats = rm.statistics()
    payload: dict[str, Any] = {"status": "ok", "samples": samples, "seed": seed, "workers": workers,
                               "options": rm.options, "statistics": stats,
                               "rates": {"parakin": rates(stats), "thesis": rates(TABLE_3_2)}, "seconds": seconds}
    files = {}
    if output is not None:
        files["roadmap"] = str(rm.save(output))
    if plot is not None:
        from parakin.viz.brrps_figures import plot_roadmap_statistics

        with atomic_path(plot) as tmp:
            plot_roadmap_statistics(rm, tmp, TABLE_3_2)
        files["plot"] = str(plot)
    if files:
        payload["files"] = files
    return payload


register_planner("nbrrps", METHODS, plan_nbrrps)
