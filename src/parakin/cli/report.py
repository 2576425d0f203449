"""``parakin report [ROBOT ...] -o DIR``: the static report site (``make run``); see ``docs/report.md``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer
from rich.progress import BarColumn, Progress, TextColumn

from parakin.cli.common import emit, finish, handles_input_errors, robot_from, stderr, stdout
from parakin.cli.main import app
from parakin.model import catalog


@app.command("report")
@handles_input_errors
def report_command(
    robots: Annotated[
        Optional[list[str]], typer.Argument(help="Catalog names or robot YAML files (default: the whole catalog).")
    ] = None,
    output: Annotated[Path, typer.Option("--output", "-o", help="Directory of the site.")] = Path("out/report"),
    resolution: Annotated[
        int, typer.Option(min=2, max=200, help="Grid points per axis of the (reduced) workspace sweeps.")
    ] = 15,
    frames: Annotated[int, typer.Option(min=1, max=200, help="Poses along the path of each 3-D view.")] = 21,
    threshold: Annotated[float, typer.Option(min=0.0, max=1.0, help="Singular below this inverse condition number.")] = 0.01,
    workspace: Annotated[bool, typer.Option("--workspace/--no-workspace", help="Run the workspace sweeps.")] = True,
    static_figures: Annotated[
        bool, typer.Option("--static-figures", help="Also draw the PNG workspace figures (slower).")
    ] = False,
    strict: Annotated[bool, typer.Option("--strict", help="Exit 1 if any section or seed example raised.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Write a static site: DIR/index.html (catalog, seed examples) and DIR/robots/<name>.html per robot."""
    from parakin.report import ReportOptions, build_site

    if robots:
        # Explicit robots must load (bad input is exit 2); in the whole catalog a broken file is an error row.
        for name in robots:
            robot_from(name)
        names = list(robots)
    else:
        names = catalog.names()
    options = ReportOptions(resolution=resolution, singularity_threshold=threshold, frames=frames,
                            workspace=workspace, static_figures=static_figures)
    command = " ".join(
        ["parakin report", *(robots or []), "-o", str(output), "--resolution", str(resolution), "--frames", str(frames),
         "--threshold", str(threshold)]
        + ([] if workspace else ["--no-workspace"]) + (["--static-figures"] if static_figures else [])
    )
    with Progress(
        TextColumn("report {task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
        console=stderr, transient=True, disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("", total=len(names) + 2)

        def progress(done: int, total: int, label: str) -> None:
            bar.update(task, completed=done, total=total, description=label)

        summary = build_site(names, output, options, command=command, progress=progress)

    body = {key: summary[key] for key in ("output", "index", "created", "parameters", "seconds", "errors")}
    body["robots"] = summary["robots"]
    body["examples"] = {"count": len(summary["examples"]), "agreeing": summary["examples_agreeing"]}

    def human(payload: dict[str, Any]) -> None:
        for row in payload["robots"]:
            mark = "[red]error[/]" if row["errors"] else "[green]ok[/]"
            errors = "".join(f"\n    {e.splitlines()[0]}" for e in row["errors"])
            stdout.print(f"{mark} {row['robot']}: {row['page']}{errors}", soft_wrap=True, highlight=False)
        ex = payload["examples"]
        stdout.print(f"seed examples: {ex['agreeing']}/{ex['count']} agree; built in {payload['seconds']:.1f} s")
        stdout.print(f"open {Path(payload['index']).resolve().as_uri()}", soft_wrap=True, highlight=False)

    emit(body, None, as_json, human)
    finish(summary["errors"] == 0 or not strict)
