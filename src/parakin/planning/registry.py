"""Which planners exist for which architecture (the ``parakin plan`` command dispatches here).

A planner is a function ``plan(robot, request) -> PlanOutcome``. Families register
theirs at import, so the CLI holds no list of robots or methods.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable


@dataclass(frozen=True)
class PlanRequest:
    """What the user asked for; each planner reads the fields it understands.

    ``start`` and ``goal`` are the raw JSON texts (or ``@file``) of ``--from`` and
    ``--to``: a pose for most robots, a rack state for the linapod; the planner
    parses them (raising :class:`parakin.model.errors.InputError` on bad input).
    """

    start: str
    goal: str
    method: str | None = None
    options: dict[str, Any] = field(default_factory=dict)
    plot: Path | None = None
    animate: Path | None = None


@dataclass(frozen=True)
class PlanOutcome:
    """The JSON payload of a plan and whether it succeeded (exit code 0 or 1)."""

    payload: dict[str, Any]
    ok: bool


Planner = Callable[[Any, PlanRequest], PlanOutcome]


@dataclass(frozen=True)
class PlannerEntry:
    architecture: str
    methods: tuple[str, ...]
    plan: Planner


_PLANNERS: dict[str, PlannerEntry] = {}


def register_planner(architecture: str, methods: tuple[str, ...], plan: Planner) -> None:
    """Register the planner of an architecture and the method names it accepts."""
    _PLANNERS[architecture] = PlannerEntry(architecture, methods, plan)


def planner_for(architecture: str) -> PlannerEntry | None:
    return _PLANNERS.get(architecture)


def planners() -> dict[str, PlannerEntry]:
    return dict(_PLANNERS)
