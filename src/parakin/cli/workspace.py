"""``parakin workspace``: constant-orientation and orientation sweeps with plots."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import numpy as np
import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from parakin.analysis.workspace import (
    WorkspaceRequest,
    WorkspaceResult,
    constant_orientation_workspace,
    custom_workspace,
    orientation_workspace,
)
from parakin.cli.common import emit, fail_input, handles_input_errors, print_mapping, robot_from, stderr
from parakin.cli.main import app
from parakin.geometry.pose import TaskSpace
from parakin.model.poses import parse_pose


def default_box(robot: Any) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
    """A box around the home position as wide as the longest stroke (or 2 characteristic lengths)."""
    span = getattr(robot, "stroke_max", np.array([np.inf])) - getattr(robot, "stroke_min", np.array([0.0]))
    half = float(np.max(span)) if np.all(np.isfinite(span)) else 2.0 * robot.characteristic_length
    x, y, z = robot.home.position
    return (x - half, x + half), (y - half, y + half), (z - half, z + half)


def run_workspace(
    robot: Any,
    sweep: str,
    resolution: int,
    threshold: float,
    box: tuple[Any, Any, Any] | None = None,
    orientation: Any = None,
    position: Any = None,
    show_progress: bool = True,
) -> WorkspaceResult:
    """Run a sweep with a progress bar on stderr (shared by `workspace` and `tour`)."""
    with Progress(
        TextColumn(f"{robot.name} {sweep}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeRemainingColumn(),
        console=stderr,
        transient=True,
        disable=not (show_progress and sys.stderr.isatty()),
    ) as bar:
        task = bar.add_task("sweep", total=1)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        if sweep == "position":
            bx, by, bz = box or default_box(robot)
            axes = [np.linspace(lo, hi, resolution) for lo, hi in (bx, by, bz)]
            rotation = None if orientation is None else orientation.rotation
            theta = 0.0 if orientation is None or orientation.theta is None else float(orientation.theta)
            return constant_orientation_workspace(
                robot, *axes, rotation, theta=theta, singularity_threshold=threshold, progress=progress
            )
        lim = box or ((-0.6, 0.6),) * 3
        axes = [np.linspace(lo, hi, resolution) for lo, hi in lim]
        return orientation_workspace(
            robot, *axes, position=position, singularity_threshold=threshold, progress=progress
        )


FIGURE_FORMATS = ("png", "pdf", "svg")


def write_outputs(result: WorkspaceResult, output: Path, stem: str, fmt: str = "png") -> dict[str, str]:
    """Save the sweep as .npz, a static figure of slices (``fmt``: png, pdf or svg) and an
    interactive HTML view; the keys are ``"npz"``, ``fmt`` and ``"html"``."""
    from parakin.viz.workspace_plots import plot_slices, workspace_html

    if fmt not in FIGURE_FORMATS:
        raise ValueError(f"fmt must be one of {FIGURE_FORMATS}, got {fmt!r}")
    files = {
        "npz": str(result.save_npz(output / f"{stem}.npz")),
        fmt: str(plot_slices(result, output / f"{stem}.{fmt}")),
        "html": str(workspace_html(result, output / f"{stem}.html")),
    }
    return files


@app.command("workspace")
@handles_input_errors
def workspace_command(
    robot: Annotated[str, typer.Argument(help="A catalog name or a robot YAML file.")],
    sweep: Annotated[
        Optional[str], typer.Option(help="`position` (constant orientation) or `orientation` (fixed position).")
    ] = None,
    resolution: Annotated[int, typer.Option(min=2, max=400, help="Grid points per axis.")] = 31,
    x: Annotated[Optional[tuple[float, float]], typer.Option(help="x range MIN MAX (m) of a position sweep.")] = None,
    y: Annotated[Optional[tuple[float, float]], typer.Option(help="y range MIN MAX (m).")] = None,
    z: Annotated[Optional[tuple[float, float]], typer.Option(help="z range MIN MAX (m).")] = None,
    roll: Annotated[Optional[tuple[float, float]], typer.Option(help="roll range (rad) of an orientation sweep.")] = None,
    pitch: Annotated[Optional[tuple[float, float]], typer.Option(help="pitch range (rad).")] = None,
    yaw: Annotated[Optional[tuple[float, float]], typer.Option(help="yaw range (rad).")] = None,
    pose: Annotated[
        Optional[str], typer.Option("--pose", help="Orientation (position sweep) or position (orientation sweep) to hold.")
    ] = None,
    threshold: Annotated[float, typer.Option(help="Singular if the inverse condition number is below this.")] = 0.01,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", help="Directory for .npz, the figure and .html.")] = None,
    fmt: Annotated[str, typer.Option("--format", help="Static figure format with --output: png, pdf or svg.")] = "png",
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Sweep a grid of poses and count, per constraint, the poses that satisfy it."""
    r = robot_from(robot)
    if not 0.0 <= threshold <= 1.0:
        fail_input(f"--threshold must be in [0, 1], got {threshold}")
    if fmt not in FIGURE_FORMATS:
        fail_input(f"--format must be one of {', '.join(FIGURE_FORMATS)}, got {fmt!r}")
    special = custom_workspace(r.architecture)
    if special is not None:
        # A family with its own workspace representation (e.g. the nS-2UPS (e_x, e_y, gamma)).
        options = {k: v for k, v in {"sweep": sweep, "pose": pose, "format": fmt}.items() if v is not None}
        if fmt == "png":
            options.pop("format")  # the default: families without static figures need not know the option
        request = WorkspaceRequest(resolution, threshold, output, None, options)
        emit(special(r, request), r.name, as_json, print_mapping)
        return
    if sweep is None:
        sweep = "orientation" if r.task_space is TaskSpace.SO3 else "position"
    if sweep not in ("position", "orientation"):
        fail_input(f"--sweep must be 'position' or 'orientation', got {sweep!r}")
    if not 0.0 <= threshold <= 1.0:
        fail_input(f"--threshold must be in [0, 1], got {threshold}")
    held = parse_pose(pose, r.task_space) if pose else None
    if sweep == "position":
        if r.task_space not in (TaskSpace.SE3, TaskSpace.SCHOENFLIES):
            fail_input(f"{r.name} does not translate ({r.task_space.value}): use --sweep orientation")
        default = default_box(r)
        box = (x or default[0], y or default[1], z or default[2])
        for name, (lo, hi) in zip("xyz", box):
            if not lo < hi:
                fail_input(f"--{name}: MIN must be smaller than MAX, got {lo} {hi}")
        result = run_workspace(r, "position", resolution, threshold, box=box, orientation=held)
    else:
        if r.task_space not in (TaskSpace.SE3, TaskSpace.SO3):
            fail_input(f"{r.name} ({r.task_space.value}) has no orientation sweep")
        box = (roll or (-0.6, 0.6), pitch or (-0.6, 0.6), yaw or (-0.6, 0.6))
        position = None if held is None or held.position is None else held.position
        result = run_workspace(r, "orientation", resolution, threshold, box=box, position=position)
    payload: dict[str, Any] = {"summary": result.summary()}
    if output is not None:
        payload["files"] = write_outputs(result, output, f"{r.name}-{sweep}-workspace", fmt)
    emit(payload, r.name, as_json, print_mapping)
