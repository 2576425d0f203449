"""Alg. 3.1 BestViaPose for the 4-bRRPS (thesis 000 sec. 3.3)."""

import numpy as np
import pytest

import parakin.robots.brrps  # noqa: F401  (registration)
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_log
from parakin.planning import maneuvers as M
from parakin.robots import load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


@pytest.fixture(scope="module")
def maneuver(robot):
    start = Pose(np.array([0.01, 0.0, 0.42]), rpy_to_matrix([0.0, 0.01, 0.0]))
    final = Pose(np.array([0.0, 0.012, 0.421]), rpy_to_matrix([0.01, 0.0, 0.02]))
    return M.best_via_pose(robot, start, final)


def test_via_pose_conditions(robot, maneuver):
    """Fig. 3.3: the via pose keeps the first pair in its initial planes and the second in its
    final planes, i.e. phi_V = (phi_I[i], phi_I[j], phi_F[k], phi_F[l])."""
    assert maneuver.found
    first, second = maneuver.batch.sequences[maneuver.best]
    phi_i = robot.configuration(maneuver.start).angles
    phi_f = robot.configuration(maneuver.final).angles
    phi_v = robot.configuration(maneuver.via).angles
    assert np.allclose(phi_v[list(first)], phi_i[list(first)], atol=1e-9)
    assert np.allclose(phi_v[list(second)], phi_f[list(second)], atol=1e-9)


def test_resimulated_maneuver_reaches_final_pose(robot, maneuver):
    """The best maneuver's actuator program, re-simulated with a finer FK tracking, reaches X_F,
    with exactly two clutches engaged in every motion."""
    program = maneuver.program()
    assert all(len(step["locked"]) == 2 for step in program)
    reached = M.simulate_program(robot, maneuver.start, program, steps=50)
    assert np.linalg.norm(reached.position[-1] - maneuver.final.position) < 1e-7
    assert np.abs(reached.rotation[-1] - maneuver.final.rotation).max() < 1e-7


def test_cost_is_reciprocal_objective(maneuver):
    """Sec. 3.3: cost = 1/n of (3.25) at the via pose; the best is the cheapest valid candidate."""
    b = maneuver.batch
    valid = b.valid
    assert np.allclose(b.cost[valid], 1.0 / b.objective[valid])
    assert np.isinf(b.cost[~valid]).all()
    assert maneuver.cost == pytest.approx(b.cost[valid].min())


def test_json_keys_and_reasons(robot, maneuver):
    """CLI keys of issue #6 and one reason per rejected candidate."""
    out = M.maneuver_to_json(maneuver)
    assert out["status"] == "ok"
    assert len(out["candidates"]) == 6
    for c in out["candidates"]:
        assert set(c) >= {"locked_first", "valid", "reason", "cost", "status", "samples"}
        assert (c["reason"] is None) == c["valid"]
        if not c["valid"]:
            assert c["reason"] in M.REASONS
    assert out["best"]["via"]["position"] == out["via_pose"]["position"]
    assert len(out["best"]["program"]) == 2


def test_rejection_out_of_stroke(robot):
    """A far target whose legs leave the stroke: every candidate is rejected with a reason."""
    start = Pose(np.array([0.0, 0.0, 0.42]), np.eye(3))
    final = Pose(np.array([0.0, 0.0, 0.47]), np.eye(3))
    m = M.best_via_pose(robot, start, final)
    assert not m.found
    assert (m.batch.flags[:, 2] | m.batch.flags[:, 0] | m.batch.flags[:, 1]).all()
    assert M.maneuver_to_json(m)["status"] == "no valid maneuver"


def test_turn_of_a_level_platform_needs_the_tilted_restarts(robot):
    """Turning a level platform about z (the prototype's normal maneuver, sec. 3.5): at roll =
    pitch = 0 the plane-condition Jacobian has rank 3 (vertical planes, horizontal levers), so
    Newton from the start alone cannot reach a via pose; the tilted restarts of via_pose can, and
    the re-simulated program reaches the turned pose with two clutches engaged in every motion."""
    start = Pose(np.array([0.0, 0.0, 0.42]), np.eye(3))
    final = Pose(start.position, rpy_to_matrix([0.0, 0.0, 0.05]))
    first, second = (0, 1), (2, 3)
    ang1 = robot.configuration(start).angles[list(first)]
    ang2 = robot.configuration(final).angles[list(second)]
    legs = first + second
    angles = np.concatenate([ang1, ang2])
    lever = robot.legs(start)[2][list(legs)]
    w = M.axis_direction(angles)
    jac = np.concatenate([w, np.cross(lever, w)], axis=-1)
    assert np.linalg.matrix_rank(jac, tol=1e-12) == 3
    _, _, err = M._via_newton(robot, start.position.copy(), start.rotation.copy(), legs, angles, 1e-11, 30)
    assert err > 1e-6  # stuck: no first-order descent direction
    via, ok, err = M.via_pose(robot, start, first, ang1, second, ang2)
    assert ok and err < 1e-11 * robot.characteristic_length
    tilt = np.linalg.norm(so3_log(via.rotation)[:2])
    assert tilt > 1e-4  # the via pose is tilted
    m = M.best_via_pose(robot, start, final)
    assert m.found
    reached = M.simulate_program(robot, start, m.program(), steps=40)
    assert np.abs(reached.position[-1] - final.position).max() < 1e-6 * robot.characteristic_length
    assert np.abs(reached.rotation[-1] - final.rotation).max() < 1e-6
    assert all(len(motion["locked"]) == 2 for motion in m.program())
