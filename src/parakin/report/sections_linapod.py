"""Report section of the linapod: the Fig. 2.3 rack sequence (thesis sec. 2.3, seed ``000_da51c03f9b928e57.txt``).

The caption's five rack moves (:func:`parakin.examples.linapod.fig23_moves`) from
:data:`parakin.examples.linapod.FIG23_START`, re-simulated under the hooking rules and tracked by
:func:`parakin.planning.rack_sequences.kinetostatic_check` (the platform's assembly mode followed
continuously, the leg-line singularity measure at each state). Drawn for the catalog ``linapod``
(the instance of docs/robots/linapod.md); other linapod files get the same moves when they apply.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.report.figures import line_figure, scene_figure
from parakin.report.sections import register_section

ROMAN = ("I", "II", "III", "IV", "V", "VI")


def linapod_sections(robot: Any, options: Any) -> list[dict[str, Any]]:
    """The Fig. 2.3 sequence as an animation over its states, and the singularity measure per state."""
    from parakin.examples.linapod import FIG23_GOAL, FIG23_START, fig23_moves
    from parakin.planning.rack_sequences import RackPlan, kinetostatic_check, simulate
    from parakin.report.scene import validate_scene

    moves = fig23_moves(robot)
    states = simulate(robot, FIG23_START, moves)
    checked = kinetostatic_check(robot, RackPlan("fig-2.3", "ok" if states[-1] == FIG23_GOAL else "failed",
                                                 states, moves))
    frames = []
    for k, (state, pose) in enumerate(zip(checked.states, checked.poses)):
        u = robot.universal_joint_centres(state)
        if pose is None:
            raise RuntimeError(f"state {k}: the platform could not be tracked (a singularity on the way)")
        s = pose.position + robot.platform_points @ pose.rotation.T
        ring = np.stack([s, np.roll(s, -1, axis=0)], axis=1)
        label = "start" if k == 0 else f"after move {k}: rack {moves[k - 1][0]} by {moves[k - 1][1] * 1e3:+.0f} mm"
        frames.append({"label": f"state {k} ({label})", "points": {"U joints (housings)": u},
                       "segments": {"legs": np.stack([u, s], axis=1), "platform": ring}})
    scene = validate_scene({"frames": frames, "slider": "state", "note": ""}, robot.name)
    anim = scene_figure(scene, f"{robot.name}: Fig. 2.3 sequence", slider_values=np.arange(len(frames)),
                        slider_prefix="state ")
    measure = line_figure(np.arange(len(frames)), {"leg-line measure": checked.singularity_measures},
                          f"{robot.name}: singularity measure per state", "state", "sigma_min / sigma_max",
                          hlines=[(float(robot.singular_tolerance), "singular_tolerance")], mode="lines+markers")
    rows = [[k, "start" if k == 0 else f"rack {moves[k - 1][0]} by {moves[k - 1][1] * 1e3:+.1f} mm",
             " ".join(f"{ROMAN[i]}:{r}{'' if r == 'X' else f'{j:+d}'}" for i, (r, j) in enumerate(st.to_json()["housings"])),
             f"{m:.3g}"] for k, (st, m) in enumerate(zip(checked.states, checked.singularity_measures))]
    return [{
        "title": "Fig. 2.3: moving housing II onto rack II",
        "note": ("Thesis sec. 2.3, Fig. 2.3: the caption's five rack moves from its start state, re-simulated under "
                 "the hooking rules (parakin.planning.rack_sequences.simulate), with the platform tracked "
                 "continuously along each rack motion (kinetostatic_check, Newton continuation in half-pitch "
                 f"steps). {len(states)} states, {len(moves)} transitions; reaches the Fig. 2.3 target: "
                 f"{states[-1] == FIG23_GOAL}; singular states: {checked.singular_states or 'none'}."),
        "parameters": {"start": FIG23_START.to_json(), "goal": FIG23_GOAL.to_json(),
                       "moves (rack, m)": [[r, float(d)] for r, d in moves], "pitch (m)": float(robot.pitch),
                       "singular_tolerance": float(robot.singular_tolerance), "substeps per hook": 2,
                       "command": "parakin plan linapod --from START --to GOAL --strategy shortest --json"},
        "figures": [{"id": "maneuver-fig23", "figure": anim, "kind": "3d"},
                    {"id": "measure-fig23", "figure": measure, "kind": "2d"}],
        "table": {"columns": ["state", "move", "housings (rack, hook)", "singularity measure"], "rows": rows},
    }]


register_section("linapod", linapod_sections)
