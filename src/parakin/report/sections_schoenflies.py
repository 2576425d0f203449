"""Report sections of the Schoenflies robots H4, I4 and Par4 (seed ``002_5d8f96ce2ad845c4.txt``).

* **Assembly modes** (seed 002 sec. 3.2): every forward-kinematics solution of
  one joint vector, by the degree-8 eliminant (:meth:`forward_kinematics_all_report`,
  as ``parakin fk ROBOT --all``): the table of all modes, complex ones included,
  and a 3-D view with one slider position per real mode. The joints are those
  of eq. (33) for ``h4-example`` (the seed's own example) and the inverse
  kinematics of a pose of the workspace for the other robots.
* **Conditioning** (seed 002 sec. 3.6): the condition number of the
  homogenised inverse Jacobian (:func:`parakin.robots.schoenflies.condition_number`)
  over the ``x-y`` square of the documented workspace at the middle height and
  ``theta = 0``, on a reduced grid.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.geometry.pose import Pose
from parakin.report.figures import scene_figure
from parakin.report.sections import register_section

#: Seed 002 eq. (33): the joints of the sec. 3.2.2 example (mm) of ``h4-example``.
SEED_JOINTS_MM = (13.021, -7.488, 9.679, 15.770)
#: Grid of the conditioning map (points per axis).
GRID = 41


def _reference_joints(robot: Any) -> tuple[np.ndarray, str]:
    """The joint vector whose assembly modes are shown, and where it comes from."""
    if robot.name == "h4-example":
        return np.array(SEED_JOINTS_MM) * 1e-3, "the joints of seed 002 eq. (33) (the sec. 3.2.2 example)"
    ws = robot.geometry.workspace
    lo, hi = np.array([ws[k][0] for k in "xyz"]), np.array([ws[k][1] for k in "xyz"])
    pose = Pose.schoenflies(lo + 0.6 * (hi - lo), 0.3)
    x, y, z = (1e3 * pose.position).tolist()
    where = f"the inverse kinematics of the pose x, y, z = ({x:.2f}, {y:.2f}, {z:.2f}) mm, theta = 0.3 rad"
    return robot.inverse_kinematics(pose).joints, where


def _mode_frame(robot: Any, position: np.ndarray, theta: float, label: str) -> dict[str, Any]:
    details = robot.inverse_kinematics(Pose.schoenflies(position, theta)).details
    a, b = np.asarray(details["actuator_points"], float), np.asarray(details["platform_points"], float)
    return {
        "label": label,
        "points": {"actuators A_i": a, "plate joints B_i": b},
        "segments": {"rods": np.stack([a, b], axis=1), "plate": np.stack([b, np.roll(b, -1, axis=0)], axis=1)},
    }


def assembly_modes_section(robot: Any) -> dict[str, Any]:
    """All assembly modes of one joint vector (seed 002 sec. 3.2)."""
    q, origin = _reference_joints(robot)
    payload, complete = robot.forward_kinematics_all_report(q)
    rows, frames = [], []
    for k, s in enumerate(payload["solutions"]):
        p = s["pose"]
        rows.append([k + 1, "real" if s["real"] else "complex", *(f"{1e3 * v:.3f}" for v in p["position"]),
                     f"{p['theta']:.4f}", f"{s['residual']:.1e}",
                     f"{s['condition']:.3g}" if s.get("condition") is not None else "-"])
        if s["real"]:
            frames.append(_mode_frame(robot, np.array(p["position"]), float(p["theta"]), f"mode {k + 1}"))
    note = (f"Every solution of the forward kinematics for {origin}, by the degree-{payload.get('degree', 8)} "
            f"eliminant in T = tan(theta/2) with certified complex roots and Newton polishing on the rod "
            f"equations: {payload['count']} solutions, {payload['real_count']} real; complete: {complete}. "
            "Complex modes are listed with the real parts of their coordinates.")
    figures = []
    if frames:
        scene = {"frames": frames, "slider": "assembly mode",
                 "note": "One slider position per real assembly mode: motors A_i, rods, plate joints B_i."}
        from parakin.report.scene import validate_scene

        modes = [k + 1 for k, s in enumerate(payload["solutions"]) if s["real"]]
        fig = scene_figure(validate_scene(scene, robot.name), f"{robot.name}: real assembly modes",
                           slider_values=modes, slider_prefix="mode ")
        figures.append({"id": f"modes-{robot.name}", "figure": fig, "kind": "3d"})
    return {
        "title": "Seed 002 sec. 3.2: every assembly mode",
        "note": note,
        "parameters": {"joints (m)": [float(v) for v in q], "command": "parakin fk ROBOT --joints Q --all --json"},
        "figures": figures,
        "table": {"columns": ["mode", "kind", "x (mm)", "y (mm)", "z (mm)", "theta (rad)", "rod residual (m)",
                              "condition"], "rows": rows},
    }


def conditioning_section(robot: Any, grid: int = GRID) -> dict[str, Any]:
    """The condition number over the x-y square of the workspace at mid height, theta = 0 (seed 002 sec. 3.6)."""
    from parakin.robots import schoenflies as S

    geometry = robot.geometry
    ws = geometry.workspace
    xs, ys = np.linspace(*ws["x"], grid), np.linspace(*ws["y"], grid)
    z = 0.5 * (ws["z"][0] + ws["z"][1])
    X, Y = np.meshgrid(xs, ys)
    poses = np.stack([X, Y, np.full_like(X, z), np.zeros_like(X)], axis=-1)
    _, reachable = S.inverse_kinematics(geometry, poses)
    with np.errstate(all="ignore"):
        cond = np.where(reachable, S.condition_number(geometry, poses), np.nan)
    finite = np.isfinite(cond)
    shown = np.where(finite, np.log10(cond), np.nan)
    fig = {
        "data": [{"type": "heatmap", "x": (1e3 * xs).tolist(), "y": (1e3 * ys).tolist(),
                  "z": [[None if not np.isfinite(v) else float(v) for v in row] for row in shown],
                  "colorscale": "Viridis", "colorbar": {"title": {"text": "log10 cond"}}}],
        "layout": {"title": {"text": f"{robot.name}: condition number at z = {1e3 * z:.1f} mm, theta = 0"},
                   "xaxis": {"title": {"text": "x (mm)"}}, "yaxis": {"title": {"text": "y (mm)"}, "scaleanchor": "x"},
                   "margin": {"l": 60, "r": 20, "t": 40, "b": 50}},
    }
    best = float(np.nanmin(cond)) if finite.any() else float("nan")
    worst = float(np.nanmax(cond)) if finite.any() else float("nan")
    note = (f"2-norm condition number of J^-1 diag(1, 1, 1, 1/L), L = {robot.characteristic_length * 1e3:.3g} mm "
            f"(seed 002 sec. 3.6.1), on a {grid} x {grid} grid over the documented workspace; unreachable poses "
            f"blank. Reachable: {int(finite.sum())} of {finite.size}; condition from {best:.3g} to {worst:.3g}.")
    return {
        "title": "Seed 002 sec. 3.6: conditioning over the workspace",
        "note": note,
        "parameters": {"grid": grid, "z (m)": z, "theta (rad)": 0.0,
                       "characteristic length (m)": robot.characteristic_length},
        "figures": [{"id": f"condition-{robot.name}", "figure": fig, "kind": "2d"}],
    }


def schoenflies_sections(robot: Any, options: Any) -> list[dict[str, Any]]:
    """The assembly modes and the conditioning map of an H4, I4 or Par4 (seed 002 secs. 3.2, 3.6)."""
    return [assembly_modes_section(robot), conditioning_section(robot)]


for _arch in ("h4", "i4", "par4"):
    register_section(_arch, schoenflies_sections)
