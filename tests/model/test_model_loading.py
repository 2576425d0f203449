"""Robot files: schema validation, units, errors that name file, field and value, the catalog."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml

from parakin.model import RobotFileError, catalog_names, load_description, load_robot
from parakin.robots.protocols import RobotKind

MINIMAL = {
    "name": "mini",
    "architecture": "gough-stewart",
    "base_points": [[math.cos(a), math.sin(a), 0.0] for a in np.radians([0, 60, 120, 180, 240, 300])],
    "platform_points": [[0.5 * math.cos(a), 0.5 * math.sin(a), 0.0] for a in np.radians([30, 30, 150, 150, 270, 270])],
}


def write(tmp_path, data, name="robot.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_catalog_lists_the_issue_robots():
    names = catalog_names()
    for expected in ("hexapod", "stewart-6-3", "octahedral-3-3", "s-3sps", "dietmeier"):
        assert expected in names


@pytest.mark.parametrize("name", catalog_names())
def test_every_catalog_robot_loads_and_is_consistent_at_home(name):
    """Every catalog robot loads, describes itself as JSON, and (holonomic or
    switched) has finite inverse kinematics at its home pose in its first mode."""
    robot = load_robot(name)
    desc = json.loads(json.dumps(robot.describe()))
    assert desc["name"] == robot.name and desc["architecture"] == robot.architecture
    if robot.kind is RobotKind.NON_HOLONOMIC:
        assert robot.n_actuators < robot.dof
        return
    target = robot.mode(robot.modes()[0]) if robot.kind is RobotKind.SWITCHED else robot
    ik = target.inverse_kinematics(robot.home)
    assert ik.joints.shape == (target.n_joints,)
    assert np.all(np.isfinite(ik.joints)) and np.all(ik.reachable)


def test_minimal_file_needs_only_four_fields(tmp_path):
    robot = load_robot(write(tmp_path, MINIMAL))
    assert robot.name == "mini"
    assert np.all(np.isinf(robot.stroke_max)) and np.all(robot.stroke_min == 0)
    assert robot.geometry == "6-3"
    # Default characteristic length: the platform radius.
    assert robot.characteristic_length == pytest.approx(0.5)


def test_units_are_converted_to_si(tmp_path):
    data = dict(MINIMAL, units={"length": "mm", "angle": "deg"}, stroke={"min": 500, "max": 1500})
    data["joint_limits"] = {"base_cone": 30}
    data["home"] = {"position": [0, 0, 800], "rpy": [0, 0, 10]}
    robot = load_robot(write(tmp_path, data))
    assert robot.stroke_min[0] == pytest.approx(0.5)
    assert robot.stroke_max[0] == pytest.approx(1.5)
    assert robot.base_cone == pytest.approx(math.radians(30))
    assert robot.home.position[2] == pytest.approx(0.8)
    assert robot.base_points[0, 0] == pytest.approx(1e-3)
    yaw = math.atan2(robot.home.rotation[1, 0], robot.home.rotation[0, 0])
    assert yaw == pytest.approx(math.radians(10))


def test_units_shorthand(tmp_path):
    robot = load_robot(write(tmp_path, dict(MINIMAL, units="cm")))
    assert robot.base_points[0, 0] == pytest.approx(0.01)


@pytest.mark.parametrize(
    "change, field, fragment",
    [
        ({"base_points": None}, "base_points", "Field required"),
        ({"base_points": "six points"}, "base_points", "valid list"),
        ({"platform_points": [[0, 0, 0]] * 5}, "platform_points", "at least 6"),
        ({"leg_radius": "thick"}, "leg_radius", "valid number"),
        ({"architecture": "tripod-9000"}, "architecture", "unknown architecture"),
        ({"stroke": {"min": -1.0, "max": 2.0}}, "stroke", "greater than or equal to 0"),
        ({"stroke": {"min": 2.0, "max": 1.0}}, "stroke", "smaller than max"),
        ({"colour": "red"}, "colour", "Extra inputs"),
    ],
)
def test_bad_files_name_file_field_and_value(tmp_path, change, field, fragment):
    data = dict(MINIMAL)
    for key, value in change.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = value
    path = write(tmp_path, data)
    with pytest.raises(RobotFileError) as info:
        load_description(path)
    message = str(info.value)
    assert str(path) in message
    assert field in message
    assert fragment in message


def test_missing_required_field_is_reported(tmp_path):
    data = {k: v for k, v in MINIMAL.items() if k != "name"}
    with pytest.raises(RobotFileError, match=r"name: Field required"):
        load_description(write(tmp_path, data))


def test_not_yaml_and_not_a_mapping(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(RobotFileError, match="not valid YAML"):
        load_description(bad)
    listy = tmp_path / "list.yaml"
    listy.write_text("- 1\n- 2\n")
    with pytest.raises(RobotFileError, match="mapping"):
        load_description(listy)


def test_unknown_name_lists_the_catalog():
    with pytest.raises(RobotFileError, match="hexapod"):
        load_description("no-such-robot")


def test_dietmeier_copy_matches_shared_benchmark():
    """The catalog's dietmeier.yaml is a copy of shared/benchmarks/dietmeier.yaml (geometry and legs)."""
    from pathlib import Path

    shared = Path(__file__).resolve().parents[3] / "shared" / "benchmarks" / "dietmeier.yaml"
    robot = load_robot("dietmeier")
    if not shared.exists():  # a checkout without shared/ beside it: compare with the printed data
        expected_legs = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071]
        assert robot.describe()["reference_leg_lengths"] == pytest.approx(expected_legs)
        return
    data = yaml.safe_load(shared.read_text())
    assert np.allclose(robot.base_points, data["base_points"])
    assert np.allclose(robot.platform_points, data["platform_points"])
    assert robot.describe()["reference_leg_lengths"] == pytest.approx(data["leg_lengths"])
