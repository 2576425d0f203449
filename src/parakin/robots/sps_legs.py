"""Robots whose platform is held by SPS/UPS legs: the shared leg computations.

Used by the Gough-Stewart family (6-6, 6-3, 3-3) and the S-3SPS spherical robot
(thesis sec. 1.1, ch. 3.1). A leg runs from its base joint centre ``a_i`` (base
frame) to its platform joint centre ``b_i`` (platform frame); at pose
``(p, R)`` its vector is ``p + R b_i - a_i`` and its length is the actuated
joint coordinate.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.lines import segment_segment_distance
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import rotate_points
from parakin.robots.protocols import InverseKinematics, RobotKind, describe_header

FloatArray = NDArray[np.float64]


def leg_geometry(
    base_points: FloatArray, platform_points: FloatArray, position: FloatArray, rotation: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Leg lengths, unit vectors, rotated platform points and world platform points.

    Parameters
    ----------
    base_points, platform_points
        ``(n, 3)`` joint centres in the base and platform frames.
    position, rotation
        ``(..., 3)`` and ``(..., 3, 3)``.

    Returns
    -------
    lengths (..., n), unit (..., n, 3), rotated (..., n, 3) = R b_i, world (..., n, 3) = p + R b_i.
    """
    rotated = rotate_points(rotation, platform_points)
    world = rotated + position[..., None, :]
    legs = world - base_points
    lengths = np.sqrt(np.einsum("...k,...k->...", legs, legs))
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = legs / lengths[..., None]
    return lengths, unit, rotated, world


def angle_between(u: FloatArray, v: FloatArray) -> FloatArray:
    """Angle between unit vectors (robust near 0 and pi: atan2 of |u x v| and u.v)."""
    cross = np.linalg.norm(np.cross(u, v), axis=-1)
    return np.arctan2(cross, np.einsum("...k,...k->...", u, v))


def sharing_pairs(base_points: FloatArray, platform_points: FloatArray, tol: float) -> list[tuple[int, int]]:
    """Leg pairs that share no joint point (legs sharing one always touch there)."""
    pairs = []
    for i, j in combinations(range(len(base_points)), 2):
        shared_base = np.linalg.norm(base_points[i] - base_points[j]) <= tol
        shared_platform = np.linalg.norm(platform_points[i] - platform_points[j]) <= tol
        if not (shared_base or shared_platform):
            pairs.append((i, j))
    return pairs


def _finite_or_none(values: FloatArray) -> list[float | None]:
    """JSON has no infinity: an unlimited stroke end is ``null``."""
    return [float(v) if np.isfinite(v) else None for v in values]


@dataclass(frozen=True, eq=False)
class SPSLegRobot:
    """Common part of robots with n SPS/UPS legs of variable length.

    All arrays are SI. ``base_axes`` / ``platform_axes`` are the joint cone axes
    (unit, base frame / platform frame); the joint angle of a leg at a joint is
    the angle between the leg direction and the cone axis.
    """

    name: str
    architecture: str
    description: str
    reference: str
    base_points: FloatArray
    platform_points: FloatArray
    stroke_min: FloatArray
    stroke_max: FloatArray
    base_cone: float
    platform_cone: float
    leg_radius: float
    base_axes: FloatArray
    platform_axes: FloatArray
    characteristic_length: float
    home: Pose
    source: dict[str, Any]

    kind = RobotKind.HOLONOMIC

    @property
    def n_joints(self) -> int:
        return len(self.base_points)

    def _geometry(self, pose: Pose) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        position = np.zeros(pose.shape + (3,)) if pose.position is None else pose.position
        return leg_geometry(self.base_points, self.platform_points, position, pose.rotation)

    def _legs(self, pose: Pose, ik: InverseKinematics | None) -> tuple[FloatArray, FloatArray]:
        """Unit leg vectors g_i and rotated platform points R b_i, from ``ik`` when given."""
        if ik is not None:
            return ik.details["unit"], ik.details["rotated_platform_points"]
        _, unit, rotated, _ = self._geometry(pose)
        return unit, rotated

    def inverse_kinematics(self, pose: Pose) -> InverseKinematics:
        """Leg lengths and unit vectors ``g_i`` (a leg pose always has a real length)."""
        lengths, unit, rotated, world = self._geometry(pose)
        return InverseKinematics(
            joints=lengths,
            reachable=np.ones(pose.shape, dtype=bool),
            details={"unit": unit, "rotated_platform_points": rotated, "platform_points_world": world},
        )

    def joint_angles(self, pose: Pose, ik: InverseKinematics | None = None) -> tuple[FloatArray, FloatArray]:
        """Angles (rad) of each leg at its base joint and at its platform joint, (..., n) each."""
        ik = ik or self.inverse_kinematics(pose)
        unit = ik.details["unit"]
        base = angle_between(unit, np.broadcast_to(self.base_axes, unit.shape))
        platform_axes_world = rotate_points(pose.rotation, self.platform_axes)
        platform = angle_between(unit, platform_axes_world)
        return base, platform

    def leg_distances(self, pose: Pose, ik: InverseKinematics | None = None) -> FloatArray:
        """Distances between the axes of leg pairs that share no joint, (..., n_pairs)."""
        ik = ik or self.inverse_kinematics(pose)
        world = ik.details["platform_points_world"]
        pairs = self.clearance_pairs
        if not pairs:
            return np.full(pose.shape + (0,), np.inf)
        i, j = np.array(pairs).T
        a = np.broadcast_to(self.base_points, world.shape)
        return segment_segment_distance(a[..., i, :], world[..., i, :], a[..., j, :], world[..., j, :])

    @property
    def clearance_pairs(self) -> list[tuple[int, int]]:
        return sharing_pairs(self.base_points, self.platform_points, 1e-9 * self.characteristic_length)

    def limit_checks(self, pose: Pose, ik: InverseKinematics | None = None) -> dict[str, NDArray[np.bool_]]:
        """``stroke``, ``joint_cones`` and ``leg_clearance`` (legs as capsules of ``leg_radius``)."""
        ik = ik or self.inverse_kinematics(pose)
        lengths = ik.joints
        stroke = np.all((lengths >= self.stroke_min) & (lengths <= self.stroke_max), axis=-1)
        base, platform = self.joint_angles(pose, ik)
        cones = np.all((base <= self.base_cone) & (platform <= self.platform_cone), axis=-1)
        if self.leg_radius > 0.0:
            clearance = np.all(self.leg_distances(pose, ik) >= 2.0 * self.leg_radius, axis=-1)
        else:
            # Lines of zero radius meet only on a set of measure zero: nothing to test.
            clearance = np.ones(pose.shape, dtype=bool)
        return {"stroke": stroke, "joint_cones": cones, "leg_clearance": clearance}

    @property
    def dof(self) -> int:
        return self.task_space.dimension  # type: ignore[attr-defined]

    def describe(self) -> dict[str, Any]:
        """The validated description in SI units (what ``parakin show`` prints)."""
        return {
            **describe_header(self),
            "base_points": self.base_points.tolist(),
            "platform_points": self.platform_points.tolist(),
            "stroke": {"min": _finite_or_none(self.stroke_min), "max": _finite_or_none(self.stroke_max)},
            "joint_limits": {
                "base_cone": None if self.base_cone >= np.pi else self.base_cone,
                "platform_cone": None if self.platform_cone >= np.pi else self.platform_cone,
            },
            "leg_radius": self.leg_radius,
            "characteristic_length": self.characteristic_length,
            "home": self.home.to_json(),
        }
