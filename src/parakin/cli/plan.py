"""``parakin plan``: motion planning, dispatched to the planner registered for the robot's architecture."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import typer

import parakin.planning  # noqa: F401  (registers the built-in planners)
from parakin.cli.common import emit, fail_input, finish, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app
from parakin.planning.registry import PlanRequest, planner_for, planners


@app.command("plan")
@handles_input_errors
def plan_command(
    robot: Annotated[str, typer.Argument(help="A catalog name or a robot YAML file.")],
    start: Annotated[str, typer.Option("--from", help="Start: a pose (or a rack state for the linapod), JSON or @file.")],
    goal: Annotated[str, typer.Option("--to", help="Goal, in the same form as --from.")],
    method: Annotated[Optional[str], typer.Option(help="Planning method (depends on the robot; see docs/cli.md).")] = None,
    strategy: Annotated[Optional[str], typer.Option(help="Sequence strategy (linapod: naive, parking, shortest; default shortest).")] = None,
    via: Annotated[Optional[int], typer.Option(help="Number of intermediate poses (orienting robots).")] = None,
    harmonics: Annotated[Optional[int], typer.Option(help="Fourier harmonics of the controls (endogenous planner).")] = None,
    horizon: Annotated[Optional[float], typer.Option(help="Time horizon T (endogenous planner).")] = None,
    gamma: Annotated[Optional[float], typer.Option(help="Step size of the endogenous planner.")] = None,
    avoid_singularities: Annotated[
        bool, typer.Option("--avoid-singularities", help="Keep the plan away from singularities (endogenous planner).")
    ] = False,
    roadmap: Annotated[Optional[Path], typer.Option(help="A saved roadmap (.npz) to query (nbRRPS planner).")] = None,
    samples: Annotated[Optional[int], typer.Option(help="Samples of the roadmap built when no --roadmap is given (nbRRPS).")] = None,
    seed: Annotated[Optional[int], typer.Option(help="Random seed of that roadmap (nbRRPS).")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Write a figure of the plan (PNG/PDF/SVG by extension).")] = None,
    animate: Annotated[Optional[Path], typer.Option(help="Write an animation of the plan (HTML).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Plan a motion from --from to --to (exit 1 when no feasible plan is found)."""
    r = robot_from(robot)
    entry = planner_for(r.architecture)
    if entry is None:
        have = ", ".join(sorted(planners())) or "none"
        fail_input(f"no planner for architecture {r.architecture!r} ({r.name}); planners exist for: {have}")
    if method is not None and method not in entry.methods:
        fail_input(f"--method {method!r} is not one of {', '.join(entry.methods)} for {r.name}")
    options: dict[str, Any] = {
        k: v
        for k, v in {
            "strategy": strategy,
            "via": via,
            "harmonics": harmonics,
            "horizon": horizon,
            "gamma": gamma,
            "avoid_singularities": avoid_singularities or None,
            "roadmap": str(roadmap) if roadmap else None,
            "samples": samples,
            "seed": seed,
        }.items()
        if v is not None
    }
    outcome = entry.plan(r, PlanRequest(start, goal, method, options, plot, animate))
    emit(outcome.payload, r.name, as_json, print_mapping)
    finish(outcome.ok)
