"""The Gough-Stewart family: 6-UPS / 6-SPS platforms, including the 6-3 and 3-3 geometries.

Thesis sec. 1.1 (the reference spatial robot). The platform pose is ``(p, R)``;
leg ``i`` joins ``a_i`` (base frame) to ``p + R b_i`` and its length ``l_i`` is
the actuated joint. The inverse kinematic Jacobian maps the platform twist
``t = [v, omega]`` at the platform reference point to the leg rates,
``l_dot = J t`` with row ``i`` equal to ``[g_i, (R b_i) x g_i]`` and ``g_i`` the
unit leg vector (the Plucker coordinates of the leg line, reduced to the
platform reference point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator
from scipy.linalg.lapack import dgesv as _dgesv
from scipy.optimize import brentq

from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import so3_exp
from parakin.model import registry
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.model.schema import JointLimits, Point3, PoseSpec, RobotFile, Stroke, angle_or_inf, points_array
from parakin.robots.protocols import ForwardKinematics, InverseKinematics
from parakin.robots.sps_legs import SPSLegRobot, leg_geometry

if TYPE_CHECKING:
    from parakin.solvers.allsolutions import AllSolutions

FloatArray = NDArray[np.float64]


class GoughStewartFile(RobotFile):
    """Schema of a ``gough-stewart`` robot file.

    Only ``name``, ``architecture``, ``base_points`` and ``platform_points`` are
    required. Defaults: no stroke limits, no joint cone limits, ``leg_radius``
    0 (legs are lines), ``home`` = identity orientation at the height where the
    mean leg length is mid-stroke (or, without strokes, at a height equal to the
    mean base radius), ``characteristic_length`` = the platform radius (mean
    distance of the platform joints from the platform origin).
    """

    architecture: Literal["gough-stewart"]
    base_points: Annotated[list[Point3], Field(min_length=6, max_length=6)]
    platform_points: Annotated[list[Point3], Field(min_length=6, max_length=6)]
    stroke: Stroke | Annotated[list[Stroke], Field(min_length=6, max_length=6)] | None = None
    joint_limits: JointLimits = JointLimits()
    leg_radius: float = Field(default=0.0, ge=0.0)
    home: PoseSpec | None = None
    characteristic_length: float | None = Field(default=None, gt=0.0)
    reference_leg_lengths: Annotated[list[float], Field(min_length=6, max_length=6)] | None = None

    @model_validator(mode="after")
    def _home_is_se3(self) -> "GoughStewartFile":
        if self.home is not None and self.home.position is None:
            raise ValueError("home: a Gough-Stewart home pose needs a 'position'")
        return self


def stroke_arrays(stroke: Stroke | list[Stroke] | None, n: int, scale: float) -> tuple[FloatArray, FloatArray]:
    """Per-leg stroke limits in SI (no stroke -> [0, inf))."""
    if stroke is None:
        return np.zeros(n), np.full(n, np.inf)
    strokes = stroke if isinstance(stroke, list) else [stroke] * n
    return np.array([s.min for s in strokes]) * scale, np.array([s.max for s in strokes]) * scale


def default_home_height(base: FloatArray, platform: FloatArray, lo: FloatArray, hi: FloatArray) -> float:
    """Height of the identity-orientation home pose: mean leg length at mid-stroke."""
    planar_gap = np.linalg.norm((platform - base)[:, :2], axis=1)
    dz = platform[:, 2] - base[:, 2]
    if np.all(np.isfinite(hi)):
        target = float(np.mean((lo + hi) / 2))

        def mean_length(z: float) -> float:
            return float(np.mean(np.hypot(planar_gap, z + dz))) - target

        top = target + float(np.max(np.abs(dz))) + 1.0
        if mean_length(0.0) < 0.0 < mean_length(top):
            return float(brentq(mean_length, 0.0, top, xtol=1e-14))
    return float(np.mean(np.linalg.norm(base[:, :2], axis=1)))


def geometry_class(base: FloatArray, platform: FloatArray, tol: float) -> str:
    """``"6-6"``, ``"6-3"``, ``"3-6"`` or ``"3-3"`` by the number of distinct joint centres."""

    def distinct(points: FloatArray) -> int:
        kept: list[FloatArray] = []
        for p in points:
            if all(np.linalg.norm(p - k) > tol for k in kept):
                kept.append(p)
        return len(kept)

    return f"{distinct(base)}-{distinct(platform)}"


@dataclass(frozen=True, eq=False)
class GoughStewart(SPSLegRobot):
    """A 6-UPS / 6-SPS Gough-Stewart platform (general 6-6, 6-3 and 3-3 geometries)."""

    task_space = TaskSpace.SE3

    @property
    def geometry(self) -> str:
        return geometry_class(self.base_points, self.platform_points, 1e-9 * self.characteristic_length)

    def describe(self) -> dict[str, Any]:
        out = super().describe()
        out["geometry"] = self.geometry
        out.update(self.source)
        return out

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> FloatArray:
        """Rows ``[g_i, (R b_i) x g_i]``: ``l_dot = J [v, omega]``, shape (..., 6, 6).

        Pass the pose's ``ik`` to reuse its leg vectors.
        """
        unit, rotated = self._legs(pose, ik)
        jac = np.empty(unit.shape[:-1] + (6,), dtype=float)
        jac[..., :3] = unit
        # (R b_i) x g_i by components: np.cross moves axes and copies, 3x slower on batches.
        r0, r1, r2 = rotated[..., 0], rotated[..., 1], rotated[..., 2]
        g0, g1, g2 = unit[..., 0], unit[..., 1], unit[..., 2]
        np.subtract(r1 * g2, r2 * g1, out=jac[..., 3])
        np.subtract(r2 * g0, r0 * g2, out=jac[..., 4])
        np.subtract(r0 * g1, r1 * g0, out=jac[..., 5])
        return jac

    def static_forces(self, pose: Pose, wrench: FloatArray) -> FloatArray:
        """Actuator forces ``tau`` that balance an external wrench ``w = [f, m]`` on the platform.

        ``tau_i`` is the force leg ``i`` exerts on the platform along ``g_i``
        (positive pushes the platform away from the base); ``m`` is taken about the
        platform reference point. Equilibrium: ``sum_i tau_i [g_i, (R b_i) x g_i] + w = 0``,
        i.e. ``J^T tau = -w`` (the transpose of the velocity map, by virtual work).
        """
        jac = self.inverse_jacobian(pose)
        return -np.linalg.solve(np.swapaxes(jac, -1, -2), np.asarray(wrench, dtype=float)[..., None])[..., 0]

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """Damped Newton (Levenberg-Marquardt) from a guess, batched over leading axes of ``joints``.

        Solves ``min_(p, R) ||l(p, R) - joints||^2`` with steps ``[v, omega]`` from
        ``(J_h^T J_h + mu I) d = -J_h^T r`` in homogenised variables
        (``omega`` scaled by the characteristic length), ``p += v``,
        ``R = exp(omega) R``; ``mu`` shrinks on success and grows on failure, per
        pose. Converged when the max leg-length error is below
        ``tol * characteristic_length``.
        """
        joints = np.asarray(joints, dtype=float)
        if joints.shape[-1:] != (6,):
            raise ValueError(f"joints must have shape (..., 6), got {joints.shape}")
        guess = guess or self.home
        shape = joints.shape[:-1]
        if shape == () and guess.position.shape == (3,):
            fast = _newton_single(self, joints, guess.position, guess.rotation, tol, max_iter)
            if fast is not None:
                return fast
        position = np.broadcast_to(guess.position, shape + (3,)).copy()
        rotation = np.broadcast_to(guess.rotation, shape + (3, 3)).copy()
        return _levenberg_marquardt(self, joints, position, rotation, tol, max_iter, translate=True)

    def forward_kinematics_all(self, joints: NDArray, *, certify: bool = True) -> "AllSolutions":
        """Every assembly mode for leg lengths ``joints`` (6,), by homotopy continuation (issue #9).

        Thin over :func:`parakin.solvers.allsolutions.forward_kinematics_all`
        (parameter homotopy in Study coordinates from the shipped start system of
        the robot's family: 40 paths for a 6-6 platform, 16 for a 6-3, 3-6 or
        octahedral 3-3 one). Positions and residuals are in SI units.

        Raises
        ------
        InputError
            If ``joints`` is not 6 finite positive leg lengths.
        """
        from parakin.solvers.allsolutions import forward_kinematics_all

        q = np.asarray(joints, dtype=float)
        if q.shape != (6,) or not np.all(np.isfinite(q)) or np.any(q <= 0):
            raise InputError(f"joints: need 6 finite positive leg lengths (m), got {q.tolist()}")
        return forward_kinematics_all(self.base_points, self.platform_points, q, certify=certify)

    def forward_kinematics_all_report(self, joints: NDArray) -> tuple[dict[str, Any], bool]:
        """``parakin fk --all``: every assembly mode, with the checks of issue #9 (see docs/fk_all.md).

        Keys: ``status``, ``joints``, ``family`` and ``generic_count`` (start
        system used and its number of paths), ``count`` (distinct solutions
        found, complex ones included), ``real_count``, ``solutions`` (real ones
        first), ``complete`` (the generic count of distinct regular solutions
        was found, each certified by Smale's alpha test), ``paths_failed``
        (paths of the first pass that did not end at a regular solution),
        ``paths_at_infinity`` (those that diverged: solutions at infinity of a
        non-generic geometry) and ``passes`` (tracking passes, 1 + re-trackings
        through random instances).
        Each solution has ``pose`` (``Pose.to_json()`` of a real solution; for
        a complex one the real parts of its ``position`` and ``quaternion``),
        ``real``, ``residual`` (max leg-length error, m), ``condition`` (of the
        6x6 leg Jacobian, lengths in units of the robot's size; large near a
        singularity), ``certified``; a real one adds ``limits`` (as ``parakin
        ik``), a complex one ``pose_imag`` (imaginary parts) and ``imag_norm``.
        ``ok`` is ``complete``.
        """
        from parakin.solvers.allsolutions import solutions_payload

        sol = self.forward_kinematics_all(joints)
        return solutions_payload(sol, joints, self.limit_checks, f"{sol.family} platform", sol.family,
                                 sol.generic_count)


def _newton_single(
    robot: "GoughStewart", target: FloatArray, position: FloatArray, rotation: FloatArray, tol: float, max_iter: int
) -> ForwardKinematics | None:
    """Undamped Newton for one pose in Python floats (the FK latency path).

    The same iteration as the batched solver without damping: leg vectors
    ``w_i = p + R b_i - a_i``, rows ``[g_i, (R b_i) x g_i]`` of the inverse
    Jacobian, the step ``J [v, omega] = -(l - target)``, ``p += v``,
    ``R = exp([omega]x) R`` (Rodrigues: ``I + a K + b K^2`` with
    ``K^2 = w w^T - |w|^2 I``). For one pose, numpy's per-call overhead on
    3x6 arrays costs more than the arithmetic, so the leg loop is scalar and
    only the 6x6 solve goes to LAPACK (``dgesv``). Returns None (so the caller
    falls back to the damped batched solver) when a step does not decrease the
    max leg-length error or the Jacobian is singular.
    """
    sqrt, sin, cos = math.sqrt, math.sin, math.cos
    base, plat, lengths_wanted = robot.base_points.tolist(), robot.platform_points.tolist(), target.tolist()
    px, py, pz = position.tolist()
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rotation.tolist()
    threshold = tol * robot.characteristic_length
    previous = math.inf
    for iteration in range(max_iter + 1):
        rows, residual, err = [], [], 0.0
        for (ax, ay, az), (bx, by, bz), wanted in zip(base, plat, lengths_wanted):
            ux, uy, uz = r00 * bx + r01 * by + r02 * bz, r10 * bx + r11 * by + r12 * bz, r20 * bx + r21 * by + r22 * bz
            wx, wy, wz = ux + px - ax, uy + py - ay, uz + pz - az
            length = sqrt(wx * wx + wy * wy + wz * wz)
            e = length - wanted
            err = max(err, abs(e))
            residual.append(e)
            gx, gy, gz = wx / length, wy / length, wz / length
            rows.append((gx, gy, gz, uy * gz - uz * gy, uz * gx - ux * gz, ux * gy - uy * gx))
        if err <= threshold:
            rot = np.array([[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]])
            return ForwardKinematics(Pose(np.array([px, py, pz]), rot), np.bool_(True), np.float64(err), np.int_(iteration))
        if not err < previous or iteration == max_iter:
            return None
        previous = err
        _, _, step, info = _dgesv(np.array(rows), np.array(residual), overwrite_a=1, overwrite_b=1)
        if info != 0:
            return None
        s0, s1, s2, w0, w1, w2 = (-step).tolist()
        px, py, pz = px + s0, py + s1, pz + s2
        t2 = w0 * w0 + w1 * w1 + w2 * w2
        if t2 < 1e-16:
            a, b = 1.0 - t2 / 6.0, 0.5 - t2 / 24.0
        else:
            t = sqrt(t2)
            a, b = sin(t) / t, (1.0 - cos(t)) / t2
        e00, e01, e02 = 1.0 + b * (w0 * w0 - t2), -a * w2 + b * w0 * w1, a * w1 + b * w0 * w2
        e10, e11, e12 = a * w2 + b * w0 * w1, 1.0 + b * (w1 * w1 - t2), -a * w0 + b * w1 * w2
        e20, e21, e22 = -a * w1 + b * w0 * w2, a * w0 + b * w1 * w2, 1.0 + b * (w2 * w2 - t2)
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = (
            e00 * r00 + e01 * r10 + e02 * r20, e00 * r01 + e01 * r11 + e02 * r21, e00 * r02 + e01 * r12 + e02 * r22,
            e10 * r00 + e11 * r10 + e12 * r20, e10 * r01 + e11 * r11 + e12 * r21, e10 * r02 + e11 * r12 + e12 * r22,
            e20 * r00 + e21 * r10 + e22 * r20, e20 * r01 + e21 * r11 + e22 * r21, e20 * r02 + e21 * r12 + e22 * r22,
        )
    return None


def _levenberg_marquardt(
    robot: SPSLegRobot,
    target: FloatArray,
    position: FloatArray,
    rotation: FloatArray,
    tol: float,
    max_iter: int,
    translate: bool,
) -> ForwardKinematics:
    """Batched LM on leg lengths; shared by the 6-dof and the spherical robot (``translate=False``)."""
    scale = robot.characteristic_length
    shape = target.shape[:-1]
    ncol = 6 if translate else 3
    mu = np.full(shape, 1e-8)
    iterations = np.zeros(shape, dtype=int)
    lengths, unit, rotated, _ = leg_geometry(robot.base_points, robot.platform_points, position, rotation)
    residual = lengths - target
    cost = np.einsum("...i,...i->...", residual, residual)
    eye = np.eye(ncol)
    for _ in range(max_iter):
        active = np.max(np.abs(residual), axis=-1) > tol * scale
        if not np.any(active):
            break
        rot_cols = np.cross(rotated, unit) / scale
        jac = np.concatenate([unit, rot_cols], axis=-1) if translate else rot_cols
        jt = np.swapaxes(jac, -1, -2)
        normal = jt @ jac
        damping = mu[..., None, None] * (np.trace(normal, axis1=-2, axis2=-1)[..., None, None] / ncol + 1e-30)
        step = -np.linalg.solve(normal + damping * eye, (jt @ residual[..., None]))[..., 0]
        omega = step[..., -3:] / scale
        new_rotation = so3_exp(omega) @ rotation
        new_position = position + step[..., :3] if translate else position
        n_lengths, n_unit, n_rotated, _ = leg_geometry(
            robot.base_points, robot.platform_points, new_position, new_rotation
        )
        n_residual = n_lengths - target
        n_cost = np.einsum("...i,...i->...", n_residual, n_residual)
        accept = active & (n_cost < cost)
        iterations = iterations + active
        mu = np.where(accept, np.maximum(mu / 10.0, 1e-12), np.where(active, mu * 8.0, mu))
        sel3, sel33, seln = accept[..., None], accept[..., None, None], accept[..., None]
        position = np.where(sel3, new_position, position)
        rotation = np.where(sel33, new_rotation, rotation)
        residual = np.where(seln, n_residual, residual)
        unit = np.where(sel33, n_unit, unit)
        rotated = np.where(sel33, n_rotated, rotated)
        cost = np.where(accept, n_cost, cost)
    res = np.max(np.abs(residual), axis=-1)
    pose = Pose(position if translate else None, rotation)
    return ForwardKinematics(pose=pose, converged=res <= tol * scale, residual=res, iterations=iterations)


def cone_axes_at(base: FloatArray, platform: FloatArray, home: Pose) -> tuple[FloatArray, FloatArray]:
    """Cone axes = leg directions at the home pose (base frame, and platform frame)."""
    position = np.zeros(3) if home.position is None else home.position
    _, unit, _, _ = leg_geometry(base, platform, position, home.rotation)
    return unit, unit @ home.rotation  # R^T g_i for each row


def build(desc: GoughStewartFile) -> GoughStewart:
    """The robot of a validated ``gough-stewart`` file, in SI units."""
    ls, angle = desc.length_scale(), desc.angle_scale()
    base = points_array(desc.base_points, ls)
    platform = points_array(desc.platform_points, ls)
    lo, hi = stroke_arrays(desc.stroke, 6, ls)
    length = desc.characteristic_length * ls if desc.characteristic_length else float(
        np.mean(np.linalg.norm(platform, axis=1))
    )
    if desc.home is not None:
        home = parse_pose(desc.home.as_json(ls, angle), TaskSpace.SE3, "home")
    else:
        home = Pose(np.array([0.0, 0.0, default_home_height(base, platform, lo, hi)]), np.eye(3))
    base_axes, platform_axes = cone_axes_at(base, platform, home)
    source: dict[str, Any] = {}
    if desc.reference_leg_lengths is not None:
        source["reference_leg_lengths"] = (np.asarray(desc.reference_leg_lengths) * ls).tolist()
    return GoughStewart(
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
        source=source,
    )


registry.register(
    "gough-stewart",
    GoughStewartFile,
    build,
    "6-UPS/6-SPS Gough-Stewart platform (6-6, 6-3, 3-3)",
)
