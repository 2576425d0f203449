"""Report sections of the nS-2UPS orienting robots (thesis ch. 8, seed ``000_da51c03f9b928e57.txt``).

* ``ns2ups-bilinear`` (the bilinear arrangement of sec. 7.3): the three-move
  bilinear maneuver of the sec. 8.2 example;
* any other ``ns2ups`` robot: the three maneuvers of the sec. 8.6 example
  (three-move, two-move, one-move between ``q_I`` and ``q_F``). They reach
  ``q_F`` in closed form but cross ``det J = 0`` (docs/robots/ns2ups.md): the
  page plots the normalised ``det J`` along each plan and marks where it
  changes sign and where the independent integration of the leg rates stopped.

Each maneuver is planned through :func:`parakin.planning.orienting.plan_maneuver`
(301 samples, as ``parakin plan``); the animation shows every 10th sample.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.geometry import quat_conjugate
from parakin.geometry.rotations import quat_to_matrix, rotate_points
from parakin.report.figures import line_figure, scene_figure
from parakin.report.sections import register_section

#: Seed 000 sec. 8.2: the printed quaternions are bilinear states p (the platform is at q = p*).
P_I_82 = np.array([0.9537, 0.2300, -0.1835, 0.0624])
P_F_82 = np.array([0.9537, 0.1835, -0.2300, -0.0624])
#: Seed 000 sec. 8.6: initial and final platform orientations of the example.
Q_I_86 = np.array([0.9355, 0.0233, -0.2188, 0.2765])
Q_F_86 = np.array([0.9664, 0.2543, 0.0335, -0.0188])
#: Samples of each plan (as ``parakin plan``) and frames of the animation.
N_SAMPLES = 301
ANIMATION_FRAMES = 31


def _unit(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q)


def orientation_scene(robot: Any, plan: Any, frames: int = ANIMATION_FRAMES) -> tuple[dict[str, Any], np.ndarray]:
    """Scene frames of a plan: legs ``a_i -> R b_i^e``, the platform frame axes, the disk direction ``r_hat``.

    Returns the scene and the sample times of its frames.
    """
    idx = np.unique(np.linspace(0, len(plan.t) - 1, frames).round().astype(int))
    q = plan.quaternion[idx]
    R = quat_to_matrix(q)  # (n, 3, 3)
    L = float(robot.characteristic_length or 1.0)
    b = rotate_points(R, robot.platform_points)  # (n, 2, 3)
    a = np.broadcast_to(robot.base_points, b.shape)
    zero = np.zeros(3)
    out = []
    for k, n in enumerate(idx):
        axes = np.stack([np.stack([zero, 0.6 * L * R[k][:, j]]) for j in range(3)])
        out.append({
            "label": f"t = {plan.t[n]:.3f} s",
            "points": {"base joints a_i": np.asarray(robot.base_points, float), "platform joints R b_i": b[k]},
            "segments": {"legs": np.stack([a[k], b[k]], axis=1), "platform axes": axes,
                         "r_hat (disk)": np.stack([[zero, 0.8 * L * np.asarray(robot.r_hat, float)]])},
        })
    note = "Platform frame axes (length 0.6 L), legs and the fixed disk direction r_hat (0.8 L)."
    return {"frames": out, "slider": "time", "note": note}, plan.t[idx]


def _crossings(t: np.ndarray, det: np.ndarray) -> list[float]:
    s = np.sign(det)
    k = np.nonzero(s[:-1] * s[1:] < 0)[0]
    # Linear interpolation of the zero between the two samples.
    return [float(t[i] - det[i] * (t[i + 1] - t[i]) / (det[i + 1] - det[i])) for i in k]


def maneuver_section(robot: Any, plans: list[Any], title: str, slug: str, intro: str,
                     parameters: dict[str, Any]) -> dict[str, Any]:
    """One section: the animation of the first plan, leg lengths and normalised det J of all of them."""
    from parakin.report.scene import validate_scene

    scene, times = orientation_scene(robot, plans[0])
    scene = validate_scene(scene, robot.name)
    anim = scene_figure(scene, f"{robot.name}: {plans[0].method}", slider_values=times, slider_prefix="t (s) = ")
    legs: dict[str, Any] = {}
    dets: dict[str, Any] = {}
    rows = []
    crossings: list[float] = []
    stops: list[tuple[float, float]] = []
    t = plans[0].t
    for p in plans:
        for i in range(p.leg_lengths.shape[1]):
            legs[f"{p.method}: l{i + 1}"] = (p.t, p.leg_lengths[:, i])
        det = robot.singularity_measures(p.quaternion).det
        dets[p.method] = (p.t, det)
        cross = _crossings(p.t, det)
        crossings += cross
        if np.isfinite(p.integrated_until) and p.integrated_until < p.t[-1] - 1e-9:
            stops.append((float(p.integrated_until), float(np.interp(p.integrated_until, p.t, det))))
        rows.append([p.method, p.status, ", ".join(p.issues) or "-", f"{p.closed_form_error:.2g}",
                     f"{p.orientation_error:.3g}", f"{p.integrated_until:.3g}",
                     ", ".join(f"{c:.3f}" for c in cross) or "none",
                     " / ".join(f"{lo:.3f}-{hi:.3f}" for lo, hi in zip(p.leg_lengths.min(0), p.leg_lengths.max(0)))])
    strokes = np.asarray(robot.strokes, float)
    hl = [(float(v), "stroke") for v in np.unique(strokes)]
    leg_fig = line_figure(t, legs, f"{robot.name}: leg lengths", "t (s)", f"leg length ({robot.units})", hlines=hl)
    det_fig = line_figure(t, dets, f"{robot.name}: normalised det J along the plans", "t (s)", "det J / L^2",
                          hlines=[(0.0, "singular")],
                          markers={"det J = 0 (crossing)": (crossings, np.zeros(len(crossings))),
                                   "the integration of the leg rates stops": ([x for x, _ in stops], [y for _, y in stops])})
    return {
        "title": title,
        "note": intro,
        "parameters": parameters,
        "figures": [
            {"id": f"maneuver-{slug}", "figure": anim, "kind": "3d"},
            {"id": f"legs-{slug}", "figure": leg_fig, "kind": "2d"},
            {"id": f"det-{slug}", "figure": det_fig, "kind": "2d"},
        ],
        "table": {"columns": ["method", "status", "issues", "closed-form error (rad)", "integration error (rad)",
                              "integrated until (s)", "det J = 0 at t (s)", "leg ranges l1 / l2"],
                  "rows": rows},
    }


def ns2ups_sections(robot: Any, options: Any) -> list[dict[str, Any]]:
    """The sec. 8.2 maneuver (bilinear arrangement) or the sec. 8.6 maneuvers (seed 000, ch. 8)."""
    from parakin.planning.orienting import plan_maneuver
    from parakin.robots.ns2ups_bilinear import is_bilinear_arrangement

    common = {"samples per plan": N_SAMPLES, "move duration (s)": 1.0, "animation frames": ANIMATION_FRAMES}
    if is_bilinear_arrangement(robot):
        qi, qf = _unit(quat_conjugate(P_I_82)), _unit(quat_conjugate(P_F_82))
        plan = plan_maneuver(robot, qi, qf, "three-move-bilinear", n_samples=N_SAMPLES)
        intro = ("Thesis sec. 8.2: the three-move maneuver of the bilinear model (eq. (8.5)). The printed "
                 "quaternions are bilinear states p; the platform moves from q_I = p_I* to q_F = p_F* "
                 "(docs/robots/ns2ups.md). Planned by parakin.planning.orienting.plan_maneuver and verified by "
                 "integrating the planned leg rates.")
        params = {"method": "three-move-bilinear", "p_I (printed)": P_I_82.tolist(), "p_F (printed)": P_F_82.tolist(),
                  "gamma": plan.parameters.get("gamma"), "omega": plan.parameters.get("omega"), **common,
                  "command": "parakin plan ns2ups-bilinear --method three-move-bilinear --from q_I --to q_F --json"}
        return [maneuver_section(robot, [plan], "Sec. 8.2: three-move bilinear maneuver", "82", intro, params)]
    plans = [plan_maneuver(robot, Q_I_86, Q_F_86, m, n_samples=N_SAMPLES) for m in ("two-move", "three-move", "one-move")]
    intro = ("Thesis sec. 8.6: the three maneuvers from q_I to q_F (the animation shows the two-move one). "
             "Every closed form reaches q_F, but det J changes sign along each path: the plans cross a "
             "singularity (leg 1 near 1 - k, Type I), where the leg rates no longer determine the motion, so the "
             "independent integration of the planned leg rates stops at (or soon after) a crossing (diamonds; the "
             "table gives where) and the plans are not-reached / near-singularity (the "
             "thesis, sec. 8.1, notes that its planners ignore singularities).")
    params = {"q_I": Q_I_86.tolist(), "q_F": Q_F_86.tolist(), "methods": [p.method for p in plans], **common,
              "command": "parakin plan ns2ups --method two-move --from q_I --to q_F --json"}
    return [maneuver_section(robot, plans, "Sec. 8.6: three maneuvers crossing a singularity", "86", intro, params)]


register_section("ns2ups", ns2ups_sections)
