"""``parakin maneuver``: the best maneuver of an nbRRPS robot between two poses (thesis 000 Alg. 3.1).

Every locking sequence is evaluated (via pose by Newton, the two tracked motions,
strokes, joint cones, leg clearance), the cheapest valid one (cost ``1 / n`` of
eq. (3.25) at the via pose) is kept, and each rejected candidate says why
(:func:`parakin.planning.maneuvers.maneuver_to_json`). ``parakin plan --method
maneuver`` runs the same search and re-simulates the program.
"""

from __future__ import annotations

from typing import Annotated

import typer

from parakin.cli.common import emit, fail_input, finish, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app
from parakin.geometry.pose import TaskSpace
from parakin.model.poses import parse_pose


@app.command("maneuver")
@handles_input_errors
def maneuver_command(
    robot: Annotated[str, typer.Argument(help="An nbrrps catalog name or robot file.")],
    start: Annotated[str, typer.Option("--from", help="Start pose: JSON or @file.json (see docs/cli.md).")],
    goal: Annotated[str, typer.Option("--to", help="Goal pose: JSON or @file.json.")],
    steps: Annotated[int, typer.Option(min=2, max=400, help="Samples per motion of the path checks.")] = 16,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Best maneuver through a via pose (Alg. 3.1): every locking sequence with its cost or rejection reason."""
    from parakin.planning.maneuvers import best_via_pose, maneuver_to_json

    r = robot_from(robot)
    if r.architecture != "nbrrps":
        fail_input(f"{r.name}: maneuvers exist for nbrrps robots, not {r.architecture!r}")
    poses = {}
    for name, text in (("from", start), ("to", goal)):
        pose = parse_pose(text, TaskSpace.SE3, name)
        bad = [k for k, ok in r.limit_checks(pose).items() if not bool(ok)]
        if bad:
            fail_input(f"--{name}: pose violates {', '.join(bad)} of {r.name}")
        poses[name] = pose
    m = best_via_pose(r, poses["from"], poses["to"], steps=steps)
    payload = maneuver_to_json(m)
    payload.pop("robot", None)
    emit(payload, r.name, as_json, print_mapping)
    finish(m.found)
