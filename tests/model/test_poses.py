"""Pose and joint parsing: every orientation key of the CLI contract, and precise errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from parakin.geometry.pose import TaskSpace
from parakin.model.errors import InputError
from parakin.model.poses import parse_joints, parse_pose


def test_all_orientation_keys_agree():
    rot = Rotation.from_euler("XZX", [0.3, -0.7, 1.1])
    xyzw = rot.as_quat()
    quat = [xyzw[3], *xyzw[:3]]
    yaw, pitch, roll = rot.as_euler("ZYX")
    forms = [
        {"position": [1, 2, 3], "quaternion": quat},
        {"position": [1, 2, 3], "rpy": [roll, pitch, yaw]},
        {"position": [1, 2, 3], "euler": {"sequence": "XZX", "angles": [0.3, -0.7, 1.1], "intrinsic": True}},
        {"position": [1, 2, 3], "matrix": rot.as_matrix().tolist()},
    ]
    for form in forms:
        pose = parse_pose(json.dumps(form), TaskSpace.SE3)
        assert np.allclose(pose.rotation, rot.as_matrix(), atol=1e-12)
        assert np.allclose(pose.position, [1, 2, 3])


def test_pose_from_file(tmp_path):
    path = tmp_path / "pose.json"
    path.write_text(json.dumps({"position": [0, 0, 1]}))
    pose = parse_pose(f"@{path}", TaskSpace.SE3)
    assert np.allclose(pose.rotation, np.eye(3))


def test_reduced_task_spaces():
    pose = parse_pose({"position": [1, 2, 3], "theta": 0.5}, TaskSpace.SCHOENFLIES)
    assert pose.to_json()["theta"] == 0.5
    assert np.allclose(pose.rotation, Rotation.from_rotvec([0, 0, 0.5]).as_matrix())
    planar = parse_pose({"position": [1, 2], "phi": -0.2}, TaskSpace.PLANAR)
    assert planar.to_json()["phi"] == -0.2
    so3 = parse_pose({"rpy": [0.1, 0, 0]}, TaskSpace.SO3)
    assert "position" not in so3.to_json()


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("{not json", "not valid JSON"),
        ('{"position": [0, 0]}', "'position' must be a list of 3"),
        ('{"position": [0, 0, 0], "quaternion": [2, 0, 0, 0]}', "unit norm"),
        ('{"position": [0, 0, 0], "rpy": [0, 0, 0], "quaternion": [1, 0, 0, 0]}', "one orientation key"),
        ('{"position": [0, 0, 0], "matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}', "rotation matrix"),
        ('{"position": [0, 0, 0], "euler": {"sequence": "XQX", "angles": [0, 0, 0]}}', "XQX"),
        ('{"rpy": [0, 0, 0]}', "'position' is required"),
        ('{"position": [0, 0, 0], "spin": 1}', "unknown keys"),
        ('[1, 2, 3]', "JSON object"),
        ("@/no/such/file.json", "cannot read"),
    ],
)
def test_malformed_poses_are_named(text, fragment):
    with pytest.raises(InputError, match=None) as info:
        parse_pose(text, TaskSpace.SE3)
    assert fragment in str(info.value)


def test_orientation_robot_rejects_position():
    with pytest.raises(InputError, match="no 'position'"):
        parse_pose({"position": [0, 0, 0]}, TaskSpace.SO3)


def test_joints():
    assert np.allclose(parse_joints("[1, 2, 3]", 3), [1, 2, 3])
    with pytest.raises(InputError, match="3 finite numbers"):
        parse_joints("[1, 2]", 3)
    with pytest.raises(InputError, match="list of 3 numbers"):
        parse_joints('[1, "x", 3]', 3)
