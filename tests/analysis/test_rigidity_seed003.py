"""Seed 003 sec. II-V (/work/shared/seeds/003_80e174555dacf005.txt): mechanisms as frameworks,
the examples A, B, C, the smooth measures, and the Gough-Stewart cross-checks of issue #3.
"""

from __future__ import annotations

import numpy as np
import pytest

import parakin.robots.redundant as R
from parakin.analysis.bodies import Bar, Joint, Mechanism, gough_stewart_framework, leg_mechanism, mechanism_framework
from parakin.analysis.rigidity import analyze_rigidity, motions_count
from parakin.analysis.singularity import singularity_measures
from parakin.analysis.unreduced import unreduced_measures, unreduced_system
from parakin.examples.redundant import EXAMPLES
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import rot_z, so3_exp
from parakin.robots import load_robot

ENTRIES = {e.id: e for e in EXAMPLES}


SLOW = {"redundant-B-rank-constant"}  # 100 spatial frameworks: ~3 s alone, much more on a loaded machine


@pytest.mark.parametrize(
    "entry_id", [pytest.param(k, marks=pytest.mark.slow) if k in SLOW else k for k in sorted(ENTRIES)]
)
def test_seed003_examples_agree(entry_id):
    """Every seed-003 entry of parakin.examples.redundant (Fig. 1 / eq. (3), sec. V-A, V-B, V-C)."""
    result = ENTRIES[entry_id].evaluate()
    assert result["agrees"], result


# ------------------------------------------------------------ sec. II: joints as subgraphs

TRI_A = {"a1": [0.0, 0.0, 0.0], "a2": [1.0, 0.0, 0.0], "a3": [0.0, 1.0, 0.3]}
TRI_B = {"b1": [0.0, 0.0, 0.0], "b2": [-1.0, 0.2, 0.1], "b3": [0.1, -1.0, 0.5]}


def _two_bodies(kind, axes=(), extra_bars=()):
    points = {**TRI_A, **TRI_B}
    points["c"] = points.pop("a1")
    points["a1"] = points["c"]
    ax = {"u": [0.0, 0.0, 1.0], "w": [1.0, 1.0, 0.0]}
    mech = Mechanism(
        3,
        {k: v for k, v in points.items() if k not in ("a1", "b1")},
        {"base": ("c", "a2", "a3"), "arm": ("c", "b2", "b3")},
        joints=(Joint(kind, "base", "arm", "c", axes),),
        bars=tuple(Bar(a, b) for a, b in extra_bars),
        axes={k: ax[k] for k in axes},
    )
    return analyze_rigidity(mechanism_framework(mech)[0])


@pytest.mark.parametrize(
    "kind, axes, flexes", [("spherical", (), 3), ("universal", ("u", "w"), 2), ("revolute", ("u",), 1)]
)
def test_joint_subgraphs_have_the_joint_freedoms(kind, axes, flexes):
    """Seed 003 sec. II: a spherical joint (shared vertex) leaves 3 relative freedoms, a universal
    joint (three vertices) 2, a revolute joint (two vertices on the axis) 1; one bar per freedom rigidifies."""
    assert _two_bodies(kind, axes).flexes == flexes
    bars = [("a2", "b2"), ("a3", "b3"), ("a2", "b3")][:flexes]
    r = _two_bodies(kind, axes, bars)
    assert r.rigid and r.full_rank


def test_gough_stewart_framework_counts():
    """6-6: base and platform complete graphs + 6 bars; the 3-3 shares vertices (6 in all)."""
    robot = load_robot("hexapod")
    world = robot.inverse_kinematics(robot.home).details["platform_points_world"]
    fw = gough_stewart_framework(robot.base_points, world)
    # Both joint hexagons are flat: each gets one auxiliary vertex off its plane (a flat K6 flexes
    # out of its plane), so 14 vertices, two K7 and six bars.
    assert (fw.n_vertices, fw.n_edges, fw.expected_rank) == (14, 21 + 21 + 6, motions_count(14, 3))
    octa = load_robot("octahedral-3-3")
    world = octa.inverse_kinematics(octa.home).details["platform_points_world"]
    fw = gough_stewart_framework(octa.base_points, world)
    assert (fw.n_vertices, fw.n_edges) == (6, 3 + 3 + 6)
    with pytest.raises(ValueError, match="platform_points"):
        leg_mechanism(np.zeros((3, 3)), np.zeros((2, 3)))


# ------------------------------------------------------------ Gough-Stewart cross-checks


@pytest.mark.parametrize("name", ["hexapod", "octahedral-3-3", "stewart-6-3"])
def test_rigidity_agrees_with_the_jacobian_on_gough_stewart(name):
    """Issue #3 deliverable 2: where the Jacobian is trustworthy the two tests agree.

    The semi-regular hexapod (and the 6-3, and the octahedral 3-3) turned by
    90 deg about its axis is singular (all leg lines meet a common line):
    1/kappa(J) is zero and the rigidity rank drops by exactly one; at other
    angles and at random poses both are regular.  Near 90 deg both measures
    vanish linearly in the angle error (ratio of two distances 10:1).
    """
    import parakin.cli.rigidity as cli

    robot = load_robot(name)

    def both(angle, position=None):
        pose = Pose(robot.home.position if position is None else position, rot_z(angle))
        fw = cli.robot_framework_at(robot, pose)
        return analyze_rigidity(fw), float(singularity_measures(robot, pose).inverse_condition)

    rig, jac = both(np.pi / 2)
    assert rig.rank == rig.expected_rank - 1 and rig.flexes == 1 and jac < 1e-12
    for angle in (0.0, 0.5, 1.2, 2.0, np.pi):
        rig, jac = both(angle)
        assert rig.rigid and rig.full_rank and jac > 1e-3
    rng = np.random.default_rng(7)
    for _ in range(5):
        pos = robot.home.position + 0.05 * robot.characteristic_length * rng.normal(size=3)
        pose = Pose(pos, so3_exp(0.2 * rng.normal(size=3)))
        fw = cli.robot_framework_at(robot, pose)
        assert analyze_rigidity(fw).rigid
        assert float(singularity_measures(robot, pose).inverse_condition) > 1e-4
    near = [both(np.pi / 2 + d) for d in (1e-2, 1e-3)]
    ratio_rig = near[0][0].min_nontrivial_singular_value / near[1][0].min_nontrivial_singular_value
    ratio_jac = near[0][1] / near[1][1]
    assert 9.0 < ratio_rig < 11.0 and 9.0 < ratio_jac < 11.0


def test_unreduced_system_agrees_on_gough_stewart():
    """The unreduced system of the locked hexapod loses rank at 90 deg and only there."""
    robot = load_robot("hexapod")
    values = {}
    for deg in (0, 45, 89, 90, 91):
        pose = Pose(robot.home.position, rot_z(np.radians(deg)))
        world = robot.inverse_kinematics(pose).details["platform_points_world"]
        values[deg] = unreduced_measures(unreduced_system(leg_mechanism(robot.base_points, world))).min_singular_value
    assert values[90] < 1e-12
    assert min(values[0], values[45]) > 1e-2 and min(values[89], values[91]) > 1e-5


# ------------------------------------------------------------ sec. V-A


def test_example_a_false_positive_and_smooth_approach():
    """Seed 003 sec. V-A: 1/kappa(J) of eq. (14) -> 0 at Fig. 6 while the rigidity matrix keeps full rank.

    The printed points give 1/kappa(J) = 0.0077, not the paper's zero: the
    printed P4 = (1.79, 1.71) is P3 + (-1, 1)/sqrt(2) rounded, and with the
    rounding the matrix inverted in eq. (11) is only nearly singular.  On the
    segment from the printed P7 to the exact one (0.46 mm in x), 1/kappa(J)
    falls linearly to zero, while the unreduced and rigidity measures, which
    need no elimination, stay at ~0.1 and ~0.19: the Jacobian's singularity
    is an artefact of the elimination (sec. VI).
    """
    printed, exact = R.example_a_points(), R.example_a_exact_points()
    rep = R.singularity_report("redundant-planar-ternary", printed)
    assert rep["rigidity"]["full_rank"] and not rep["rigidity"]["singular"]
    assert 1e-3 < rep["jacobian"]["inverse_condition"] < 2e-2
    jac, unr, rig = [], [], []
    for s in (1.0, 0.1, 0.01, 0.0):
        pts = dict(exact)
        pts["p7"] = exact["p7"] + s * (printed["p7"] - exact["p7"])
        pts["p4"] = printed["p4"] if s == 1.0 else exact["p4"]
        rep = R.singularity_report("redundant-planar-ternary", pts)
        jac.append(rep["jacobian"]["inverse_condition"])
        unr.append(rep["unreduced"]["inverse_condition"])
        rig.append(rep["rigidity"]["min_singular_value"])
        assert R.singularity_verdict(rep)["false_positive"] == (s == 0.0)
    assert jac[-1] < 1e-12 and 8.0 < jac[1] / jac[2] < 12.0
    assert min(unr) > 0.09 and max(unr) - min(unr) < 0.01
    assert min(rig) > 0.15 and max(rig) - min(rig) < 0.01


# ------------------------------------------------------------ sec. V-B


def test_example_b_false_negative_along_the_trajectory():
    """Seed 003 sec. V-B, Fig. 8: rank constant, drops by one at the final pose; 1/kappa(J) of eq. (32) does not.

    Steps 0, 50, 90 and the last three of the 101 (the constancy over all
    steps is the entry redundant-B-rank-constant, a slow test).  Ranks: S(43, 3) = 123 -> 122
    (the paper prints 88 -> 87 for its own model of the same mechanism; see
    the entry's note).  The unreduced and rigidity measures go to zero
    linearly in the distance to the final parameter t* (step 99 is one step
    away, step 98 two: ratio 1/2), and decrease monotonically over the last
    ten steps; 1/kappa(J) stays above half its initial value.
    """
    path = R.example_b_path()
    idx = [0, 50, 90, 98, 99, 100]
    reps = {k: R.singularity_report("redundant-spatial", path[k]) for k in idx}
    ranks = {k: r["rigidity"]["rank"] for k, r in reps.items()}
    assert set(ranks[k] for k in idx[:-1]) == {123} and ranks[100] == 122
    assert R.singularity_verdict(reps[100]) == {
        "jacobian_singular": False, "rigidity_singular": True, "false_positive": False, "false_negative": True,
    }
    jac = np.array([reps[k]["jacobian"]["inverse_condition"] for k in idx])
    assert jac.min() > 0.5 * jac[0]
    for key in ("unreduced", "rigidity"):
        m = {k: reps[k][key]["min_singular_value"] for k in idx}
        assert m[100] < 1e-12
        assert 0.4 < m[99] / m[98] < 0.6
        assert m[90] > m[98] > m[99]


# ------------------------------------------------------------ sec. V-C


def test_example_c_false_negative_and_linear_approach():
    """Seed 003 sec. V-C, Fig. 10: singular exactly where S, B3, B4 are collinear (x of b1 = 3.5).

    There b3 and s have the same x (the links S-B3 and S-B4 are collinear,
    vertical); 1/kappa(J) of eq. (41) stays ~0.5; the new measures vanish
    linearly: m(3.5 +- h) / h is the same for h = 0.1, 0.01, 0.001 within 5 %.
    """
    xs, path = R.example_c_path([3.5])
    pts = path[0]
    assert pts["b3"][0] == pts["s"][0] == pts["b4"][0]
    rep = R.singularity_report("redundant-planar-binary", pts)
    assert rep["rigidity"]["singular"] and rep["rigidity"]["rank"] == 12 and rep["jacobian"]["inverse_condition"] > 0.4
    hs = np.array([0.1, 0.01, 0.001])
    for sign in (1.0, -1.0):
        _, near = R.example_c_path(3.5 + sign * hs)
        reps = [R.singularity_report("redundant-planar-binary", p) for p in near]
        for key in ("unreduced", "rigidity"):
            slope = np.array([r[key]["min_singular_value"] for r in reps]) / hs
            assert np.ptp(slope) < 0.05 * slope.mean()
        assert min(r["jacobian"]["inverse_condition"] for r in reps) > 0.4


def test_fig10_like_figure_is_written(tmp_path):
    """The Fig. 10-like PNG of Ex. C (measures against the x of b1, and the rigidity rank)."""
    from parakin.viz.redundant_figures import write_seed003_figures

    out = write_seed003_figures(tmp_path, examples="C")
    assert set(out) == {"C"} and out["C"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["seed003-C-false-negative.png"]  # no temporary left
    with pytest.raises(ValueError, match="examples"):
        write_seed003_figures(tmp_path, examples="D")
