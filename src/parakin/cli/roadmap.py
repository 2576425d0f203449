"""``parakin roadmap``: build the roadmap of an nbRRPS robot (thesis 000 Alg. 3.2)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from parakin.cli.common import emit, fail_input, finish, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app


@app.command("roadmap")
@handles_input_errors
def roadmap_command(
    robot: Annotated[str, typer.Argument(help="An nbrrps catalog name or robot file.")],
    samples: Annotated[int, typer.Option(min=2, help="Random configurations.")] = 100,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
    workers: Annotated[int, typer.Option(min=1, help="Worker processes.")] = 1,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", help="Write the roadmap (.npz).")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Write the roadmap figure (PNG/PDF/SVG).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Build a probabilistic roadmap of maneuvers (Alg. 3.2) and print its Table 3.2 statistics."""
    r = robot_from(robot)
    if r.architecture != "nbrrps":
        fail_input(f"{r.name}: roadmaps exist for nbrrps robots, not {r.architecture!r}")
    from parakin.planning.brrps_cli import roadmap_payload

    with Progress(
        TextColumn(f"{r.name} roadmap"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
        disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("roadmap", total=1)
        payload = roadmap_payload(
            r, samples, seed, workers=workers, output=output, plot=plot,
            progress=lambda d, t: bar.update(task, completed=d, total=t),
        )
    emit(payload, r.name, as_json, print_mapping)
    finish(True)
