"""``parakin tour``: the main job for now -- a workspace plot and a JSON summary per catalog robot."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from parakin import __version__
from parakin.cli.common import emit, handles_input_errors, robot_from, stdout
from parakin.cli.main import app
from parakin.cli.workspace import run_workspace, write_outputs
from parakin.fileio import write_text_atomic
from parakin.geometry.pose import TaskSpace
from parakin.model import catalog
from parakin.robots.protocols import RobotKind


@app.command("tour")
@handles_input_errors
def tour_command(
    output: Annotated[Path, typer.Option("--output", "-o", help="Directory to write into.")] = Path("out"),
    resolution: Annotated[int, typer.Option(min=2, max=200, help="Grid points per axis.")] = 25,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Write a workspace plot (PNG + HTML) and a JSON summary for every catalog robot into OUTPUT."""
    entries: list[dict[str, Any]] = []
    for name in catalog.names():
        robot = robot_from(name)
        if robot.kind is not RobotKind.HOLONOMIC or robot.task_space is TaskSpace.PLANAR:
            continue
        sweep = "orientation" if robot.task_space is TaskSpace.SO3 else "position"
        result = run_workspace(robot, sweep, resolution, 0.01)
        files = write_outputs(result, output / name, "workspace")
        summary = {"robot": name, "parakin_version": __version__, "description": robot.describe(), "summary": result.summary(), "files": files}
        files["json"] = str(write_text_atomic(output / name / "summary.json", json.dumps(summary, indent=2) + "\n"))
        entries.append({"robot": name, "feasible_fraction": result.summary()["feasible_fraction"], "files": files})
        if not as_json:
            stdout.print(f"[green]{name}[/]: {files['png']}")
    index = {"parakin_version": __version__, "robots": entries}
    write_text_atomic(output / "index.json", json.dumps(index, indent=2) + "\n")

    def human(body: dict[str, Any]) -> None:
        stdout.print(f"wrote {len(entries)} robots into {output}/ (open {output}/<robot>/workspace.html)")

    emit({"output": str(output), "robots": entries}, None, as_json, human)
