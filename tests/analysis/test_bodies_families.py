"""Frameworks of every robot family (issue #3 deliverable 2).

Seed 003 sec. II (/work/shared/seeds/003_80e174555dacf005.txt), seed 001 Fig. 5 and
eqs. (1)-(2), thesis (seed 000) secs. 2.3, 3.2, 5.2 and 7.2.

For each family: at a regular pose the framework with locked actuators is rigid
and each released actuator adds exactly one flex; the flex count is
cross-checked against the family's own Jacobian (an independent computation:
rows of velocity constraints, not the framework); at a known singular pose the
rank drops by one where that Jacobian says so.  The Schoenflies singular poses
are seed 001 sec. III-B (internal singularity of the symmetric H4) and a
parallel (over-mobility, ``det J_x = 0``) singularity of the seed 002 H4;
the bRRPS one is a 2RS-2US singularity of thesis sec. 3.2.2.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import brentq
from typer.testing import CliRunner

import parakin.cli.rigidity  # noqa: F401  (registers `rigidity`)
from parakin.analysis import brrps_singularity as BS
from parakin.analysis.bodies import Mechanism, mechanism_framework, prismatic_bars, robot_framework, robot_mechanism
from parakin.analysis.rigidity import analyze_rigidity, rigidity_matrix
from parakin.cli.main import app
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import quat_from_axis_angle, so3_exp
from parakin.model import catalog
from parakin.robots import delta as D
from parakin.robots import load_robot
from parakin.robots import schoenflies_singularity as G
from parakin.robots.ns2ups import example_design
from parakin.robots.schoenflies_robot import pose_array

RTOL = 1e-9


def flexes(robot, pose, **kw) -> int:
    return analyze_rigidity(robot_framework(robot, pose, **kw)[0], basis=False).flexes


def nullity(matrix: np.ndarray, rtol: float = RTOL) -> int:
    """Columns minus rank, rows normalised first (the Jacobian side of the cross-check)."""
    m = np.asarray(matrix, dtype=float)
    norms = np.linalg.norm(m, axis=1)
    keep = norms > 1e-12 * norms.max(initial=0.0)
    if not keep.any():
        return m.shape[1]
    m = m[keep] / norms[keep, None]
    sv = np.linalg.svd(m, compute_uv=False)
    return m.shape[1] - int(np.sum(sv > rtol * sv[0]))


# ------------------------------------------------------------------- the prismatic rule


def test_prismatic_bars_leave_exactly_the_slide():
    """Five bars normal to the axis: the only non-trivial flex of two bodies is the translation along it."""
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    pts, first, second, bars = prismatic_bars("p", [0.1, 0.2, 0.3], axis, 0.5)
    points = {**pts, "a0": np.array([1.0, 0.0, 0.0]), "b0": np.array([0.0, 1.0, 2.0])}
    mech = Mechanism(3, points, {"base": first + ("a0",), "slider": second + ("b0",)}, bars=bars)
    fw, names = mechanism_framework(mech)
    res = analyze_rigidity(fw)
    assert res.flexes == 1
    # The slide (slider vertices moving along the axis, base still) is an infinitesimal motion, a
    # slide across the axis is not: with one flex, the flex is the slide.
    slider = np.array([n in second or n == "b0" for n in names])
    mat = rigidity_matrix(fw)
    for direction, in_kernel in ((axis, True), (np.cross(axis, [1.0, 0.0, 0.0]), False)):
        v = np.where(slider[:, None], direction, 0.0).ravel()
        assert bool(np.linalg.norm(mat @ v) < 1e-12) is in_kernel


# ------------------------------------------------------------------------- Schoenflies

FOUR_ROD = ["h4-example", "i4", "par4"]


def _tp_nullity(robot, pose) -> int:
    """Plate motions with locked actuators from seed 001 eq. (2): the nullity of ``J_tp``."""
    jtp, _ = G.tp_jacobian(robot.geometry, pose_array(pose))
    return nullity(jtp)


def _offset_pose(robot, dx):
    h = robot.home
    return Pose.schoenflies(h.position + np.asarray(dx) * robot.characteristic_length, 0.3 * np.pi / 4)


@pytest.mark.parametrize("name", FOUR_ROD + ["delta"])
def test_schoenflies_locked_rigid_and_one_flex_per_released_actuator(name):
    """Regular pose: rigid with the four actuators locked; k released actuators give k flexes."""
    robot = load_robot(name)
    pose = _offset_pose(robot, [0.2, -0.1, 0.15])
    assert bool(robot.inverse_kinematics(pose).reachable)
    counts = [flexes(robot, pose, released=tuple(range(k))) for k in range(5)]
    assert counts == [0, 1, 2, 3, 4]
    assert flexes(robot, pose, released=(3,)) == 1


@pytest.mark.parametrize("name", FOUR_ROD + ["h4-symmetric"])
def test_four_rod_flexes_equal_seed001_jacobian_nullity(name):
    """Independent check: flexes with locked actuators = nullity of ``J_tp`` (seed 001 eqs. (2), (7))."""
    robot = load_robot(name)
    rng = np.random.default_rng(3)
    for dx in rng.uniform(-0.4, 0.4, (2, 3)):
        pose = _offset_pose(robot, dx)
        if bool(robot.inverse_kinematics(pose).reachable):
            assert flexes(robot, pose) == _tp_nullity(robot, pose)


def test_symmetric_h4_internal_singularity():
    """Seed 001 sec. III-B: the symmetric H4 at home is internally singular (rank 3 of J_int):
    the framework flexes once with locked motors; moved off the singular locus it is rigid again."""
    robot = load_robot("h4-symmetric")
    home = Pose.schoenflies(np.zeros(3), 0.0)
    rep = robot.singularity_report(home)
    assert rep["internal"]["singular"] and rep["internal"]["rank"] == 3
    assert flexes(robot, home) == 1 == _tp_nullity(robot, home)
    off = Pose.schoenflies(np.array([0.004, 0.006, 0.0]), 0.2)
    rep_off = robot.singularity_report(off)
    assert not rep_off["internal"]["singular"]
    assert flexes(robot, off) == 0 == _tp_nullity(robot, off)


def test_h4_parallel_singularity_rank_drops_by_one():
    """Seed 002 H4: det J_x (seed 001 eq. (1), over-mobility) changes sign along theta at X = 0;
    at its root the framework has one flex (smallest non-trivial singular value ~ 0), beside it none."""
    robot = load_robot("h4-example")
    g = robot.geometry

    def det_jx(theta):
        return G.singularity_report(g, np.array([0.0, 0.0, 0.0, theta]))["det_Jx"]

    assert det_jx(-1.3) * det_jx(-1.2) < 0
    t_star = brentq(det_jx, -1.3, -1.2, xtol=1e-14)
    star = Pose.schoenflies(np.zeros(3), t_star)
    rep = robot.singularity_report(star)
    assert rep["over_mobility"] and rep["internal"]["rank"] == 4  # parallel, not internal
    at = analyze_rigidity(robot_framework(robot, star)[0], basis=False)
    near = analyze_rigidity(robot_framework(robot, Pose.schoenflies(np.zeros(3), t_star + 0.02))[0], basis=False)
    assert at.flexes == 1 and at.rank == at.expected_rank - 1 and near.flexes == 0
    assert at.min_nontrivial_singular_value < 1e-6 * near.min_nontrivial_singular_value


def test_delta_over_mobility_singularity():
    """Delta: det J_x (unit forearm rows) vanishes at z = -0.5 m between x = 0.7 and 0.8 m; the
    framework flexes there (rank drop one), and its locked flex count is 3 - rank(J_x) elsewhere."""
    robot = load_robot("delta")

    def pose(x):
        return Pose.schoenflies(np.array([x, 0.0, -0.5]), 0.0)

    def det_jx(x):
        return robot.singularity_report(pose(x))["det_Jx"]

    x_star = brentq(det_jx, 0.7, 0.8, xtol=1e-14)
    for x in (x_star, x_star - 0.03, 0.2):
        q = robot.inverse_kinematics(pose(x)).joints[:3]
        jx, _ = D.velocity_jacobians(robot.geometry, pose_array(pose(x))[:3], q)
        assert flexes(robot, pose(x)) == nullity(jx)
    assert flexes(robot, pose(x_star)) == 1 and flexes(robot, pose(x_star - 0.03)) == 0


# ---------------------------------------------------------------------------------- bRRPS

POSE = Pose(np.array([0.01, -0.02, 0.42]), rpy_to_matrix([0.02, -0.03, 0.04]))


def _mode(robot, name, pose):
    mode = robot.mode(name)
    return mode.with_locked_angles(robot.configuration(pose).angles[list(mode.locked)])


@pytest.mark.parametrize("name", ["4brrps", "5brrps"])
def test_brrps_modes_rigid_and_one_flex_per_released_actuator(name):
    """Thesis sec. 3.2: in every clutch mode the locked structure is rigid at a regular pose, as the
    6x6 "leg lengths + locked planes" Jacobian says; each released leg actuator adds one flex."""
    robot = load_robot(name)
    for mode_name in robot.modes()[:3]:
        mode = _mode(robot, mode_name, POSE)
        assert flexes(robot, POSE, mode=mode_name) == 0 == nullity(mode.full_jacobian(POSE))
        released_clutch = mode.released[0]
        locked_clutch = mode.locked[0]
        assert flexes(robot, POSE, mode=mode_name, released=(released_clutch,)) == 1
        assert flexes(robot, POSE, mode=mode_name, released=(locked_clutch,)) == 1
        assert flexes(robot, POSE, mode=mode_name, released=tuple(range(robot.n_legs))) == robot.n_legs


def test_brrps_2rs2us_singularity_rank_drops_by_one():
    """Thesis sec. 3.2.2 (locked-2-4): where the 2x2 determinant (3.23) vanishes, the framework
    flexes once, as the unreduced closure Jacobian and the 6x6 mode Jacobian say; nearby it is rigid."""
    robot = load_robot("4brrps")
    base = Pose(np.array([0.0, 0.01, 0.42]), rpy_to_matrix([0.01, 0.02, -0.03]))

    def pose_at(s):
        return Pose(base.position + np.array([s, 0.0, 0.0]), base.rotation)

    def det_at(s):
        return BS.rsrs_indices(_mode(robot, "locked-2-4", pose_at(s)), pose_at(s)).determinant

    grid = np.linspace(-0.12, 0.12, 25)
    dets = np.array([det_at(s) for s in grid])
    idx = np.nonzero(np.sign(dets[:-1]) != np.sign(dets[1:]))[0]
    assert idx.size > 0
    s_star = brentq(det_at, grid[idx[0]], grid[idx[0] + 1], xtol=1e-14)
    star, off = pose_at(s_star), pose_at(s_star + 0.02)
    mode = _mode(robot, "locked-2-4", star)
    assert BS.unreduced_singular_values(mode, star)[-1] < 1e-7
    assert nullity(mode.full_jacobian(star), rtol=1e-8) == 1
    at = analyze_rigidity(robot_framework(robot, star, mode="locked-2-4")[0], basis=False)
    assert at.flexes == 1 and at.rank == at.expected_rank - 1
    assert flexes(robot, off, mode="locked-2-4") == 0


# -------------------------------------------------------------------------------- linapod


def test_linapod_state_is_a_6us_structure():
    """Thesis sec. 2.3: a housing state + pose is a 6-US structure, rigid where its six leg lines
    (Pluecker rows) are independent; a released rack (towing its housings) adds one flex each."""
    robot = load_robot("linapod")
    for state in robot.modes():
        pose = robot.mode(state).home
        lines = robot.leg_lines(robot.state_of(state), pose)
        assert flexes(robot, pose, mode=state) == nullity(lines) == 0
        assert flexes(robot, pose, mode=state, released=("I",)) == 1
        assert flexes(robot, pose, mode=state, released=("I", "II")) == 2


# ------------------------------------------------------------------ non-holonomic robots


def test_nspu_holonomic_part_has_three_flexes():
    """Thesis ch. 5: with the legs locked the three S-P-U limbs are bars, so the framework keeps
    6 - 3 = 3 flexes (= nullity of the leg-rate rows [G K] of eq. (5.11)); the rollers' rows [S J]
    (non-holonomic, eq. (5.9)) are no bars.  Each released leg adds one flex."""
    robot = load_robot("3nspu")
    rng = np.random.default_rng(5)
    for _ in range(2):
        p = np.r_[rng.uniform(-6, 6, 2), rng.uniform(22, 40)]
        R = so3_exp(rng.normal(scale=0.4, size=3))
        pose = Pose(p, R)
        top = robot.kinematic_matrix(p, R)[:3]
        assert flexes(robot, pose) == nullity(top) == 3
        assert abs(np.linalg.det(robot.kinematic_matrix(p, R))) > 0  # regular for the full (velocity) system
        assert flexes(robot, pose, released=(0,)) == 4
        assert flexes(robot, pose, released=(0, 1, 2)) == 6


def test_ns2ups_holonomic_part_and_its_singularities():
    """Thesis sec. 7.2: the sphere and two locked UPS legs leave 3 - 2 = 1 flex (what r_hat . omega = 0
    forbids only instantaneously); the leg rows b_i x g_i of J (eq. (7.3)) decide the rest: Type I
    (identity, a_i || b_i) and Type III-d (n1 || n2 || r_hat) lose leg-row rank, and the framework
    with them; each released leg adds one flex."""
    robot = example_design()
    cases = {"regular": robot.reference_orientation, "I": np.array([1.0, 0, 0, 0]),
             "III-d": quat_from_axis_angle([0, 0, 1], 0.7)}
    for label, q in cases.items():
        assert robot.classify_singularity(q) == label
        pose = Pose.from_quaternion(None, q)
        assert flexes(robot, pose) == nullity(robot.jacobian(q)[:2])
    regular = Pose.from_quaternion(None, robot.reference_orientation)
    assert flexes(robot, regular) == 1
    assert flexes(robot, Pose.from_quaternion(None, cases["III-d"])) == 2
    assert flexes(robot, regular, released=(1,)) == 2 and flexes(robot, regular, released=(0, 1)) == 3


# ------------------------------------------------------------------------ every robot, CLI

runner = CliRunner()
SE3_POSE = '{"position": [1, 2, 30], "rpy": [0.1, 0.0, 0.2]}'


def test_every_catalog_robot_has_a_framework_through_the_cli():
    """`parakin rigidity ROBOT` exits 0 for every catalog robot (3-nSPU: with --pose, it has no home)."""
    expected_flexes = {"h4-symmetric": 1, "3nspu": 3, "ns2ups": 1, "ns2ups-bilinear": 1}
    for name in catalog.names():
        args = ["rigidity", name, "--json"] + (["--pose", SE3_POSE] if name == "3nspu" else [])
        result = runner.invoke(app, args)
        assert result.exit_code == 0, (name, result.stderr)
        body = json.loads(result.stdout)
        assert body["flexes"] == expected_flexes.get(name, 0), name
        robot = load_robot(name)
        assert ("mode" in body) == (robot.kind.value == "switched"), name


def test_cli_mode_and_errors():
    """--mode picks the bRRPS clutch mode / linapod state; bad modes and missing poses are exit 2."""
    body = json.loads(runner.invoke(app, ["rigidity", "4brrps", "--mode", "locked-3-4", "--json"]).stdout)
    assert body["mode"] == "locked-3-4" and body["rigid"]
    for args, fragment in ((["rigidity", "4brrps", "--mode", "bogus"], "not a mode"),
                           (["rigidity", "hexapod", "--mode", "x"], "has no modes"),
                           (["rigidity", "3nspu"], "has no home pose")):
        result = runner.invoke(app, [*args, "--json"])
        assert result.exit_code == 2 and fragment in result.stderr and result.stdout == ""


def test_unknown_robot_kind_is_a_value_error():
    class Thing:
        name, architecture, base_points = "thing", "thing", None

        def inverse_kinematics(self, pose):
            return type("IK", (), {"details": {}})()

    with pytest.raises(ValueError, match="no bar-and-joint framework"):
        robot_mechanism(Thing(), None)
