"""Robot files of the nS-2UPS orienting robot (``architecture: ns2ups``, thesis ch. 7).

Importing :mod:`parakin.robots.ns2ups` imports this module, which registers the
architecture with :mod:`parakin.model.registry`. A file gives the geometry in
exactly one of two forms:

* general: ``base_points`` (``a_1``, ``a_2``) and ``platform_points``
  (``b_1^e``, ``b_2^e``), lengths in ``units.length``;
* design parametrisation of thesis sec. 7.6 (Fig. 7.4): ``design: {alpha,
  beta, k, base_radius}`` with ``a_1 = base_radius (1, 0, 0)``,
  ``a_2 = Rz(alpha) a_1``, ``b_1^e = k a_1``, ``b_2^e = Rz(beta) b_1^e``
  (angles in ``units.angle``, ``base_radius`` default 1 in ``units.length``).

Both need ``r_hat``, the base-fixed direction about which the rolling disk
forbids rotation (normalised on load). Optional: ``stroke`` (one for both legs
or one per leg; default: the geometric range ``[| |a_i| - |b_i| |, |a_i| + |b_i|]``,
i.e. no limit), ``joint_cone_half_angle`` (half-aperture of the U and S joint
cones, sec. 7.6.3; default: no limit), ``reference_orientation`` (the pose
where every joint is centred in its cone: ``quaternion`` / ``rpy`` / ``euler`` /
``matrix`` as on the CLI, or ``{e_x, e_y, gamma}`` of sec. 7.6.1; default
:func:`parakin.robots.ns2ups.default_reference_orientation`) and
``characteristic_length`` (default: the base radius). Everything is converted
to SI (metres, radians) on load; unknown fields are errors.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from parakin.geometry.pose import TaskSpace
from parakin.model import registry
from parakin.model.errors import InputError, RobotFileError
from parakin.model.poses import parse_pose
from parakin.model.schema import Point3, PoseSpec, RobotFile, StrictModel, Stroke
from parakin.robots.ns2ups import NS2UPSRobot, default_reference_orientation, design_points

__all__ = ["DesignParameters", "MidpointOrientation", "NS2UPSFile", "build"]


class DesignParameters(StrictModel):
    """``(alpha, beta, k)`` of thesis sec. 7.6 (angles in the file's angle unit) and the base radius ``|a_i|``."""

    alpha: float
    beta: float
    k: float = Field(gt=0.0, description="platform-to-base radius ratio, b_1^e = k a_1")
    base_radius: float = Field(default=1.0, gt=0.0, description="|a_i| in the file's length unit")


class MidpointOrientation(StrictModel):
    """An orientation in the ``(e_x, e_y, gamma)`` representation of thesis sec. 7.6.1 (``gamma`` in angle units)."""

    e_x: float
    e_y: float
    gamma: float = 0.0

    @model_validator(mode="after")
    def _in_disk(self) -> "MidpointOrientation":
        if self.e_x**2 + self.e_y**2 > 1.0:
            raise ValueError(f"(e_x, e_y) = ({self.e_x}, {self.e_y}) must lie in the unit disk")
        return self


class NS2UPSFile(RobotFile):
    """Schema of an ``ns2ups`` robot file (see the module docstring)."""

    architecture: Literal["ns2ups"]
    r_hat: Point3
    base_points: Annotated[list[Point3], Field(min_length=2, max_length=2)] | None = None
    platform_points: Annotated[list[Point3], Field(min_length=2, max_length=2)] | None = None
    design: DesignParameters | None = None
    stroke: Stroke | Annotated[list[Stroke], Field(min_length=2, max_length=2)] | None = None
    joint_cone_half_angle: float | None = Field(default=None, gt=0.0)
    reference_orientation: MidpointOrientation | PoseSpec | None = None
    characteristic_length: float | None = Field(default=None, gt=0.0)

    @model_validator(mode="after")
    def _one_geometry(self) -> "NS2UPSFile":
        general = (self.base_points is not None, self.platform_points is not None)
        if general[0] != general[1]:
            raise ValueError("base_points and platform_points go together (the general form)")
        if general[0] == (self.design is not None):
            raise ValueError("give exactly one geometry: base_points + platform_points, or design {alpha, beta, k}")
        ref = self.reference_orientation
        if isinstance(ref, PoseSpec) and (ref.position is not None or ref.theta is not None or ref.phi is not None):
            raise ValueError("reference_orientation is an orientation: give no position, theta or phi")
        return self


def _strokes(desc: NS2UPSFile, base: np.ndarray, platform: np.ndarray, scale: float) -> np.ndarray:
    if desc.stroke is None:
        ra, rb = np.linalg.norm(base, axis=-1), np.linalg.norm(platform, axis=-1)
        return np.stack([np.abs(ra - rb), ra + rb], axis=-1)
    strokes = desc.stroke if isinstance(desc.stroke, list) else [desc.stroke, desc.stroke]
    return np.array([[s.min, s.max] for s in strokes]) * scale


def build(desc: NS2UPSFile) -> NS2UPSRobot:
    """The robot of a validated ``ns2ups`` file, in SI units.

    Raises
    ------
    RobotFileError
        When the geometry is degenerate (parallel ``a_i``, zero ``r_hat``, a
        cone wider than a half-space ...), naming the file and the problem.
    """
    ls, an = desc.length_scale(), desc.angle_scale()
    source: dict[str, Any] = {}
    if desc.design is not None:
        d = desc.design
        base, platform = design_points(d.alpha * an, d.beta * an, d.k, d.base_radius * ls)
        source["design"] = {"alpha": d.alpha * an, "beta": d.beta * an, "k": d.k, "base_radius": d.base_radius * ls}
    else:
        base = np.asarray(desc.base_points, dtype=float) * ls
        platform = np.asarray(desc.platform_points, dtype=float) * ls
    cone = math.pi if desc.joint_cone_half_angle is None else desc.joint_cone_half_angle * an
    units = "dimensionless" if desc.units.length == "dimensionless" else "m"
    try:
        robot = NS2UPSRobot(
            base_points=base,
            platform_points=platform,
            r_hat=np.asarray(desc.r_hat, dtype=float),
            strokes=_strokes(desc, base, platform, ls),
            cone_half_angle=cone,
            reference_orientation=np.array([1.0, 0.0, 0.0, 0.0]),
            name=desc.name,
            units=units,
            characteristic_length=(desc.characteristic_length or 0.0) * ls,
            description=desc.description,
            reference=desc.reference,
            source=source,
        )
        ref = desc.reference_orientation
        if ref is None:
            q_ref = default_reference_orientation(robot)
        elif isinstance(ref, MidpointOrientation):
            q_ref = robot.orientation_from_midpoint(ref.e_x, ref.e_y, ref.gamma * an)
        else:
            q_ref = parse_pose(ref.as_json(ls, an), TaskSpace.SO3, "reference_orientation").quaternion
        return replace(robot, reference_orientation=q_ref)
    except InputError as exc:
        raise RobotFileError(desc.name, [("reference_orientation", str(exc), ...)]) from None
    except ValueError as exc:
        raise RobotFileError(desc.name, [("", str(exc), ...)]) from None


registry.register(
    "ns2ups", NS2UPSFile, build, "nS-2UPS non-holonomic orienting robot (two legs and a rolling disk, thesis ch. 7-8)"
)
