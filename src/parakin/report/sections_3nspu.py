"""Report section of the 3-nSPU: the endogenous plans of thesis sec. 6.3 (seed ``000_da51c03f9b928e57.txt``).

Two plans of the thesis example (``parakin.planning.endogenous.thesis_example``: p0 = (0, 0, 25), yaw
-pi/6 to pd = (-0.4, -0.2, 35), yaw -pi/2, h = 2):

* the thesis's own (T = 1): it converges in the planner's model but its path crosses ``det M = 0``
  twice (docs/robots/3nspu.md);
* the singularity-avoiding plan (T = 2, ``--avoid-singularities``), which keeps ``det M`` away from
  zero and verifies against the physical system (6.3) in an open-loop replay.

**Stored warm starts.** Planning from the thesis's initial coefficients takes about 8 s (thesis) and
15 s (avoiding) on one core, too slow for the report. The report therefore starts the same planner
(:func:`parakin.planning.endogenous.nspu_plan`, same options as ``parakin plan 3nspu``) from the
converged Fourier coefficients stored below, so it re-converges in a few iterations and everything
shown is recomputed (the path, leg lengths, det M, the replay). They were computed by::

    python -c "from parakin.report.sections_3nspu import recompute_warm_starts as r; print(r())"

which runs the planner from :func:`parakin.planning.endogenous_cli.initial_coefficients`, as
``parakin plan 3nspu --from ... --to ... [--horizon 2 --avoid-singularities] --json`` does.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.report.figures import line_figure
from parakin.report.sections import register_section

HARMONICS = 2
#: name -> (horizon T, avoid singularities, stored converged coefficients of (6.15)).
PLANS: dict[str, tuple[float, bool, list[float]]] = {
    "thesis (T = 1)": (1.0, False, [
        -0.10515855699274439, -2.2661758794841615, 0.09596563705946094, 1.0374536654736095, -0.8966687417191769,
        0.40452684884154233, -0.7911681037530217, -0.11172223654193303, -0.4704601223120283, -0.44261636636195323,
        0.9834915462464954, 2.100231382470892, 3.7387068243142965, 0.14144320875522215, 0.022491093617699968]),
    "singularity-avoiding (T = 2)": (2.0, True, [
        0.02429628847218664, 0.8853920757854459, 0.8818688198008923, -0.685480275506279, 0.444290658947947,
        0.045381791150004944, 0.7357763197920986, -0.19042189898745282, 0.023565741259326346, 0.512048490223413,
        0.35113947520071254, 0.7215823772855954, 0.9593861674366717, 0.3503702199524216, -0.546947333851157]),
}
#: The thesis plan's open-loop replay stalls near the crossing (several seconds): it is not run here.
REPLAY = {"thesis (T = 1)": False, "singularity-avoiding (T = 2)": True}


def _plan(robot: Any, horizon: float, avoid: bool, initial: Any, replay: bool) -> Any:
    from parakin.planning.endogenous import nspu_plan, thesis_example

    ex = thesis_example()
    return nspu_plan(robot, ex["start"], ex["goal"], HARMONICS, horizon, 1.0, adaptive=True, initial=initial,
                     avoid_singularities=avoid, tol=ex["tol"], replay=replay)


def recompute_warm_starts(robot: Any = None) -> dict[str, list[float]]:
    """The converged coefficients of :data:`PLANS` from the thesis's initial guess (slow: ~25 s)."""
    from parakin.planning.endogenous_cli import initial_coefficients
    from parakin.robots import load_robot

    robot = robot or load_robot("3nspu")
    return {name: _plan(robot, T, avoid, initial_coefficients(HARMONICS, T), False).coefficients.tolist()
            for name, (T, avoid, _) in PLANS.items()}


def nspu_sections(robot: Any, options: Any) -> list[dict[str, Any]]:
    """The thesis sec. 6.3 plan and the singularity-avoiding one: leg lengths and normalised det M."""
    from parakin.planning.endogenous import thesis_example

    ex = thesis_example()
    legs: dict[str, Any] = {}
    dets: dict[str, Any] = {}
    vlines: list[tuple[float, str]] = []
    rows = []
    for name, (T, avoid, coeffs) in PLANS.items():
        res = _plan(robot, T, avoid, np.asarray(coeffs), REPLAY[name])
        if res.status == "diverged" or not res.converged:
            raise RuntimeError(f"{name}: the planner did not converge from the stored warm start "
                               f"({res.status}, E = {res.error:.3g}); recompute it (see the module docstring)")
        tau = res.t / T
        ll = np.asarray(res.extra["leg_lengths"])
        for i in range(ll.shape[1]):
            legs[f"{name}: l{i + 1}"] = (tau, ll[:, i])
        dets[name] = (tau, np.asarray(res.measure))
        vlines += [(float(c) / T, "det M = 0") for c in res.crossings]
        replay = res.extra.get("replay")
        verdict = "not run here" if replay is None else (
            f"{'verified' if replay['verified'] else 'fails'}: error {replay['error']:.3g} at t = {replay['t_end']:.3g}")
        rows.append([name, res.status, res.iterations, f"{res.error:.3g}",
                     ", ".join(f"{c:.4f}" for c in res.crossings) or "none",
                     f"{np.min(np.abs(res.measure)):.3g}", verdict])
    legs_fig = line_figure([0.0, 1.0], legs, f"{robot.name}: leg lengths", "t / T", "leg length (aul)")
    det_fig = line_figure([0.0, 1.0], dets, f"{robot.name}: normalised det M along the paths", "t / T",
                          "det M (normalised)", vlines=vlines, hlines=[(0.0, "singular")])
    start, goal = ex["start"], ex["goal"]
    params = {"start position": start[0].tolist(), "start yaw (rad)": -np.pi / 6, "goal position": goal[0].tolist(),
              "goal yaw (rad)": -np.pi / 2, "harmonics h": HARMONICS, "horizons T": [v[0] for v in PLANS.values()],
              "step": "adaptive (as parakin plan without --gamma)", "tolerance E": ex["tol"],
              "warm start": "stored converged coefficients (see note)",
              "commands": "parakin plan 3nspu --from P0 --to PD --json; ... --horizon 2 --avoid-singularities --json"}
    note = ("Thesis sec. 6.3 example, planned by the endogenous configuration space method (eqs. (6.8)-(6.17)) "
            "through parakin.planning.endogenous.nspu_plan. The thesis plan converges in the planner's model but "
            "its path crosses det M = 0 twice (red lines), so the physical system cannot follow it (its open-loop "
            "replay stops near the first crossing; `parakin plan 3nspu` reports it; not re-run here, it takes "
            "seconds). The singularity-avoiding plan keeps |det M| above half the smaller of its start and goal "
            "values, and its open-loop replay of (6.3) reaches the goal. To keep the report fast the planner "
            "starts from stored converged coefficients (from-scratch planning takes about 8 s and 15 s) and "
            "re-converges in a few iterations; everything plotted is recomputed. Time is shown as t / T.")
    return [{
        "title": "Sec. 6.3: endogenous plans, with and without singularity avoidance",
        "note": note,
        "parameters": params,
        "figures": [{"id": "legs-3nspu", "figure": legs_fig, "kind": "2d"},
                    {"id": "det-3nspu", "figure": det_fig, "kind": "2d"}],
        "table": {"columns": ["plan", "planner status", "iterations from the warm start", "planner error E",
                              "det M = 0 at t (s)", "min |det M|", "open-loop replay"], "rows": rows},
    }]


register_section("3-nspu", nspu_sections)
