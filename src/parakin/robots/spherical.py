"""The S-3SPS spherical robot: a platform on a passive spherical joint, oriented by three SPS legs.

Thesis sec. 1.1 and ch. 3.1 (the spherical counterpart of the Gough-Stewart
platform). The centre of the passive spherical joint is the origin of both the
base and the platform frames, so the platform pose is a rotation ``R`` alone;
leg ``i`` joins ``a_i`` to ``R b_i`` and ``l_dot_i = ((R b_i) x g_i) . omega``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from parakin.geometry.pose import Pose, TaskSpace
from parakin.model import registry
from parakin.model.poses import parse_pose
from parakin.model.schema import JointLimits, Point3, PoseSpec, RobotFile, Stroke, angle_or_inf, points_array
from parakin.robots.gough_stewart import _levenberg_marquardt, cone_axes_at, stroke_arrays
from parakin.robots.protocols import ForwardKinematics, InverseKinematics
from parakin.robots.sps_legs import SPSLegRobot

FloatArray = NDArray[np.float64]


class SphericalSPSFile(RobotFile):
    """Schema of an ``s-3sps`` robot file.

    Points are given relative to the centre of the passive spherical joint (the
    origin of both frames). Defaults as for Gough-Stewart files; ``home`` is an
    orientation (no ``position``), identity by default; ``characteristic_length``
    defaults to the mean distance of the platform joints from the centre.
    """

    architecture: Literal["s-3sps"]
    base_points: Annotated[list[Point3], Field(min_length=3, max_length=3)]
    platform_points: Annotated[list[Point3], Field(min_length=3, max_length=3)]
    stroke: Stroke | Annotated[list[Stroke], Field(min_length=3, max_length=3)] | None = None
    joint_limits: JointLimits = JointLimits()
    leg_radius: float = Field(default=0.0, ge=0.0)
    home: PoseSpec | None = None
    characteristic_length: float | None = Field(default=None, gt=0.0)

    @model_validator(mode="after")
    def _home_is_orientation(self) -> "SphericalSPSFile":
        if self.home is not None and self.home.position is not None:
            raise ValueError("home: an S-3SPS home pose is an orientation; remove 'position'")
        return self


@dataclass(frozen=True, eq=False)
class SphericalSPS(SPSLegRobot):
    """S-3SPS: three SPS legs orienting a platform about a fixed spherical joint."""

    task_space = TaskSpace.SO3

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> FloatArray:
        """Rows ``(R b_i) x g_i``: ``l_dot = J omega``, shape (..., 3, 3)."""
        unit, rotated = self._legs(pose, ik)
        return np.cross(rotated, unit)

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """Damped Newton on the orientation (as :meth:`GoughStewart.forward_kinematics`)."""
        joints = np.asarray(joints, dtype=float)
        if joints.shape[-1:] != (3,):
            raise ValueError(f"joints must have shape (..., 3), got {joints.shape}")
        guess = guess or self.home
        shape = joints.shape[:-1]
        rotation = np.broadcast_to(guess.rotation, shape + (3, 3)).copy()
        return _levenberg_marquardt(self, joints, np.zeros(shape + (3,)), rotation, tol, max_iter, translate=False)


def build(desc: SphericalSPSFile) -> SphericalSPS:
    """The robot of a validated ``s-3sps`` file, in SI units."""
    ls, angle = desc.length_scale(), desc.angle_scale()
    base = points_array(desc.base_points, ls)
    platform = points_array(desc.platform_points, ls)
    lo, hi = stroke_arrays(desc.stroke, 3, ls)
    length = desc.characteristic_length * ls if desc.characteristic_length else float(
        np.mean(np.linalg.norm(platform, axis=1))
    )
    home = Pose(None, np.eye(3)) if desc.home is None else parse_pose(desc.home.as_json(ls, angle), TaskSpace.SO3, "home")
    base_axes, platform_axes = cone_axes_at(base, platform, home)
    return SphericalSPS(
        name=desc.name,
        architecture=desc.architecture,
        description=desc.description,
        reference=desc.reference,
        base_points=base,
        platform_points=platform,
        stroke_min=lo,
        stroke_max=hi,
        base_cone=angle_or_inf(desc.joint_limits.base_cone, angle),
        platform_cone=angle_or_inf(desc.joint_limits.platform_cone, angle),
        leg_radius=desc.leg_radius * ls,
        base_axes=base_axes,
        platform_axes=platform_axes,
        characteristic_length=length,
        home=home,
        source={},
    )


registry.register("s-3sps", SphericalSPSFile, build, "S-3SPS spherical robot (passive S joint + 3 SPS legs)")
