"""``parakin cycle``: the Adept pick-and-place cycle of seed 001 sec. V, its time and torques.

The plate runs the Adept path (25 mm up, 305 mm across, 25 mm down and back)
centred at the robot's home pose with the time-optimal law under the limits;
a Par4 gets its actuator torques from the dynamic model of seed 001 eq. (35)
(:func:`parakin.planning.pick_and_place.cycle_report`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from parakin.cli.common import emit, fail_input, finish, handles_input_errors, robot_from, stdout
from parakin.cli.main import app
from parakin.planning.pick_and_place import cycle_report


def _human(body: dict[str, Any]) -> None:
    par = body["parameters"]
    stdout.print(f"{body['robot']}: Adept cycle at v_max = {par['vmax']} m/s, a_max = {par['amax']} m/s^2"
                 + (f", j_max = {par['jmax']} m/s^3" if par["jmax"] else "") + f" ({par['time_law']})")
    stdout.print(f"  status: {body['status']}")
    stdout.print(f"  cycle time (round trip): {body['cycle_time']:.4f} s")
    if body.get("paper"):
        stdout.print(f"  measured on the prototype (seed 001 sec. V): {body['paper']['measured_cycle_time']} s")
    if body["peak_torque"] is not None:
        stdout.print("  peak torque per actuator (N m): " + ", ".join(f"{x:.2f}" for x in body["peak_torque"]))
    else:
        stdout.print("  peak torque: no dynamic model for this robot (Par4 only)")
    if "files" in body:
        stdout.print(f"  plot: {body['files']['png']}")


@app.command("cycle")
@handles_input_errors
def cycle_command(
    robot: Annotated[str, typer.Argument(help="A catalog name (see `parakin robots`) or a path to a robot YAML file.")],
    vmax: Annotated[float, typer.Option("--vmax", help="Path speed limit (m/s).")],
    amax: Annotated[float, typer.Option("--amax", help="Acceleration-norm limit (m/s^2).")],
    jmax: Annotated[Optional[float], typer.Option("--jmax", help="Jerk limit (m/s^3); stop-and-go path.")] = None,
    blend_radius: Annotated[
        Optional[float],
        typer.Option("--blend-radius", help="Corner arcs (m, 0 to 0.025); default 0.0125, or 0 with --jmax."),
    ] = None,
    samples: Annotated[int, typer.Option("--samples", help="Samples of the round trip (uniform in time).")] = 401,
    theta: Annotated[float, typer.Option("--theta", help="Constant tool angle along the cycle (rad).")] = 0.0,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="Write the path and torques as a PNG file.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")] = False,
) -> None:
    """Cycle time and peak actuator torques of the Adept cycle (seed 001 sec. V); exit 1 if out of reach."""
    r = robot_from(robot)
    geometry = getattr(r, "geometry", None)
    from parakin.robots.schoenflies import SchoenfliesRobot

    if not isinstance(geometry, SchoenfliesRobot):
        fail_input(f"`cycle` needs a four-rod Schoenflies robot (h4, i4, par4); {r.name} is {r.architecture}")
    for name, value in (("--vmax", vmax), ("--amax", amax), ("--jmax", jmax)):
        if value is not None and not value > 0:
            fail_input(f"{name} must be positive, got {value}")
    if blend_radius is not None and not 0 <= blend_radius <= 0.025:
        fail_input(f"--blend-radius must be in [0, 0.025] m, got {blend_radius}")
    if jmax is not None and blend_radius:
        fail_input(f"--jmax needs the stop-and-go path (--blend-radius 0), got --blend-radius {blend_radius}")
    if samples < 3:
        fail_input(f"--samples must be >= 3, got {samples}")
    report = cycle_report(geometry, vmax, amax, jmax, blend_radius=blend_radius, n_samples=samples, theta=theta)
    report.pop("robot")
    if plot is not None:
        from parakin.viz.dynamics_figures import plot_cycle_torques

        report["files"] = {"png": str(plot_cycle_torques([{**report, "robot": r.name}], plot))}
    emit(report, r.name, as_json, _human)
    finish(report["reachable"])
