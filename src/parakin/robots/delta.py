"""Clavel's Delta robot (seed 001 sec. I, seed 002 sec. 2): three translations.

Three revolute motors at ``P_i = R u_i`` (``u_i`` horizontal at 0, 120, 240
degrees) drive arms ``A_i = P_i + L (cos q_i u_i - sin q_i e_z)`` (``q > 0``
down); forearm parallelograms of length ``M`` keep the platform parallel to the
base, so ``B_i = X + r u_i`` and the chains are equivalent to spheres of radius
``M`` about ``A_i - r u_i`` (the classic closed form).  The telescopic RUPUR
leg that gives the fourth (rotation) dof is passive for the position problem
and not modelled.  Default geometry: dimensions of the order of the ABB
FlexPicker IRB 340 (R = 0.2 m, L = 0.35 m, M = 0.8 m, r = 0.05 m), our choice.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.robots.schoenflies import revolute_arm_angles

__all__ = ["Delta", "delta_default", "forward_jacobian", "forward_kinematics", "inverse_jacobian",
           "inverse_kinematics", "sphere_intersection", "velocity_jacobians"]

_EZ = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True, eq=False)
class Delta:
    """Delta geometry (SI): base radius, arm and forearm lengths, platform radius."""

    name: str = "delta"
    base_radius: float = 0.2
    arm_length: float = 0.35
    forearm_length: float = 0.8
    platform_radius: float = 0.05
    angles: NDArray[np.float64] = field(default_factory=lambda: np.deg2rad([0.0, 120.0, 240.0]))
    workspace: dict[str, tuple[float, float]] = field(
        default_factory=lambda: {"x": (-0.3, 0.3), "y": (-0.3, 0.3), "z": (-0.95, -0.5)})
    home_pose: NDArray[np.float64] = field(default_factory=lambda: np.array([0.0, 0.0, -0.7]))

    def __post_init__(self) -> None:
        for name in ("base_radius", "arm_length", "forearm_length"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        if self.platform_radius < 0:
            raise ValueError(f"platform_radius must be >= 0, got {self.platform_radius}")

    @property
    def axes(self) -> NDArray[np.float64]:
        """Unit radial directions ``u_i`` (3, 3)."""
        a = np.asarray(self.angles)
        return np.stack([np.cos(a), np.sin(a), np.zeros(3)], -1)

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "architecture": "delta", "dof": 3, "units": "m, rad",
                "task_space": "x, y, z", "base_radius": self.base_radius, "arm_length": self.arm_length,
                "forearm_length": self.forearm_length, "platform_radius": self.platform_radius,
                "angles": [float(v) for v in self.angles], "home": self.home_pose.tolist(),
                "workspace": {k: list(v) for k, v in self.workspace.items()},
                "source": {"architecture": "Clavel's Delta (seed 001 sec. I)",
                           "geometry": "order of the ABB FlexPicker (our choice)"}}


def delta_default() -> Delta:
    """The default Delta geometry."""
    return Delta()


def _check(x: NDArray, name: str) -> NDArray[np.float64]:
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got {arr.shape}")
    return arr


def arm_points(robot: Delta, q: NDArray) -> NDArray[np.float64]:
    """Elbows ``A_i`` (..., 3, 3)."""
    q = _check(q, "q")
    u = robot.axes
    arm = np.cos(q)[..., None] * u - np.sin(q)[..., None] * _EZ
    return robot.base_radius * u + robot.arm_length * arm


def inverse_kinematics(robot: Delta, position: NDArray) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Closed-form arm angles (elbows out), NaN and ``reachable = False`` where impossible."""
    position = _check(position, "position")
    u = robot.axes
    d = position[..., None, :] + (robot.platform_radius - robot.base_radius) * u
    n = np.ones(3)
    q, ok = revolute_arm_angles(d, u, robot.arm_length * n, robot.forearm_length * n, -n)
    return np.where(ok, q, np.nan), np.all(ok, -1)


def sphere_intersection(robot: Delta, q: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """The two assembly modes ``X0 +- sqrt(h2) nu`` of the three spheres ``|X - S_i| = M``.

    ``S_i = A_i - r u_i``. ``X0`` (..., 3) is the circumcentre of the ``S_i``
    (equal radii: the differences of the sphere equations give two planes
    meeting on the normal line through it), ``nu`` (..., 3) the unit normal of
    their plane pointing down, ``h2`` (...) the squared distance along ``nu``
    (negative: a complex pair ``X0 +- i sqrt(-h2) nu``), ``planar`` (...)
    False where the three centres are collinear (no finite solution line).
    """
    S = arm_points(robot, q) - robot.platform_radius * robot.axes
    n = np.cross(S[..., 1, :] - S[..., 0, :], S[..., 2, :] - S[..., 0, :])
    nn = np.sum(n * n, -1)
    planar = nn > 1e-30
    nu = n / np.sqrt(np.where(planar, nn, 1.0))[..., None]
    a, b = S[..., 1, :] - S[..., 0, :], S[..., 2, :] - S[..., 0, :]
    cc = (np.sum(a * a, -1)[..., None] * np.cross(b, n) + np.sum(b * b, -1)[..., None] * np.cross(n, a))
    X0 = S[..., 0, :] + cc / (2 * np.where(planar, nn, 1.0))[..., None]
    h2 = robot.forearm_length**2 - np.sum((X0 - S[..., 0, :]) ** 2, -1)
    nu = np.where((nu[..., 2] > 0)[..., None], -nu, nu)
    return X0, nu, h2, planar


def forward_kinematics(robot: Delta, q: NDArray, both: bool = False) -> tuple[NDArray, NDArray]:
    """Closed-form FK: intersection of the three spheres ``|X - S_i| = M``, ``S_i = A_i - r u_i``.

    Differences of the sphere equations give two planes (a line ``X0 + t n``);
    the first sphere gives ``t`` (see :func:`sphere_intersection`).  Returns the
    lower solution (the working mode) ``(..., 3)`` or, with ``both``,
    ``(..., 2, 3)`` lower first, and the ``assembled`` flag (False where the
    spheres do not meet).
    """
    X0, nu, h2, planar = sphere_intersection(robot, q)
    ok = planar & (h2 >= 0)
    h = np.sqrt(np.where(ok, h2, 0.0))
    sols = np.stack([X0 + h[..., None] * nu, X0 - h[..., None] * nu], -2)
    sols = np.where(ok[..., None, None], sols, np.nan)
    return (sols if both else sols[..., 0, :]), ok


def velocity_jacobians(robot: Delta, position: NDArray, q: NDArray) -> tuple[NDArray, NDArray]:
    """``J_x`` (..., 3, 3) rows ``l_i^T`` and diag ``J_q`` (..., 3), ``J_x x_dot = J_q q_dot``."""
    position = _check(position, "position")
    q = _check(q, "q")
    l = position[..., None, :] + robot.platform_radius * robot.axes - arm_points(robot, q)
    u = robot.axes
    dA = robot.arm_length * (-np.sin(q)[..., None] * u - np.cos(q)[..., None] * _EZ)
    return l, np.sum(l * dA, -1)


def inverse_jacobian(robot: Delta, position: NDArray) -> NDArray[np.float64]:
    """``dq/dx = J_q^{-1} J_x`` (..., 3, 3) at positions (NaN where unreachable)."""
    q, _ = inverse_kinematics(robot, position)
    Jx, Jq = velocity_jacobians(robot, position, q)
    return Jx / Jq[..., None]


def forward_jacobian(robot: Delta, position: NDArray) -> NDArray[np.float64]:
    """``dx/dq = J_x^{-1} J_q`` (..., 3, 3); NaN at parallel singularities."""
    J = inverse_jacobian(robot, position)
    det = np.linalg.det(np.where(np.isfinite(J), J, 0.0))
    good = np.isfinite(J).all((-2, -1)) & (np.abs(det) > 1e-14)
    inv = np.linalg.inv(np.where(good[..., None, None], J, np.eye(3)))
    return np.where(good[..., None, None], inv, np.nan)
