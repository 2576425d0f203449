"""H4, I4, Par4 and Delta as parakin robots (the :class:`~parakin.robots.protocols.HolonomicRobot` protocol).

Thin, immutable wrappers over the kinematics of :mod:`parakin.robots.schoenflies`
(seed 002 sec. 3, seed 001 secs. II-III), :mod:`parakin.robots.schoenflies_fk`,
:mod:`parakin.robots.schoenflies_singularity` and :mod:`parakin.robots.delta`,
built from the robot files of :mod:`parakin.robots.schoenflies_files` and
registered as the architectures ``h4``, ``i4``, ``par4`` and ``delta``.

Conventions shared by the four families:

* **Task space** ``SCHOENFLIES``: poses are :meth:`Pose.schoenflies`
  ``(x, y, z, theta)``, ``X`` the plate reference point and ``theta`` the tool
  rotation about the vertical; Jacobians are ``dq/d(x, y, z, theta)``, (..., 4, 4).
* **Delta** is the 4-axis Delta of Clavel's patent (ABB FlexPicker): three arms
  position the plate, and a fourth motor at the base turns the tool through a
  telescopic RUPUR shaft. Base and plate stay parallel, so the shaft's two
  Cardan joints make equal angles with the parallel input and output axes: with
  yokes in phase the transmission is homokinetic and ``theta = q4`` exactly. It
  is therefore a genuine Schoenflies robot with ``n_joints = 4`` and the
  block-diagonal inverse Jacobian ``diag(J_xyz, 1)`` (4x4), instead of a 3-dof
  robot with a 3x3 Jacobian and no task space of its own.
* **Characteristic length** (homogenises the theta column, see
  :mod:`parakin.analysis.singularity`): by default the platform radius, the mean
  distance of the plate joints ``B_i`` from ``X`` at ``theta = 0``, so that the
  tool rotation is measured by the speed it gives to a point at the plate's
  rim (the same rule as the other families); a file may override it.
* **FK residual**: the largest rod-length error ``max_i | |B_i - A_i| - M_i |``
  (m) at the returned pose; converged when it is at most ``tol *
  characteristic_length``. (The joints mix lengths and angles for revolute
  actuators, so the rod error is the common measure.)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose, TaskSpace
from parakin.model import registry
from parakin.robots import delta as D
from parakin.robots import schoenflies as S
from parakin.robots import schoenflies_fk as F
from parakin.robots import schoenflies_singularity as G
from parakin.robots.protocols import ForwardKinematics, InverseKinematics, RobotKind, describe_header, rotational_mask
from parakin.robots.schoenflies_files import (
    DeltaFile,
    FourRodFile,
    H4File,
    I4File,
    Par4File,
    delta_geometry,
    four_rod_geometry,
)

FloatArray = NDArray[np.float64]
_EZ = np.array([0.0, 0.0, 1.0])
_SINGULAR_TOL = 1e-9

__all__ = ["ArticulatedPlateRobot", "DeltaRobot", "build_delta", "build_four_rod"]


def pose_array(pose: Pose) -> FloatArray:
    """``(x, y, z, theta)`` (..., 4) of a Schoenflies pose (theta from the rotation if absent)."""
    if pose.position is None or np.shape(pose.position)[-1:] != (3,):
        raise ValueError("pose: a Schoenflies robot needs a position (..., 3) and theta")
    theta = pose.theta if pose.theta is not None else np.arctan2(pose.rotation[..., 1, 0], pose.rotation[..., 0, 0])
    return np.concatenate([np.asarray(pose.position, float), np.asarray(theta, float)[..., None]], -1)


def _joints(joints: NDArray, n: int, single: bool = False) -> FloatArray:
    q = np.asarray(joints, dtype=float)
    if q.ndim == 0 or q.shape[-1] != n or (single and q.shape != (n,)):
        raise ValueError(f"joints must have shape {'(' if single else '(..., '}{n}), got {q.shape}")
    return q


def _angle(u: FloatArray, v: FloatArray) -> FloatArray:
    """Angle between vectors (any length), robust near 0 and pi."""
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.sum(u * v, -1))


def _condition(J: NDArray) -> FloatArray:
    """2-norm condition numbers of square matrices (..., n, n), complex allowed."""
    sv = np.linalg.svd(J, compute_uv=False)
    return sv[..., 0] / np.maximum(sv[..., -1], 1e-300)


def _fk_condition(g: S.SchoenfliesRobot, q: FloatArray, poses: NDArray, length: float) -> FloatArray:
    """Condition of the FK Jacobian at (complex) solutions (k, 4): rows ``l_i^T dB_i/d(x, y, z, theta) / M_i``
    (seed 002 eqs. (34)-(35)), theta column divided by ``length``; bilinear, so valid at complex
    solutions; infinite at an over-mobility singularity (seed 001 eq. (1))."""
    poses = np.asarray(poses, dtype=complex)
    gv, dg, _ = S._g(g, S.internal_coordinate(g, poses[:, 3]))
    ell = poses[:, None, :3] + g.lever[:, None] * gv[:, None, :] + g.offsets - S.actuator_points(g, q)
    J = np.empty((poses.shape[0], 4, 4), dtype=complex)
    J[..., :3] = ell
    J[..., 3] = g.lever * np.einsum("kij,kj->ki", ell, dg) / g.ratio / length
    return _condition(J / g.rod_lengths[:, None])


def _rotate(v: FloatArray, axis: FloatArray, angle: FloatArray) -> FloatArray:
    """Rodrigues: ``v`` (n, 3) turned about unit ``axis`` (n, 3) by ``angle`` (..., n)."""
    c, s = np.cos(angle)[..., None], np.sin(angle)[..., None]
    return v * c + np.cross(axis, v) * s + axis * np.sum(axis * v, -1)[:, None] * (1 - c)


def _limit_or_none(value: float, unlimited: float) -> float | None:
    return None if value == unlimited else float(value)


def _range_json(lo: FloatArray, hi: FloatArray) -> dict[str, list[float | None]]:
    return {"min": [float(v) if np.isfinite(v) else None for v in lo],
            "max": [float(v) if np.isfinite(v) else None for v in hi]}


@dataclass(frozen=True, eq=False, kw_only=True)
class _RodChains:
    """What the four-rod and Delta robots share: rod joint limits and the protocol constants.

    ``joint_min`` / ``joint_max`` bound the actuated joints (SI, +-inf = none);
    ``rod_cone`` (pi = none) and ``parallelogram_min_angle`` (0 = none) are the
    limits of :class:`parakin.robots.schoenflies_files.RodJointLimits`;
    ``home_rods`` the rod directions at home (cone axes) and ``home_joints`` the
    joints there.
    """

    name: str
    architecture: str
    description: str
    reference: str
    joint_min: FloatArray
    joint_max: FloatArray
    rod_cone: float
    parallelogram_min_angle: float
    characteristic_length: float
    home: Pose
    home_joints: FloatArray
    home_rods: FloatArray

    kind = RobotKind.HOLONOMIC
    task_space = TaskSpace.SCHOENFLIES

    @property
    def dof(self) -> int:
        return 4

    @property
    def n_joints(self) -> int:
        return 4

    def _rod_angles(self, rods: FloatArray, q: FloatArray, motor_axes: FloatArray | None) -> tuple[FloatArray, FloatArray]:
        n = rods.shape[-2]
        plate_end = _angle(rods, self.home_rods)
        if motor_axes is None:
            return plate_end, plate_end
        axis = _rotate(self.home_rods, motor_axes, q[..., :n] - self.home_joints[:n])
        return plate_end, _angle(rods, axis)

    def _rod_checks(self, rods: FloatArray, q: FloatArray, pair_axes: FloatArray,
                    motor_axes: FloatArray | None) -> dict[str, NDArray[np.bool_]]:
        """``joint_cones`` and ``parallelogram`` of the rods ``l_i = B_i - A_i`` (..., n, 3)."""
        plate_end, actuator_end = self._rod_angles(rods, q, motor_axes)
        cones = np.all((plate_end <= self.rod_cone) & (actuator_end <= self.rod_cone), -1)
        skew = _angle(rods, np.broadcast_to(pair_axes, rods.shape))
        lo = self.parallelogram_min_angle
        flat = np.all((skew >= lo) & (skew <= np.pi - lo), -1)
        return {"joint_cones": cones, "parallelogram": flat}

    def joint_angles(self, pose: Pose, ik: InverseKinematics | None = None) -> tuple[FloatArray, FloatArray]:
        """Angles (rad) of each rod from its ball joints' cone axes, at the plate end and at the actuator end.

        The cone axes are the rod directions at home: fixed at the plate end
        (the plate halves only translate) and at the end of a slide; turned
        with the arm about its motor axis ``e_z x a_i`` for revolute actuators.
        Returns two arrays (..., n_rods).
        """
        ik = ik or self.inverse_kinematics(pose)  # type: ignore[attr-defined]
        return self._rod_angles(ik.details["rods"], ik.joints, self._motor_axes())

    def _motor_axes(self) -> FloatArray | None:
        raise NotImplementedError

    def _measures(self, pose: Pose, characteristic_length: float | None) -> dict[str, Any]:
        # analysis sits above robots (and imports robots.protocols): a module-level import would be circular.
        from parakin.analysis.singularity import jacobian_measures

        length = self.characteristic_length if characteristic_length is None else float(characteristic_length)
        jac = self.inverse_jacobian(pose)  # type: ignore[attr-defined]
        return jacobian_measures(jac, rotational_mask(self.task_space), length).to_json()

    def _common_json(self) -> dict[str, Any]:
        return {
            **describe_header(self), "n_joints": self.n_joints,
            "joint_limits": {"rod_cone": _limit_or_none(self.rod_cone, np.pi),
                             "parallelogram_min_angle": _limit_or_none(self.parallelogram_min_angle, 0.0)},
            "characteristic_length": float(self.characteristic_length),
            "home": self.home.to_json(),
        }


@dataclass(frozen=True, eq=False, kw_only=True)
class ArticulatedPlateRobot(_RodChains):
    """H4, I4 or Par4: four actuated chains on an articulated traveling plate (seed 002 sec. 3, seed 001).

    ``geometry`` is the SI :class:`~parakin.robots.schoenflies.SchoenfliesRobot`;
    ``theta_min`` / ``theta_max`` bound the tool rotation.
    """

    geometry: S.SchoenfliesRobot
    theta_min: float = -np.inf
    theta_max: float = np.inf

    def _motor_axes(self) -> FloatArray | None:
        g = self.geometry
        return None if g.actuator == "linear" else np.cross(_EZ, g.actuator_axes)

    def inverse_kinematics(self, pose: Pose) -> InverseKinematics:
        """Joints of seed 002 eq. (11) (slides) or of the Delta-like arm equation (revolute).

        ``details``: ``platform_points`` ``B_i`` and ``actuator_points`` ``A_i``
        (..., 4, 3), ``rods`` ``B_i - A_i``; NaN where a chain cannot close.
        """
        x = pose_array(pose)
        q, ok = S.inverse_kinematics(self.geometry, x)
        B = S.platform_points(self.geometry, x)
        A = S.actuator_points(self.geometry, np.where(np.isfinite(q), q, 0.0))
        A = np.where(np.isfinite(q)[..., None], A, np.nan)
        return InverseKinematics(q, ok, {"platform_points": B, "actuator_points": A, "rods": B - A})

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> FloatArray:
        """``dq/d(x, y, z, theta) = J_q^{-1} J_x`` (..., 4, 4), seed 002 eqs. (34)-(35); NaN if unreachable."""
        x = pose_array(pose)
        q = (ik or self.inverse_kinematics(pose)).joints
        jx, jq = S.velocity_jacobians(self.geometry, x, q)
        return jx / jq[..., None]

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """Newton on the rod equations ``|B_i(x) - A_i(q_i)|^2 = M_i^2`` from ``guess`` (default home), batched.

        See :func:`parakin.robots.schoenflies_fk.forward_kinematics_newton`;
        converged when the largest rod-length error is at most
        ``tol * characteristic_length``.
        """
        q = _joints(joints, 4)
        start = pose_array(guess or self.home)
        sol = F.forward_kinematics_newton(self.geometry, q, start, tol=tol * self.characteristic_length,
                                          max_iter=max_iter)
        pose = Pose.schoenflies(sol.pose[..., :3], sol.pose[..., 3])
        return ForwardKinematics(pose, sol.converged, sol.residual, sol.iterations)

    def limit_checks(self, pose: Pose, ik: InverseKinematics | None = None) -> dict[str, NDArray[np.bool_]]:
        """Per-constraint feasibility (True = satisfied).

        * ``stroke`` (slides) or ``arm_range`` (revolute arms): every ``q_i`` in the actuator range;
        * ``theta_range``: the tool rotation in its range (Par4: the plate
          parallelogram's +-pi/4 times rho = 4, seed 001 sec. II);
        * ``joint_cones``: every rod within ``rod_cone`` of its home direction at both ends;
        * ``parallelogram``: every rod at least ``parallelogram_min_angle`` from
          the width ``f_i`` of its parallelogram (seed 001 Fig. 5).
        """
        ik = ik or self.inverse_kinematics(pose)
        q = ik.joints
        actuator = np.all((q >= self.joint_min) & (q <= self.joint_max), -1)
        theta = pose_array(pose)[..., 3]
        g = self.geometry
        rods = self._rod_checks(ik.details["rods"], q, g.rod_pair_axes, self._motor_axes())
        return {"stroke" if g.actuator == "linear" else "arm_range": actuator,
                "theta_range": (theta >= self.theta_min) & (theta <= self.theta_max), **rods}

    def forward_kinematics_all_report(self, joints: NDArray) -> tuple[dict[str, Any], bool]:
        """``parakin fk --all``: every finite assembly mode (seed 002 sec. 3.2).

        Keys: ``count``, ``real_count``, ``degree`` (of the univariate eliminant
        in ``T = tan(tau/2)``, 8 for H4 and Par4, 4 for our I4), ``solutions``
        (real ones first), each with ``pose`` (the real part:
        ``position``, ``quaternion``, ``theta``), ``real``, ``residual`` (rod
        error, m), ``imag`` (imaginary parts of ``x, y, z, theta``) and ``T``
        (``[re, im]``), ``condition`` (2-norm condition number of the FK Jacobian,
        rows ``l_i^T dB_i/d(x, y, z, theta) / M_i``, theta column divided by the
        characteristic length; ``None`` if infinite); ``complete`` (every root of the
        eliminant gave a distinct solution with a finite condition) and
        ``paths_failed`` (roots that gave no solution, ``degree - count``). ``ok`` is
        True when at least one mode is real.
        """
        q = _joints(joints, 4, single=True)
        sol = F.forward_kinematics_all(self.geometry, q)
        n = min(int(sol.count), sol.poses.shape[0])
        cond = _fk_condition(self.geometry, q, sol.poses[:n], self.characteristic_length) if n else np.zeros(0)
        out = []
        for s in range(n):
            p = sol.poses[s]
            out.append({"pose": Pose.schoenflies(p[:3].real, p[3].real).to_json(), "real": bool(sol.real[s]),
                        "residual": float(sol.residual[s]), "imag": [float(v) for v in p.imag],
                        "T": [float(sol.T[s].real), float(sol.T[s].imag)],
                        "condition": float(cond[s]) if np.isfinite(cond[s]) else None})
        real = int(sol.real_count)
        degree = int(sol.degree)
        failed = max(degree - int(sol.count), 0)
        complete = failed == 0 and bool(np.all(np.isfinite(cond)))
        payload = {"status": "ok" if real else "no real assembly mode", "joints": q.tolist(),
                   "count": int(sol.count), "real_count": real, "degree": degree, "solutions": out,
                   "complete": complete, "paths_failed": failed}
        return payload, real > 0

    def singularity_report(self, pose: Pose, characteristic_length: float | None = None) -> dict[str, Any]:
        """``parakin singularity``: Jacobian measures plus the complete analysis of seed 001 eqs. (1)-(16).

        ``measures``: determinant, inverse condition, smallest singular value of
        the homogenised ``dq/d(x, y, z, theta)``; ``det_Jx`` / ``det_Jq``
        (normalised, over-mobility where ``det J_x = 0``, under-mobility where
        ``det J_q = 0``, seed 001 eq. (1)) with the flags ``over_mobility`` /
        ``under_mobility``; ``internal``: ``rank`` of ``J_int`` (eq. (11)), ``D``
        the four ``D_ijk`` of eq. (16) (unit rows; for H4, whose lateral bars
        turn independently, ``[det]`` of its 4x4 internal matrix), ``size``,
        ``singular`` (see :func:`parakin.robots.schoenflies_singularity.singularity_report`).
        """
        x = pose_array(pose)
        if x.shape != (4,):
            raise ValueError(f"singularity_report needs a single pose, got batch shape {x.shape[:-1]}")
        out: dict[str, Any] = {"measures": self._measures(pose, characteristic_length)}
        g = self.geometry
        if characteristic_length is not None:
            g = replace(g, characteristic_length=float(characteristic_length))
        rep = G.singularity_report(g, x, tol=_SINGULAR_TOL)
        out["reachable"] = bool(rep["reachable"])
        for key in ("det_Jx", "det_Jq", "over_mobility", "under_mobility", "internal"):
            out[key] = rep.get(key)
        return out

    def describe(self) -> dict[str, Any]:
        """The validated description in SI units (``parakin show``); JSON-ready."""
        g = self.geometry
        out = self._common_json()
        actuators: dict[str, Any] = {"type": g.actuator, "points": g.base_points.tolist(),
                                     "axes": g.actuator_axes.tolist(), "branch": g.ik_branch.tolist(),
                                     "range": _range_json(self.joint_min, self.joint_max)}
        if g.actuator == "revolute":
            actuators["arm_lengths"] = g.arm_lengths.tolist()
        plate: dict[str, Any] = {"type": g.platform, "lever": g.lever.tolist(), "offsets": g.offsets.tolist(),
                                 "ratio": float(g.ratio), "coupled_halves": bool(g.coupled_halves)}
        if g.platform == "circular":
            plate["tau0"] = float(g.tau0)
        else:
            plate["internal_direction"] = g.internal_direction.tolist()
        out.update({
            "actuators": actuators,
            "rods": {"lengths": g.rod_lengths.tolist(), "parallelogram_widths": g.rod_pair_widths.tolist(),
                     "parallelogram_axes": g.rod_pair_axes.tolist()},
            "plate": plate,
            "theta_range": {"min": float(self.theta_min) if np.isfinite(self.theta_min) else None,
                            "max": float(self.theta_max) if np.isfinite(self.theta_max) else None},
        })
        return out


@dataclass(frozen=True, eq=False, kw_only=True)
class DeltaRobot(_RodChains):
    """Clavel's Delta with its tool-turning shaft: joints ``(q1, q2, q3, q4 = theta)`` (see the module doc).

    ``geometry`` is the SI :class:`~parakin.robots.delta.Delta`;
    ``parallelogram_width`` the width of the forearm parallelograms (their
    axes are the motor axes ``e_z x u_i``); ``joint_min`` / ``joint_max`` bound
    the three arm angles (the tool shaft turns freely).
    """

    geometry: D.Delta
    parallelogram_width: float = 0.0

    def _motor_axes(self) -> FloatArray:
        """Unit motor axes ``e_z x u_i`` (3, 3), also the forearm parallelogram widths."""
        return np.cross(_EZ, self.geometry.axes)

    def inverse_kinematics(self, pose: Pose) -> InverseKinematics:
        """Closed-form arm angles (elbows out) and ``q4 = theta``; ``details`` as for the four-rod robots."""
        x = pose_array(pose)
        g = self.geometry
        q3, ok = D.inverse_kinematics(g, x[..., :3])
        B = x[..., None, :3] + g.platform_radius * g.axes
        A = D.arm_points(g, np.where(np.isfinite(q3), q3, 0.0))
        A = np.where(np.isfinite(q3)[..., None], A, np.nan)
        joints = np.concatenate([q3, x[..., 3:]], -1)
        return InverseKinematics(joints, ok, {"platform_points": B, "actuator_points": A, "rods": B - A})

    def inverse_jacobian(self, pose: Pose, ik: InverseKinematics | None = None) -> FloatArray:
        """``diag(J_q^{-1} J_x, 1)`` (..., 4, 4): the arms' ``dq/dx`` (rows ``l_i / (l_i . dA_i/dq_i)``) and ``q4 = theta``."""
        x = pose_array(pose)
        q = (ik or self.inverse_kinematics(pose)).joints
        jx, jq = D.velocity_jacobians(self.geometry, x[..., :3], q[..., :3])
        out = np.zeros(x.shape[:-1] + (4, 4))
        out[..., :3, :3] = jx / jq[..., None]
        out[..., 3, 3] = 1.0
        return out

    def _rod_error(self, position: FloatArray, q3: FloatArray) -> FloatArray:
        g = self.geometry
        rods = position[..., None, :] + g.platform_radius * g.axes - D.arm_points(g, q3)
        return np.max(np.abs(np.linalg.norm(rods, axis=-1) - g.forearm_length), -1)

    def forward_kinematics(
        self, joints: NDArray, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """Closed form (sphere intersection, :func:`parakin.robots.delta.sphere_intersection`), batched.

        Of the two assembly modes the one nearest to ``guess`` (default: home,
        the lower mode) is returned, so the answer is the one Newton from the
        guess converges to, without iterating (``iterations`` = 0, ``max_iter``
        unused). Where the spheres do not meet, the circumcentre of their
        centres is returned with ``converged = False`` and its rod error.
        """
        q = _joints(joints, 4)
        start = pose_array(guess or self.home)
        x0, nu, h2, planar = D.sphere_intersection(self.geometry, q[..., :3])
        ok = planar & (h2 >= 0)
        h = np.sqrt(np.where(ok, h2, 0.0))[..., None]
        cands = np.stack([x0 + h * nu, x0 - h * nu], -2)
        dist = np.linalg.norm(cands - start[..., None, :3], axis=-1)
        pick = np.argmin(dist, -1)
        position = np.take_along_axis(cands, pick[..., None, None], -2)[..., 0, :]
        residual = self._rod_error(position, q[..., :3])
        converged = ok & (residual <= tol * self.characteristic_length)
        pose = Pose.schoenflies(position, q[..., 3])
        return ForwardKinematics(pose, converged, residual, np.zeros(pose.shape, dtype=int))

    def forward_kinematics_all_report(self, joints: NDArray) -> tuple[dict[str, Any], bool]:
        """``parakin fk --all``: the two assembly modes ``X0 +- sqrt(h2) nu`` (complex pair when ``h2 < 0``).

        Keys as for the four-rod robots (``degree`` 2, the quadratic in the
        distance along ``nu``; ``condition`` of the unit-rod Jacobian with
        ``theta = q4``); ``count`` is 0 when the three sphere centres are
        collinear (the spheres then meet in a circle or not at all), and
        ``complete`` is False then and at the double root ``h2 = 0``.
        """
        q = _joints(joints, 4, single=True)
        x0, nu, h2, planar = D.sphere_intersection(self.geometry, q[:3])
        out = []
        if planar:
            root = np.sqrt(complex(h2))
            g = self.geometry
            for sign in (1.0, -1.0):
                X = x0 + sign * root * nu
                rods = X[None, :] + g.platform_radius * g.axes - D.arm_points(g, q[:3])
                # Bilinear |l|^2 - M^2 (valid for complex points), as a length error.
                residual = float(np.max(np.abs(np.sum(rods * rods, -1) - g.forearm_length**2)) / (2 * g.forearm_length))
                J = np.zeros((4, 4), dtype=complex)
                J[:3, :3] = rods / g.forearm_length
                J[3, 3] = 1.0
                cond = float(_condition(J))
                out.append({"pose": Pose.schoenflies(X.real, q[3]).to_json(), "real": bool(h2 >= 0),
                            "residual": residual, "imag": [float(v) for v in X.imag] + [0.0],
                            "condition": cond if np.isfinite(cond) else None})
        real = sum(s["real"] for s in out)
        payload = {"status": "ok" if real else "no real assembly mode", "joints": q.tolist(), "count": len(out),
                   "real_count": real, "degree": 2, "solutions": out,
                   "complete": bool(planar and h2 != 0), "paths_failed": 2 - len(out)}
        return payload, real > 0

    def limit_checks(self, pose: Pose, ik: InverseKinematics | None = None) -> dict[str, NDArray[np.bool_]]:
        """``arm_range`` (the three arm angles), ``joint_cones`` and ``parallelogram`` (as for
        :meth:`ArticulatedPlateRobot.limit_checks`; the forearm parallelograms are along the motor axes)."""
        ik = ik or self.inverse_kinematics(pose)
        q = ik.joints[..., :3]
        arms = np.all((q >= self.joint_min) & (q <= self.joint_max), -1)
        return {"arm_range": arms, **self._rod_checks(ik.details["rods"], q, self._motor_axes(), self._motor_axes())}

    def singularity_report(self, pose: Pose, characteristic_length: float | None = None) -> dict[str, Any]:
        """``measures`` of the homogenised 4x4 Jacobian, ``det_Jx`` (unit rods ``l_i / |l_i|``,
        zero: over-mobility, the plate can move with locked motors) and ``det_Jq``
        (``prod l_i . dA_i/dq_i / (|l_i| |dA_i/dq_i|)``, zero: an arm stretched or
        folded along its forearm, under-mobility), seed 001 eq. (1). The Delta's
        plate is one rigid body: no internal singularity."""
        x = pose_array(pose)
        if x.shape != (4,):
            raise ValueError(f"singularity_report needs a single pose, got batch shape {x.shape[:-1]}")
        out: dict[str, Any] = {"measures": self._measures(pose, characteristic_length)}
        ik = self.inverse_kinematics(pose)
        out["reachable"] = bool(ik.reachable)
        if not ik.reachable:
            return {**out, "det_Jx": None, "det_Jq": None, "over_mobility": None, "under_mobility": None}
        g = self.geometry
        q = ik.joints[:3]
        jx, jq = D.velocity_jacobians(g, x[:3], q)
        dA = g.arm_length * (-np.sin(q)[:, None] * g.axes - np.cos(q)[:, None] * _EZ)
        lengths = np.linalg.norm(jx, axis=-1)
        det_jx = float(np.linalg.det(jx / lengths[:, None]))
        det_jq = float(np.prod(jq / (lengths * np.linalg.norm(dA, axis=-1))))
        return {**out, "det_Jx": det_jx, "det_Jq": det_jq, "over_mobility": abs(det_jx) < _SINGULAR_TOL,
                "under_mobility": abs(det_jq) < _SINGULAR_TOL}

    def describe(self) -> dict[str, Any]:
        """The validated description in SI units (``parakin show``); JSON-ready."""
        g = self.geometry
        out = self._common_json()
        out.update({
            "base_radius": g.base_radius, "arm_length": g.arm_length, "forearm_length": g.forearm_length,
            "platform_radius": g.platform_radius, "motor_angles": [float(v) for v in g.angles],
            "parallelogram_width": self.parallelogram_width,
            "arm_range": _range_json(self.joint_min, self.joint_max),
            "tool_rotation": "theta = q4 (telescopic RUPUR shaft, homokinetic Cardan pair)",
        })
        return out


def _rods_at_home(robot_details: dict[str, FloatArray]) -> FloatArray:
    rods = robot_details["rods"]
    return rods / np.linalg.norm(rods, axis=-1, keepdims=True)


def build_four_rod(desc: FourRodFile) -> ArticulatedPlateRobot:
    """The robot of a validated ``h4``, ``i4`` or ``par4`` file, in SI units."""
    g = four_rod_geometry(desc)
    act = desc.actuators
    scale = desc.length_scale() if act.type == "linear" else desc.angle_scale()
    lo = np.full(4, act.range.min * scale if act.range else -np.inf)
    hi = np.full(4, act.range.max * scale if act.range else np.inf)
    limits = desc.joint_limits
    angle = desc.angle_scale()
    home = Pose.schoenflies(g.home_pose[:3], g.home_pose[3])
    theta = g.theta_range if desc.theta_range else (-np.inf, np.inf)
    probe = ArticulatedPlateRobot(
        name=desc.name, architecture=desc.architecture, description=desc.description, reference=desc.reference,
        joint_min=lo, joint_max=hi, rod_cone=np.pi if limits.rod_cone is None else limits.rod_cone * angle,
        parallelogram_min_angle=(limits.parallelogram_min_angle or 0.0) * angle,
        characteristic_length=g.characteristic_length, home=home, home_joints=np.zeros(4),
        home_rods=np.tile(_EZ, (4, 1)), geometry=g, theta_min=float(theta[0]), theta_max=float(theta[1]))
    ik = probe.inverse_kinematics(home)
    return replace(probe, home_joints=ik.joints, home_rods=_rods_at_home(ik.details))


def build_delta(desc: DeltaFile) -> DeltaRobot:
    """The robot of a validated ``delta`` file, in SI units."""
    g = delta_geometry(desc)
    angle = desc.angle_scale()
    lo = np.full(3, desc.arm_range.min * angle if desc.arm_range else -np.inf)
    hi = np.full(3, desc.arm_range.max * angle if desc.arm_range else np.inf)
    limits = desc.joint_limits
    pose = desc.home.as_json(desc.length_scale(), angle)
    home = Pose.schoenflies(np.array(pose["position"]), np.float64(pose.get("theta", 0.0)))
    length = desc.characteristic_length * desc.length_scale() if desc.characteristic_length else g.platform_radius
    probe = DeltaRobot(
        name=desc.name, architecture=desc.architecture, description=desc.description, reference=desc.reference,
        joint_min=lo, joint_max=hi, rod_cone=np.pi if limits.rod_cone is None else limits.rod_cone * angle,
        parallelogram_min_angle=(limits.parallelogram_min_angle or 0.0) * angle, characteristic_length=length,
        home=home, home_joints=np.zeros(3), home_rods=np.tile(_EZ, (3, 1)), geometry=g,
        parallelogram_width=(desc.parallelogram_width or 0.0) * desc.length_scale())
    ik = probe.inverse_kinematics(home)
    return replace(probe, home_joints=ik.joints[:3], home_rods=_rods_at_home(ik.details))


registry.register("h4", H4File, build_four_rod,
                  "H4: four drives, articulated plate with a turning central bar (Schoenflies, seed 002)")
registry.register("i4", I4File, build_four_rod,
                  "I4: four drives, plate halves on a prismatic joint with rack and pinion (Schoenflies)")
registry.register("par4", Par4File, build_four_rod,
                  "Par4: four arms at 90 deg, planar-parallelogram plate amplified by rho (Schoenflies, seed 001)")
registry.register("delta", DeltaFile, build_delta,
                  "Clavel's Delta: three arms, parallelogram forearms, tool turned by a telescopic shaft")
