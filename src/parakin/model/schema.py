"""The parts of a robot file that every architecture shares (pydantic, strict).

A robot file is YAML. Every file has ``name`` and ``architecture``; the
architecture selects the schema of the rest (see :mod:`parakin.model.registry`).
Unknown fields are errors. Lengths are in the file's ``units.length`` and angles
in ``units.angle``; :meth:`RobotFile.length_scale` and :meth:`RobotFile.angle_scale`
convert them to SI, which is what every robot object holds.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from parakin.model.units import AngleUnit, LengthUnit, angle_scale, length_scale

Point3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class StrictModel(BaseModel):
    """Immutable, no unknown fields, no silent coercion of strings to numbers."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=False)


class Units(StrictModel):
    """Units of the file's lengths and angles (converted to SI on load)."""

    length: LengthUnit = "m"
    angle: AngleUnit = "rad"


class Stroke(StrictModel):
    """Admissible range of an actuated prismatic joint (a leg length), in file length units."""

    min: float = Field(ge=0.0, description="shortest leg length; must be >= 0")
    max: float = Field(gt=0.0, description="longest leg length")

    @model_validator(mode="after")
    def _ordered(self) -> "Stroke":
        if not self.min < self.max:
            raise ValueError(f"stroke min ({self.min}) must be smaller than max ({self.max})")
        return self


class JointLimits(StrictModel):
    """Cone half-angles of the passive S/U joints, in file angle units.

    The angle of a joint is the angle between the leg axis and the joint's cone
    axis. By default the cone axes are the leg directions at the robot's home
    pose (the usual way joints are mounted), so the limits say how far a leg may
    swing away from its home direction.
    """

    base_cone: float | None = Field(default=None, gt=0.0, description="half-angle at the base joints")
    platform_cone: float | None = Field(default=None, gt=0.0, description="half-angle at the platform joints")


class PoseSpec(StrictModel):
    """A pose in a robot file: a position plus one orientation key (as on the CLI)."""

    position: list[float] | None = None
    quaternion: Annotated[list[float], Field(min_length=4, max_length=4)] | None = None
    rpy: Point3 | None = None
    euler: dict[str, Any] | None = None
    matrix: list[list[float]] | None = None
    theta: float | None = None
    phi: float | None = None

    def as_json(self, length_scale: float = 1.0, angle_scale: float = 1.0) -> dict[str, Any]:
        """The pose in the CLI's JSON form, with lengths and angles converted to SI."""
        out = self.model_dump(exclude_none=True)
        if "position" in out:
            out["position"] = [v * length_scale for v in out["position"]]
        if "rpy" in out:
            out["rpy"] = [v * angle_scale for v in out["rpy"]]
        if "euler" in out and isinstance(out["euler"].get("angles"), list):
            out["euler"] = {**out["euler"], "angles": [v * angle_scale for v in out["euler"]["angles"]]}
        for key in ("theta", "phi"):
            if key in out:
                out[key] *= angle_scale
        return out


class RobotFile(StrictModel):
    """Fields common to every robot file."""

    name: str = Field(min_length=1)
    architecture: str
    description: str = ""
    reference: str = ""
    units: Units = Units()

    @field_validator("units", mode="before")
    @classmethod
    def _units_shorthand(cls, value: Any) -> Any:
        # `units: mm` is the common case; it means lengths in mm, angles in radians.
        if isinstance(value, str):
            return {"length": value}
        return value

    def length_scale(self) -> float:
        return length_scale(self.units.length)

    def angle_scale(self) -> float:
        return angle_scale(self.units.angle)


def points_array(points: list[list[float]], scale: float) -> np.ndarray:
    """Points of a file as an SI array of shape (n, 3)."""
    return np.asarray(points, dtype=float) * scale


def angle_or_inf(value: float | None, scale: float) -> float:
    """An optional cone half-angle in radians (no limit -> pi, i.e. unconstrained)."""
    return math.pi if value is None else float(value) * scale
