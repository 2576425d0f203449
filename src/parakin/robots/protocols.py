"""The three kinds of robot and the interfaces that generic analyses and the CLI dispatch on.

See ``docs/architecture.md``. A robot object is an immutable description plus
methods that are pure functions of arrays (batched over leading axes):

* :class:`HolonomicRobot`: inverse and forward kinematics, the inverse kinematic
  Jacobian, limit checks (strokes, joint cones, leg clearance). Gough-Stewart,
  S-3SPS, H4, ...
* :class:`SwitchedRobot`: a set of modes (which lockable joints are engaged),
  each mode a holonomic robot (4-bRRPS, the one-motor 6-PUS).
* :class:`NonHolonomicRobot`: a driftless control system ``x_dot = G(x) u`` on
  the robot's state manifold and the map from state to actuator coordinates
  (3-nSPU, nS-2UPS).

Dispatch is on the ``kind`` attribute (a :class:`RobotKind`), so a new family
slots in by implementing the protocol of its kind.

Optional methods that the CLI uses when a family has them (so that a family with
its own measures or outputs never edits the CLI):

* ``singularity_report(pose, characteristic_length=None) -> dict`` -- the payload of
  ``parakin singularity`` (must hold ``"measures"``); default: the homogenised
  Jacobian measures of :mod:`parakin.analysis.singularity`;
* ``forward_kinematics_all_report(joints) -> (dict, ok)`` -- ``parakin fk --all``;
* ``inverse_kinematics_report(pose) -> (dict, ok)`` -- ``parakin ik`` for families
  whose inverse kinematics is not one joint vector (the linapod's arrangements);
* ``controllability_report(pose) -> dict`` -- ``parakin controllability``;
* ``scene(frames) -> dict`` -- the 3-D view of ``parakin report`` (see :mod:`parakin.report.scene`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose, TaskSpace


SI_UNITS = {"length": "m", "angle": "rad"}


def describe_header(robot: Any, units: Any = None) -> dict[str, Any]:
    """The keys every ``describe()`` (the ``parakin show`` payload) starts with: ``name``,
    ``architecture``, ``kind``, ``task_space``, ``dof``, ``description``, ``reference`` and
    ``units`` (SI unless the robot works in other units, e.g. the thesis's ``aul``)."""
    return {
        "name": robot.name,
        "architecture": robot.architecture,
        "kind": robot.kind.value,
        "task_space": robot.task_space.value,
        "dof": robot.dof,
        "description": robot.description,
        "reference": robot.reference,
        "units": dict(SI_UNITS) if units is None else units,
    }


class RobotKind(str, Enum):
    HOLONOMIC = "holonomic"
    SWITCHED = "switched"
    NON_HOLONOMIC = "non-holonomic"


@dataclass(frozen=True)
class InverseKinematics:
    """Result of inverse kinematics for a batch of poses.

    ``joints`` has shape ``(..., n_joints)`` in SI units; ``reachable`` is False
    where the pose has no real solution (``joints`` is NaN there). ``details``
    holds family-specific arrays (leg unit vectors, joint points, ...).
    """

    joints: NDArray[np.float64]
    reachable: NDArray[np.bool_]
    details: dict[str, NDArray[np.float64]] = field(default_factory=dict)


@dataclass(frozen=True)
class ForwardKinematics:
    """Result of forward kinematics from a guess (batched).

    Never a silent wrong answer: ``converged`` says whether the joint residual
    reached the tolerance; ``residual`` is the max-norm of the joint error at the
    returned pose; ``iterations`` how many Newton steps were taken.
    """

    pose: Pose
    converged: NDArray[np.bool_]
    residual: NDArray[np.float64]
    iterations: NDArray[np.int_]


@runtime_checkable
class Robot(Protocol):
    """What every robot has."""

    name: str
    architecture: str
    kind: RobotKind
    task_space: TaskSpace

    @property
    def dof(self) -> int: ...

    def describe(self) -> dict[str, Any]: ...


@runtime_checkable
class HolonomicRobot(Robot, Protocol):
    """A robot whose actuator coordinates are a function of the platform pose."""

    @property
    def n_joints(self) -> int: ...

    @property
    def characteristic_length(self) -> float:
        """Length that homogenises rotational Jacobian columns (see :mod:`parakin.analysis.singularity`)."""
        ...

    @property
    def home(self) -> Pose: ...

    def inverse_kinematics(self, pose: Pose) -> InverseKinematics: ...

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics: ...

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> NDArray[np.float64]:
        """``dq/dt = J(x) t`` with ``t`` the platform twist in the task space, shape (..., n_joints, dim).

        ``ik``, the pose's inverse kinematics, may be passed to reuse its work.
        """
        ...

    def limit_checks(self, pose: Pose, ik: InverseKinematics | None = None) -> dict[str, NDArray[np.bool_]]:
        """Per-constraint feasibility (True = satisfied), e.g. ``stroke``, ``joint_cones``, ``leg_clearance``."""
        ...


@runtime_checkable
class SwitchedRobot(Robot, Protocol):
    """A robot with lockable joints: each mode is a holonomic robot."""

    def modes(self) -> list[str]: ...

    def mode(self, name: str) -> HolonomicRobot: ...


@runtime_checkable
class NonHolonomicRobot(Robot, Protocol):
    """A driftless control system ``x_dot = G(x) u`` and the actuator coordinates of a state."""

    def control_vector_fields(self, state: NDArray) -> NDArray[np.float64]: ...

    def actuator_coordinates(self, state: NDArray) -> NDArray[np.float64]: ...


def rotational_mask(task_space: TaskSpace) -> NDArray[np.bool_]:
    """Which components of a task-space twist are angular velocities."""
    return {
        TaskSpace.SE3: np.array([False, False, False, True, True, True]),
        TaskSpace.SO3: np.array([True, True, True]),
        TaskSpace.SCHOENFLIES: np.array([False, False, False, True]),
        TaskSpace.PLANAR: np.array([False, False, True]),
    }[task_space]
