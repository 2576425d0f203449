"""Robot families; importing this package registers every built-in architecture."""

from parakin.model.loading import load_robot
from parakin.robots import gough_stewart, spherical  # noqa: F401  (registration)
from parakin.robots.gough_stewart import GoughStewart
from parakin.robots.protocols import (
    ForwardKinematics,
    HolonomicRobot,
    InverseKinematics,
    NonHolonomicRobot,
    RobotKind,
    SwitchedRobot,
)
from parakin.robots.spherical import SphericalSPS

__all__ = [
    "ForwardKinematics",
    "GoughStewart",
    "HolonomicRobot",
    "InverseKinematics",
    "NonHolonomicRobot",
    "RobotKind",
    "SphericalSPS",
    "SwitchedRobot",
    "load_robot",
]
