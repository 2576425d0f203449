"""Poses and joint vectors as users write them: JSON strings, ``@file.json``, or dicts.

The formats are the CLI contract of ``docs/cli.md``: ``{"position": [x, y, z]}``
plus one orientation key among ``"quaternion": [w, x, y, z]``,
``"rpy": [roll, pitch, yaw]`` (R = Rz(yaw) Ry(pitch) Rx(roll)),
``"euler": {"sequence": "XZX", "angles": [...], "intrinsic": true}`` and
``"matrix": [[...], [...], [...]]``. Orientation-only robots omit ``position``;
Schoenflies robots use ``{"position": [x, y, z], "theta": t}`` and planar robots
``{"position": [x, y], "phi": p}``. Angles are radians, lengths metres.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from parakin.geometry.euler import euler_to_matrix, rpy_to_matrix
from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import is_rotation_matrix, quat_to_matrix
from parakin.model.errors import InputError

ORIENTATION_KEYS = ("quaternion", "rpy", "euler", "matrix")



QUATERNION_NORM_TOLERANCE = 1e-3
"""A quaternion whose norm is this close to 1 is normalised; further off it is an error."""

def read_json_argument(text: str, what: str) -> Any:
    """Parse a CLI argument that is a JSON string or ``@path`` to a JSON file."""
    source = what
    if text.startswith("@"):
        path = Path(text[1:])
        source = f"{what} file {path}"
        try:
            text = path.read_text()
        except OSError as exc:
            raise InputError(f"{source}: cannot read ({exc.strerror})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{source}: not valid JSON ({exc.msg} at position {exc.pos})") from None


def _vector(obj: dict[str, Any], key: str, length: int, what: str) -> np.ndarray:
    value = obj[key]
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what}: {key!r} must be a list of {length} numbers, got {value!r}") from None
    if arr.shape != (length,) or not np.all(np.isfinite(arr)):
        raise InputError(f"{what}: {key!r} must be a list of {length} finite numbers, got {value!r}")
    return arr


def _number(obj: dict[str, Any], key: str, what: str) -> float:
    value = obj[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise InputError(f"{what}: {key!r} must be a finite number, got {value!r}")
    return float(value)


def _rotation(obj: dict[str, Any], what: str) -> np.ndarray:
    keys = [k for k in ORIENTATION_KEYS if k in obj]
    if len(keys) > 1:
        raise InputError(f"{what}: give one orientation key, got {keys}")
    if not keys:
        return np.eye(3)
    key = keys[0]
    if key == "quaternion":
        q = _vector(obj, key, 4, what)
        norm = np.linalg.norm(q)
        # Within 1e-3 of unit norm: normalised (published quaternions carry 4-digit rounding).
        if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
            raise InputError(
                f"{what}: 'quaternion' must have unit norm (within {QUATERNION_NORM_TOLERANCE:g}), got norm {norm:.6g}"
            )
        return quat_to_matrix(q / norm)
    if key == "rpy":
        return rpy_to_matrix(_vector(obj, key, 3, what))
    if key == "matrix":
        try:
            m = np.asarray(obj[key], dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{what}: 'matrix' must be 3x3 numbers, got {obj[key]!r}") from None
        if m.shape != (3, 3) or not is_rotation_matrix(m, atol=1e-6):
            raise InputError(f"{what}: 'matrix' must be a 3x3 rotation matrix, got {obj[key]!r}")
        return m
    spec = obj[key]
    if not isinstance(spec, dict) or "sequence" not in spec or "angles" not in spec:
        raise InputError(f"{what}: 'euler' must be {{'sequence': 'XZX', 'angles': [a, b, c], 'intrinsic': true}}")
    unknown = set(spec) - {"sequence", "angles", "intrinsic"}
    if unknown:
        raise InputError(f"{what}: unknown keys in 'euler': {sorted(unknown)}")
    angles = _vector(spec, "angles", 3, f"{what} euler")
    intrinsic = spec.get("intrinsic", True)
    if not isinstance(intrinsic, bool):
        raise InputError(f"{what}: 'euler.intrinsic' must be true or false, got {intrinsic!r}")
    try:
        return euler_to_matrix(angles, sequence=str(spec["sequence"]), intrinsic=intrinsic)
    except ValueError as exc:
        raise InputError(f"{what}: {exc}") from None


def parse_pose(value: Any, task_space: TaskSpace, what: str = "pose") -> Pose:
    """A single pose from its JSON form (see the module docstring) for ``task_space``."""
    if isinstance(value, str):
        value = read_json_argument(value, what)
    if not isinstance(value, dict):
        raise InputError(f"{what}: must be a JSON object, got {value!r}")
    allowed = {"position", *ORIENTATION_KEYS}
    if task_space is TaskSpace.SCHOENFLIES:
        allowed = {"position", "theta"}
    elif task_space is TaskSpace.PLANAR:
        allowed = {"position", "phi"}
    unknown = set(value) - allowed
    if unknown:
        raise InputError(f"{what}: unknown keys {sorted(unknown)} for a {task_space.value} robot (allowed: {sorted(allowed)})")
    if task_space is TaskSpace.SO3:
        if "position" in value:
            raise InputError(f"{what}: an orientation-only robot takes no 'position'")
        return Pose(None, _rotation(value, what))
    if "position" not in value:
        raise InputError(f"{what}: 'position' is required for a {task_space.value} robot")
    if task_space is TaskSpace.SCHOENFLIES:
        theta = _number(value, "theta", what) if "theta" in value else 0.0
        return Pose.schoenflies(_vector(value, "position", 3, what), np.float64(theta))
    if task_space is TaskSpace.PLANAR:
        phi = _number(value, "phi", what) if "phi" in value else 0.0
        return Pose.planar(_vector(value, "position", 2, what), np.float64(phi))
    return Pose(_vector(value, "position", 3, what), _rotation(value, what))


def parse_joints(value: Any, count: int, what: str = "joints") -> np.ndarray:
    """A joint vector (SI units) from JSON: a list of ``count`` finite numbers."""
    if isinstance(value, str):
        value = read_json_argument(value, what)
    if isinstance(value, dict) or not isinstance(value, list):
        raise InputError(f"{what}: must be a JSON list of {count} numbers, got {value!r}")
    return _vector({"joints": value}, "joints", count, what)
