"""``parakin rigidity``: the rigidity-matrix singularity test (seed 003 sec. II).

``parakin rigidity FRAMEWORK.json`` analyses a bar-and-joint framework file
``{"dimension", "vertices", "edges", "pinned"}``; ``parakin rigidity ROBOT
[--pose P] [--mode M]`` builds the framework of any catalog robot at a pose
with its actuators locked (:func:`parakin.analysis.bodies.robot_framework`;
``--mode`` the bRRPS clutch mode or the linapod housing state) and analyses it;
``--points FILE`` / ``--path FILE`` give a redundant robot's configuration by
its joint points and print the three tests of seed 003 sec. V (eliminated
Jacobian, unreduced system, rigidity matrix), ``--plot out.png`` the figure
of a path (like seed 003 Figs. 8, 10).  Keys: ``docs/robots/redundant.md``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import numpy as np
import typer

from parakin.analysis.bodies import robot_framework
from parakin.analysis.rigidity import DEFAULT_RTOL, Framework, analyze_rigidity
from parakin.cli.common import emit, fail_input, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app
from parakin.geometry.pose import Pose
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose, read_json_argument
from parakin.robots.protocols import RobotKind

__all__ = ["default_pose", "framework_payload", "points_payload", "robot_framework_at", "rigidity_command"]


def framework_payload(framework: Framework, *, rtol: float = DEFAULT_RTOL) -> dict[str, Any]:
    """The keys of ``parakin rigidity``: the verdict of seed 003 sec. II and the distance-like measure."""
    r = analyze_rigidity(framework, rtol=rtol)
    return {
        "dimension": framework.dimension,
        "n_vertices": framework.n_vertices,
        "n_edges": framework.n_edges,
        "n_pinned": len(framework.pinned),
        "rank": int(r.rank),
        "expected_rank": int(r.expected_rank),
        "full_rank": bool(r.full_rank),
        "rigid": bool(r.rigid),
        "flexes": int(r.flexes),
        "min_nontrivial_singular_value": float(r.min_nontrivial_singular_value),
        "singular_values": [float(x) for x in r.singular_values],
        "spectrum_complete": bool(r.spectrum_complete),
        "tolerance": float(r.tolerance),
        "rtol": float(rtol),
    }


def robot_framework_at(robot: Any, pose: Pose, mode: str | None = None) -> Framework:
    """Framework of a robot at one pose with its actuators locked (:func:`parakin.analysis.bodies.robot_framework`).

    ``mode``: the clutch mode of a bRRPS or the housing state of the linapod.
    Raises InputError for robots without a framework and for unreachable poses.
    """
    try:
        return robot_framework(robot, pose, mode=mode)[0]
    except ValueError as exc:
        text = str(exc)
        named = text.startswith(("pose:", "mode:", "released:", "robot:"))
        raise InputError(text if named else f"pose: {text}") from None


def default_pose(robot: Any) -> Pose:
    """The robot's home; the reference orientation of an nS-2UPS; InputError for a robot with neither."""
    home = getattr(robot, "home", None)
    if home is not None:
        return home
    reference = getattr(robot, "reference_orientation", None)
    if reference is not None:
        return Pose.from_quaternion(None, np.asarray(reference, dtype=float))
    raise InputError(f"--pose: {robot.name} ({robot.architecture}) has no home pose; give --pose")


def points_payload(robot: Any, points: str | None, path: str | None, plot: Path | None) -> dict[str, Any]:
    """``--points`` / ``--path`` of a redundant robot: one report, or ``"steps"`` (and ``"files"``)."""
    if not hasattr(robot, "singularity_points_report"):
        raise InputError(f"--points/--path: {robot.name} ({robot.architecture}) is not configured by joint points")
    if (points is None) == (path is None):
        raise InputError("give exactly one of --points and --path")
    if points is not None:
        if plot is not None:
            raise InputError("--plot needs --path")
        data = read_json_argument(_at(points), "--points")
        try:
            return robot.singularity_points_report(data)
        except ValueError as exc:
            raise InputError(f"--points: {exc}") from None
    data = read_json_argument(_at(path), "--path")
    if not isinstance(data, list) or not data:
        raise InputError(f"--path: expected a non-empty JSON list of point objects, got {type(data).__name__}")
    steps = []
    for k, obj in enumerate(data):
        try:
            steps.append(robot.singularity_points_report(obj))
        except ValueError as exc:
            raise InputError(f"--path[{k}]: {exc}") from None
    payload: dict[str, Any] = {"steps": steps}
    if plot is not None:
        from parakin.viz.redundant_figures import plot_singularity_path

        payload["files"] = {"png": str(plot_singularity_path(steps, plot, title=robot.name))}
    return payload


def _at(value: str) -> str:
    """Accept ``FILE`` or ``@FILE`` (JSON text too, as the pose options do)."""
    stripped = value.lstrip()
    return value if value.startswith("@") or stripped[:1] in ("{", "[") else f"@{value}"


@app.command("rigidity")
@handles_input_errors
def rigidity_command(
    target: Annotated[
        str, typer.Argument(help="A framework JSON file, a catalog robot name or a robot YAML file.")
    ],
    pose: Annotated[Optional[str], typer.Option("--pose", help="Pose (JSON or @file.json) of a robot; default its home.")] = None,
    mode: Annotated[
        Optional[str], typer.Option("--mode", help="bRRPS: clutch mode (default the first); linapod: housing state (default home).")
    ] = None,
    points: Annotated[
        Optional[str], typer.Option("--points", help="Redundant robots: one configuration, {point name: coordinates} (file or JSON).")
    ] = None,
    path: Annotated[
        Optional[str], typer.Option("--path", help="Redundant robots: a JSON list of configurations (file or JSON).")
    ] = None,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="With --path: write the measures along the path as a PNG.")] = None,
    rtol: Annotated[float, typer.Option("--rtol", help="Relative rank tolerance (singular values <= rtol * sigma_max are zero).")] = DEFAULT_RTOL,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Rank of the rigidity matrix: rigid or flexible, by how many flexes, and the smallest non-trivial singular value."""
    if not rtol > 0 or not np.isfinite(rtol) or rtol >= 1:
        fail_input(f"--rtol: expected a number in (0, 1), got {rtol}")
    file = Path(target)
    if file.suffix.lower() == ".json":
        if pose is not None or mode is not None or points is not None or path is not None or plot is not None:
            fail_input("--pose, --mode, --points, --path and --plot apply to robots, not to a framework file")
        obj = read_json_argument(f"@{file}", "framework")
        try:
            fw = Framework.from_json(obj)
        except ValueError as exc:
            fail_input(f"framework file {file}: {exc}")
        emit({"source": str(file), **framework_payload(fw, rtol=rtol)}, None, as_json, print_mapping)
        return
    robot = robot_from(target)
    if points is not None or path is not None:
        if pose is not None or mode is not None:
            fail_input("--pose and --mode cannot be combined with --points or --path")
        emit(points_payload(robot, points, path, plot), robot.name, as_json, print_mapping)
        return
    if plot is not None:
        fail_input("--plot needs --path")
    p = default_pose(robot) if pose is None else parse_pose(pose, robot.task_space)
    fw = robot_framework_at(robot, p, mode)
    head: dict[str, Any] = {"pose": p.to_json()}
    if robot.kind is RobotKind.SWITCHED:
        head["mode"] = mode if mode is not None else _default_mode(robot)
    emit({**head, **framework_payload(fw, rtol=rtol)}, robot.name, as_json, print_mapping)


def _default_mode(robot: Any) -> str:
    """The mode :func:`parakin.analysis.bodies.robot_mechanism` takes when ``--mode`` is not given."""
    state = getattr(robot, "home_state", None)
    return state.name() if state is not None else robot.modes()[0]
