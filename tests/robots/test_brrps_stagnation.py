"""The stagnation case of the 4-bRRPS (thesis 000 sec. 3.5; issue #6 item 5).

The thesis (sec. 3.5, second video): with all leg planes (defined by ``w_1i``)
through one line and the legs moving with the same vertical velocity, the
platform does not rotate, whatever the number of maneuver iterations and
whichever clutch pair is engaged. Reproduced on the catalog ``4brrps`` with its
legs rearranged so that their planes share a vertical line; controls show that a
program that is not the common vertical translation does rotate the platform
(so the stagnation assertions can fail). One finding of the model is tested too:
its leg planes are always vertical, so the common vertical translation
stagnates even when the planes do not share a line (see
:mod:`parakin.robots.brrps_stagnation`).
"""

from __future__ import annotations

import numpy as np
import pytest

from parakin.examples.brrps_stagnation import EXAMPLES, LINE_POINT
from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import so3_log
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.robots import load_robot
from parakin.robots.brrps_stagnation import (
    leg_planes, relocate_legs_through_line, stagnation_check, track_program, translation_program,
)

DEPTH = 0.05
SAMPLES = 10


@pytest.fixture(scope="module")
def catalog():
    return load_robot("4brrps")


@pytest.fixture(scope="module")
def robot(catalog):
    return relocate_legs_through_line(catalog, LINE_POINT)


def _rotation(run, start) -> np.ndarray:
    """Angle (rad) of every sample's rotation relative to the start."""
    return np.linalg.norm(so3_log(run.poses.rotation @ start.rotation.T), axis=-1)


def _cycle(robot, start, depth=DEPTH, samples=SAMPLES):
    down = translation_program(robot, start, np.linspace(0.0, -depth, samples + 1))
    return np.concatenate([down, down[::-1][1:]])


def _trace_intersection(a0, d0, a1, d1):
    """Intersection of two lines of the base plane, each a point and a direction (independent of the library)."""
    t = np.linalg.solve(np.column_stack([d0, -d1]), a1 - a0)
    return a0 + t[0] * d0


def test_relocated_legs_share_one_line(robot, catalog):
    """The rearranged robot: every pair of leg traces meets at the chosen point (2-D line intersections)."""
    world = robot.legs(robot.home)[3][:, :2]
    a = robot.base_points[:, :2]
    meets = [_trace_intersection(a[i], world[i] - a[i], a[j], world[j] - a[j])
             for i in range(4) for j in range(i + 1, 4)]
    assert np.allclose(meets, LINE_POINT, atol=1e-12)
    check = stagnation_check(robot, robot.home)
    assert bool(check.shares_line) and bool(check.shares_direction)
    assert np.allclose(check.line_point[:2], LINE_POINT, atol=1e-12) and np.allclose(check.direction, [0, 0, 1])
    # Unchanged by the rearrangement: home leg lengths (equal), limits, home pose.
    assert np.allclose(robot.legs(robot.home)[0], catalog.legs(catalog.home)[0], atol=1e-12)
    assert all(bool(v) for v in robot.limit_checks(robot.home).values())


def test_catalog_planes_do_not_share_a_line(catalog):
    """The catalog's alternating twist: planes 1 and 3 (2 and 4) are parallel and distinct, no common line."""
    check = stagnation_check(catalog, catalog.home)
    planes = leg_planes(catalog, catalog.home)
    assert abs(abs(planes.normals[0] @ planes.normals[2]) - 1) < 1e-12
    assert not bool(check.shares_line) and float(check.line_residual) > 0.05
    assert bool(check.shares_direction)  # every plane of this model is vertical


def test_translation_rates_match_finite_differences(robot):
    """``translation_rates`` (g_i . z) against the derivative of :func:`translation_program`."""
    pose = parse_pose('{"position": [0.004, -0.003, 0.31], "rpy": [0.02, -0.01, 0.03]}', TaskSpace.SE3, "pose")
    h = 1e-6
    lengths = translation_program(robot, pose, [-h, h])
    fd = (lengths[1] - lengths[0]) / (2 * h)
    assert np.allclose(stagnation_check(robot, pose).translation_rates, fd, atol=1e-8)


def test_translation_lies_on_every_clutch_manifold(robot):
    """Along the vertical translation all four legs stay in their start planes (all clutches could be engaged)."""
    start = robot.home
    s = np.linspace(0.0, -DEPTH, 6)
    moved = Pose(start.position + s[:, None] * [0.0, 0.0, 1.0], np.broadcast_to(start.rotation, (6, 3, 3)))
    angles = robot.configuration(start).angles
    assert np.max(np.abs(robot.plane_residual(moved, (0, 1, 2, 3), angles))) < 1e-15
    assert np.allclose(robot.legs(moved)[0], translation_program(robot, start, s), atol=1e-15)
    for name in robot.modes():
        mode = robot.mode(name, angles[list(robot.mode(name).locked)])
        assert np.max(np.abs(mode.constraint_residual(moved))) < 1e-15
        # Not singular along the path, so forward kinematics has no other branch to follow.
        cond = np.linalg.cond(mode.full_jacobian(moved) * np.array([1, 1, 1, 10, 10, 10]))
        assert np.max(cond) < 1e3


def test_no_rotation_in_any_single_mode(robot):
    """Each of the six clutch pairs engaged throughout: the platform only translates; no phi_i changes."""
    start = robot.home
    program = _cycle(robot, start)
    for locked in robot.locked_sets():
        run = track_program(robot, start, program, locked)
        assert run.ok, locked
        assert np.max(_rotation(run, start)) < 1e-9, locked
        assert np.max(np.abs(run.angles - run.angles[0])) < 1e-9
        assert np.max(np.abs(run.poses.position[:, :2] - start.position[:2])) < 1e-9
        assert np.isclose(run.poses.position[SAMPLES, 2], start.position[2] - DEPTH, atol=1e-9)


def test_no_rotation_whatever_the_switching_and_iterations(robot):
    """Every locking sequence of Alg. 3.1, three maneuver iterations: the orientation never changes."""
    start = robot.home
    cycle = _cycle(robot, start)
    program = np.concatenate([cycle, cycle[1:], cycle[1:]])
    check = stagnation_check(robot, start, leg_rates=program[1] - program[0])
    assert bool(check.stagnant) and bool(check.shares_line)
    for first, second in robot.locking_sequences():
        run = track_program(robot, start, program, ([first] * SAMPLES + [second] * SAMPLES) * 3)
        assert run.ok and np.max(_rotation(run, start)) < 1e-9, (first, second)
        assert np.allclose(run.poses.position[-1], start.position, atol=1e-9)


def test_control_a_program_off_the_translation_rotates(robot):
    """Control: leg 1 two per cent faster. With clutch switching the platform ends rotated by > 0.02 rad
    (the maneuver effect); in one mode down and back it returns (no switching, no net motion). So the
    stagnation assertions above can fail."""
    start = robot.home
    program = _cycle(robot, start)
    program[:, 0] = program[0, 0] + 1.02 * (program[:, 0] - program[0, 0])
    check = stagnation_check(robot, start, leg_rates=program[1] - program[0])
    assert bool(check.shares_line) and not bool(check.stagnant) and float(check.program_residual) > 1e-3
    for first, second in robot.locking_sequences():
        switched = track_program(robot, start, program, [first] * SAMPLES + [second] * SAMPLES)
        assert switched.ok and _rotation(switched, start)[-1] > 0.02, (first, second)
        same = track_program(robot, start, program, first)
        assert same.ok and _rotation(same, start)[SAMPLES] > 0.01 and _rotation(same, start)[-1] < 1e-9


def test_model_finding_shared_line_not_needed(catalog):
    """The model's planes are always vertical: the catalog robot, whose planes share no line, does not rotate
    under the common vertical translation either (every locking sequence, from a tilted pose where all six
    modes are regular). What decides stagnation here is the program."""
    start = parse_pose('{"position": [0.01, 0.005, 0.40], "rpy": [0.02, 0.01, 0.03]}', TaskSpace.SE3, "start")
    assert not bool(stagnation_check(catalog, start).shares_line)
    program = _cycle(catalog, start)
    for first, second in catalog.locking_sequences():
        run = track_program(catalog, start, program, [first] * SAMPLES + [second] * SAMPLES)
        assert run.ok and np.max(_rotation(run, start)) < 1e-9, (first, second)


def test_seed_examples_agree():
    """The SeedExample entries of sec. 3.5 (evaluated like ``parakin examples``)."""
    for entry in EXAMPLES:
        result = entry.evaluate()
        assert result["agrees"], result


def test_bad_input(catalog):
    with pytest.raises(InputError, match="base joint lies on the line"):
        relocate_legs_through_line(catalog, catalog.base_points[0, :2])
    with pytest.raises(InputError, match="line_point"):
        relocate_legs_through_line(catalog, (0.0, 0.0, 0.0))
    with pytest.raises(InputError, match="leg_rates"):
        stagnation_check(catalog, catalog.home, leg_rates=np.ones(3))
    with pytest.raises(InputError, match="single pose"):
        translation_program(catalog, catalog.home[None], [0.0, 0.01])
    with pytest.raises(InputError, match="direction"):
        translation_program(catalog, catalog.home, [0.0], direction=[0.0, 0.0, 0.0])
    with pytest.raises(InputError, match="clutch sets"):
        track_program(catalog, catalog.home, np.ones((3, 4)), [(0, 1)])


def test_batched_check_matches_single(robot, catalog):
    """The detector is batched over leading axes."""
    poses = Pose(np.stack([robot.home.position, robot.home.position + [0.01, 0, 0]]),
                 np.stack([robot.home.rotation] * 2))
    batch = stagnation_check(robot, poses)
    for k in range(2):
        single = stagnation_check(robot, poses[k])
        assert np.allclose(batch.line_point[k], single.line_point)
        assert bool(batch.shares_line[k]) == bool(single.shares_line)
    assert bool(batch.shares_line[0]) and not bool(batch.shares_line[1])


def test_five_leg_robot_stagnates_too():
    """The 5-bRRPS (one clutch engaged, Table 3.1) rearranged the same way: no rotation in its modes either."""
    robot = relocate_legs_through_line(load_robot("5brrps"), LINE_POINT)
    start = robot.home
    assert bool(stagnation_check(robot, start).shares_line)
    program = _cycle(robot, start)
    for first, second in robot.locking_sequences()[::4]:
        run = track_program(robot, start, program, [first] * SAMPLES + [second] * SAMPLES)
        assert run.ok and np.max(_rotation(run, start)) < 1e-9, (first, second)
