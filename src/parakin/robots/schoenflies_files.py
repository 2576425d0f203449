"""Robot files of the Schoenflies robots: H4, I4, Par4 (articulated plates) and Delta.

Pydantic schemas (strict: unknown fields are errors, see
:mod:`parakin.model.schema`) and the conversion of a validated file to the SI
geometry objects of :mod:`parakin.robots.schoenflies` and
:mod:`parakin.robots.delta`. The robot objects built from them (and the
registration of the architectures) are in :mod:`parakin.robots.schoenflies_robot`.

Lengths are in the file's ``units.length``, angles (``theta``, revolute
actuator ranges, joint limits, motor angles) in ``units.angle``. Chains are
numbered 1-4 as in seed 002 sec. 3 and seed 001 Fig. 1: chains 1 and 2 are
attached to the first half of the traveling plate, chains 3 and 4 to the second.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from parakin.model.schema import Point3, PoseSpec, RobotFile, StrictModel, points_array
from parakin.robots.delta import Delta
from parakin.robots.delta import inverse_kinematics as delta_inverse_kinematics
from parakin.robots.schoenflies import SchoenfliesRobot, inverse_kinematics

FloatArray = NDArray[np.float64]
_EZ = np.array([0.0, 0.0, 1.0])

Positive = Annotated[float, Field(gt=0.0)]
NonNegative = Annotated[float, Field(ge=0.0)]
FourPositive = Union[Positive, Annotated[list[Positive], Field(min_length=4, max_length=4)]]
FourNonNegative = Union[NonNegative, Annotated[list[NonNegative], Field(min_length=4, max_length=4)]]
FourPoints = Annotated[list[Point3], Field(min_length=4, max_length=4)]


class Range(StrictModel):
    """A closed interval ``[min, max]`` of a joint or of the tool rotation (file units)."""

    min: float
    max: float

    @model_validator(mode="after")
    def _ordered(self) -> "Range":
        if not self.min < self.max:
            raise ValueError(f"range min ({self.min}) must be smaller than max ({self.max})")
        return self


class RodJointLimits(StrictModel):
    """Limits of the passive joints of the rods (spatial parallelograms), file angle units.

    ``rod_cone``: half-angle of the ball joints at both ends of each rod; the
    cone axis is the rod direction at the home pose (fixed to the plate half at
    the plate end, which only translates, and fixed to the slide or the arm at
    the actuator end). ``parallelogram_min_angle``: smallest admissible angle
    between a rod and the width ``f_i`` of its parallelogram (the parallelogram
    flattens, and its ball joints reach their stops, as the rods turn towards
    ``f_i``). Absent = no limit.
    """

    rod_cone: Positive | None = None
    parallelogram_min_angle: NonNegative | None = None


class Actuators(StrictModel):
    """The four actuated joints (seed 002 sec. 3.1.1; Delta-like arms for Par4).

    ``linear``: ``A_i = P_i + q_i a_i`` with ``a_i`` the slide direction
    (default vertical, ``e_z``); ``q_i`` a length. ``revolute``: a motor on the
    horizontal axis ``e_z x a_i`` at ``P_i`` swings an arm of length ``L_i``:
    ``A_i = P_i + L_i (cos q_i a_i - sin q_i e_z)`` (``q_i > 0`` down), with
    ``a_i`` the horizontal arm direction at ``q = 0`` (default: radial, from
    the z axis towards ``P_i``). ``branch`` picks the root of each chain's
    inverse kinematics (default +1 for slides, the + root of seed 002 eq. (11),
    and -1 for arms, elbows out). ``range`` bounds every ``q_i`` (length units
    for slides, angle units for arms).
    """

    type: Literal["linear", "revolute"]
    points: FourPoints
    axes: Point3 | FourPoints | None = None
    arm_lengths: FourPositive | None = None
    range: Range | None = None
    branch: Annotated[list[Literal[-1, 1]], Field(min_length=4, max_length=4)] | None = None

    @model_validator(mode="after")
    def _arms(self) -> "Actuators":
        if self.type == "revolute" and self.arm_lengths is None:
            raise ValueError("arm_lengths: revolute actuators need the length of their arms")
        if self.type == "linear" and self.arm_lengths is not None:
            raise ValueError("arm_lengths: linear actuators have no arms; remove the field")
        return self


class Rods(StrictModel):
    """The rods ``A_iB_i``: spatial parallelograms replaced by their mid-line (seed 001 Fig. 5).

    ``lengths`` ``M_i``; ``parallelogram_widths`` ``|f_i|`` (the distance
    between the two rods of a chain, which decides the internal singularities
    of seed 001 eq. (11)); ``parallelogram_axes`` the directions of ``f_i``
    (default: horizontal, along the motor axis for arms, and normal to the
    vertical plane of the rod at the home pose for slides).
    """

    lengths: FourPositive
    parallelogram_widths: FourPositive
    parallelogram_axes: FourPoints | None = None


class H4Plate(StrictModel):
    """H4 traveling plate (seed 002 eqs. (7)-(8)): a central bar that turns by theta, two lateral bars.

    ``C1,2 = X -+ h R(theta) e_x``; ``B1 = C1 - d e_y``, ``B2 = C1 + d e_y``,
    ``B3 = C2 + d e_y``, ``B4 = C2 - d e_y`` (the lateral bars translate).
    """

    central_half_length: Positive
    lateral_half_length: NonNegative


class I4Plate(StrictModel):
    """I4 traveling plate: two halves on a prismatic joint and a rack and pinion.

    The halves slide apart along ``slide_axis`` by ``s`` (half 1 by ``-s/2``,
    half 2 by ``+s/2``; the pose ``X`` is their midpoint) and the pinion turns
    the tool by ``theta = s / pinion_radius``. ``joint_offsets`` are the ``B_i``
    relative to ``X`` at ``s = 0``.
    """

    joint_offsets: FourPoints
    slide_axis: Point3 = [0.0, 1.0, 0.0]
    pinion_radius: Positive


class Par4Plate(StrictModel):
    """Par4 traveling plate (seed 001 sec. II): two halves joined by a planar parallelogram.

    The plate rods of length ``rod_length`` make the angle ``tau`` with x in the
    horizontal plane; the half centres are ``X -+ (rod_length / 2) g(tau)``
    with ``g = (cos tau, sin tau, 0)`` (circular translation) and
    ``theta = amplification (tau - rod_angle_at_zero)`` (the belt/pulley ratio
    ``rho``). ``joint_offsets`` are the ``B_i`` relative to the centre of their half.
    """

    rod_length: Positive
    joint_offsets: FourPoints
    amplification: Positive = 4.0
    rod_angle_at_zero: float = 0.0


def _check_home(home: PoseSpec) -> None:
    extra = sorted(k for k, v in home.model_dump(exclude_none=True).items() if k not in ("position", "theta"))
    if extra:
        raise ValueError(f"home: a Schoenflies pose has only 'position' and 'theta', got {extra}")
    if home.position is None or len(home.position) != 3:
        raise ValueError("home: needs a 'position' [x, y, z]")


class _FourRodFile(RobotFile):
    """Fields shared by the H4, I4 and Par4 files.

    ``home`` (required) must be reachable: ``{"position": [x, y, z], "theta": t}``
    with ``X`` the plate reference point (the midpoint of the halves; for H4
    the middle of the central bar, at the height of the ``B_i``).
    ``theta_range`` bounds the tool rotation (absent = unlimited).
    ``characteristic_length`` homogenises the theta column of the Jacobian
    (default: the platform radius, mean distance of the ``B_i`` from ``X``
    at ``theta = 0``).
    """

    actuators: Actuators
    rods: Rods
    theta_range: Range | None = None
    joint_limits: RodJointLimits = RodJointLimits()
    home: PoseSpec
    characteristic_length: Positive | None = None

    @model_validator(mode="after")
    def _home_reachable(self) -> "_FourRodFile":
        _check_home(self.home)
        geometry = four_rod_geometry(self)
        _, ok = inverse_kinematics(geometry, home_array(self))
        if not ok:
            raise ValueError(f"home: pose {self.home.as_json()} is not reachable (a rod cannot close its chain)")
        return self


class H4File(_FourRodFile):
    """Schema of an ``h4`` robot file (seed 002 sec. 3)."""

    architecture: Literal["h4"]
    plate: H4Plate


class I4File(_FourRodFile):
    """Schema of an ``i4`` robot file (seed 001 sec. III-A, seed 002 sec. 2)."""

    architecture: Literal["i4"]
    plate: I4Plate


class Par4File(_FourRodFile):
    """Schema of a ``par4`` robot file (seed 001 sec. II)."""

    architecture: Literal["par4"]
    plate: Par4Plate


class DeltaFile(RobotFile):
    """Schema of a ``delta`` robot file (Clavel's Delta, seed 001 sec. I).

    Three motors at ``P_i = base_radius u_i`` (``u_i`` horizontal at
    ``motor_angles``, default 0, 120, 240 degrees) swing arms of
    ``arm_length``; forearm parallelograms of ``forearm_length`` and width
    ``parallelogram_width`` hold the plate joints ``B_i = X + platform_radius u_i``.
    ``arm_range`` bounds the three arm angles (angle units). The fourth joint
    is the motor of the telescopic RUPUR shaft that turns the tool (see
    :class:`parakin.robots.schoenflies_robot.DeltaRobot`).
    """

    architecture: Literal["delta"]
    base_radius: Positive
    arm_length: Positive
    forearm_length: Positive
    platform_radius: NonNegative
    motor_angles: Annotated[list[float], Field(min_length=3, max_length=3)] | None = None
    parallelogram_width: Positive | None = None
    arm_range: Range | None = None
    joint_limits: RodJointLimits = RodJointLimits()
    home: PoseSpec
    characteristic_length: Positive | None = None

    @model_validator(mode="after")
    def _home_reachable(self) -> "DeltaFile":
        _check_home(self.home)
        _, ok = delta_inverse_kinematics(delta_geometry(self), home_array(self)[:3])
        if not ok:
            raise ValueError(f"home: position {self.home.as_json()} is not reachable by the three arms")
        return self


FourRodFile = Union[H4File, I4File, Par4File]


def home_array(desc: _FourRodFile | DeltaFile) -> FloatArray:
    """The home pose ``(x, y, z, theta)`` of a file in SI units."""
    pose = desc.home.as_json(desc.length_scale(), desc.angle_scale())
    return np.array([*pose["position"], pose.get("theta", 0.0)], dtype=float)


def _four(value: float | list[float], scale: float) -> FloatArray:
    return np.broadcast_to(np.asarray(value, dtype=float) * scale, (4,)).copy()


def _unit_rows(rows: FloatArray, what: str) -> FloatArray:
    norm = np.linalg.norm(rows, axis=-1, keepdims=True)
    if np.any(norm < 1e-12):
        raise ValueError(f"{what}: every direction must be a non-zero vector, got {rows.tolist()}")
    return rows / norm


def _plate(desc: _FourRodFile, ls: float, angle: float) -> dict:
    """Keyword arguments of :class:`SchoenfliesRobot` for the plate of ``desc``."""
    plate = desc.plate
    if isinstance(plate, H4Plate):
        h, d = plate.central_half_length * ls, plate.lateral_half_length * ls
        offsets = np.array([[0, -d, 0], [0, d, 0], [0, d, 0], [0, -d, 0]], dtype=float)
        return dict(platform="circular", lever=np.array([-h, -h, h, h]), offsets=offsets, ratio=1.0,
                    tau0=0.0, coupled_halves=False)
    if isinstance(plate, I4Plate):
        return dict(platform="linear", lever=np.array([-0.5, -0.5, 0.5, 0.5]),
                    offsets=points_array(plate.joint_offsets, ls), ratio=1.0 / (plate.pinion_radius * ls),
                    internal_direction=_unit_rows(np.array(plate.slide_axis, dtype=float), "plate.slide_axis"),
                    coupled_halves=True)
    h = plate.rod_length * ls
    return dict(platform="circular", lever=np.array([-h / 2, -h / 2, h / 2, h / 2]),
                offsets=points_array(plate.joint_offsets, ls), ratio=float(plate.amplification),
                tau0=plate.rod_angle_at_zero * angle, coupled_halves=True)


def _default_pair_axes(kind: str, base: FloatArray, axes: FloatArray, home_b: FloatArray) -> FloatArray:
    """Horizontal parallelogram widths: the motor axes ``e_z x a_i`` for arms, and for
    slides the normal of the vertical plane through ``P_i`` and the home ``B_i``."""
    if kind == "revolute":
        return _unit_rows(np.cross(_EZ, axes), "actuators.axes")
    approach = (base - home_b) * np.array([1.0, 1.0, 0.0])
    return _unit_rows(np.cross(_EZ, approach), "rods.parallelogram_axes (default: P_i and B_i on one vertical)")


def four_rod_geometry(desc: _FourRodFile) -> SchoenfliesRobot:
    """The SI geometry (:class:`SchoenfliesRobot`) of a validated H4, I4 or Par4 file."""
    ls, angle = desc.length_scale(), desc.angle_scale()
    act = desc.actuators
    base = points_array(act.points, ls)
    if act.axes is None:
        axes = np.tile(_EZ, (4, 1)) if act.type == "linear" else base * np.array([1.0, 1.0, 0.0])
    else:
        axes = np.broadcast_to(np.asarray(act.axes, dtype=float), (4, 3)).copy()
    axes = _unit_rows(axes, "actuators.axes")
    if act.type == "revolute" and np.any(np.abs(axes[:, 2]) > 1e-9):
        raise ValueError(f"actuators.axes: arm directions at q = 0 must be horizontal, got {axes.tolist()}")
    plate = _plate(desc, ls, angle)
    home = home_array(desc)
    tau = plate["tau0"] + home[3] / plate["ratio"] if plate["platform"] == "circular" else home[3] / plate["ratio"]
    g = np.array([np.cos(tau), np.sin(tau), 0.0]) if plate["platform"] == "circular" else tau * plate["internal_direction"]
    home_b = home[:3] + plate["lever"][:, None] * g + plate["offsets"]
    if desc.rods.parallelogram_axes is None:
        pair_axes = _default_pair_axes(act.type, base, axes, home_b)
    else:
        pair_axes = _unit_rows(points_array(desc.rods.parallelogram_axes, 1.0), "rods.parallelogram_axes")
    g0 = (np.array([np.cos(plate["tau0"]), np.sin(plate["tau0"]), 0.0]) if plate["platform"] == "circular"
          else np.zeros(3))
    radius = float(np.mean(np.linalg.norm(plate["lever"][:, None] * g0 + plate["offsets"], axis=1)))
    length = desc.characteristic_length * ls if desc.characteristic_length else radius
    if not length > 0:
        raise ValueError("characteristic_length: the plate joints are all at X; give a characteristic_length")
    theta = (np.array([desc.theta_range.min, desc.theta_range.max]) * angle if desc.theta_range
             else np.array([-np.pi, np.pi]))
    default_branch = 1.0 if act.type == "linear" else -1.0
    box = {k: (float(home[i] - 2 * length), float(home[i] + 2 * length)) for i, k in enumerate("xyz")}
    return SchoenfliesRobot(
        name=desc.name,
        architecture=desc.architecture,
        actuator=act.type,
        base_points=base,
        actuator_axes=axes,
        arm_lengths=_four(act.arm_lengths, ls) if act.arm_lengths is not None else np.zeros(4),
        rod_lengths=_four(desc.rods.lengths, ls),
        rod_pair_axes=pair_axes,
        rod_pair_widths=_four(desc.rods.parallelogram_widths, ls),
        ik_branch=np.asarray(act.branch, dtype=float) if act.branch else np.full(4, default_branch),
        characteristic_length=length,
        theta_range=theta,
        workspace=box,
        home_pose=home,
        source={"reference": desc.reference},
        **plate,
    )


def delta_geometry(desc: DeltaFile) -> Delta:
    """The SI geometry (:class:`parakin.robots.delta.Delta`) of a validated ``delta`` file."""
    ls, angle = desc.length_scale(), desc.angle_scale()
    angles = (np.asarray(desc.motor_angles, dtype=float) * angle if desc.motor_angles is not None
              else np.deg2rad([0.0, 120.0, 240.0]))
    home = home_array(desc)
    length = desc.characteristic_length * ls if desc.characteristic_length else desc.platform_radius * ls
    if not length > 0:
        raise ValueError("characteristic_length: needed when platform_radius is 0")
    box = {k: (float(home[i] - 2 * length), float(home[i] + 2 * length)) for i, k in enumerate("xyz")}
    return Delta(name=desc.name, base_radius=desc.base_radius * ls, arm_length=desc.arm_length * ls,
                 forearm_length=desc.forearm_length * ls, platform_radius=desc.platform_radius * ls,
                 angles=angles, workspace=box, home_pose=home[:3])
