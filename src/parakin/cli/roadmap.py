"""``parakin roadmap``: build the roadmap of an nbRRPS robot (thesis 000 Alg. 3.2).

Runs serially, on ``--workers`` local processes, or on a Dask cluster with
``--scheduler ADDR`` (``--scheduler local`` starts one in this process with
``--workers`` workers); see docs/roadmap-dask.md.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from parakin.cli.common import emit, fail_input, finish, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app
from parakin.model.errors import InputError


@app.command("roadmap")
@handles_input_errors
def roadmap_command(
    robot: Annotated[str, typer.Argument(help="An nbrrps catalog name or robot file.")],
    samples: Annotated[int, typer.Option(min=2, help="Random configurations.")] = 100,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
    workers: Annotated[Optional[int], typer.Option(
        min=1, help="Worker processes (default 1; with --scheduler local: all cores).")] = None,
    scheduler: Annotated[Optional[str], typer.Option(
        help="Run on the Dask cluster of this scheduler address (tcp://HOST:PORT), or 'local' to start "
             "a local Dask cluster; needs parakin\\[dask].")] = None,
    scheduler_timeout: Annotated[float, typer.Option(
        min=0.1, help="Seconds to wait for the scheduler to answer (and to have a worker).")] = 10.0,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", help="Write the roadmap (.npz).")] = None,
    resume: Annotated[Optional[Path], typer.Option(
        help="Continue from this roadmap or checkpoint (.npz) of the same robot, samples and seed.")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Write the roadmap figure (PNG/PDF/SVG).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Build a probabilistic roadmap of maneuvers (Alg. 3.2) and print its Table 3.2 statistics."""
    r = robot_from(robot)
    if r.architecture != "nbrrps":
        fail_input(f"{r.name}: roadmaps exist for nbrrps robots, not {r.architecture!r}")
    if scheduler is None:
        payload = _build(r, samples, seed, 1 if workers is None else workers, output, plot, resume)
        payload["scheduler"] = None
    else:
        payload = _build_on_dask(r, samples, seed, workers, scheduler, scheduler_timeout, output, plot, resume)
    emit(payload, r.name, as_json, print_mapping)
    finish(True)


def _build_on_dask(r: Any, samples: int, seed: int, workers: int | None, scheduler: str, timeout: float,
                   output: Path | None, plot: Path | None, resume: Path | None) -> dict[str, Any]:
    """The build on a Dask cluster: a local one for ``--scheduler local``, else the given scheduler's."""
    from parakin.parallel import LOCAL, dask_executor

    if scheduler != LOCAL and workers is not None:
        fail_input(f"--workers applies without --scheduler or with --scheduler {LOCAL}; the cluster at "
                   f"--scheduler {scheduler} uses the workers started for it")
    try:
        executor = dask_executor(scheduler, workers, timeout)
    except InputError as exc:
        raise InputError(f"--scheduler {scheduler}: {exc}") from exc
    with executor:
        payload = _build(r, samples, seed, executor.workers, output, plot, resume, executor)
    payload["scheduler"] = scheduler
    return payload


def _build(r: Any, samples: int, seed: int, workers: int, output: Path | None, plot: Path | None,
           resume: Path | None, executor: Any = None) -> dict[str, Any]:
    """Build with a progress bar on stderr (when it is a terminal); the roadmap_payload dict."""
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
            r, samples, seed, workers=workers, output=output, plot=plot, executor=executor, resume=resume,
            progress=lambda d, t: bar.update(task, completed=d, total=t),
        )
    return payload
