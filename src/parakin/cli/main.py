"""The ``parakin`` command: thin over the library; every command has ``--json``.

See ``docs/cli.md`` for the contract (keys, exit codes, pose formats).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import numpy as np
import typer

from parakin import __version__
from parakin.analysis.singularity import singularity_measures
from parakin.cli.common import (
    emit,
    fail_input,
    finish,
    handles_input_errors,
    print_mapping,
    robot_from,
    stdout,
)
from parakin.model import catalog
from parakin.model.poses import parse_joints, parse_pose
from parakin.robots.protocols import RobotKind

app = typer.Typer(
    name="parakin",
    help="Analysis, motion planning and simulation of parallel robots.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

RobotArg = Annotated[str, typer.Argument(help="A catalog name (see `parakin robots`) or a path to a robot YAML file.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")]
PoseOpt = Annotated[str, typer.Option("--pose", help='Pose as JSON or @file.json, e.g. \'{"position": [0, 0, 0.75], "rpy": [0, 0, 0]}\'.')]


def _version(value: bool) -> None:
    if value:
        stdout.print(f"parakin {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        Optional[bool], typer.Option("--version", callback=_version, is_eager=True, help="Show the version.")
    ] = None,
) -> None:
    """parakin: parallel robots, including the unconventional ones."""


def _holonomic(robot: Any, command: str, mode: str | None = None) -> Any:
    """The robot itself, or with ``--mode`` one mode of a switched robot (a holonomic robot)."""
    if mode is not None:
        if robot.kind is not RobotKind.SWITCHED:
            fail_input(f"--mode: {robot.name} is {robot.kind.value}; modes exist for switched robots only")
        names = list(robot.modes())
        if mode not in names:
            fail_input(f"--mode {mode!r}: not a mode of {robot.name} (modes: {', '.join(names)})")
        return robot.mode(mode)
    if robot.kind is not RobotKind.HOLONOMIC:
        hint = " (give --mode for a switched robot)" if robot.kind is RobotKind.SWITCHED else ""
        fail_input(f"`{command}` needs a holonomic robot; {robot.name} is {robot.kind.value}{hint}")
    return robot


@app.command("robots")
@handles_input_errors
def robots_command(as_json: JsonOpt = False) -> None:
    """List the robots of the bundled catalog."""
    rows = []
    for name in catalog.names():
        robot = robot_from(name)
        rows.append(
            {"name": name, "architecture": robot.architecture, "dof": robot.dof, "description": robot.description}
        )

    def human(body: dict[str, Any]) -> None:
        from rich.table import Table

        table = Table("name", "architecture", "dof", "description", title="parakin catalog")
        for row in body["robots"]:
            table.add_row(row["name"], row["architecture"], str(row["dof"]), row["description"])
        stdout.print(table)

    emit({"robots": rows}, None, as_json, human)


@app.command("show")
@handles_input_errors
def show_command(robot: RobotArg, as_json: JsonOpt = False) -> None:
    """Print the validated description of a robot (SI units, defaults filled in)."""
    r = robot_from(robot)
    emit(r.describe(), r.name, as_json, print_mapping)


@app.command("ik")
@handles_input_errors
def ik_command(robot: RobotArg, pose: PoseOpt, as_json: JsonOpt = False) -> None:
    """Inverse kinematics: the joint coordinates of a pose, and which limits it respects."""
    r = robot_from(robot)
    p = parse_pose(pose, r.task_space)
    if hasattr(r, "inverse_kinematics_report"):
        # Families whose IK is not a single joint vector (e.g. the linapod's arrangements).
        payload, ok = r.inverse_kinematics_report(p)
        emit(payload, r.name, as_json, print_mapping)
        finish(ok)
        return
    _holonomic(r, "ik")
    ik = r.inverse_kinematics(p)
    limits = {k: bool(v) for k, v in r.limit_checks(p, ik).items()}
    reachable = bool(ik.reachable)
    violated = [k for k, ok in limits.items() if not ok]
    if not reachable:
        status = "unreachable: the inverse kinematics has no real solution"
    elif violated:
        status = "unreachable: violates " + ", ".join(violated)
    else:
        status = "ok"
    emit({"status": status, "pose": p.to_json(), "joints": ik.joints, "limits": limits}, r.name, as_json, print_mapping)
    finish(status == "ok")


@app.command("fk")
@handles_input_errors
def fk_command(
    robot: RobotArg,
    joints: Annotated[str, typer.Option("--joints", help="Joint coordinates (SI) as a JSON list or @file.json.")],
    guess: Annotated[Optional[str], typer.Option("--guess", help="Initial pose (default: the robot's home).")] = None,
    tol: Annotated[float, typer.Option(help="Tolerance on joint errors, relative to the characteristic length.")] = 1e-12,
    max_iter: Annotated[int, typer.Option(help="Maximum Newton iterations.")] = 50,
    all_solutions: Annotated[
        bool, typer.Option("--all", help="Every assembly mode (all solutions), not Newton from a guess.")
    ] = False,
    mode: Annotated[
        Optional[str], typer.Option("--mode", help="Switched robots: the mode (e.g. locked-1-2 of the 4-bRRPS).")
    ] = None,
    as_json: JsonOpt = False,
) -> None:
    """Forward kinematics by damped Newton from a guess, or every assembly mode with --all."""
    parent = robot_from(robot)
    r = _holonomic(parent, "fk", mode)
    q = parse_joints(joints, r.n_joints)
    if all_solutions:
        if not hasattr(r, "forward_kinematics_all_report"):
            fail_input(f"{parent.name} ({parent.architecture}) has no all-solutions forward kinematics yet")
        payload, ok = r.forward_kinematics_all_report(q)
        if mode is not None:
            payload = {"mode": mode, **payload}
        emit(payload, parent.name, as_json, print_mapping)
        finish(ok)
        return
    start = parse_pose(guess, r.task_space, "guess") if guess else None
    fk = r.forward_kinematics(q, start, tol=tol, max_iter=max_iter)
    converged = bool(fk.converged)
    status = "ok" if converged else f"not converged: residual {float(fk.residual):.3g} after {int(fk.iterations)} iterations"
    body = {
        "status": status,
        "converged": converged,
        "pose": fk.pose.to_json(),
        "residual": float(fk.residual),
        "iterations": int(fk.iterations),
    }
    if mode is not None:
        body["mode"] = mode
    emit(body, parent.name, as_json, print_mapping)
    finish(converged)


@app.command("jacobian")
@handles_input_errors
def jacobian_command(robot: RobotArg, pose: PoseOpt, as_json: JsonOpt = False) -> None:
    """Inverse kinematic Jacobian (joint rates per platform twist; rows [g_i, (R b_i) x g_i] for leg robots)."""
    r = _holonomic(robot_from(robot), "jacobian")
    p = parse_pose(pose, r.task_space)
    emit({"pose": p.to_json(), "inverse_jacobian": r.inverse_jacobian(p)}, r.name, as_json, print_mapping)


@app.command("singularity")
@handles_input_errors
def singularity_command(
    robot: RobotArg,
    pose: Annotated[Optional[str], typer.Option("--pose", help="Pose: JSON or @file.json (see docs/cli.md).")] = None,
    characteristic_length: Annotated[
        Optional[float], typer.Option(help="Length (m) homogenising rotational columns (default: the robot's).")
    ] = None,
    points: Annotated[
        Optional[str], typer.Option("--points", help="Redundant robots: one configuration {point: coordinates} (file or JSON).")
    ] = None,
    path: Annotated[Optional[str], typer.Option("--path", help="Redundant robots: a JSON list of configurations.")] = None,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="With --path: PNG of the measures along the path.")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Determinant, inverse condition number and smallest singular value of the homogenised Jacobian."""
    r = robot_from(robot)
    if points is not None or path is not None:
        from parakin.cli.rigidity import points_payload

        emit(points_payload(r, points, path, plot), r.name, as_json, print_mapping)
        return
    if pose is None:
        fail_input("--pose is required (or --points/--path for the redundant robots)")
    if characteristic_length is not None and not characteristic_length > 0:
        fail_input(f"--characteristic-length must be positive, got {characteristic_length}")
    p = parse_pose(pose, r.task_space)
    payload: dict[str, Any] = {"pose": p.to_json()}
    if hasattr(r, "singularity_report"):
        # Families with their own measures (det M of the 3-nSPU, internal singularities of H4...).
        payload.update(r.singularity_report(p, characteristic_length))
    else:
        _holonomic(r, "singularity")
        payload["measures"] = singularity_measures(r, p, characteristic_length).to_json()
    emit(payload, r.name, as_json, print_mapping)


from parakin.cli import controllability as _controllability  # noqa: E402,F401  (registers `controllability`)
from parakin.cli import dynamics as _dynamics  # noqa: E402,F401  (registers `cycle`)
from parakin.cli import examples as _examples  # noqa: E402,F401  (registers `examples`)
from parakin.cli import maneuver as _maneuver  # noqa: E402,F401  (registers `maneuver`)
from parakin.cli import plan as _plan  # noqa: E402,F401  (registers `plan`)
from parakin.cli import report as _report  # noqa: E402,F401  (registers `report`)
from parakin.cli import rigidity as _rigidity  # noqa: E402,F401  (registers `rigidity`)
from parakin.cli import roadmap as _roadmap  # noqa: E402,F401  (registers `roadmap`)
from parakin.cli import tour as _tour  # noqa: E402,F401  (registers `tour`)
from parakin.cli import workspace as _workspace  # noqa: E402,F401  (registers `workspace`)


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    main()
