"""Report section of the Par4: the Adept pick-and-place cycle (seed ``001``, sec. IV-V; ``parakin cycle``).

:func:`parakin.planning.pick_and_place.cycle_report` with the paper's faster limit pair
(3.8 m/s, 130 m/s^2) and the default corner arcs (12.5 mm): the time-optimal time law along the
path and the actuator torques of the simplified model, eq. (35). Sampled at 201 points
(``parakin cycle`` defaults to 401) to keep the page small.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.report.figures import line_figure
from parakin.report.sections import register_section

VMAX, AMAX = 3.8, 130.0
N_SAMPLES = 201


def par4_sections(robot: Any, options: Any) -> list[dict[str, Any]]:
    """Time law (speed, acceleration along the path) and torques of the Adept cycle."""
    from parakin.planning.pick_and_place import cycle_report

    geometry = getattr(robot, "geometry", robot)  # as `parakin cycle`: the four-rod geometry of the robot
    rep = cycle_report(geometry, VMAX, AMAX, n_samples=N_SAMPLES)
    s = rep["samples"]
    t = np.asarray(s["t"])
    pos = np.asarray(s["position"])
    vel = np.gradient(pos, t, axis=0)
    speed = np.linalg.norm(vel, axis=1)
    figures = [{"id": "timelaw-par4", "kind": "2d", "figure": line_figure(
        t, {"x (m)": pos[:, 0], "y (m)": pos[:, 1], "z (m)": pos[:, 2], "speed |v| (m/s, finite differences)": speed},
        f"{robot.name}: Adept cycle time law, cycle time {rep['cycle_time']:.4f} s", "t (s)", "m, m/s",
        hlines=[(VMAX, "vmax")])}]
    if s["torque"] is not None:
        tau = np.asarray(s["torque"])
        figures.append({"id": "torques-par4", "kind": "2d", "figure": line_figure(
            t, {f"actuator {i + 1}": tau[:, i] for i in range(tau.shape[1])},
            f"{robot.name}: actuator torques, seed 001 eq. (35)", "t (s)", "torque (N m)")})
    q = np.asarray(s["joints"])
    figures.append({"id": "joints-par4", "kind": "2d", "figure": line_figure(
        t, {f"q{i + 1}": q[:, i] for i in range(q.shape[1])}, f"{robot.name}: actuator angles", "t (s)", "rad")})
    paper = rep.get("paper") or {}
    rows = [["cycle time (s)", f"{rep['cycle_time']:.4f}"], ["one-way time (s)", f"{rep['one_way_time']:.4f}"],
            ["peak torque per actuator (N m)", ", ".join(f"{v:.3g}" for v in rep["peak_torque"] or [])],
            ["peak joint velocity (rad/s)", ", ".join(f"{v:.3g}" for v in rep["peak_joint_velocity"] or [])]]
    rows += [[f"paper: {k}", str(v)] for k, v in paper.items() if k not in ("explanation",)]
    p = rep["parameters"]
    return [{
        "title": "Adept cycle: time law and torques",
        "note": (f"Status {rep['status']}. The Adept path (25 mm up, 305 mm across, 25 mm down, and back) centred at "
                 "the home pose, time-optimal under |v| <= vmax and |a| <= amax "
                 f"({p['time_law']}); torques {p['torque_model'] or 'not modelled'}. "
                 f"{N_SAMPLES} samples (parakin cycle: 401). {paper.get('explanation', '')}"),
        "parameters": {"vmax (m/s)": VMAX, "amax (m/s^2)": AMAX, "path": p["path"], "samples": N_SAMPLES,
                       "command": f"parakin cycle {robot.name} --vmax {VMAX} --amax {AMAX} --json"},
        "figures": figures,
        "table": {"columns": ["quantity", "value"], "rows": rows},
    }]


register_section("par4", par4_sections)
