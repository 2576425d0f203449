"""Robot families; importing this package registers every built-in architecture."""

from parakin.model.loading import load_robot
from parakin.robots import (  # noqa: F401  (registration)
    brrps,
    gough_stewart,
    linapod,
    ns2ups_file,
    nspu,
    redundant,
    schoenflies_robot,
    spherical,
)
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
