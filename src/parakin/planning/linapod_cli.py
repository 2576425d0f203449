"""``parakin plan`` for the one-motor 6-PUS linapod (architecture ``linapod``, thesis ch. 2, sec. 2.3).

Importing this module registers :func:`plan_linapod` with
:func:`parakin.planning.registry.register_planner` for the strategies
``naive``, ``parking`` and ``shortest`` (the default; see
:mod:`parakin.planning.rack_sequences`). The strategy may be given as
``--method`` or ``--strategy`` (both are accepted; when both are given they must
agree).

``--from`` / ``--to`` are rack states ``{"housings": [[rack, index], ...]}`` (six
entries in leg order; rack ``"I"``, ``"II"`` or ``"X"`` for the crossing with
index 0; the index is the signed hook position counted from the crossing),
optionally with ``"offsets": {"I": m, "II": m}`` (sub-pitch rack displacements
of an inverse-kinematics state), as JSON text or ``@file.json``.

Payload: ``"status"`` (``"ok"``; ``"unreachable"`` when no rack-move sequence
joins the states within the guides; ``"limit"`` when the search for the
shortest sequence gave up; ``"failed"`` when a heuristic strategy found no
sequence; ``"singular"`` when the sequence passes a singular state),
``"strategy"``, ``"states"`` (the sequence, start and target included),
``"transitions"`` (number of rack moves, ``len(states) - 1``), ``"moves"``
(``{"rack", "distance"}``, metres), ``"singular_states"`` (indices into
``"states"`` of the states whose 6-US structure is singular or where the
platform could not be tracked), ``"singularity_measures"`` (per state, the
leg-line ``sigma_min / sigma_max``; 0 where untracked) and, with ``--plot`` /
``--animate``, ``"files"``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from parakin.model.errors import InputError
from parakin.model.poses import read_json_argument
from parakin.planning.rack_sequences import STRATEGIES, kinetostatic_check, plan, plan_to_json, state_from_json
from parakin.planning.registry import PlanOutcome, PlanRequest, register_planner
from parakin.robots.linapod import HousingState, Linapod

__all__ = ["DEFAULT_STRATEGY", "parse_state", "plan_linapod"]

DEFAULT_STRATEGY = "shortest"


def parse_state(text: str, robot: Linapod, what: str) -> HousingState:
    """A rack state from CLI text (JSON or ``@file``); InputError naming ``what`` and the bad entry."""
    data = read_json_argument(text, what)
    try:
        return state_from_json(data, robot)
    except ValueError as exc:
        raise InputError(f"--{what}: {exc}") from None


def _strategy(request: PlanRequest) -> str:
    method, strategy = request.method, request.options.get("strategy")
    if method is not None and strategy is not None and method != strategy:
        raise InputError(f"--method {method!r} and --strategy {strategy!r} disagree; give one of them")
    chosen = strategy or method or DEFAULT_STRATEGY
    if chosen not in STRATEGIES:
        raise InputError(f"--strategy must be one of {', '.join(STRATEGIES)}, got {chosen!r}")
    return chosen


def _check_outputs(plot: Path | None, animate: Path | None) -> None:
    if plot is not None and plot.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise InputError(f"--plot {plot}: the extension picks the format, one of .png, .pdf, .svg")
    if animate is not None and animate.suffix.lower() not in (".html", ".htm"):
        raise InputError(f"--animate {animate}: the 3-D view is an HTML page (.html)")


def plan_linapod(robot: Linapod, request: PlanRequest) -> PlanOutcome:
    """Plan the rack moves ``request.start -> request.goal`` (the ``parakin plan`` planner of ``linapod``).

    Thesis sec. 2.3: the sequence of states, each joined to the next by the
    motion of one rack, re-simulated under the hooking rules of sec. 2.2 and
    checked for singular 6-US structures along the way (kinetostatic check).
    The outcome is ok when the status is ``"ok"``.

    Raises
    ------
    InputError
        For a malformed state, an unknown strategy, or an output file whose
        extension cannot be written.
    """
    start = parse_state(request.start, robot, "from")
    goal = parse_state(request.goal, robot, "to")
    strategy = _strategy(request)
    _check_outputs(request.plot, request.animate)
    result = kinetostatic_check(robot, plan(robot, start, goal, strategy))
    payload: dict[str, Any] = plan_to_json(result)
    if payload["status"] == "ok" and result.singular_states:
        payload["status"] = "singular"
    files: dict[str, str] = {}
    if request.plot is not None:
        from parakin.viz.linapod_figures import plot_sequence_png

        files["plot"] = str(plot_sequence_png(robot, result, request.plot))
    if request.animate is not None:
        from parakin.viz.linapod_figures import linapod_html

        files["animation"] = str(linapod_html(robot, result, request.animate))
    if files:
        payload["files"] = files
    return PlanOutcome(payload=payload, ok=payload["status"] == "ok")


register_planner("linapod", STRATEGIES, plan_linapod)
