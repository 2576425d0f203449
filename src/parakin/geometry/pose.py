"""Poses of a platform in the task space a robot declares, batched over leading axes."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.rotations import matrix_to_quat, quat_to_matrix, rot_z


class TaskSpace(str, Enum):
    """The space in which a robot's platform moves.

    ``SE3``: position and orientation (6 dof). ``SO3``: orientation only (spherical
    robots, orienting robots). ``SCHOENFLIES``: x, y, z and a rotation theta about
    the vertical z axis (H4, I4, Par4, Delta with a rotating tool). ``PLANAR``:
    x, y and a rotation phi about z.
    """

    SE3 = "SE(3)"
    SO3 = "SO(3)"
    SCHOENFLIES = "Schoenflies x-y-z-theta"
    PLANAR = "planar x-y-phi"

    @property
    def dimension(self) -> int:
        return {"SE(3)": 6, "SO(3)": 3, "Schoenflies x-y-z-theta": 4, "planar x-y-phi": 3}[self.value]


@dataclass(frozen=True)
class Pose:
    """A batch of platform poses; a single pose has batch shape ().

    ``rotation`` is always present (identity-derived for reduced spaces) so that
    generic code can use it; ``theta`` / ``phi`` carry the reduced coordinate for
    Schoenflies and planar robots.
    """

    position: NDArray[np.float64] | None
    rotation: NDArray[np.float64]
    theta: NDArray[np.float64] | None = None
    phi: NDArray[np.float64] | None = None

    @property
    def shape(self) -> tuple[int, ...]:
        return self.rotation.shape[:-2]

    @property
    def quaternion(self) -> NDArray[np.float64]:
        return matrix_to_quat(self.rotation)

    @classmethod
    def from_quaternion(cls, position: NDArray | None, quaternion: NDArray) -> "Pose":
        rot = quat_to_matrix(np.asarray(quaternion, dtype=float))
        pos = None if position is None else np.asarray(position, dtype=float)
        return cls(pos, rot)

    @classmethod
    def schoenflies(cls, position: NDArray, theta: NDArray) -> "Pose":
        theta = np.asarray(theta, dtype=float)
        return cls(np.asarray(position, dtype=float), rot_z(theta), theta=theta)

    @classmethod
    def planar(cls, position: NDArray, phi: NDArray) -> "Pose":
        phi = np.asarray(phi, dtype=float)
        return cls(np.asarray(position, dtype=float), rot_z(phi), phi=phi)

    def __getitem__(self, index: Any) -> "Pose":
        def pick(a: NDArray | None) -> NDArray | None:
            return None if a is None else a[index]

        return Pose(pick(self.position), self.rotation[index], pick(self.theta), pick(self.phi))

    def to_json(self) -> dict[str, Any]:
        """JSON of a single pose: ``position`` (if any) and ``quaternion``, plus theta/phi."""
        if self.shape != ():
            raise ValueError(f"to_json needs a single pose, got batch shape {self.shape}")
        out: dict[str, Any] = {}
        if self.position is not None:
            out["position"] = [float(v) for v in self.position]
        out["quaternion"] = [float(v) for v in self.quaternion]
        if self.theta is not None:
            out["theta"] = float(self.theta)
        if self.phi is not None:
            out["phi"] = float(self.phi)
        return out
