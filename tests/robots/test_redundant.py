"""The kinematically redundant robots of seed 003 Fig. 2 (/work/shared/seeds/003_80e174555dacf005.txt).

Catalog robots, pose -> joint points, inverse kinematics and its Jacobian
(checked by finite differences), forward kinematics, and the eliminated
Jacobians of eqs. (14), (32), (41) checked against finite differences of
motions of the whole mechanism (sec. IV).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import parakin.robots.redundant as R
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_exp
from parakin.model.errors import RobotFileError
from parakin.robots import load_robot
from parakin.robots.protocols import HolonomicRobot, RobotKind

E = np.array([[0.0, -1.0], [1.0, 0.0]])


def _rot2(a):
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def _perturbed(robot, scale=1.0):
    h = robot.home
    if robot.dimension == 2:
        return Pose.planar(h.position + scale * np.array([0.05, -0.03]), scale * 0.04)
    return Pose(h.position + scale * np.array([0.02, -0.01, 0.03]), so3_exp(scale * np.array([0.03, -0.02, 0.05])))


@pytest.mark.parametrize("name", R.ROBOT_NAMES)
def test_catalog_robot_loads_describes_and_round_trips(name):
    robot = load_robot(name)
    assert robot.architecture == name and robot.kind is RobotKind.HOLONOMIC
    assert isinstance(robot, HolonomicRobot)
    desc = json.loads(json.dumps(robot.describe()))
    assert set(desc["points"]) == set(R.ROBOT_POINTS[name])
    # The home pose reproduces the file's points exactly.
    conf = robot.configuration(robot.home)
    for k, v in robot.home_points.items():
        np.testing.assert_allclose(conf[k], v, atol=1e-12)
    pose = _perturbed(robot)
    ik = robot.inverse_kinematics(pose)
    assert ik.joints.shape == (robot.n_joints,) and ik.reachable
    fk = robot.forward_kinematics(ik.joints, robot.home)
    assert fk.converged
    np.testing.assert_allclose(fk.pose.position, pose.position, atol=1e-10)
    np.testing.assert_allclose(fk.pose.rotation, pose.rotation, atol=1e-10)


@pytest.mark.parametrize("name", R.ROBOT_NAMES)
def test_inverse_jacobian_against_finite_differences(name):
    """Rows u^T (x_dot - y_dot) against central differences of the actuator lengths."""
    robot = load_robot(name)
    pose = _perturbed(robot)
    jac = robot.inverse_jacobian(pose)
    h = 1e-6
    cols = []
    for k in range(robot.dof):
        tw = np.zeros(robot.dof)
        tw[k] = h
        q = []
        for sign in (1.0, -1.0):
            if robot.dimension == 2:
                p = Pose.planar(pose.position + sign * tw[:2], pose.phi + sign * tw[2])
            else:
                p = Pose(pose.position + sign * tw[:3], so3_exp(sign * tw[3:]) @ pose.rotation)
            q.append(robot.inverse_kinematics(p).joints)
        cols.append((q[0] - q[1]) / (2 * h))
    np.testing.assert_allclose(jac, np.stack(cols, -1), atol=1e-7)
    # Batched over leading axes.
    batch = Pose(np.stack([pose.position] * 2), np.stack([pose.rotation] * 2),
                 phi=None if pose.phi is None else np.stack([pose.phi] * 2))
    np.testing.assert_allclose(robot.inverse_jacobian(batch)[1], jac, atol=1e-14)


def test_ternary_jacobian_eq14_against_mechanism_motion():
    """Eq. (14), J c_dot = K q_dot, on a finite-difference motion of the whole mechanism.

    The ternary link turns about P3 (the redundant variable) while the
    platform moves; K is diag(rho_1, rho_2) for rows 1-2 (eqs. (5), (6)) and
    p35^T N diag(rho_3, rho_4) for row 3 with N from eq. (11) computed here
    with a plain matrix inverse.
    """
    base = R.example_a_points()
    p6l = base["p6"] - 0.5 * (base["p6"] + base["p7"])
    p7l = base["p7"] - 0.5 * (base["p6"] + base["p7"])
    pe0 = 0.5 * (base["p6"] + base["p7"])

    def conf(t):
        pts = dict(base)
        rot = _rot2(0.1 * t)
        pts["p4"] = base["p3"] + rot @ (base["p4"] - base["p3"])
        pts["p5"] = base["p3"] + rot @ (base["p5"] - base["p3"])
        pe = pe0 + t * np.array([0.07, -0.05])
        ph = 0.3 * t
        pts["p6"] = pe + _rot2(ph) @ p6l
        pts["p7"] = pe + _rot2(ph) @ p7l
        return pts, np.array([*pe, ph])

    def rho(pts):
        return np.array([np.linalg.norm(pts[b] - pts[a]) for a, b in R.ACTUATORS["redundant-planar-ternary"]])

    h = 1e-6
    pts, _ = conf(0.0)
    c_dot = (conf(h)[1] - conf(-h)[1]) / (2 * h)
    rho_dot = (rho(conf(h)[0]) - rho(conf(-h)[0])) / (2 * h)
    r = rho(pts)
    p35, p34 = pts["p5"] - pts["p3"], pts["p4"] - pts["p3"]
    lam_m = np.array([[p35 @ p34, -(p35[0] * p34[1] - p35[1] * p34[0])],
                      [p35[0] * p34[1] - p35[1] * p34[0], p35 @ p34]]) / (p35 @ p35)
    np.testing.assert_allclose(lam_m @ p35, p34, atol=1e-12)  # eq. (9)
    n_mat = np.linalg.inv(np.array([(pts["p6"] - pts["p4"]) @ lam_m, pts["p7"] - pts["p5"]]))
    k_mat = np.zeros((3, 4))
    k_mat[0, 0], k_mat[1, 1] = r[0], r[1]
    k_mat[2, 2:] = (p35 @ n_mat) * r[2:]
    jac = R.jacobian_ternary(pts)
    np.testing.assert_allclose(jac @ c_dot, k_mat @ rho_dot, atol=1e-7)


def test_binary_jacobian_eq41_against_mechanism_motion():
    """Eq. (41): rows 1-2 give rho_i rho_i_dot; row 3 vanishes on motions with rho_3, rho_4 locked.

    With S B3 B4 a rigid triangle (rho_3, rho_4 locked), S moves with the
    platform and on its circle about A3: (s - a3)^T (p_dot + phi_dot E (s - p)) = 0.
    """
    _, path = R.example_c_path([0.0])
    base = path[0]
    p0 = sum(base[f"b{i}"] for i in range(1, 5)) / 4
    r3 = np.linalg.norm(base["s"] - base["a3"])
    th0 = np.arctan2(*(base["s"] - base["a3"])[::-1])

    def conf(t):
        pts = dict(base)
        s = base["a3"] + r3 * np.array([np.cos(th0 + 0.2 * t), np.sin(th0 + 0.2 * t)])
        rot = _rot2(0.15 * t)
        for i in range(1, 5):
            pts[f"b{i}"] = s + rot @ (base[f"b{i}"] - base["s"])
        pts["s"] = s
        p = sum(pts[f"b{i}"] for i in range(1, 5)) / 4
        return pts, np.array([*p, 0.15 * t])

    h = 1e-6
    pts, _ = conf(0.0)
    np.testing.assert_allclose(conf(0.0)[1][:2], p0)
    c_dot = (conf(h)[1] - conf(-h)[1]) / (2 * h)
    lengths = {k: [np.linalg.norm(conf(t)[0][b] - conf(t)[0][a]) for t in (h, -h)]
               for k, (a, b) in enumerate(R.ACTUATORS["redundant-planar-binary"])}
    rho_dot = np.array([(v[0] - v[1]) / (2 * h) for v in lengths.values()])
    rho = np.array([np.linalg.norm(pts[b] - pts[a]) for a, b in R.ACTUATORS["redundant-planar-binary"]])
    assert np.abs(rho_dot[2:]).max() < 1e-8  # the motion keeps legs 3, 4 locked
    assert np.abs(c_dot[:2]).max() > 0.1  # and is not trivial
    jc = R.jacobian_binary(pts) @ c_dot
    np.testing.assert_allclose(jc[:2], rho[:2] * rho_dot[:2], atol=1e-6)
    assert abs(jc[2]) < 1e-6


def test_spatial_jacobian_eq32_against_mechanism_motion():
    """Eq. (32): J c_dot = ((s_i - b_i)^T s_i_dot, rho_j rho_j_dot) on a rigid platform motion.

    Rows 1-3 come from |S_i B_i| constant: (s_i - b_i)^T b_i_dot = (s_i - b_i)^T s_i_dot
    (eq. (28) after the H_i^{-1} term drops out); rows 4-6 are the UPS legs.
    """
    robot = load_robot("redundant-spatial")
    h = 1e-6
    axis = np.array([0.3, -0.2, 0.5])
    v = np.array([0.05, 0.02, -0.04])

    def pose(t):
        return Pose(robot.home.position + t * v, so3_exp(t * axis))

    pts = robot.configuration(pose(0.0))
    fwd, bwd = robot.configuration(pose(h)), robot.configuration(pose(-h))
    dot = {k: (fwd[k] - bwd[k]) / (2 * h) for k in pts}
    c_dot = np.concatenate([(sum(dot[f"b{i}"] for i in (1, 2, 3)) / 3), axis])
    rhs = [(pts[f"s{i}"] - pts[f"b{i}"]) @ dot[f"s{i}"] for i in (1, 2, 3)]
    rhs += [(pts[b] - pts[a]) @ (dot[b] - dot[a]) for a, b in R.SPATIAL_UPS_LEGS]
    np.testing.assert_allclose(R.jacobian_spatial(pts) @ c_dot, rhs, atol=1e-8)


def test_example_b_first_configuration_matches_printed_points():
    """Seed 003 sec. V-B: the printed s_i (two decimals) follow from the S_i rule and |S_i B_i| = 0.1.

    The rule is applied to the printed b_i, themselves rounded to 0.005, so
    s_i can differ from its printed value by a rounding of b_i plus one of
    s_i: 0.01 (s3 z is 1.0754 from b3 = (0.35, 0, 1.15), printed 1.07).
    """
    first = R.example_b_path(2)[0]
    printed = {"s1": (-0.23, -0.43, 1.59), "s2": (-0.15, 0.47, 1.59), "s3": (0.39, -0.06, 1.07)}
    for k, v in printed.items():
        np.testing.assert_allclose(first[k], v, atol=0.01)
        assert np.linalg.norm(first[k] - first[f"b{k[1]}"]) == pytest.approx(0.1, abs=1e-12)
    robot = load_robot("redundant-spatial")
    for k in printed:
        np.testing.assert_allclose(robot.configuration(robot.home)[k], first[k], atol=1e-12)


def test_errors_name_the_field(tmp_path):
    with pytest.raises(ValueError, match=r"missing point\(s\) \['p7'\]"):
        R.validate_points("redundant-planar-ternary", {f"p{i}": [0, 0] for i in range(1, 7)})
    with pytest.raises(ValueError, match=r"points\['p1'\]"):
        R.validate_points("redundant-planar-ternary", {**{f"p{i}": [0, 0] for i in range(1, 8)}, "p1": [0, 0, 0]})
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\narchitecture: redundant-planar-binary\npoints: {a1: [0, 0]}\n")
    with pytest.raises(RobotFileError, match="missing point"):
        load_robot(str(bad))
    robot = load_robot("redundant-planar-binary")
    with pytest.raises(ValueError, match="joints"):
        robot.forward_kinematics(np.zeros(3))


@pytest.mark.parametrize("name", R.ROBOT_NAMES)
def test_scene_hook_is_valid(name):
    """The report's scene hook: frames of the same shapes, first frame at -0.2 L from home."""
    from parakin.report.scene import validate_scene

    robot = load_robot(name)
    scene = validate_scene(robot.scene(3))
    assert len(scene["frames"]) == 3
    mid = scene["frames"][1]["points"]["joint points"]
    home = np.array([np.pad(robot.home_points[k], (0, 3 - robot.dimension)) for k in R.ROBOT_POINTS[name]])
    np.testing.assert_allclose(mid, home, atol=1e-12)
    assert scene["frames"][0]["segments"]["actuators"].shape == (robot.n_joints, 2, 3)


def test_planar_workspace_hook():
    """The planar sweep: every grid pose reachable; the singular poses of the held-redundancy
    Jacobian are counted, and the counts are consistent."""
    from parakin.analysis.workspace import WorkspaceRequest

    robot = load_robot("redundant-planar-binary")
    s = R.planar_workspace(robot, WorkspaceRequest(7, 0.01))["summary"]
    assert s["points"] == 49 and s["measure_unit"] == "m^2"
    assert s["satisfied"]["reachable"] == 49 and s["feasible"] <= s["satisfied"]["singularity"]
    assert s["grid"]["x"]["min"] == pytest.approx(robot.home.position[0] - 2 * robot.characteristic_length)
    with pytest.raises(Exception, match="planar"):
        R.planar_workspace(load_robot("redundant-spatial"), WorkspaceRequest(3, 0.01))
