"""The 3-D scene of the report: the family hook, its validation and the generic fallback."""

from __future__ import annotations

import numpy as np
import pytest

from parakin.report.figures import scene_figure
from parakin.report.scene import generic_scene, robot_scene, validate_scene
from parakin.robots import load_robot


def _leg_lengths(frame: dict) -> np.ndarray:
    legs = frame["segments"]["legs"]
    return np.linalg.norm(legs[:, 1] - legs[:, 0], axis=-1)


def test_gough_stewart_path_legs_match_inverse_kinematics():
    """Drawn legs are as long as the IK joints of the pose in the frame title, every pose within the limits."""
    robot = load_robot("hexapod")
    scene = robot_scene(robot, 9)
    assert len(scene["frames"]) == 9
    # Rebuild the poses independently: heave 0.25 L s and R = R_home Rz(0.3 s) Ry(0) Rx(0.15 s), s in [-1, 1].
    from parakin.geometry.euler import rpy_to_matrix
    from parakin.geometry.pose import Pose

    s = np.linspace(-1, 1, 9)
    assert scene["note"] == ""  # the nominal amplitude fits the hexapod's limits: no shortening
    scale = 1.0
    pos = robot.home.position + np.outer(0.25 * scale * robot.characteristic_length * s, [0, 0, 1])
    rot = rpy_to_matrix(np.stack([0.15 * scale * s, 0 * s, 0.3 * scale * s], -1))
    ik = robot.inverse_kinematics(Pose(pos, rot))
    drawn = np.array([_leg_lengths(f) for f in scene["frames"]])
    np.testing.assert_allclose(drawn, ik.joints, rtol=0, atol=1e-12)
    limits = robot.limit_checks(Pose(pos, rot), ik)
    assert all(np.all(m) for m in limits.values()) and np.all(ik.reachable)
    # The base joints stay put; the platform moves.
    base = np.array([f["points"]["base joints"] for f in scene["frames"]])
    np.testing.assert_allclose(base, np.broadcast_to(robot.base_points, base.shape))
    top = np.array([f["points"]["platform joints"] for f in scene["frames"]])
    assert np.ptp(top[:, :, 2]) > 0.1 * robot.characteristic_length


def test_non_holonomic_legs_match_actuator_coordinates():
    """3-nSPU: the drawn legs have the lengths of thesis eq. (5.1) computed by the robot at the drawn pose."""
    robot = load_robot("3nspu")
    scene = robot_scene(robot, 5)
    assert len(scene["frames"]) == 1 and "illustrative" in scene["note"]
    frame = scene["frames"][0]
    p = np.array([0.0, 0.0, 0.6 * robot.characteristic_length])
    lengths = np.asarray(robot.actuator_coordinates(p, np.eye(3)), dtype=float)
    np.testing.assert_allclose(_leg_lengths(frame), lengths, rtol=1e-12)


def test_rod_robot_rods_have_their_lengths():
    """H4: the segments actuator end -> platform joint are the rods of the description, at every frame."""
    robot = load_robot("h4-example")
    scene = robot_scene(robot, 7)
    assert len(scene["frames"]) == 7
    rods = np.array(robot.describe()["rods"]["lengths"])
    for frame in scene["frames"]:
        seg = frame["segments"]["rods"]
        np.testing.assert_allclose(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=-1), rods, rtol=1e-9)


@pytest.mark.parametrize("name", ["4brrps", "linapod", "s-3sps", "delta", "ns2ups"])
def test_generic_scene_for_every_kind(name):
    scene = robot_scene(load_robot(name), 5)
    assert scene["frames"] and all(np.all(np.isfinite(a)) for f in scene["frames"] for a in f["points"].values())


class _HookRobot:
    name = "hooked"

    def __init__(self, scene):
        self._scene = scene

    def scene(self, frames):
        return self._scene(frames)


def test_family_hook_is_used_and_validated():
    def good(frames):
        return {"frames": [{"label": str(k), "points": {"tip": [[0, 0, k]]}, "segments": {}} for k in range(frames)],
                "slider": "k"}

    scene = robot_scene(_HookRobot(good), 3)
    assert [f["points"]["tip"][0, 2] for f in scene["frames"]] == [0, 1, 2]
    with pytest.raises(ValueError, match=r"frames\[0\]\.points\['tip'\] must have shape \(n, 3\)"):
        robot_scene(_HookRobot(lambda n: {"frames": [{"points": {"tip": [0, 0]}}]}), 3)
    with pytest.raises(ValueError, match=r"frames\[1\] has other names or shapes"):
        validate_scene({"frames": [{"points": {"a": [[0, 0, 0]]}}, {"points": {"a": [[0, 0, 0], [1, 1, 1]]}}]})
    with pytest.raises(ValueError, match="non-empty list 'frames'"):
        validate_scene({"frames": []})


def test_scene_figure_has_a_frame_and_a_slider_step_per_pose():
    scene = generic_scene(load_robot("stewart-6-3"), 6)
    fig = scene_figure(scene, "stewart-6-3")
    assert len(fig["frames"]) == 6
    assert len(fig["layout"]["sliders"][0]["steps"]) == 6
    assert all(len(f["data"]) == len(fig["data"]) for f in fig["frames"])
    labels = [b["label"] for b in fig["layout"]["updatemenus"][0]["buttons"]]
    assert labels == ["play", "pause"]
    single = scene_figure(robot_scene(load_robot("ns2ups"), 6), "ns2ups")
    assert "frames" not in single and "sliders" not in single["layout"]
