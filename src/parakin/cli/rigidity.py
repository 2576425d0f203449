"""``parakin rigidity``: the rigidity-matrix singularity test (seed 003 sec. II).

``parakin rigidity FRAMEWORK.json`` analyses a bar-and-joint framework file
``{"dimension", "vertices", "edges", "pinned"}``; ``parakin rigidity ROBOT
[--pose P]`` builds the framework of a robot at a pose (the redundant robots
of seed 003 and the SPS-leg families: Gough-Stewart, S-3SPS) and analyses it;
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

from parakin.analysis.bodies import leg_mechanism, mechanism_framework
from parakin.analysis.rigidity import DEFAULT_RTOL, Framework, analyze_rigidity
from parakin.cli.common import emit, fail_input, handles_input_errors, print_mapping, robot_from
from parakin.cli.main import app
from parakin.geometry.pose import Pose, TaskSpace
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose, read_json_argument

__all__ = ["framework_payload", "points_payload", "robot_framework_at", "rigidity_command"]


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


def robot_framework_at(robot: Any, pose: Pose) -> Framework:
    """Framework of a robot at one pose: the family's own ``framework(pose)`` or its locked SPS legs.

    Raises InputError for families that have neither.
    """
    if hasattr(robot, "framework"):
        return robot.framework(pose)[0]
    ik_details = getattr(robot.inverse_kinematics(pose), "details", {})
    world = ik_details.get("platform_points_world")
    base = getattr(robot, "base_points", None)
    if world is None or base is None or np.shape(base)[-1:] != (3,):
        raise InputError(
            f"{robot.name} ({robot.architecture}) has no bar-and-joint framework; "
            "available for the redundant-* robots and the SPS-leg families (Gough-Stewart, S-3SPS)"
        )
    centre = np.zeros(3) if robot.task_space is TaskSpace.SO3 else None
    try:
        return mechanism_framework(leg_mechanism(base, world, centre=centre))[0]
    except ValueError as exc:
        raise InputError(f"pose: {exc}") from None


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
        if pose is not None or points is not None or path is not None or plot is not None:
            fail_input("--pose, --points, --path and --plot apply to robots, not to a framework file")
        obj = read_json_argument(f"@{file}", "framework")
        try:
            fw = Framework.from_json(obj)
        except ValueError as exc:
            fail_input(f"framework file {file}: {exc}")
        emit({"source": str(file), **framework_payload(fw, rtol=rtol)}, None, as_json, print_mapping)
        return
    robot = robot_from(target)
    if points is not None or path is not None:
        if pose is not None:
            fail_input("--pose cannot be combined with --points or --path")
        emit(points_payload(robot, points, path, plot), robot.name, as_json, print_mapping)
        return
    if plot is not None:
        fail_input("--plot needs --path")
    p = robot.home if pose is None else parse_pose(pose, robot.task_space)
    fw = robot_framework_at(robot, p)
    emit({"pose": p.to_json(), **framework_payload(fw, rtol=rtol)}, robot.name, as_json, print_mapping)
