"""Reconfigurable nbRRPS robots with lockable revolute joints (thesis ch. 3).

Leg ``i`` runs from its base point ``a_i`` to the platform point ``b_i``
(platform frame). At ``a_i`` two revolute joints meet: the first, lockable by a
clutch (``bR``), turns about the base normal ``z``; the second turns about the
horizontal axis ``w_1i = (cos phi_i, sin phi_i, 0)`` that the first carries
(Fig. 3.1). The prismatic joint, perpendicular to ``w_1i``, is actuated and the
platform joint is spherical. Released, the two revolute joints form a U joint
(a UPS leg: only ``|p + R b_i - a_i| = l_i``); locked, the leg is RPS and
stays in the plane through ``a_i`` normal to ``w_1i``:

    (p + R b_i - a_i) . w_1i(phi_i) = 0.

With ``6 - n`` clutches engaged (two for the 4-bRRPS, one for the 5-bRRPS)
the actuators and the plane conditions give six equations for the six pose
coordinates (sec. 3.2): each *mode* is a holonomic robot.

How a mode represents its motion manifold
-----------------------------------------
A mode's task space is SE(3), but for fixed locked angles the platform moves
on the ``n``-dimensional submanifold ``M`` of SE(3) where the locked legs stay
in their planes (for 2RPS-2UPS: 4 dimensions). :class:`BRRPSMode` keeps the
locked angles; its ``dof`` is ``n``; its inverse kinematics marks poses off
``M`` (plane residual above ``manifold_tol``) unreachable; its forward
kinematics solves the square system "leg lengths + plane conditions" so it
always returns a pose on ``M``; :meth:`BRRPSMode.constraint_jacobian` gives the
normals of ``M`` and :meth:`BRRPSMode.inverse_jacobian` the leg rates of a
twist tangent to it.

The configuration ``X = (l, phi)`` of sec. 3.3 (leg lengths and the angles of
all ``w_1i``) follows from a pose by :meth:`NBRRPS.configuration`; ``phi_i`` is
taken modulo pi (``w`` and ``-w`` give the same leg plane) nearest to its home
value so that it varies continuously.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from itertools import combinations
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from parakin.geometry.lines import segment_segment_distance
from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import rotate_points, so3_exp
from parakin.model import registry
from parakin.model.poses import parse_pose
from parakin.model.schema import JointLimits, Point3, PoseSpec, RobotFile, Stroke, StrictModel, angle_or_inf
from parakin.robots.protocols import ForwardKinematics, InverseKinematics, RobotKind, describe_header
from parakin.robots.sps_legs import angle_between, leg_geometry

FloatArray = NDArray[np.float64]

POSE_COORDINATES = ("x", "y", "z", "roll", "pitch", "yaw")
_Z = np.array([0.0, 0.0, 1.0])


def axis_direction(phi: NDArray) -> FloatArray:
    """The horizontal axis ``w_1i`` of angle ``phi`` with the world x axis (Fig. 3.1), shape (..., 3)."""
    phi = np.asarray(phi, dtype=float)
    return np.stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)], axis=-1)


def wrap_half_turn(angle: NDArray) -> FloatArray:
    """Angle modulo pi into [-pi/2, pi/2) (an axis and its opposite are one axis)."""
    return (np.asarray(angle, dtype=float) + np.pi / 2) % np.pi - np.pi / 2


def _twist_update(position: FloatArray, rotation: FloatArray, step: FloatArray, length: float) -> tuple:
    """Apply a homogenised twist step ``[v, L omega]`` to a pose batch."""
    return position + step[..., :3], so3_exp(step[..., 3:] / length) @ rotation


@dataclass(frozen=True)
class Configuration:
    """``X = (l, phi)`` of thesis sec. 3.3, plus the tilt of each leg in its plane.

    ``lengths`` and ``angles`` (the angles ``phi_i`` of ``w_1i``) have shape
    (..., n); ``tilt`` is the second revolute angle (from ``z`` towards
    ``w_1i x z``), ``plane_normal`` the axes ``w_1i`` (..., n, 3).
    """

    lengths: FloatArray
    angles: FloatArray
    tilt: FloatArray
    plane_normal: FloatArray


class SamplingRegion(StrictModel):
    """Sampling box of the roadmap, offsets relative to ``home`` (file units); RPY angles."""

    x: Annotated[list[float], Field(min_length=2, max_length=2)]
    y: Annotated[list[float], Field(min_length=2, max_length=2)]
    z: Annotated[list[float], Field(min_length=2, max_length=2)]
    roll: Annotated[list[float], Field(min_length=2, max_length=2)]
    pitch: Annotated[list[float], Field(min_length=2, max_length=2)]
    yaw: Annotated[list[float], Field(min_length=2, max_length=2)]

    @model_validator(mode="after")
    def _ordered(self) -> "SamplingRegion":
        for key in POSE_COORDINATES:
            lo, hi = getattr(self, key)
            if not lo <= hi:
                raise ValueError(f"sampling_region.{key}: lower bound {lo} exceeds upper bound {hi}")
        return self


class NBRRPSFile(RobotFile):
    """Schema of an ``nbrrps`` robot file (n = 4 or 5 legs).

    ``base_points`` are the U-joint centres ``a_i`` (where the clutch axis ``z``
    meets ``w_1i``), ``platform_points`` the spherical-joint centres in the
    platform frame. ``home`` must be a position plus an orientation;
    ``sampling_region`` is relative to ``home`` (thesis sec. 3.6).
    """

    architecture: Literal["nbrrps"]
    base_points: Annotated[list[Point3], Field(min_length=4, max_length=5)]
    platform_points: Annotated[list[Point3], Field(min_length=4, max_length=5)]
    home: PoseSpec
    stroke: Stroke | None = None
    joint_limits: JointLimits = JointLimits()
    leg_radius: float = Field(default=0.0, ge=0.0)
    characteristic_length: float | None = Field(default=None, gt=0.0)
    sampling_region: SamplingRegion | None = None

    @model_validator(mode="after")
    def _consistent(self) -> "NBRRPSFile":
        if len(self.base_points) != len(self.platform_points):
            raise ValueError(
                f"base_points ({len(self.base_points)}) and platform_points ({len(self.platform_points)}) "
                "must have the same number of legs"
            )
        if self.home.position is None:
            raise ValueError("home: an nbRRPS home pose needs a 'position'")
        return self


@dataclass(frozen=True, eq=False)
class NBRRPS:
    """An nbRRPS robot (n = 4, 5): a switched robot whose modes are the engaged clutch sets.

    All arrays are SI. ``home_angles`` are the angles ``phi_i`` at ``home``;
    ``base_axes`` / ``platform_axes`` the joint cone axes (home leg directions in
    the base / platform frame); ``sampling_offsets`` (6, 2) the roadmap region
    relative to home (x, y, z, roll, pitch, yaw).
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
    characteristic_length: float
    home: Pose
    home_angles: FloatArray
    base_axes: FloatArray
    platform_axes: FloatArray
    sampling_offsets: FloatArray
    manifold_tol: float = 1e-9

    kind = RobotKind.SWITCHED
    task_space = TaskSpace.SE3

    @property
    def n_legs(self) -> int:
        return len(self.base_points)

    @property
    def n_locked(self) -> int:
        """Clutches engaged in every mode: six constraints for six pose coordinates."""
        return 6 - self.n_legs

    @property
    def dof(self) -> int:
        # Maneuvers through via poses reach all six dimensions (sec. 3.3).
        return 6

    def locked_sets(self) -> list[tuple[int, ...]]:
        """The engaged clutch sets (0-based legs): six pairs for n = 4, five singletons for n = 5."""
        return list(combinations(range(self.n_legs), self.n_locked))

    def locking_sequences(self) -> list[tuple[tuple[int, ...], tuple[int, ...]]]:
        """Maneuver sequences (first locked set, second locked set), disjoint (Alg. 3.1 line 1).

        For n = 4 these are the six 4-tuples of Alg. 3.1: [i, j, k, l] -> ((i, j), (k, l)).
        """
        out = []
        for first in self.locked_sets():
            rest = [i for i in range(self.n_legs) if i not in first]
            for second in combinations(rest, self.n_locked):
                out.append((first, second))
        return out

    @staticmethod
    def mode_name(locked: tuple[int, ...]) -> str:
        """``"locked-1-2"``: 1-based leg numbers as in the thesis."""
        return "locked-" + "-".join(str(i + 1) for i in locked)

    def modes(self) -> list[str]:
        return [self.mode_name(s) for s in self.locked_sets()]

    def mode(self, name: str | tuple[int, ...], locked_angles: NDArray | None = None) -> "BRRPSMode":
        """The holonomic robot of a clutch mode, its clutches locked at ``locked_angles`` (default: home)."""
        if isinstance(name, str):
            table = dict(zip(self.modes(), self.locked_sets()))
            if name not in table:
                raise ValueError(f"mode {name!r} is not a mode of {self.name} (modes: {', '.join(table)})")
            locked = table[name]
        else:
            locked = tuple(int(i) for i in name)
            if locked not in self.locked_sets():
                raise ValueError(f"mode {name!r}: need {self.n_locked} distinct sorted legs in 0..{self.n_legs - 1}")
        angles = self.home_angles[list(locked)] if locked_angles is None else np.asarray(locked_angles, float)
        if angles.shape[-1:] != (len(locked),):
            raise ValueError(f"locked_angles must have shape (..., {len(locked)}), got {angles.shape}")
        return BRRPSMode(self, locked, angles)

    def legs(self, pose: Pose) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Leg lengths, unit vectors ``g_i``, ``R b_i`` and world platform points (see sps_legs)."""
        return leg_geometry(self.base_points, self.platform_points, pose.position, pose.rotation)

    def configuration(self, pose: Pose, reference_angles: NDArray | None = None) -> Configuration:
        """``X = (l, phi)`` of a pose (sec. 3.3): every leg's length and the angle of its ``w_1i``.

        ``w_1i`` is normal to the plane of ``z`` and the leg, ``z x g_i``
        normalised; of ``phi`` and ``phi + pi`` the one nearest to
        ``reference_angles`` (default: the home angles) is returned.
        """
        lengths, unit, _, _ = self.legs(pose)
        raw = np.arctan2(unit[..., 0], -unit[..., 1])
        ref = self.home_angles if reference_angles is None else np.asarray(reference_angles, dtype=float)
        angles = ref + wrap_half_turn(raw - ref)
        normal = axis_direction(angles)
        horizontal = np.cross(normal, _Z)
        tilt = np.arctan2(np.einsum("...k,...k->...", unit, horizontal), unit[..., 2])
        return Configuration(lengths, angles, tilt, normal)

    def plane_residual(self, pose: Pose, legs: tuple[int, ...], angles: NDArray) -> FloatArray:
        """``(p + R b_i - a_i) . w_1i(phi_i)`` for the given legs, shape (..., len(legs))."""
        _, _, _, world = self.legs(pose)
        leg_vectors = world[..., list(legs), :] - self.base_points[list(legs)]
        return np.einsum("...ik,...ik->...i", leg_vectors, axis_direction(angles))

    def joint_angles(self, pose: Pose) -> tuple[FloatArray, FloatArray]:
        """Cone angles of each leg at its base U joint and its platform S joint, (..., n) each."""
        _, unit, _, _ = self.legs(pose)
        base = angle_between(unit, np.broadcast_to(self.base_axes, unit.shape))
        platform_axes = rotate_points(pose.rotation, self.platform_axes)
        return base, angle_between(unit, platform_axes)

    def leg_distances(self, pose: Pose) -> FloatArray:
        """Distances between the leg segments of all leg pairs, (..., n(n-1)/2)."""
        _, _, _, world = self.legs(pose)
        i, j = np.array(list(combinations(range(self.n_legs), 2))).T
        a = np.broadcast_to(self.base_points, world.shape)
        return segment_segment_distance(a[..., i, :], world[..., i, :], a[..., j, :], world[..., j, :])

    def limit_checks(self, pose: Pose) -> dict[str, NDArray[np.bool_]]:
        """``stroke``, ``joint_cones`` and ``leg_clearance`` (legs as capsules of ``leg_radius``)."""
        lengths = self.legs(pose)[0]
        stroke = np.all((lengths >= self.stroke_min) & (lengths <= self.stroke_max), axis=-1)
        base, platform = self.joint_angles(pose)
        cones = np.all((base <= self.base_cone) & (platform <= self.platform_cone), axis=-1)
        clearance = np.all(self.leg_distances(pose) >= 2.0 * self.leg_radius, axis=-1)
        return {"stroke": stroke, "joint_cones": cones, "leg_clearance": clearance}

    def sampling_region(self) -> dict[str, list[float]]:
        """Absolute bounds per pose coordinate (home position plus offsets; RPY about home's RPY)."""
        from parakin.geometry.euler import matrix_to_rpy

        centre = np.concatenate([self.home.position, matrix_to_rpy(self.home.rotation)])
        bounds = centre[:, None] + self.sampling_offsets
        return {key: [float(lo), float(hi)] for key, (lo, hi) in zip(POSE_COORDINATES, bounds)}

    def describe(self) -> dict[str, Any]:
        """The validated description in SI units (what ``parakin show`` prints)."""
        finite = [float(v) if np.isfinite(v) else None for v in self.stroke_max]
        return {
            **describe_header(self),
            "legs": self.n_legs,
            "clutches_engaged_per_mode": self.n_locked,
            "modes": self.modes(),
            "base_points": self.base_points.tolist(),
            "platform_points": self.platform_points.tolist(),
            "home_axis_angles": self.home_angles.tolist(),
            "stroke": {"min": self.stroke_min.tolist(), "max": finite},
            "joint_limits": {
                "base_cone": None if self.base_cone >= np.pi else self.base_cone,
                "platform_cone": None if self.platform_cone >= np.pi else self.platform_cone,
            },
            "leg_radius": self.leg_radius,
            "characteristic_length": self.characteristic_length,
            "home": self.home.to_json(),
            "sampling_region": self.sampling_region(),
        }


@dataclass(frozen=True)
class TrackResult:
    """Forward kinematics tracked along a leg-length path (batched over leading axes).

    ``poses`` (..., m + 1) holds the pose at each sample (the start first);
    ``converged`` says whether Newton converged at every sample; ``branch_jump``
    flags a sample where the solution jumped (sign change of the constraint
    Jacobian's determinant, or a correction larger than the predicted step);
    ``failed_at`` is the first bad sample index (-1 if none).
    """

    poses: Pose
    converged: NDArray[np.bool_]
    branch_jump: NDArray[np.bool_]
    failed_at: NDArray[np.int_]
    residual: FloatArray


@dataclass(frozen=True, eq=False)
class BRRPSMode:
    """One clutch mode of an nbRRPS robot: a holonomic robot on the manifold of its locked legs.

    ``locked`` are the engaged legs (0-based), ``locked_angles`` their
    ``phi`` (may carry leading batch axes matching the poses).
    """

    robot: NBRRPS
    locked: tuple[int, ...]
    locked_angles: FloatArray

    kind = RobotKind.HOLONOMIC
    task_space = TaskSpace.SE3
    architecture = "nbrrps-mode"

    @property
    def name(self) -> str:
        return f"{self.robot.name}:{NBRRPS.mode_name(self.locked)}"

    @property
    def released(self) -> tuple[int, ...]:
        return tuple(i for i in range(self.robot.n_legs) if i not in self.locked)

    @property
    def dof(self) -> int:
        return self.robot.n_legs

    @property
    def n_joints(self) -> int:
        return self.robot.n_legs

    @property
    def characteristic_length(self) -> float:
        return self.robot.characteristic_length

    @property
    def home(self) -> Pose:
        return self.robot.home

    def with_locked_angles(self, angles: NDArray) -> "BRRPSMode":
        return replace(self, locked_angles=np.asarray(angles, dtype=float))

    def describe(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "kind": self.kind.value,
            "locked": [i + 1 for i in self.locked],
            "locked_angles": np.asarray(self.locked_angles).tolist(),
            "dof": self.dof,
        }

    def constraint_residual(self, pose: Pose) -> FloatArray:
        """Plane conditions of the locked legs, (..., 6 - n); zero on the mode's manifold."""
        return self.robot.plane_residual(pose, self.locked, self.locked_angles)

    def forward_kinematics_all_report(self, joints: NDArray) -> tuple[dict[str, Any], bool]:
        """``fk --all``: every assembly mode of the 2RS-2US structure (seed 000 sec. 3.2.1; docs/fk_all.md)."""
        from parakin.solvers.two_rs_two_us import two_rs_two_us_report

        return two_rs_two_us_report(self, joints)

    def inverse_kinematics(self, pose: Pose) -> InverseKinematics:
        """Leg lengths of a pose on the manifold; passive angles in ``details``.

        ``details``: ``angles`` (phi of every ``w_1i``; the locked ones equal
        ``locked_angles`` on the manifold, the released ones are what the pose
        implies), ``tilt`` (second revolute angles), ``unit``, ``constraint_residual``.
        Poses off the manifold (residual > ``manifold_tol * L``) are unreachable, joints NaN.
        """
        config = self.robot.configuration(pose)
        residual = self.constraint_residual(pose)
        reachable = np.max(np.abs(residual), axis=-1) <= self.robot.manifold_tol * self.characteristic_length
        joints = np.where(reachable[..., None], config.lengths, np.nan)
        locked = np.asarray(self.locked_angles, dtype=float)
        angles = config.angles.copy()
        angles[..., list(self.locked)] = locked + wrap_half_turn(angles[..., list(self.locked)] - locked)
        _, unit, _, _ = self.robot.legs(pose)
        return InverseKinematics(
            joints=joints,
            reachable=reachable,
            details={"angles": angles, "tilt": config.tilt, "unit": unit, "constraint_residual": residual},
        )

    def full_jacobian(self, pose: Pose) -> FloatArray:
        """Rows ``[g_i, (R b_i) x g_i]`` (all legs) then ``[w_j, (R b_j) x w_j]`` (locked legs), (..., 6, 6).

        Derivative of (leg lengths, plane residuals) by the twist ``[v, omega]``;
        singular exactly at the singularities of the locked structure (sec. 3.2.2).
        """
        _, unit, rotated, _ = self.robot.legs(pose)
        w = np.broadcast_to(axis_direction(self.locked_angles), unit.shape[:-2] + (len(self.locked), 3))
        lever = rotated[..., list(self.locked), :]
        rows_l = np.concatenate([unit, np.cross(rotated, unit)], axis=-1)
        rows_c = np.concatenate([w, np.cross(lever, w)], axis=-1)
        return np.concatenate([rows_l, rows_c], axis=-2)

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> FloatArray:
        """``l_dot = J t`` for twists ``t = [v, omega]`` tangent to the manifold, shape (..., n, 6)."""
        return self.full_jacobian(pose)[..., : self.n_joints, :]

    def constraint_jacobian(self, pose: Pose) -> FloatArray:
        """Normals of the manifold: ``C t = 0`` for every admissible twist, shape (..., 6 - n, 6)."""
        return self.full_jacobian(pose)[..., self.n_joints :, :]

    def limit_checks(self, pose: Pose, ik: InverseKinematics | None = None) -> dict[str, NDArray[np.bool_]]:
        return self.robot.limit_checks(pose)

    def _residual(self, pose: Pose, lengths: FloatArray) -> FloatArray:
        current = self.robot.legs(pose)[0]
        return np.concatenate([current - lengths, self.constraint_residual(pose)], axis=-1)

    def _residual_and_jacobian(self, pose: Pose, lengths: FloatArray) -> tuple[FloatArray, FloatArray]:
        """:meth:`_residual` and :meth:`full_jacobian` from one leg evaluation (Newton's inner loop)."""
        current, unit, rotated, world = self.robot.legs(pose)
        locked = list(self.locked)
        w = np.broadcast_to(axis_direction(self.locked_angles), unit.shape[:-2] + (len(locked), 3))
        planes = np.einsum("...ik,...ik->...i", world[..., locked, :] - self.robot.base_points[locked], w)
        residual = np.concatenate([current - lengths, planes], axis=-1)
        rows_l = np.concatenate([unit, np.cross(rotated, unit)], axis=-1)
        rows_c = np.concatenate([w, np.cross(rotated[..., locked, :], w)], axis=-1)
        return residual, np.concatenate([rows_l, rows_c], axis=-2)

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """Newton on "leg lengths + locked-plane conditions" (the 2RS-2US closure, eqs. (3.1)-(3.9)).

        Solves ``l(p, R) = joints`` and ``(p + R b_j - a_j) . w_1j = 0`` for the
        locked legs, steps ``J_h d = -r`` in homogenised twist coordinates
        (``omega`` times the characteristic length), steps longer than ``L/4``
        shortened, batched. Converged when the max residual is below ``tol * L``.
        The solution is the assembly mode Newton reaches from ``guess`` (default home).
        """
        joints = np.asarray(joints, dtype=float)
        if joints.shape[-1:] != (self.n_joints,):
            raise ValueError(f"joints must have shape (..., {self.n_joints}), got {joints.shape}")
        guess = guess or self.home
        shape = np.broadcast_shapes(joints.shape[:-1], guess.shape, np.shape(self.locked_angles)[:-1])
        position = np.broadcast_to(guess.position, shape + (3,)).copy()
        rotation = np.broadcast_to(guess.rotation, shape + (3, 3)).copy()
        pose, converged, residual, iterations = self._newton(joints, position, rotation, tol, max_iter)
        return ForwardKinematics(pose, converged, residual, iterations)

    def _newton(self, lengths, position, rotation, tol, max_iter, mask=None):
        """Batched Newton on the flattened batch, iterating only the poses not yet converged.

        Poses where ``mask`` is False are left as they are (reported unconverged).
        """
        scale = self.characteristic_length
        shape = position.shape[:-1]
        size = int(np.prod(shape, dtype=int))
        n = self.n_joints
        pos = position.reshape(size, 3).copy()
        rot = rotation.reshape(size, 3, 3).copy()
        target = np.broadcast_to(lengths, shape + (n,)).reshape(size, n)
        angles = np.asarray(self.locked_angles, dtype=float)
        angles = np.broadcast_to(angles, shape + angles.shape[-1:]).reshape(size, -1)
        err = np.zeros(size)
        iterations = np.zeros(size, dtype=int)
        column_scale = np.array([1, 1, 1, 1 / scale, 1 / scale, 1 / scale])
        idx = np.arange(size)
        if mask is not None:
            err[:] = np.inf
            idx = idx[np.broadcast_to(mask, shape).reshape(size)]
        for it in range(max_iter + 1):
            sub = replace(self, locked_angles=angles[idx])
            pose = Pose(pos[idx], rot[idx])
            residual, jac = sub._residual_and_jacobian(pose, target[idx])
            e = np.max(np.abs(residual), axis=-1)
            err[idx] = e
            active = e > tol * scale
            idx, residual, pose, jac = idx[active], residual[active], pose[active], jac[active]
            if idx.size == 0 or it == max_iter:
                break
            jac = jac * column_scale
            step = _safe_solve(jac, -residual)
            norm = np.linalg.norm(step, axis=-1)
            step *= np.minimum(1.0, 0.25 * scale / np.maximum(norm, 1e-300))[..., None]
            iterations[idx] += 1
            pos[idx], rot[idx] = _twist_update(pose.position, pose.rotation, step, scale)
        final = Pose(pos.reshape(shape + (3,)), rot.reshape(shape + (3, 3)))
        err = err.reshape(shape)
        return final, err <= tol * scale, err, iterations.reshape(shape)

    def track(
        self, start: Pose, lengths_start: NDArray, lengths_end: NDArray, steps: int = 20, *,
        tol: float = 1e-10, max_iter: int = 8,
    ) -> TrackResult:
        """Forward kinematics along the linear leg-length path ``l(s)``, branch tracked (sec. 3.3).

        At each of ``steps`` samples Newton starts from the previous pose. A
        jump to another assembly mode is flagged when the determinant of
        :meth:`full_jacobian` changes sign (a singularity was crossed or the
        solution left its branch) or when Newton's correction beyond its first
        (predictor) step exceeds that step plus ``1e-3 L`` (Newton went far:
        quadratic convergence keeps it small on the branch). Samples after the
        first failure are not refined further.
        """
        if steps < 1:
            raise ValueError(f"steps must be >= 1, got {steps}")
        l0 = np.asarray(lengths_start, dtype=float)
        l1 = np.asarray(lengths_end, dtype=float)
        scale = self.characteristic_length
        shape = np.broadcast_shapes(l0.shape[:-1], l1.shape[:-1], start.shape)
        position = np.broadcast_to(start.position, shape + (3,)).copy()
        rotation = np.broadcast_to(start.rotation, shape + (3, 3)).copy()
        column_scale = np.array([1, 1, 1, 1 / scale, 1 / scale, 1 / scale])
        sign0 = np.sign(np.linalg.det(self.full_jacobian(Pose(position, rotation))))
        positions, rotations = [position], [rotation]
        converged = np.ones(shape, dtype=bool)
        jump = np.zeros(shape, dtype=bool)
        failed_at = np.full(shape, -1)
        residual = np.zeros(shape)
        for s in range(1, steps + 1):
            target = l0 + (l1 - l0) * (s / steps)
            rhs, jac = self._residual_and_jacobian(Pose(position, rotation), target)
            predictor = _safe_solve(jac * column_scale, -rhs)
            p_pred, r_pred = _twist_update(position, rotation, predictor, scale)
            alive = failed_at < 0
            pose, ok, err, _ = self._newton(target, p_pred, r_pred, tol, max_iter, mask=alive)
            moved = _pose_distance_h(pose, Pose(p_pred, r_pred), scale)
            far = moved > np.linalg.norm(predictor, axis=-1) + 1e-3 * scale
            flipped = np.sign(np.linalg.det(self.full_jacobian(pose))) != sign0
            bad = alive & (~ok | far | flipped)
            converged &= ~(alive & ~ok)
            jump |= alive & ok & (far | flipped)
            failed_at = np.where(bad, s, failed_at)
            residual = np.where(alive, err, residual)
            keep = (alive & ~bad)
            position = np.where(keep[..., None], pose.position, position)
            rotation = np.where(keep[..., None, None], pose.rotation, rotation)
            positions.append(position)
            rotations.append(rotation)
        poses = Pose(np.stack(positions, axis=-2), np.stack(rotations, axis=-3))
        return TrackResult(poses, converged, jump, failed_at, residual)


def _safe_solve(matrix: FloatArray, rhs: FloatArray) -> FloatArray:
    """Batched ``matrix x = rhs``; zero where a matrix is exactly singular (the caller flags it)."""
    good = np.abs(np.linalg.det(matrix)) > 1e-300
    safe = np.where(good[..., None, None], matrix, np.eye(matrix.shape[-1]))
    out = np.linalg.solve(safe, rhs[..., None])[..., 0]
    return np.where(good[..., None] & np.isfinite(out), out, 0.0)


def _pose_distance_h(a: Pose, b: Pose, scale: float) -> FloatArray:
    """Homogenised distance: ``|dp| + L * angle(R_a R_b^T)``."""
    rel = a.rotation @ np.swapaxes(b.rotation, -1, -2)
    cos = np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    return np.linalg.norm(a.position - b.position, axis=-1) + scale * np.arccos(cos)


def build(desc: NBRRPSFile) -> NBRRPS:
    """The robot of a validated ``nbrrps`` file, in SI units."""
    ls, angle = desc.length_scale(), desc.angle_scale()
    base = np.asarray(desc.base_points, dtype=float) * ls
    platform = np.asarray(desc.platform_points, dtype=float) * ls
    n = len(base)
    if desc.stroke is None:
        lo, hi = np.zeros(n), np.full(n, np.inf)
    else:
        lo, hi = np.full(n, desc.stroke.min * ls), np.full(n, desc.stroke.max * ls)
    home = parse_pose(desc.home.as_json(ls, angle), TaskSpace.SE3, "home")
    length = desc.characteristic_length * ls if desc.characteristic_length else float(
        np.mean(np.linalg.norm(platform, axis=1))
    )
    _, unit, _, _ = leg_geometry(base, platform, home.position, home.rotation)
    home_angles = np.arctan2(unit[:, 0], -unit[:, 1])
    if desc.sampling_region is None:
        offsets = np.zeros((6, 2))
    else:
        region = desc.sampling_region
        offsets = np.array([getattr(region, key) for key in POSE_COORDINATES], dtype=float)
        offsets[:3] *= ls
        offsets[3:] *= angle
    return NBRRPS(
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
        characteristic_length=length,
        home=home,
        home_angles=home_angles,
        base_axes=unit,
        platform_axes=unit @ home.rotation,
        sampling_offsets=offsets,
    )


registry.register("nbrrps", NBRRPSFile, build, "reconfigurable nbRRPS robot with lockable revolute joints (n = 4, 5)")
