"""The 3-D scene of a robot for the report: a family hook, and a generic fallback.

A scene is plain data (no plotting library), a ``dict``::

    {
        "frames": [                       # one per slider position (>= 1)
            {
                "label": "z = 0.75 m",    # shown on the slider
                "points": {"base joints": (n, 3) array, ...},      # markers
                "segments": {"legs": (m, 2, 3) array, ...},         # line segments
            },
            ...
        ],
        "slider": "what the slider moves",  # optional
        "note": "how the scene was made",    # optional, shown under the view
    }

Every frame has the same point and segment names with the same shapes (the
report animates one trace per name). Coordinates are in metres in the base frame.

**The optional family hook.** A robot object may define ``scene(frames: int) -> dict``
returning the structure above with about ``frames`` frames (its own geometry:
rods and elbows, a maneuver, the travelling plate, ...). Robots never import
this module (it is above them); :func:`validate_scene` checks what they return.
Without the hook, :func:`generic_scene` draws what :meth:`describe` and the
inverse kinematics give:

* a holonomic robot (or the first mode of a switched one) is moved along a small
  path through its home pose (heave plus a rotation, halved until every pose is
  reachable and within the limits); legs join the base joints to the platform
  joints given by the inverse kinematics (``platform_points_world`` of leg
  robots; ``actuator_points`` -> ``platform_points`` for rod robots such as H4);
* a non-holonomic robot is drawn at its reference orientation (one frame).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import quat_to_matrix
from parakin.robots.protocols import RobotKind

Scene = dict[str, Any]

# Fractions of the nominal motion tried in turn until every pose of the path is feasible.
_SCALES = (1.0, 0.5, 0.25, 0.125)


def robot_scene(robot: Any, frames: int = 21) -> Scene:
    """The robot's own ``scene(frames)`` if it has one, else :func:`generic_scene`; validated."""
    hook = getattr(robot, "scene", None)
    scene = hook(frames) if callable(hook) else generic_scene(robot, frames)
    return validate_scene(scene, getattr(robot, "name", "robot"))


def validate_scene(scene: Any, who: str = "scene") -> Scene:
    """Check the scene structure (see the module docstring); return it with float arrays.

    Raises ``ValueError`` naming the frame and field that is wrong.
    """
    if not isinstance(scene, dict) or not isinstance(scene.get("frames"), list) or not scene["frames"]:
        raise ValueError(f"{who}: a scene is a dict with a non-empty list 'frames'")
    shapes: dict[tuple[str, str], tuple[int, ...]] | None = None
    frames = []
    for k, frame in enumerate(scene["frames"]):
        current: dict[tuple[str, str], tuple[int, ...]] = {}
        clean: dict[str, Any] = {"label": str(frame.get("label", k)), "points": {}, "segments": {}}
        for group, width in (("points", 2), ("segments", 3)):
            for name, value in dict(frame.get(group, {})).items():
                arr = np.asarray(value, dtype=float)
                if arr.ndim != width or arr.shape[-1] != 3 or (group == "segments" and arr.shape[1] != 2):
                    want = "(n, 3)" if group == "points" else "(m, 2, 3)"
                    raise ValueError(f"{who}: frames[{k}].{group}[{name!r}] must have shape {want}, got {arr.shape}")
                clean[group][name] = arr
                current[(group, name)] = arr.shape
        if shapes is None:
            shapes = current
        elif current != shapes:
            raise ValueError(f"{who}: frames[{k}] has other names or shapes than frames[0]")
        frames.append(clean)
    return {"frames": frames, "slider": str(scene.get("slider", "")), "note": str(scene.get("note", ""))}


def generic_scene(robot: Any, frames: int = 21) -> Scene:
    """A scene from :meth:`describe` and the inverse kinematics (see the module docstring)."""
    description = robot.describe()
    note = ""
    target = robot
    if robot.kind is RobotKind.SWITCHED:
        mode = robot.modes()[0]
        target = robot.mode(mode)
        note = f"mode {mode} (the first of {len(robot.modes())}). "
    if target.kind is RobotKind.HOLONOMIC:
        poses, slider, scale = _feasible_path(target, frames)
        if scale is None:
            note += "The home pose only: no pose of the path around it is within the limits. "
        elif scale < 1:
            note += f"Path shortened to {scale:g} of the nominal amplitude to stay within the limits. "
        ik = target.inverse_kinematics(poses)
        geometry = _geometry(robot, target, description, poses, ik.details)
        labels = _labels(poses, target.task_space)
    else:
        poses = _reference_pose(robot, description)
        geometry = _geometry(robot, robot, description, poses, {})
        labels = ["reference pose"]
        slider = ""
        note += f"{robot.kind.value} robot: drawn at its reference orientation"
        note += ". " if robot.task_space is TaskSpace.SO3 else " at an illustrative height (0.6 L). "
    if not geometry:
        raise ValueError(f"{robot.name}: describe() has no joint points and the inverse kinematics no details to draw")
    out_frames = []
    for k, label in enumerate(labels):
        frame: dict[str, Any] = {"label": label, "points": {}, "segments": {}}
        for group, name, arr in geometry:
            frame[group][name] = arr[k]
        out_frames.append(frame)
    return {"frames": out_frames, "slider": slider, "note": note.strip()}


def _path(robot: Any, s: NDArray[np.float64], scale: float) -> tuple[Pose, str]:
    """Poses ``home * motion(s)`` for ``s`` in [-1, 1]: heave ``0.25 L s`` and a rotation ``0.3 s`` rad."""
    home = robot.home
    length = 0.25 * scale * robot.characteristic_length
    angle = 0.3 * scale * s
    space = robot.task_space
    if space is TaskSpace.SCHOENFLIES:
        position = home.position + np.outer(s * length, [0.0, 0.0, 1.0])
        return Pose.schoenflies(position, float(home.theta if home.theta is not None else 0.0) + angle), "heave and theta"
    if space is TaskSpace.PLANAR:
        position = home.position + np.outer(s * length, [1.0, 0.0])
        return Pose.planar(position, float(home.phi if home.phi is not None else 0.0) + angle), "x and phi"
    rotation = home.rotation @ rpy_to_matrix(np.stack([0.5 * angle, np.zeros_like(s), angle], axis=-1))
    if space is TaskSpace.SO3 or home.position is None:
        return Pose(None, rotation), "roll and yaw"
    position = home.position + np.outer(s * length, [0.0, 0.0, 1.0])
    return Pose(position, rotation), "heave, roll and yaw"


def _feasible(robot: Any, poses: Pose) -> bool:
    ik = robot.inverse_kinematics(poses)
    ok = np.asarray(ik.reachable, dtype=bool)
    for mask in robot.limit_checks(poses, ik).values():
        ok = ok & np.asarray(mask, dtype=bool)
    return bool(np.all(ok))


def _feasible_path(robot: Any, frames: int) -> tuple[Pose, str, float | None]:
    s = np.linspace(-1.0, 1.0, max(int(frames), 2))
    for scale in _SCALES:
        poses, slider = _path(robot, s, scale)
        if _feasible(robot, poses):
            return poses, slider, scale
    home = robot.home
    return home[None] if home.shape == () else home, "", None


def _labels(poses: Pose, space: TaskSpace) -> list[str]:
    out = []
    for k in range(poses.shape[0]):
        pose = poses[k]
        parts = []
        if pose.position is not None:
            parts.append("p=(" + ", ".join(f"{v:.3g}" for v in pose.position) + ")")
        if space is TaskSpace.SCHOENFLIES and pose.theta is not None:
            parts.append(f"theta={float(pose.theta):.3g}")
        elif space is TaskSpace.PLANAR and pose.phi is not None:
            parts.append(f"phi={float(pose.phi):.3g}")
        else:
            w = float(np.clip(pose.quaternion[0], -1.0, 1.0))
            parts.append(f"angle={2 * np.arccos(abs(w)):.3g} rad")
        out.append(" ".join(parts))
    return out


def _reference_pose(robot: Any, description: dict[str, Any]) -> Pose:
    """A non-holonomic robot's reference orientation; an illustrative height for SE(3) robots."""
    orientation = description.get("reference_orientation") or description.get("home") or {}
    quaternion = orientation.get("quaternion", [1.0, 0.0, 0.0, 0.0]) if isinstance(orientation, dict) else [1, 0, 0, 0]
    rotation = quat_to_matrix(np.asarray(quaternion, dtype=float))[None]
    if robot.task_space is TaskSpace.SO3:
        return Pose(np.zeros((1, 3)), rotation)
    return Pose(np.array([[0.0, 0.0, 0.6 * float(robot.characteristic_length)]]), rotation)


def _points(value: Any) -> NDArray[np.float64] | None:
    if value is None:
        return None
    arr = np.asarray(value, dtype=float)
    return arr if arr.ndim == 2 and arr.shape[-1] == 3 else None


def _outline(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Segments joining consecutive points (closed), shape (..., n, 2, 3)."""
    return np.stack([points, np.roll(points, -1, axis=-2)], axis=-2)


def _geometry(
    robot: Any, target: Any, description: dict[str, Any], poses: Pose, details: dict[str, Any]
) -> list[tuple[str, str, NDArray[np.float64]]]:
    """(group, name, array with a leading frame axis) to draw, from the IK details or the description."""
    count = poses.shape[0]
    out: list[tuple[str, str, NDArray[np.float64]]] = []

    def every(arr: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.broadcast_to(arr, (count,) + arr.shape)

    if "platform_points_world" in details:
        base = _points(getattr(target, "base_points", None))
        top = np.asarray(details["platform_points_world"], dtype=float)
        if base is not None:
            out.append(("points", "base joints", every(base)))
            out.append(("segments", "base", every(_outline(base))))
            out.append(("segments", "legs", np.stack([every(base), top], axis=-2)))
        out.append(("points", "platform joints", top))
        out.append(("segments", "platform", _outline(top)))
        return out
    if "actuator_points" in details and "platform_points" in details:
        elbows = np.asarray(details["actuator_points"], dtype=float)
        plate = np.asarray(details["platform_points"], dtype=float)
        motors = _points((description.get("actuators") or {}).get("points") if isinstance(description.get("actuators"), dict) else None)
        if motors is not None and motors.shape == elbows.shape[-2:]:
            out.append(("points", "actuators", every(motors)))
            out.append(("segments", "arms / carriages", np.stack([every(motors), elbows], axis=-2)))
        out.append(("points", "rod ends (actuator side)", elbows))
        out.append(("segments", "rods", np.stack([elbows, plate], axis=-2)))
        out.append(("points", "platform joints", plate))
        out.append(("segments", "platform", _outline(plate)))
        return out
    base = _points(description.get("base_points"))
    local = _points(description.get("platform_points"))
    if local is None:
        return out
    position = np.zeros((count, 3)) if poses.position is None else np.asarray(poses.position, dtype=float)
    top = position[:, None, :] + np.einsum("kij,nj->kni", poses.rotation, local)
    if base is not None:
        out.append(("points", "base joints", every(base)))
        out.append(("segments", "base", every(_outline(base))))
        if base.shape == local.shape:
            out.append(("segments", "legs", np.stack([every(base), top], axis=-2)))
    out.append(("points", "platform joints", top))
    out.append(("segments", "platform", _outline(top)))
    return out
