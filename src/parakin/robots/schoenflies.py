"""Four-rod Schoenflies robots (H4, I4, Par4): shared kinematics.

The robots of seed 002 sec. 3 (H4) and seed 001 (I4, Par4) share one model:
four actuated points ``A_i(q_i)`` (linear slides or revolute arms) joined by
rods of length ``M_i`` (in reality spatial parallelograms, replaced by the rod
between their mid-points, seed 001 Fig. 5) to four points ``B_i`` of an
articulated traveling plate made of two halves that only translate.  The
halves are kept apart by an internal mobility with coordinate ``tau``::

    B_i = X + sigma_i g(tau) + b_i

* circular (H4 central bar, Par4 planar parallelogram): ``g = (cos tau, sin tau, 0)``,
  the operational rotation is ``theta = ratio * (tau - tau0)`` (``ratio = 1`` for H4,
  the amplification ``rho = 4`` of Par4, seed 001 sec. II);
* linear (I4 prismatic joint): ``g = tau * direction``, ``theta = ratio * tau``
  (``ratio = 1 / pinion radius`` of the rack and pinion).

Poses are arrays ``(..., 4) = (x, y, z, theta)``, joints ``(..., 4)``, SI units.
Rod constraint (seed 002 eq. (15)): ``|B_i - A_i|^2 = M_i^2``.  The forward
kinematics is in :mod:`parakin.robots.schoenflies_fk`, the singularity analysis of seed 001 is in
:mod:`parakin.robots.schoenflies_singularity`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

__all__ = [
    "SchoenfliesRobot",
    "actuator_points",
    "actuator_point_derivatives",
    "as_pose_array",
    "condition_number",
    "ik_json",
    "internal_coordinate",
    "inverse_jacobian_json",
    "inverse_jacobian",
    "inverse_kinematics",
    "isotropic_length_scale",
    "joint_accelerations",
    "joint_motion",
    "joint_velocities",
    "platform_point_derivatives",
    "platform_points",
    "pose_acceleration",
    "pose_velocity",
    "revolute_arm_angles",
    "rod_residuals",
    "theta_from_internal",
    "velocity_jacobians",
]

_EZ = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True, eq=False)
class SchoenfliesRobot:
    """Immutable description of a four-rod Schoenflies robot (SI units).

    Parameters
    ----------
    name, architecture : str
        Catalog name and family (``"h4"``, ``"i4"``, ``"par4"``).
    actuator : {"linear", "revolute"}
        Linear: ``A_i = P_i + q_i a_i`` (seed 002 sec. 3.1.1, ``a_i = z``).
        Revolute: ``A_i = P_i + L_i (cos q_i a_i - sin q_i e_z)`` with ``a_i`` the
        horizontal radial direction of arm ``i`` (Delta-like arm, ``q`` > 0 down).
    base_points : (4, 3) array
        ``P_i``: slide origin or motor axis point.
    actuator_axes : (4, 3) array
        Slide direction (linear) or arm direction at ``q = 0`` (revolute), unit.
    arm_lengths : (4,) array
        ``L_i`` (revolute only; ignored for linear actuators).
    rod_lengths : (4,) array
        ``M_i``.
    rod_pair_axes : (4, 3) array
        Unit direction of ``f_i = B_i1 - B_i2`` of each spatial parallelogram
        (seed 001 Fig. 5); constant since the parallelogram keeps it parallel to
        the actuator-side bar.
    rod_pair_widths : (4,) array
        ``|f_i|``.
    platform : {"circular", "linear"}
        Internal mobility of the traveling plate.
    lever : (4,) array
        ``sigma_i`` of ``B_i = X + sigma_i g(tau) + b_i``.
    offsets : (4, 3) array
        ``b_i``.
    ratio, tau0 : float
        ``theta = ratio (tau - tau0)`` (circular) or ``ratio tau`` (linear).
    internal_direction : (3,) array
        Slide direction of a linear internal mobility.
    ik_branch : (4,) array of +-1
        Root taken by the inverse kinematics of each chain.
    coupled_halves : bool
        True when the halves stay parallel (I4 prismatic joint, Par4 planar
        parallelogram: 4x3 ``J_int``); False for H4, whose lateral bars can turn
        independently about z (4x4 internal matrix).
    halves : (4,) int array
        Half (0 or 1) each chain is attached to.
    characteristic_length : float
        Length that homogenises the rotation column (condition number).
    theta_range : (2,) array
        Operational range of ``theta`` (workspace sweeps).
    workspace : dict
        Box used by sweeps: ``{"x": (lo, hi), "y": ..., "z": ...}``.
    source : dict
        Where the numbers come from.
    """

    name: str
    architecture: str
    actuator: Literal["linear", "revolute"]
    base_points: NDArray[np.float64]
    actuator_axes: NDArray[np.float64]
    arm_lengths: NDArray[np.float64]
    rod_lengths: NDArray[np.float64]
    rod_pair_axes: NDArray[np.float64]
    rod_pair_widths: NDArray[np.float64]
    platform: Literal["circular", "linear"]
    lever: NDArray[np.float64]
    offsets: NDArray[np.float64]
    ratio: float = 1.0
    tau0: float = 0.0
    internal_direction: NDArray[np.float64] = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    ik_branch: NDArray[np.float64] = field(default_factory=lambda: np.ones(4))
    coupled_halves: bool = True
    halves: NDArray[np.int_] = field(default_factory=lambda: np.array([0, 0, 1, 1]))
    characteristic_length: float = 1.0
    theta_range: NDArray[np.float64] = field(default_factory=lambda: np.array([-np.pi, np.pi]))
    workspace: dict[str, tuple[float, float]] = field(default_factory=dict)
    home_pose: NDArray[np.float64] = field(default_factory=lambda: np.zeros(4))
    source: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.actuator not in ("linear", "revolute"):
            raise ValueError(f"actuator must be 'linear' or 'revolute', got {self.actuator!r}")
        if self.platform not in ("circular", "linear"):
            raise ValueError(f"platform must be 'circular' or 'linear', got {self.platform!r}")
        for name, shape in (("base_points", (4, 3)), ("actuator_axes", (4, 3)), ("offsets", (4, 3)),
                            ("rod_pair_axes", (4, 3)), ("rod_lengths", (4,)), ("lever", (4,)),
                            ("arm_lengths", (4,)), ("rod_pair_widths", (4,)), ("ik_branch", (4,))):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != shape:
                raise ValueError(f"{name} must have shape {shape}, got {value.shape}")
            object.__setattr__(self, name, value)
        if np.any(self.rod_lengths <= 0):
            raise ValueError(f"rod_lengths must be positive, got {self.rod_lengths}")
        if self.ratio == 0:
            raise ValueError("ratio must be non-zero")

    def to_json(self) -> dict[str, Any]:
        """Self-describing dictionary of the geometry (SI units)."""
        return {
            "name": self.name,
            "architecture": self.architecture,
            "dof": 4,
            "task_space": "x, y, z, theta (rotation about z)",
            "units": "m, rad",
            "actuator": self.actuator,
            "base_points": self.base_points.tolist(),
            "actuator_axes": self.actuator_axes.tolist(),
            "arm_lengths": self.arm_lengths.tolist(),
            "rod_lengths": self.rod_lengths.tolist(),
            "rod_pair_axes": self.rod_pair_axes.tolist(),
            "rod_pair_widths": self.rod_pair_widths.tolist(),
            "platform": self.platform,
            "lever": self.lever.tolist(),
            "offsets": self.offsets.tolist(),
            "ratio": self.ratio,
            "tau0": self.tau0,
            "coupled_halves": self.coupled_halves,
            "ik_branch": self.ik_branch.tolist(),
            "characteristic_length": self.characteristic_length,
            "theta_range": list(map(float, self.theta_range)),
            "workspace": {k: list(v) for k, v in self.workspace.items()},
            "home": self.home_pose.tolist(),
            "source": dict(self.source),
        }


def as_pose_array(pose: NDArray | Any, name: str = "pose") -> NDArray[np.float64]:
    """Check and return a pose array of shape ``(..., 4)``."""
    arr = np.asarray(pose, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(f"{name} must have shape (..., 4) = (x, y, z, theta), got {arr.shape}")
    return arr


def internal_coordinate(robot: SchoenfliesRobot, theta: NDArray) -> NDArray:
    """``tau`` of the internal mobility from the operational angle (seed 001 sec. II, rho)."""
    if robot.platform == "circular":
        return robot.tau0 + np.asarray(theta) / robot.ratio
    return np.asarray(theta) / robot.ratio


def theta_from_internal(robot: SchoenfliesRobot, tau: NDArray) -> NDArray:
    """Inverse of :func:`internal_coordinate`; circular ``tau - tau0`` wrapped to (-pi, pi]."""
    if robot.platform == "circular":
        d = np.angle(np.exp(1j * (np.asarray(tau) - robot.tau0))) if np.isrealobj(tau) else np.asarray(tau) - robot.tau0
        return robot.ratio * d
    return robot.ratio * np.asarray(tau)


def _g(robot: SchoenfliesRobot, tau: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """``g(tau)``, ``dg/dtau``, ``d2g/dtau2``, each (..., 3); works for complex tau."""
    tau = np.asarray(tau)
    zero = np.zeros_like(tau)
    if robot.platform == "circular":
        c, s = np.cos(tau), np.sin(tau)
        return (np.stack([c, s, zero], -1), np.stack([-s, c, zero], -1), np.stack([-c, -s, zero], -1))
    d = robot.internal_direction
    one = np.ones_like(tau)
    return tau[..., None] * d, one[..., None] * d, zero[..., None] * d


def platform_points(robot: SchoenfliesRobot, pose: NDArray) -> NDArray[np.float64]:
    """``B_i = X + sigma_i g(tau) + b_i`` (seed 002 eqs. (7)-(8)), shape (..., 4, 3)."""
    pose = as_pose_array(pose)
    g, _, _ = _g(robot, internal_coordinate(robot, pose[..., 3]))
    return pose[..., None, :3] + robot.lever[:, None] * g[..., None, :] + robot.offsets


def platform_point_derivatives(robot: SchoenfliesRobot, pose: NDArray) -> tuple[NDArray, NDArray]:
    """``dB_i/d(x, y, z, theta)`` (..., 4, 3, 4) and ``d2B_i/dtheta2`` (..., 4, 3).

    Seed 002 eq. (33): the lateral bars translate, so only the theta column
    depends on the pose (``sigma_i g'(tau) / ratio``).
    """
    pose = as_pose_array(pose)
    _, dg, ddg = _g(robot, internal_coordinate(robot, pose[..., 3]))
    shape = pose.shape[:-1] + (4, 3, 4)
    dB = np.zeros(shape)
    dB[..., :, :, :3] = np.eye(3)
    dB[..., :, :, 3] = robot.lever[:, None] * dg[..., None, :] / robot.ratio
    ddB = robot.lever[:, None] * ddg[..., None, :] / robot.ratio**2
    return dB, ddB


def actuator_points(robot: SchoenfliesRobot, q: NDArray) -> NDArray[np.float64]:
    """``A_i(q_i)`` (..., 4, 3): ``P_i + q_i a_i`` (seed 002 sec. 3.1.1) or the arm end."""
    q = as_pose_array(q, "q")
    if robot.actuator == "linear":
        return robot.base_points + q[..., None] * robot.actuator_axes
    arm = np.cos(q)[..., None] * robot.actuator_axes - np.sin(q)[..., None] * _EZ
    return robot.base_points + robot.arm_lengths[:, None] * arm


def actuator_point_derivatives(robot: SchoenfliesRobot, q: NDArray) -> tuple[NDArray, NDArray]:
    """``dA_i/dq_i`` and ``d2A_i/dq_i2``, each (..., 4, 3)."""
    q = as_pose_array(q, "q")
    if robot.actuator == "linear":
        d1 = np.broadcast_to(robot.actuator_axes, q.shape + (3,)).copy()
        return d1, np.zeros_like(d1)
    L = robot.arm_lengths[:, None]
    c, s = np.cos(q)[..., None], np.sin(q)[..., None]
    d1 = L * (-s * robot.actuator_axes - c * _EZ)
    d2 = L * (-c * robot.actuator_axes + s * _EZ)
    return d1, d2


def inverse_kinematics(robot: SchoenfliesRobot, pose: NDArray) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Joint coordinates of a batch of poses (seed 002 eq. (11); + root for H4).

    Linear: ``q = a.(B-P) + branch sqrt((a.(B-P))^2 - |B-P|^2 + M^2)``.
    Revolute: ``(B-P).a cos q - (B-P)_z sin q = (|B-P|^2 + L^2 - M^2) / (2L)``,
    ``q = atan2(-(B-P)_z, (B-P).a) + branch acos(...)``.

    Returns
    -------
    q : (..., 4) array, NaN where a chain cannot reach.
    reachable : (...) bool array.
    """
    B = platform_points(robot, pose)
    d = B - robot.base_points
    if robot.actuator == "linear":
        ad = np.einsum("...ij,ij->...i", d, robot.actuator_axes)
        disc = ad**2 - np.einsum("...ij,...ij->...i", d, d) + robot.rod_lengths**2
        ok = disc >= 0
        q = ad + robot.ik_branch * np.sqrt(np.where(ok, disc, 0.0))
    else:
        q, ok = revolute_arm_angles(d, robot.actuator_axes, robot.arm_lengths, robot.rod_lengths, robot.ik_branch)
    q = np.where(ok, q, np.nan)
    return q, np.all(ok, axis=-1)


def revolute_arm_angles(d: NDArray, axes: NDArray, L: NDArray, M: NDArray,
                        branch: NDArray) -> tuple[NDArray, NDArray]:
    """Arm angles putting the arm end at distance ``M`` from ``P + d`` (Delta-like chains).

    ``A = P + L (cos q a - sin q e_z)`` and ``|P + d - A| = M`` give
    ``(d.a) cos q - d_z sin q = (|d|^2 + L^2 - M^2) / (2L)`` (Clavel's Delta
    inverse kinematics), ``q = atan2(-d_z, d.a) + branch acos(rhs / r)``.
    Returns the angles (..., n) wrapped to (-pi, pi] and the per-chain flag.
    """
    a = np.einsum("...ij,ij->...i", d, axes)
    b = -d[..., 2]
    rhs = (np.einsum("...ij,...ij->...i", d, d) + L**2 - M**2) / (2 * L)
    r = np.hypot(a, b)
    ratio = np.divide(rhs, r, out=np.full_like(r, 2.0), where=r > 0)
    ok = np.abs(ratio) <= 1
    q = np.arctan2(b, a) + branch * np.arccos(np.clip(ratio, -1, 1))
    return np.angle(np.exp(1j * q)), ok


def rod_residuals(robot: SchoenfliesRobot, pose: NDArray, q: NDArray) -> NDArray[np.float64]:
    """``|B_i - A_i| - M_i`` (..., 4): length error of each rod (m)."""
    diff = platform_points(robot, pose) - actuator_points(robot, q)
    return np.linalg.norm(diff, axis=-1) - robot.rod_lengths


def velocity_jacobians(robot: SchoenfliesRobot, pose: NDArray, q: NDArray) -> tuple[NDArray, NDArray]:
    """``J_x`` (..., 4, 4) and the diagonal of ``J_q`` (..., 4) of ``J_x x_dot = J_q q_dot``.

    Seed 002 eqs. (34)-(35) (equiprojectivity ``A_iB_i . v_Bi = A_iB_i . v_Ai``),
    seed 001 eq. (1): row ``i`` of ``J_x`` is ``l_i^T dB_i/dx`` with
    ``l_i = B_i - A_i``, ``J_q = diag(l_i . dA_i/dq_i)``.
    """
    l = platform_points(robot, pose) - actuator_points(robot, q)
    dB, _ = platform_point_derivatives(robot, pose)
    dA, _ = actuator_point_derivatives(robot, q)
    Jx = np.einsum("...ik,...ikj->...ij", l, dB)
    Jq = np.einsum("...ik,...ik->...i", l, dA)
    return Jx, Jq


def inverse_jacobian(robot: SchoenfliesRobot, pose: NDArray) -> NDArray[np.float64]:
    """``dq/d(x, y, z, theta) = J_q^{-1} J_x`` (..., 4, 4) (seed 002 eq. (35)); NaN if unreachable."""
    q, _ = inverse_kinematics(robot, pose)
    Jx, Jq = velocity_jacobians(robot, pose, q)
    return Jx / Jq[..., None]


def joint_velocities(robot: SchoenfliesRobot, pose: NDArray, pose_dot: NDArray) -> NDArray[np.float64]:
    """``q_dot = J^{-1} x_dot`` (seed 002 sec. 3.4, eq. (35))."""
    return np.einsum("...ij,...j->...i", inverse_jacobian(robot, pose), as_pose_array(pose_dot, "pose_dot"))


def _solve(A: NDArray, b: NDArray) -> NDArray:
    """Batched ``A x = b``; singular matrices give NaN instead of raising."""
    try:
        return np.linalg.solve(A, b[..., None])[..., 0]
    except np.linalg.LinAlgError:
        det = np.linalg.det(A)
        good = np.abs(det) > 0
        safe = np.where(good[..., None, None], A, np.eye(A.shape[-1]))
        x = np.linalg.solve(safe, b[..., None])[..., 0]
        return np.where(good[..., None], x, np.nan)


def pose_velocity(robot: SchoenfliesRobot, pose: NDArray, q_dot: NDArray) -> NDArray[np.float64]:
    """``x_dot = J_x^{-1} J_q q_dot`` at a known pose (seed 002 sec. 3.4, direct inversion)."""
    q, _ = inverse_kinematics(robot, pose)
    Jx, Jq = velocity_jacobians(robot, pose, q)
    return _solve(Jx, Jq * as_pose_array(q_dot, "q_dot"))


def _acceleration_bias(robot: SchoenfliesRobot, pose, q, pose_dot, q_dot) -> NDArray:
    """``l . d2B/dtheta2 theta_dot^2 - l . d2A/dq2 q_dot^2 + |B_dot - A_dot|^2`` (..., 4).

    The velocity-product term of the second derivative of the rod constraint
    (seed 002 eqs. (39)-(41), derivative of the inverse Jacobian).
    """
    l = platform_points(robot, pose) - actuator_points(robot, q)
    dB, ddB = platform_point_derivatives(robot, pose)
    dA, ddA = actuator_point_derivatives(robot, q)
    v = np.einsum("...ikj,...j->...ik", dB, pose_dot) - dA * q_dot[..., None]
    return (np.einsum("...ik,...ik->...i", l, ddB) * pose_dot[..., 3, None] ** 2
            - np.einsum("...ik,...ik->...i", l, ddA) * q_dot**2
            + np.einsum("...ik,...ik->...i", v, v))


def joint_accelerations(robot: SchoenfliesRobot, pose: NDArray, pose_dot: NDArray, pose_ddot: NDArray) -> NDArray:
    """``q_ddot = J_q^{-1} (J_x x_ddot + bias)`` (seed 002 sec. 3.5, eqs. (40)-(41)).

    From the second time derivative of ``|B_i - A_i|^2 = M_i^2``:
    ``l_i.(B_ddot - A_ddot) + |B_dot - A_dot|^2 = 0``.
    """
    pose_dot = as_pose_array(pose_dot, "pose_dot")
    pose_ddot = as_pose_array(pose_ddot, "pose_ddot")
    q, _ = inverse_kinematics(robot, pose)
    Jx, Jq = velocity_jacobians(robot, pose, q)
    q_dot = np.einsum("...ij,...j->...i", Jx, pose_dot) / Jq
    bias = _acceleration_bias(robot, pose, q, pose_dot, q_dot)
    return (np.einsum("...ij,...j->...i", Jx, pose_ddot) + bias) / Jq


def joint_motion(robot: SchoenfliesRobot, pose: NDArray, pose_dot: NDArray,
                 pose_ddot: NDArray) -> tuple[NDArray, NDArray[np.bool_], NDArray, NDArray]:
    """``q, reachable, q_dot, q_ddot`` of a pose trajectory with one inverse kinematics.

    The same relations as :func:`joint_velocities` (seed 002 eq. (35)) and
    :func:`joint_accelerations` (seed 002 eqs. (40)-(41)), sharing ``q``,
    ``J_x`` and ``J_q`` (for the dynamics, which needs all of them).
    """
    pose_dot = as_pose_array(pose_dot, "pose_dot")
    pose_ddot = as_pose_array(pose_ddot, "pose_ddot")
    q, ok = inverse_kinematics(robot, pose)
    Jx, Jq = velocity_jacobians(robot, pose, q)
    q_dot = np.einsum("...ij,...j->...i", Jx, pose_dot) / Jq
    bias = _acceleration_bias(robot, pose, q, pose_dot, q_dot)
    return q, ok, q_dot, (np.einsum("...ij,...j->...i", Jx, pose_ddot) + bias) / Jq


def pose_acceleration(robot: SchoenfliesRobot, pose: NDArray, q_dot: NDArray, q_ddot: NDArray) -> NDArray:
    """``x_ddot = J_x^{-1} (J_q q_ddot - bias)`` at a known pose (seed 002 eq. (41), inverted)."""
    q_dot = as_pose_array(q_dot, "q_dot")
    q_ddot = as_pose_array(q_ddot, "q_ddot")
    q, _ = inverse_kinematics(robot, pose)
    Jx, Jq = velocity_jacobians(robot, pose, q)
    pose_dot = _solve(Jx, Jq * q_dot)
    bias = _acceleration_bias(robot, pose, q, pose_dot, q_dot)
    return _solve(Jx, Jq * q_ddot - bias)


def condition_number(robot: SchoenfliesRobot, pose: NDArray, length_scale: float | None = None) -> NDArray:
    """2-norm condition number of ``J^{-1} diag(1, 1, 1, 1/L)`` (seed 002 sec. 3.6.1).

    The rotation column of ``J^{-1}`` is a length while the others are
    dimensionless; dividing it by ``L`` (``length_scale``, default the robot's
    ``characteristic_length``) measures the rotation by the arc ``L theta``.
    The seed's value 8.56 at the origin pose of the H4 example is the
    unscaled matrix in millimetres, i.e. ``length_scale = 1e-3`` m.
    """
    L = robot.characteristic_length if length_scale is None else float(length_scale)
    if not L > 0:
        raise ValueError(f"length_scale must be positive, got {length_scale}")
    J = inverse_jacobian(robot, pose) * np.array([1.0, 1.0, 1.0, 1.0 / L])
    bad = ~np.all(np.isfinite(J), axis=(-2, -1))
    sv = np.linalg.svd(np.where(bad[..., None, None], np.eye(4), J), compute_uv=False)
    cond = np.divide(sv[..., 0], sv[..., -1], out=np.full(sv.shape[:-1], np.inf), where=sv[..., -1] > 0)
    return np.where(bad, np.nan, cond)


def isotropic_length_scale(robot: SchoenfliesRobot, pose: NDArray) -> tuple[float, float]:
    """Length ``L`` minimising the condition number at one pose, and that minimum (sec. 3.6.2).

    An isotropic pose (condition number 1) exists for some normalisation only
    if the translational block of ``J^{-1}`` is isotropic and orthogonal to
    the rotation column.
    """
    pose = as_pose_array(pose)
    if pose.shape != (4,):
        raise ValueError(f"isotropic_length_scale needs a single pose, got shape {pose.shape}")
    ref = robot.characteristic_length
    res = minimize_scalar(lambda s: float(condition_number(robot, pose, ref * np.exp(s))),
                          bounds=(-12.0, 12.0), method="bounded", options={"xatol": 1e-10})
    return float(ref * np.exp(res.x)), float(res.fun)


def _pose_json(pose: NDArray) -> dict[str, Any]:
    return {"position": [float(v) for v in pose[:3]], "theta": float(pose[3])}


def _single(robot: SchoenfliesRobot, pose: NDArray, name: str = "pose") -> NDArray[np.float64]:
    pose = as_pose_array(pose, name)
    if pose.shape != (4,):
        raise ValueError(f"{name} must be a single (x, y, z, theta), got shape {pose.shape}")
    return pose


def ik_json(robot: SchoenfliesRobot, pose: NDArray) -> dict[str, Any]:
    """CLI ``ik``: ``{"robot", "pose": {"position", "theta"}, "joints", "reachable"}`` (SI)."""
    pose = _single(robot, pose)
    q, ok = inverse_kinematics(robot, pose)
    return {"robot": robot.name, "pose": _pose_json(pose),
            "joints": [float(v) if np.isfinite(v) else None for v in q], "reachable": bool(ok)}


def inverse_jacobian_json(robot: SchoenfliesRobot, pose: NDArray, length_scale: float | None = None) -> dict[str, Any]:
    """CLI ``jacobian``: ``"inverse_jacobian"`` = dq/d(x, y, z, theta) (4x4, seed 002 eq. (35)).

    Also ``"condition_number"`` (seed 002 sec. 3.6) with its ``"length_scale"``.
    """
    pose = _single(robot, pose)
    J = inverse_jacobian(robot, pose)
    L = robot.characteristic_length if length_scale is None else float(length_scale)
    cond = float(condition_number(robot, pose, L))
    return {"robot": robot.name, "pose": _pose_json(pose), "columns": ["x", "y", "z", "theta"],
            "inverse_jacobian": [[float(v) for v in row] for row in J] if np.all(np.isfinite(J)) else None,
            "condition_number": cond if np.isfinite(cond) else None, "length_scale": L}
