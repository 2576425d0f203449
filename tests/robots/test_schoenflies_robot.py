"""H4, I4, Par4 and Delta as catalog robots: files, the HolonomicRobot protocol, CLI (seeds 001, 002)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import parakin.robots.schoenflies_robot  # noqa: F401  (registers h4, i4, par4, delta)
from parakin.analysis.singularity import jacobian_measures
from parakin.cli.main import app
from parakin.geometry.pose import Pose, TaskSpace
from parakin.model import RobotFileError, catalog_names
from parakin.model.catalog import path_of
from parakin.robots import delta as D
from parakin.robots import load_robot
from parakin.robots.delta import delta_default
from parakin.robots.h4 import h4_example, h4_symmetric
from parakin.robots.par4 import i4, par4
from parakin.robots.protocols import HolonomicRobot, rotational_mask

NAMES = ["h4-example", "h4-symmetric", "i4", "par4", "delta"]
MM = 1e-3
SEED_POSE = Pose.schoenflies(np.array([5, -5, -30]) * MM, np.pi / 6)
SEED_Q = np.array([13.021, -7.488, 9.679, 15.770]) * MM
runner = CliRunner()


def _near_home(robot, shape, seed):
    """Reachable poses around home: x, y, z within one characteristic length, theta within 0.3 rad."""
    rng = np.random.default_rng(seed)
    n = int(np.prod(shape))
    L = robot.characteristic_length
    home = np.concatenate([robot.home.position, [robot.home.theta]])
    x = home + rng.uniform(-1, 1, (4 * n, 4)) * np.array([L, L, L, 0.3])
    ok = robot.inverse_kinematics(Pose.schoenflies(x[:, :3], x[:, 3])).reachable
    x = x[ok][:n]
    assert len(x) == n
    x = x.reshape(shape + (4,))
    return Pose.schoenflies(x[..., :3], x[..., 3]), x


def _file(tmp_path, name, **changes):
    data = yaml.safe_load(path_of(name).read_text())
    for key, value in changes.items():
        if value is None:
            data.pop(key, None)
        else:
            data[key] = value
    path = tmp_path / f"{name}-variant.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _cli(*args):
    result = runner.invoke(app, list(args))
    return result.exit_code, json.loads(result.stdout) if result.stdout.strip() else None


@pytest.mark.parametrize("name", NAMES)
def test_catalog_robot_loads_and_satisfies_the_protocol(name):
    robot = load_robot(name)
    assert name in catalog_names()
    assert isinstance(robot, HolonomicRobot)
    assert robot.task_space is TaskSpace.SCHOENFLIES and robot.dof == 4 and robot.n_joints == 4
    assert robot.architecture == name.split("-")[0] and robot.characteristic_length > 0
    ik = robot.inverse_kinematics(robot.home)
    assert ik.joints.shape == (4,) and bool(ik.reachable)
    checks = robot.limit_checks(robot.home, ik)
    assert checks and all(bool(v) for v in checks.values())
    text = json.dumps(robot.describe(), allow_nan=False)
    desc = json.loads(text)
    assert desc["name"] == name and desc["dof"] == 4 and desc["units"] == {"length": "m", "angle": "rad"}


@pytest.mark.parametrize("name, factory", [("h4-example", h4_example), ("h4-symmetric", h4_symmetric),
                                           ("i4", i4), ("par4", par4)])
def test_catalog_geometry_is_the_documented_one(name, factory):
    """The files (in mm and degrees) give, in SI, exactly the geometries of parakin.robots.h4 / par4."""
    got, ref = load_robot(name).geometry, factory()
    for key in ("base_points", "actuator_axes", "arm_lengths", "rod_lengths", "rod_pair_axes", "rod_pair_widths",
                "lever", "offsets", "ik_branch", "home_pose"):
        np.testing.assert_allclose(getattr(got, key), getattr(ref, key), atol=1e-12, err_msg=key)
    assert (got.actuator, got.platform, got.coupled_halves) == (ref.actuator, ref.platform, ref.coupled_halves)
    assert got.ratio == pytest.approx(ref.ratio) and got.tau0 == ref.tau0


def test_delta_file_is_the_default_geometry():
    got, ref = load_robot("delta").geometry, delta_default()
    for key in ("base_radius", "arm_length", "forearm_length", "platform_radius"):
        assert getattr(got, key) == pytest.approx(getattr(ref, key), abs=1e-15)
    np.testing.assert_allclose(got.axes, ref.axes, atol=1e-15)


def test_seed_002_inverse_kinematics_through_the_catalog():
    """Seed 002 sec. 3.2.2: (5, -5, -30 mm, pi/6) gives q = (13.021, -7.488, 9.679, 15.770) mm (printed to 1 um)."""
    robot = load_robot("h4-example")
    ik = robot.inverse_kinematics(SEED_POSE)
    assert bool(ik.reachable)
    np.testing.assert_allclose(ik.joints / MM, SEED_Q / MM, atol=6e-4)
    np.testing.assert_allclose(np.linalg.norm(ik.details["rods"], axis=-1), robot.geometry.rod_lengths, atol=1e-15)


def test_seed_002_condition_number_at_the_origin():
    """Seed 002 sec. 3.6.2: condition number about 8.56 at the origin pose, i.e. the unscaled J^-1 in mm
    (rotation column per mm of characteristic length); 1 / inverse_condition of the measures."""
    robot = load_robot("h4-example")
    m = robot.singularity_report(robot.home, characteristic_length=1e-3)["measures"]
    assert 1.0 / m["inverse_condition"] == pytest.approx(8.559, abs=1e-3)


@pytest.mark.parametrize("name", NAMES)
def test_ik_fk_round_trip_batched(name):
    robot = load_robot(name)
    pose, x = _near_home(robot, (3, 4), seed=1)
    ik = robot.inverse_kinematics(pose)
    assert ik.joints.shape == (3, 4, 4) and ik.reachable.all()
    L = robot.characteristic_length
    guess = Pose.schoenflies(x[..., :3] + 0.1 * L, x[..., 3] + 0.05)
    fk = robot.forward_kinematics(ik.joints, guess)
    assert fk.converged.all() and fk.residual.max() <= 1e-12 * L
    np.testing.assert_allclose(fk.pose.position, x[..., :3], atol=1e-10 * L)
    np.testing.assert_allclose(fk.pose.theta, x[..., 3], atol=1e-9)


@pytest.mark.parametrize("name", NAMES)
def test_inverse_jacobian_against_finite_differences(name):
    """dq/d(x, y, z, theta) against central differences of the IK through Pose.schoenflies."""
    robot = load_robot(name)
    pose, x = _near_home(robot, (6,), seed=2)
    J = robot.inverse_jacobian(pose)
    assert J.shape == (6, 4, 4)
    np.testing.assert_allclose(J, robot.inverse_jacobian(pose, robot.inverse_kinematics(pose)), atol=0)
    steps = np.array([1e-4, 1e-4, 1e-4, 1e-3]) * np.array([robot.characteristic_length] * 3 + [1.0])
    fd = np.empty_like(J)
    for k in range(4):
        d = np.zeros(4)
        d[k] = steps[k]
        plus, minus = x + d, x - d
        fd[..., k] = (robot.inverse_kinematics(Pose.schoenflies(plus[:, :3], plus[:, 3])).joints
                      - robot.inverse_kinematics(Pose.schoenflies(minus[:, :3], minus[:, 3])).joints) / (2 * steps[k])
    scale = np.abs(J).max(axis=(-2,), keepdims=True)
    np.testing.assert_allclose(J / scale, fd / scale, atol=1e-6)


def test_delta_jacobian_is_block_diagonal():
    """The tool shaft: q4 = theta, so J = diag(J_xyz, 1) and FK keeps theta = q4."""
    robot = load_robot("delta")
    pose, x = _near_home(robot, (5,), seed=3)
    J = robot.inverse_jacobian(pose)
    np.testing.assert_allclose(J[:, :3, 3], 0, atol=0)
    np.testing.assert_allclose(J[:, 3], np.tile([0, 0, 0, 1.0], (5, 1)), atol=0)
    np.testing.assert_allclose(J[:, :3, :3], D.inverse_jacobian(robot.geometry, x[:, :3]), rtol=1e-14)
    np.testing.assert_allclose(robot.inverse_kinematics(pose).joints[:, 3], x[:, 3], atol=0)


def test_fk_all_report_of_the_seed_joints():
    """Seed 002 sec. 3.2.2: FK of q has the real roots T = 0.268 (the pose) and T = -2.882
    (x = 3, y = -7.95, z = -14.58 mm, theta = -2.47); 8 complex modes in all (the seed's
    "16th degree / twelve solutions" come from squaring eq. (29); see test_h4.py)."""
    robot = load_robot("h4-example")
    payload, ok = robot.forward_kinematics_all_report(SEED_Q)
    assert ok and payload["count"] == 8 and payload["real_count"] == 2 and len(payload["solutions"]) == 8
    real = [s for s in payload["solutions"] if s["real"]]
    assert len(real) == 2 and all(s["residual"] < 1e-12 for s in payload["solutions"])
    assert all(set(s["pose"]) == {"position", "quaternion", "theta"} for s in payload["solutions"])
    by_theta = sorted(real, key=lambda s: s["pose"]["theta"])
    np.testing.assert_allclose(np.array(by_theta[1]["pose"]["position"]) / MM, [5, -5, -30], atol=5e-3)
    assert np.tan(by_theta[1]["pose"]["theta"] / 2) == pytest.approx(0.268, abs=5e-4)
    np.testing.assert_allclose(np.array(by_theta[0]["pose"]["position"]) / MM, [3.0, -7.95, -14.58], atol=6e-3)
    assert by_theta[0]["pose"]["theta"] == pytest.approx(-2.47, abs=5e-3)
    w, _, _, z = by_theta[0]["pose"]["quaternion"]
    assert 2 * np.arctan2(z, w) == pytest.approx(by_theta[0]["pose"]["theta"], abs=1e-12)


def _unassemblable_delta_joints(robot):
    """Arm angles whose three forearm spheres do not meet (h2 < 0), plus q4 = 0."""
    qs = np.random.default_rng(4).uniform(-np.pi, np.pi, (4000, 3))
    _, _, h2, planar = D.sphere_intersection(robot.geometry, qs)
    return np.append(qs[planar & (h2 < -1e-3)][0], 0.0)


def test_delta_fk_all_real_and_complex():
    """Two assembly modes of the sphere intersection: real at home (the lower one is home), a complex
    pair (residual ~0 in the bilinear equations, ok = False) where the spheres do not meet."""
    robot = load_robot("delta")
    q = robot.inverse_kinematics(robot.home).joints
    payload, ok = robot.forward_kinematics_all_report(q)
    assert ok and payload["count"] == 2 and payload["real_count"] == 2
    lower = min(payload["solutions"], key=lambda s: s["pose"]["position"][2])
    np.testing.assert_allclose(lower["pose"]["position"], robot.home.position, atol=1e-12)
    payload, ok = robot.forward_kinematics_all_report(_unassemblable_delta_joints(robot))
    assert not ok and payload["count"] == 2 and payload["real_count"] == 0
    assert all(s["residual"] < 1e-12 and max(map(abs, s["imag"])) > 1e-3 for s in payload["solutions"])


def test_delta_fk_picks_the_mode_nearest_the_guess():
    robot = load_robot("delta")
    q = robot.inverse_kinematics(robot.home).joints
    both, _ = D.forward_kinematics(robot.geometry, q[:3], both=True)
    up = robot.forward_kinematics(q, Pose.schoenflies(both[1] + 0.01, 0.0))
    np.testing.assert_allclose(up.pose.position, both[1], atol=1e-14)
    assert bool(up.converged) and int(up.iterations) == 0


def test_fk_failures_are_values():
    """Joints that cannot be assembled: converged False with the residual, no exception."""
    h4 = load_robot("h4-example")
    bad = h4.forward_kinematics(np.array([0.0, 0.0, 0.0, 1.0]), max_iter=20)
    assert not bool(bad.converged) and float(bad.residual) > 0.1
    delta = load_robot("delta")
    bad = delta.forward_kinematics(_unassemblable_delta_joints(delta))
    assert not bool(bad.converged) and float(bad.residual) > 1e-4
    with pytest.raises(ValueError, match="joints"):
        h4.forward_kinematics(np.zeros(3))


def _arm_frame_angle(rods, q, q_home, rods_home, axes):
    """Independent arm-end joint angle: the rod in the arm frame (a(q), w, a(q) x w) against home."""
    w = np.cross([0.0, 0.0, 1.0], axes)

    def frame(angle):
        a = np.cos(angle)[..., None] * axes - np.sin(angle)[..., None] * np.array([0.0, 0.0, 1.0])
        return np.stack([a, np.broadcast_to(w, a.shape), np.cross(a, w)], -2)

    local = np.einsum("...ij,...j->...i", frame(q), rods)
    local_home = np.einsum("...ij,...j->...i", frame(q_home), rods_home)
    cos = np.sum(local * local_home, -1) / (np.linalg.norm(local, axis=-1) * np.linalg.norm(local_home, axis=-1))
    return np.arccos(np.clip(cos, -1, 1))


@pytest.mark.parametrize("name", ["par4", "delta"])
def test_arm_end_joint_angles_against_the_arm_frame(name):
    robot = load_robot(name)
    pose, _ = _near_home(robot, (8,), seed=5)
    ik = robot.inverse_kinematics(pose)
    plate_end, arm_end = robot.joint_angles(pose, ik)
    n = plate_end.shape[-1]
    axes = robot.geometry.actuator_axes if name == "par4" else robot.geometry.axes
    home_ik = robot.inverse_kinematics(robot.home)
    ref = _arm_frame_angle(ik.details["rods"], ik.joints[:, :n], home_ik.joints[:n], home_ik.details["rods"], axes)
    np.testing.assert_allclose(arm_end, ref, atol=1e-7)
    assert np.all(plate_end > 1e-4) and not np.allclose(plate_end, arm_end)


def test_limit_checks_follow_the_file(tmp_path):
    """Each limit of a par4 file switches its check (and only its check) at the stated value."""
    base = load_robot("par4")
    pose, _ = _near_home(base, (50,), seed=6)
    plate_end, arm_end = base.joint_angles(pose)
    worst = np.degrees(np.maximum(plate_end, arm_end).max(-1))
    cone = float(np.median(worst))
    robot = load_robot(_file(tmp_path, "par4", joint_limits={"rod_cone": cone, "parallelogram_min_angle": 89.99},
                             theta_range={"min": -10, "max": 10}, actuators={
                                 **yaml.safe_load(path_of("par4").read_text())["actuators"],
                                 "range": {"min": 15, "max": 25}}))
    checks = robot.limit_checks(pose)
    np.testing.assert_array_equal(checks["joint_cones"], worst <= cone)
    assert 0 < checks["joint_cones"].sum() < 50
    np.testing.assert_array_equal(checks["theta_range"], np.abs(pose.theta) <= np.radians(10))
    q = robot.inverse_kinematics(pose).joints
    np.testing.assert_array_equal(checks["arm_range"], np.all((q >= np.radians(15)) & (q <= np.radians(25)), -1))
    assert not checks["parallelogram"].any()
    assert all(base.limit_checks(pose)[k].all() for k in ("joint_cones", "parallelogram", "arm_range"))


def test_units_are_converted(tmp_path):
    """The same H4 written in metres and radians is the same robot."""
    data = yaml.safe_load(path_of("h4-example").read_text())
    metres = dict(data, units={"length": "m", "angle": "rad"})
    metres["actuators"] = dict(data["actuators"], points=[[v * MM for v in p] for p in data["actuators"]["points"]])
    metres["rods"] = {"lengths": [v * MM for v in data["rods"]["lengths"]], "parallelogram_widths": 0.012}
    metres["plate"] = {"central_half_length": 0.006, "lateral_half_length": 0.006}
    path = tmp_path / "h4-m.yaml"
    path.write_text(yaml.safe_dump(metres))
    a, b = load_robot(path), load_robot("h4-example")
    np.testing.assert_allclose(a.inverse_kinematics(SEED_POSE).joints, b.inverse_kinematics(SEED_POSE).joints, atol=1e-15)


@pytest.mark.parametrize("change, fragment", [
    ({"colour": "red"}, "Extra inputs"),
    ({"home": {"position": [0, 0, 2000], "theta": 0}}, "not reachable"),
    ({"home": {"position": [0, 0, -800], "rpy": [0, 0, 0]}}, "only 'position' and 'theta'"),
    ({"actuators": {"type": "revolute", "points": [[0, 0, 0]] * 4}}, "arm_lengths"),
    ({"theta_range": {"min": 1, "max": -1}}, "smaller than max"),
    ({"plate": {"rod_length": 100}}, "joint_offsets"),
])
def test_file_errors_name_the_field(tmp_path, change, fragment):
    with pytest.raises(RobotFileError, match=fragment):
        load_robot(_file(tmp_path, "par4", **change))


def test_singularity_reports():
    """Seed 001 sec. III-B: symmetric H4 is internally singular at home (rank 3 of its 4x4 matrix),
    the non-symmetric example is not (rank 4), Par4 is not (J_int of rank 3, eq. (14)); the measures
    are those of the homogenised inverse Jacobian."""
    sym = load_robot("h4-symmetric").singularity_report(Pose.schoenflies(np.zeros(3), 0.0))
    assert sym["internal"]["rank"] == 3 and sym["internal"]["singular"] and abs(sym["internal"]["D"][0]) < 1e-12
    assert load_robot("h4-example").singularity_report(SEED_POSE)["internal"]["rank"] == 4
    par4_robot = load_robot("par4")
    rep = par4_robot.singularity_report(par4_robot.home)
    assert rep["internal"]["rank"] == 3 and not rep["internal"]["singular"] and len(rep["internal"]["D"]) == 4
    assert not rep["over_mobility"] and not rep["under_mobility"] and abs(rep["det_Jx"]) > 1e-3
    ref = jacobian_measures(par4_robot.inverse_jacobian(par4_robot.home), rotational_mask(TaskSpace.SCHOENFLIES),
                            par4_robot.characteristic_length).to_json()
    assert rep["measures"] == pytest.approx(ref)
    delta = load_robot("delta")
    rep = delta.singularity_report(delta.home)
    assert "internal" not in rep and rep["reachable"] and 0 < rep["measures"]["inverse_condition"] <= 1
    far = delta.singularity_report(Pose.schoenflies(np.array([0, 0, -5.0]), 0.0))
    assert far["reachable"] is False and far["det_Jx"] is None


def _pose_json(pose):
    return json.dumps({"position": [float(v) for v in pose.position], "theta": float(pose.theta)})


@pytest.mark.parametrize("name", ["h4-example", "par4"])
def test_cli_commands(name):
    robot = load_robot(name)
    pose = SEED_POSE if name == "h4-example" else _near_home(robot, (1,), seed=7)[0][0]
    p = _pose_json(pose)
    code, ik = _cli("ik", name, "--pose", p, "--json")
    assert code == 0 and ik["status"] == "ok" and len(ik["joints"]) == 4 and ik["robot"] == name
    assert set(ik["limits"]) >= {"joint_cones", "parallelogram", "theta_range"}
    q = json.dumps(ik["joints"])
    code, fk = _cli("fk", name, "--joints", q, "--guess", p, "--json")
    assert code == 0 and fk["converged"]
    np.testing.assert_allclose(fk["pose"]["position"], pose.position, atol=1e-12)
    code, fk_all = _cli("fk", name, "--joints", q, "--all", "--json")
    assert code == 0 and fk_all["count"] == 8 and fk_all["real_count"] >= 1
    assert {"pose", "real", "residual"} <= set(fk_all["solutions"][0])
    assert min(np.abs(np.array(s["pose"]["position"]) - pose.position).max() for s in fk_all["solutions"] if s["real"]) < 1e-9
    code, jac = _cli("jacobian", name, "--pose", p, "--json")
    assert code == 0
    np.testing.assert_allclose(jac["inverse_jacobian"], robot.inverse_jacobian(pose), rtol=1e-12)
    code, sing = _cli("singularity", name, "--pose", p, "--json")
    assert code == 0 and {"determinant", "inverse_condition", "min_singular_value",
                          "characteristic_length"} <= set(sing["measures"])
    assert {"rank", "D"} <= set(sing["internal"]) and {"det_Jx", "det_Jq"} <= set(sing)


def test_cli_seed_values_and_exit_codes():
    code, ik = _cli("ik", "h4-example", "--pose", _pose_json(SEED_POSE), "--json")
    np.testing.assert_allclose(np.array(ik["joints"]) / MM, SEED_Q / MM, atol=6e-4)
    code, fk_all = _cli("fk", "h4-example", "--joints", json.dumps(list(SEED_Q)), "--all", "--json")
    assert code == 0 and (fk_all["count"], fk_all["real_count"]) == (8, 2)
    code, out = _cli("ik", "delta", "--pose", '{"position": [0, 0, -5], "theta": 0}', "--json")
    assert code == 1 and out["status"].startswith("unreachable")
    code, sing = _cli("singularity", "delta", "--pose", '{"position": [0, 0, -0.7], "theta": 0.3}', "--json")
    assert code == 0 and "internal" not in sing and sing["measures"]["determinant"] is not None


def test_cli_workspace_sweep():
    code, body = _cli("workspace", "h4-example", "--resolution", "6", "--json")
    assert code == 0
    summary = body["summary"]
    assert summary["points"] == 216 and summary["sweep"] == "constant-orientation"
    assert {"reachable", "stroke", "theta_range", "joint_cones", "parallelogram", "singularity"} <= set(summary["satisfied"])
    assert 0 < summary["feasible"] < 216


def test_fk_all_reports_completeness_and_conditioning():
    """`fk --all` of the Schoenflies robots carries "complete", "paths_failed" and per-solution
    "condition" (as the Gough-Stewart payload does); the condition number agrees with an
    independent one from the velocity Jacobians of seed 002 eqs. (34)-(35)."""
    from parakin.model import load_robot
    from parakin.robots import schoenflies as S

    robot = load_robot("h4-example")
    q = robot.inverse_kinematics(robot.home).joints
    payload, ok = robot.forward_kinematics_all_report(q)
    assert ok and payload["complete"] and payload["paths_failed"] == 0 and payload["count"] == 8
    g = robot.geometry
    for sol in payload["solutions"]:
        if not sol["real"]:
            continue
        x = np.array(sol["pose"]["position"] + [sol["pose"]["theta"]])
        Jx, _ = S.velocity_jacobians(g, x, q)
        J = np.array(Jx, dtype=float).copy()
        J[:, 3] /= robot.characteristic_length
        expected = np.linalg.cond(J / g.rod_lengths[:, None])
        assert sol["condition"] == pytest.approx(expected, rel=1e-6)
    sym = load_robot("h4-symmetric")
    payload, _ = sym.forward_kinematics_all_report(sym.inverse_kinematics(sym.home).joints)
    assert not payload["complete"] and payload["paths_failed"] == 4
    delta = load_robot("delta")
    payload, ok = delta.forward_kinematics_all_report(delta.inverse_kinematics(delta.home).joints)
    assert ok and payload["complete"] and payload["paths_failed"] == 0
    assert all(s["condition"] is None or s["condition"] >= 1 for s in payload["solutions"])
