"""``parakin controllability``: local controllability of a non-holonomic robot at one pose (Lie brackets).

The report comes from the family's hook registered with
:func:`parakin.analysis.controllability.register_controllability` (the 3-nSPU:
det L of thesis eqs. (5.35)-(5.36), its smooth form det L~, the rank of the
bracket distribution at depths 1 and 2).
"""

from __future__ import annotations

from typing import Annotated

import typer

from parakin.analysis.controllability import controllability_for
from parakin.cli.common import emit, fail_input, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app
from parakin.model.poses import parse_pose


@app.command("controllability")
@handles_input_errors
def controllability_command(
    robot: Annotated[str, typer.Argument(help="A catalog name (see `parakin robots`) or a path to a robot YAML file.")],
    pose: Annotated[
        str, typer.Option("--pose", help='Pose as JSON or @file.json, e.g. \'{"position": [0, 0, 25], "rpy": [0, 0, 0]}\'.')
    ],
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Lie-bracket rank test: det L, det L~ (smooth fields), rank at depth 1 and 2, locally controllable."""
    r = robot_from(robot)
    report = controllability_for(r)
    if report is None:
        fail_input(
            f"{r.name} ({r.architecture}, {r.kind.value}) has no controllability analysis; "
            "it is defined for non-holonomic families such as 3-nspu"
        )
    p = parse_pose(pose, r.task_space)
    emit(report(p), r.name, as_json, print_mapping)
