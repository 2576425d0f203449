"""Report sections of the reconfigurable nbRRPS robots (thesis ch. 3, seed ``000_da51c03f9b928e57.txt``).

One section: a maneuver of sec. 3.3 (Alg. 3.1 BestViaPose) that turns the
platform about ``z`` at the centre of the sampling region of sec. 3.6, a motion
no single clutch mode can make with fixed leg lengths: the robot reaches it by
locking one pair of clutches, moving to the via pose, switching to another pair
and moving on. The maneuver is planned by :func:`parakin.planning.maneuvers.best_via_pose`,
turned into the actuator program and re-simulated by forward-kinematics
tracking (:func:`parakin.planning.roadmap.execute_steps`, independent of the
planner), as ``parakin plan ROBOT --method maneuver`` does. The page shows the
re-simulated motion (legs whose clutch is engaged in red), the leg lengths with
the strokes, and why each of the candidate locking sequences was kept or
rejected.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.report.figures import line_figure, scene_figure
from parakin.report.sections import register_section

#: The yaw of the demonstrated turn (rad): the edge of the thesis' sampling region (sec. 3.6).
YAW = 0.05
#: Samples per motion of the re-simulation (as ``parakin plan``) and frames of the animation.
SAMPLES = 40
ANIMATION_FRAMES = 41


def region_centre(robot: Any) -> Pose:
    """The centre of the robot's sampling region (absolute pose, ``R = Rz Ry Rx`` of the rpy offsets)."""
    centre = robot.sampling_offsets.mean(axis=1)
    return Pose(robot.home.position + centre[:3], rpy_to_matrix(centre[3:]) @ robot.home.rotation)


def execution_scene(robot: Any, run: Any, frames: int = ANIMATION_FRAMES) -> tuple[dict[str, Any], np.ndarray]:
    """Scene frames of a re-simulated program: base and platform polygons, legs by clutch state.

    Returns the scene and the sample index of each frame.
    """
    n = robot.n_legs
    idx = np.unique(np.linspace(0, len(run.motion) - 1, frames).round().astype(int))
    base = np.asarray(robot.base_points, float)
    ring = np.stack([base, np.roll(base, -1, axis=0)], axis=1)
    worlds = robot.legs(Pose(run.poses.position[idx], run.poses.rotation[idx]))[3]  # (frames, n, 3)
    out = []
    for k, world in zip(idx, worlds):
        locked = [i - 1 for i in run.steps[int(run.motion[k])]["locked"]]
        free = [i for i in range(n) if i not in locked]
        legs = np.stack([base, world], axis=1)
        out.append({
            "label": f"sample {k}",
            "points": {"base joints": base, "platform joints": world},
            "segments": {"legs, clutch engaged": legs[locked], "legs, clutch released": legs[free],
                         "base": ring, "platform": np.stack([world, np.roll(world, -1, axis=0)], axis=1)},
        })
    note = ("The re-simulated maneuver: legs whose clutch is engaged in the current motion, and those released "
            "(their first revolute joint turns).")
    return {"frames": out, "slider": "sample", "note": note}, idx


def maneuver_section(robot: Any, options: Any) -> list[dict[str, Any]]:
    """The sec. 3.3 maneuver that turns the platform by :data:`YAW` at the centre of the sampling region."""
    from parakin.planning.maneuvers import REASONS, best_via_pose
    from parakin.planning.roadmap import Leg, execute_steps, pose_errors, program
    from parakin.report.scene import validate_scene

    start = region_centre(robot)
    goal = Pose(start.position, rpy_to_matrix(np.array([0.0, 0.0, YAW])) @ start.rotation)
    m = best_via_pose(robot, start, goal)
    rows = []
    for k, (first, second) in enumerate(m.batch.sequences):
        valid = bool(m.batch.valid[k])
        cost = float(m.batch.cost[k]) if valid else float("nan")
        rows.append([" & ".join(str(i + 1) for i in first), " & ".join(str(i + 1) for i in second),
                     "yes" + (" (best)" if k == m.best else "") if valid else "no",
                     "-" if valid else REASONS[int(m.batch.reason[k])], f"{cost:.4g}" if valid else "-"])
    params = {
        "start": start.to_json(), "goal (turned about z)": goal.to_json(), "yaw (rad)": YAW,
        "samples per motion (re-simulation)": SAMPLES, "animation frames": ANIMATION_FRAMES,
        "command": "parakin plan ROBOT --method maneuver --from START --to GOAL --json",
    }
    table = {"columns": ["locked first", "locked second", "valid", "rejected because", "cost 1/n (3.25)"],
             "rows": rows}
    title = "Sec. 3.3: a maneuver that turns the platform"
    if not m.found:
        note = (f"No valid maneuver from the centre of the sampling region to the same pose turned by {YAW} rad "
                "about z: every locking sequence was rejected (table).")
        return [{"title": title, "note": note, "parameters": params, "figures": [], "table": table}]
    first, second = m.batch.sequences[m.best]
    run = execute_steps(robot, start, program(robot, [Leg(start, goal, m.via, first, second, m.cost)]), SAMPLES)
    position_error, orientation_error = pose_errors(run.reached, goal)
    scene, idx = execution_scene(robot, run)
    anim = scene_figure(validate_scene(scene, robot.name), f"{robot.name}: maneuver via pose",
                        slider_values=idx, slider_prefix="sample ")
    samples = np.arange(len(run.motion))
    legs = {f"l{i + 1}": run.lengths[:, i] for i in range(robot.n_legs)}
    strokes = sorted({float(v) for v in np.concatenate([robot.stroke_min, robot.stroke_max]) if np.isfinite(v)})
    switch = float(np.flatnonzero(run.motion == 1)[0]) - 0.5 if (run.motion == 1).any() else None
    leg_fig = line_figure(samples, legs, f"{robot.name}: leg lengths of the maneuver", "sample", "leg length (m)",
                          hlines=[(v, "stroke") for v in strokes],
                          vlines=[(switch, "clutches switched at the via pose")] if switch is not None else None)
    note = (f"Alg. 3.1 over the {len(m.batch.sequences)} locking sequences; the best one locks legs "
            f"{' & '.join(str(i + 1) for i in first)} to the via pose, then {' & '.join(str(i + 1) for i in second)}. "
            f"Re-simulated by FK tracking ({SAMPLES} samples per motion, clutches engaged at the angles the legs have "
            f"when each motion starts): {'every motion tracked' if run.ok else 'a motion failed or jumped branch'}, "
            f"final error {position_error:.2g} m and {orientation_error:.2g} rad.")
    slug = robot.name
    return [{
        "title": title,
        "note": note,
        "parameters": params,
        "figures": [
            {"id": f"maneuver-{slug}", "figure": anim, "kind": "3d"},
            {"id": f"legs-{slug}", "figure": leg_fig, "kind": "2d"},
        ],
        "table": table,
    }]


register_section("nbrrps", maneuver_section)
