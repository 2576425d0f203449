"""Report sections of the redundant robots: the seed 003 sec. V path measures (``003_*.txt``).

Per catalog family, the example of seed 003 sec. V that uses it (as
:func:`parakin.viz.redundant_figures.write_seed003_figures`):

* ``redundant-planar-ternary``: Ex. A, the approach to the exact Fig. 6 configuration
  (41 steps; 1/kappa(J) -> 0 while the rigidity matrix keeps full rank: a false positive);
* ``redundant-spatial``: Ex. B (Fig. 8), the trajectory at 21 steps (101 in the figure; rank drops at the last step);
* ``redundant-planar-binary``: Ex. C (Fig. 10), x of b1 from -3 to 10 (singular at x = 3.5).

Each configuration is evaluated by :func:`parakin.robots.redundant.singularity_report`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from parakin.report.figures import line_figure
from parakin.report.sections import register_section

_FLOOR = 1e-17  # a log axis cannot show exact zeros
#: Steps of the Ex. B trajectory in the report (reduced from the 101 of Fig. 8: each step costs 0.05-0.2 s).
B_STEPS = 21


def _example(architecture: str) -> tuple[str, str, Any, list[dict[str, Any]], str, dict[str, Any]]:
    from parakin.robots import redundant as R

    if architecture == "redundant-planar-ternary":
        fractions, path = R.example_a_path(41)
        steps = [R.singularity_report(architecture, p) for p in path]
        return ("Seed 003 Ex. A: a false positive of 1/kappa(J)", "fraction of the P7 rounding left", fractions, steps,
                "P7 moves from its printed (rounded) position to the exact Fig. 6 configuration: 1/kappa(J) tends "
                "to 0 while the rigidity matrix stays full rank (not a singularity of the mechanism).",
                {"steps": 41})
    if architecture == "redundant-spatial":
        steps = [R.singularity_report(architecture, p) for p in R.example_b_path(B_STEPS)]
        return ("Seed 003 Ex. B (Fig. 8): a false negative", "trajectory step", np.arange(len(steps)), steps,
                f"The linear trajectory of seed 003 sec. V-B: the rigidity rank drops at the last step while "
                f"1/kappa(J) does not vanish. Reduced to {B_STEPS} steps (Fig. 8 has 101; 0.05-0.2 s per step): "
                f"`parakin singularity {architecture} --path` or write_seed003_figures runs all 101.",
                {"steps": B_STEPS})
    if architecture == "redundant-planar-binary":
        xs, path = R.example_c_path()
        steps = [R.singularity_report(architecture, p) for p in path]
        return ("Seed 003 Ex. C (Fig. 10): a false negative", "x of b1", np.asarray(xs), steps,
                "The horizontal path of seed 003 sec. V-C: singular at x = 3.5 (S, B3, B4 collinear), where "
                "1/kappa(J) stays about 0.5.", {"x of b1": "-3 to 10, step 0.1"})
    raise ValueError(f"architecture: no seed 003 example for {architecture!r}")


def redundant_sections(robot: Any, options: Any) -> list[dict[str, Any]]:
    """The seed 003 path measures of the robot's family: 1/kappa(J), unreduced 1/kappa, rigidity sigma and rank."""
    title, xlabel, xs, steps, note, params = _example(robot.architecture)
    jac = np.array([s["jacobian"]["inverse_condition"] for s in steps], dtype=float)
    unr = np.array([s["unreduced"]["inverse_condition"] for s in steps], dtype=float)
    rig = np.array([s["rigidity"]["min_singular_value"] for s in steps], dtype=float)
    rank = np.array([s["rigidity"]["rank"] for s in steps], dtype=float)
    singular = np.array([bool(s["rigidity"]["singular"]) for s in steps])
    measures = line_figure(xs, {"1/kappa(J), eliminated Jacobian": np.maximum(jac, _FLOOR),
                                "1/kappa, unreduced system": np.maximum(unr, _FLOOR),
                                "smallest non-trivial sigma, rigidity matrix": np.maximum(rig, _FLOOR)},
                           f"{robot.name}: {title}", xlabel, "measure (log)", log=True)
    ranks = line_figure(xs, {"rigidity rank": rank}, f"{robot.name}: rigidity rank", xlabel, "rank",
                        mode="lines+markers")
    where = [float(x) for x, s in zip(np.asarray(xs, dtype=float), singular) if s]
    return [{
        "title": title,
        "note": note + " Measures of parakin.robots.redundant.singularity_report at each configuration "
                       f"(values below {_FLOOR:g} drawn at {_FLOOR:g}). Rank-deficient at: "
                       f"{', '.join(f'{x:.4g}' for x in where) or 'none'}.",
        "parameters": {**params, "seed": "003 sec. V", "command": f"parakin singularity {robot.name} --path ... --json"},
        "figures": [{"id": "measures-seed003", "figure": measures, "kind": "2d"},
                    {"id": "rank-seed003", "figure": ranks, "kind": "2d"}],
    }]


for _arch in ("redundant-planar-ternary", "redundant-spatial", "redundant-planar-binary"):
    register_section(_arch, redundant_sections)
