"""Par4 inverse dynamic model of seed 001 sec. IV (eqs. (17)-(35)).

The actuator torques are the sum of four contributions (seed 001 eq. (35)):

``tau = I_act Q_ddot + J_1^T M_1 (X_ddot_1 + g) + J_2^T M_2 (X_ddot_2 + g) + tau_4``

with the simplifications of seed 001 sec. IV-A: each forearm rod (two per
spatial parallelogram) is replaced by two point masses ``m5 / 2`` at its ends,
so that each elbow carries ``m5`` (``i_fa = m5 L^2``, eq. (17)) and each half
plate carries ``2 m5`` (eqs. (24), (30)); the rods of the planar parallelogram
of the travelling plate lose their rotational inertia and are split between
the two halves (``m3`` on each half).

Conventions of :mod:`parakin.robots.schoenflies` (the kinematics used here):

* ``q`` > 0 moves the arm down, ``A_i = P_i + L (cos q a_i - sin q e_z)``; the
  paper's ``Q`` is measured from the vertical, so its ``sin Q`` of eq. (34) is
  our ``-cos q`` (gravity torque ``dV/dq``).
* The pose reference point ``X`` is the centre of the plate; half ``k`` has its
  centre at ``D_k = X + sigma_k g(tau)``, ``sigma = -h/2, +h/2``.  The paper puts
  ``D`` on half 1, which makes ``T_1`` of eq. (23) trivial; with the reference at
  the centre both halves get the form (31)-(32) of the second half.
* The fourth (rotation) row of ``T_k`` is kept so that the tool inertia ``I_1``
  of eq. (24) (the gripper turning with ``theta`` through the belt amplification)
  enters; the printed ``T_1`` (eq. (23)) has a zero there, which makes its ``I_1``
  irrelevant.  Half 2 carries no rotating part (``I_2 = 0``).
* Eq. (33) prints ``X_ddot_1`` where eq. (35) (and the virtual power) have the
  acceleration of the second half, ``X_ddot_2``; we use the latter.
* Eq. (32) prints ``-h cos theta, -h sin theta`` for ``dD_2/dtheta``; the derivative
  of ``h g(theta / rho)`` is ``(h / rho) (-sin tau, cos tau)``, which we use.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.robots.schoenflies import (
    SchoenfliesRobot,
    actuator_point_derivatives,
    actuator_points,
    as_pose_array,
    internal_coordinate,
    inverse_kinematics,
    joint_motion,
    joint_velocities,
    platform_point_derivatives,
    platform_points,
)

__all__ = [
    "Par4DynamicParameters",
    "Par4Torques",
    "actuator_inertia",
    "half_plate_accelerations",
    "half_plate_jacobians",
    "half_plate_positions",
    "has_dynamic_model",
    "inverse_dynamics",
    "lumped_energies",
    "plate_parallelogram_length",
    "rod_inertia_correction",
]


@dataclass(frozen=True)
class Par4DynamicParameters:
    """Mass and inertia parameters of Par4 (SI units; seed 001 sec. IV-A, Fig. 6).

    Seed 001 names the parameters but prints no values; these are of the order
    of a Delta-like picker with carbon arms (ABB FlexPicker / Adept Quattro
    class, the dimensions of :func:`parakin.robots.par4.par4`):

    Parameters
    ----------
    arm_mass : float
        ``m4``: one arm with its elbow fitting (0.6 kg).
    arm_com_distance : float
        ``L_G``: motor axis to arm centre of mass (0.17 m for a 0.375 m arm with
        a heavy hub).
    arm_inertia : float
        ``i_a``: arm inertia about the motor axis (0.025 kg m^2); must exceed
        ``m4 L_G^2`` (the part about the centre of mass is positive).
    motor_inertia : float
        ``i_m``: rotor and gear inertia seen at the arm (0.01 kg m^2, e.g. a
        1e-4 kg m^2 rotor through a 10:1 reducer).
    forearm_rod_mass : float
        ``m5``: one of the two carbon rods of a spatial parallelogram with its
        ball cups (0.1 kg).
    forearm_rod_gyration : float or None
        Radius of gyration of a forearm rod about its centre, perpendicular to
        it; ``None`` is a uniform rod, ``M / sqrt(12)``.  ``M / 2`` makes the
        rod exactly the two point masses of simplification i) (used to test
        that the multibody model and eq. (35) describe the same mechanics).
    half_plate_masses : tuple of float
        ``m1, m2``: the two halves of the travelling plate (0.25, 0.2 kg), the
        tool body excluded.
    plate_rod_mass : float
        ``m3``: one rod of the planar parallelogram (0.03 kg).
    plate_rod_gyration : float or None
        As ``forearm_rod_gyration`` for the plate rods (``None``: ``h / sqrt(12)``).
    plate_rod_spacing : float
        Distance between the two plate rods (0.06 m; geometry of the multibody
        model only, it does not enter the dynamics).
    tool_mass : float
        Gripper and payload carried by half 1 (0.1 kg).
    tool_inertia : float
        ``I_1`` of eq. (24): gripper inertia about the vertical axis, turning at
        ``theta_dot`` (2e-4 kg m^2).
    gravity : float
        ``g`` (9.81 m/s^2), along ``-e_z``.
    """

    arm_mass: float = 0.6
    arm_com_distance: float = 0.17
    arm_inertia: float = 0.025
    motor_inertia: float = 0.01
    forearm_rod_mass: float = 0.1
    forearm_rod_gyration: float | None = None
    half_plate_masses: tuple[float, float] = (0.25, 0.2)
    plate_rod_mass: float = 0.03
    plate_rod_gyration: float | None = None
    plate_rod_spacing: float = 0.06
    tool_mass: float = 0.1
    tool_inertia: float = 2e-4
    gravity: float = 9.81

    def __post_init__(self) -> None:
        for name in ("arm_mass", "arm_com_distance", "arm_inertia", "forearm_rod_mass", "plate_rod_mass",
                     "plate_rod_spacing"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        for name in ("motor_inertia", "tool_mass", "tool_inertia", "gravity"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)}")
        if len(self.half_plate_masses) != 2 or not all(m > 0 for m in self.half_plate_masses):
            raise ValueError(f"half_plate_masses must be two positive masses, got {self.half_plate_masses}")
        if not self.arm_inertia > self.arm_mass * self.arm_com_distance**2:
            raise ValueError(f"arm_inertia {self.arm_inertia} must exceed arm_mass * arm_com_distance^2 = "
                             f"{self.arm_mass * self.arm_com_distance**2} (inertia about the centre of mass > 0)")
        for name in ("forearm_rod_gyration", "plate_rod_gyration"):
            value = getattr(self, name)
            if value is not None and not value > 0:
                raise ValueError(f"{name} must be positive or None, got {value}")

    def to_json(self) -> dict[str, Any]:
        """Self-describing dictionary (SI units)."""
        out = asdict(self)
        out["half_plate_masses"] = list(self.half_plate_masses)
        out["units"] = "kg, m, kg m^2, m/s^2"
        out["source"] = "seed 001 sec. IV-A names the parameters; values are ours (Delta-like picker)"
        return out


@dataclass(frozen=True)
class Par4Torques:
    """Actuator torques of eq. (35) and their contributions, each ``(..., 4)`` (N m).

    ``inertia`` is eq. (17), ``half_plate_1`` eq. (25), ``half_plate_2`` eq. (33),
    ``gravity`` eq. (34), ``total`` eq. (35).  ``q, q_dot, q_ddot`` are the joint
    trajectory, ``reachable`` flags poses inside the workspace.
    """

    total: NDArray[np.float64]
    inertia: NDArray[np.float64]
    half_plate_1: NDArray[np.float64]
    half_plate_2: NDArray[np.float64]
    gravity: NDArray[np.float64]
    q: NDArray[np.float64]
    q_dot: NDArray[np.float64]
    q_ddot: NDArray[np.float64]
    reachable: NDArray[np.bool_]


def has_dynamic_model(robot: SchoenfliesRobot) -> bool:
    """True for a Par4-like robot (revolute actuators, circular plate of coupled halves), the
    robots eq. (35) of seed 001 describes."""
    return robot.actuator == "revolute" and robot.platform == "circular" and bool(robot.coupled_halves)


def _check_par4(robot: SchoenfliesRobot) -> None:
    if not has_dynamic_model(robot):
        raise ValueError(f"robot must be a Par4-like robot (revolute actuators, circular coupled plate), "
                         f"got {robot.name!r} ({robot.actuator}, {robot.platform})")


def plate_parallelogram_length(robot: SchoenfliesRobot) -> float:
    """``h``, the length of the planar parallelogram of the plate (seed 001 Fig. 6)."""
    _check_par4(robot)
    levers = np.unique(robot.lever)
    if levers.size != 2 or not np.isclose(levers[0], -levers[1]):
        raise ValueError(f"robot.lever must be -h/2, +h/2 per half, got {robot.lever}")
    return float(levers[1] - levers[0])


def _half_levers(robot: SchoenfliesRobot) -> NDArray[np.float64]:
    h = plate_parallelogram_length(robot)
    return np.array([-h / 2, h / 2])


def _g(tau: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    c, s, z = np.cos(tau), np.sin(tau), np.zeros_like(tau)
    return np.stack([c, s, z], -1), np.stack([-s, c, z], -1), np.stack([-c, -s, z], -1)


def half_plate_positions(robot: SchoenfliesRobot, pose: NDArray) -> NDArray[np.float64]:
    """Centres ``D_k = X + sigma_k g(tau)`` of the two half plates, ``(..., 2, 3)``."""
    pose = as_pose_array(pose)
    g, _, _ = _g(internal_coordinate(robot, pose[..., 3]))
    return pose[..., None, :3] + _half_levers(robot)[:, None] * g[..., None, :]


def half_plate_accelerations(robot: SchoenfliesRobot, pose: NDArray, pose_dot: NDArray,
                             pose_ddot: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """``T_k`` (..., 2, 4, 4), ``X_dot_k`` and ``X_ddot_k = T_k X_ddot + T_dot_k X_dot`` (..., 2, 4).

    Seed 001 eqs. (22)-(23) and (31)-(32): the halves translate, so
    ``X_k = (D_k, theta)`` with ``dD_k/dtheta = sigma_k g'(tau) / rho`` and
    ``T_dot_k X_dot = sigma_k g''(tau) theta_dot^2 / rho^2``.
    """
    pose, pose_dot, pose_ddot = (as_pose_array(a, n) for a, n in
                                 ((pose, "pose"), (pose_dot, "pose_dot"), (pose_ddot, "pose_ddot")))
    rho = robot.ratio
    _, dg, ddg = _g(internal_coordinate(robot, pose[..., 3]))
    sig = _half_levers(robot)
    T = np.zeros(pose.shape[:-1] + (2, 4, 4))
    T[..., :, :, :] = np.eye(4)
    T[..., :, :3, 3] = sig[:, None] * dg[..., None, :] / rho
    xd = np.einsum("...kij,...j->...ki", T, pose_dot)
    xdd = np.einsum("...kij,...j->...ki", T, pose_ddot)
    xdd[..., :, :3] += sig[:, None] * ddg[..., None, :] * (pose_dot[..., 3, None, None] / rho) ** 2
    return T, xd, xdd


def half_plate_jacobians(robot: SchoenfliesRobot, pose: NDArray,
                         q: NDArray | None = None) -> NDArray[np.float64]:
    """``J_k = J_xk^{-1} J_qk`` (..., 2, 4, 4): ``X_dot_k = J_k q_dot`` (seed 001 eqs. (18)-(20), (26)-(28)).

    ``J_xk`` is written at the half-plate centre ``D_k`` as in eqs. (19), (27):
    row ``i`` is ``(l_i^T, l_i . dB_i/dtheta|_{D_k})`` with ``l_i = A_iB_i`` and
    ``dB_i/dtheta|_{D_k} = (sigma_i - sigma_k) g'(tau) / rho`` (zero for the rods
    on half ``k``); ``J_qk = diag((A_iB_i x P_iA_i) . v_i)`` (eq. (20)), i.e.
    ``l_i . dA_i/dq_i`` with ``v_i`` the motor axis.  NaN where the pose is out of
    reach or ``J_xk`` is singular.
    """
    _check_par4(robot)
    pose = as_pose_array(pose)
    if q is None:
        q, _ = inverse_kinematics(robot, pose)
    l = platform_points(robot, pose) - actuator_points(robot, q)
    dA, _ = actuator_point_derivatives(robot, q)
    Jq = np.einsum("...ik,...ik->...i", l, dA)
    _, dg, _ = _g(internal_coordinate(robot, pose[..., 3]))
    sig = _half_levers(robot)
    rel = robot.lever[None, :] - sig[:, None]  # (2, 4): sigma_i - sigma_k
    Jx = np.zeros(pose.shape[:-1] + (2, 4, 4))
    Jx[..., :, :, :3] = l[..., None, :, :]
    Jx[..., :, :, 3] = rel * np.einsum("...ij,...j->...i", l, dg)[..., None, :] / robot.ratio
    finite = np.all(np.isfinite(Jx), axis=(-2, -1))
    safe = np.where(finite[..., None, None], Jx, np.eye(4))
    det = np.linalg.det(safe)
    good = finite & (np.abs(det) > 1e-14 * np.max(np.abs(safe), axis=(-2, -1)) ** 4)
    J = np.linalg.solve(np.where(good[..., None, None], safe, np.eye(4)), np.eye(4)) * Jq[..., None, None, :]
    return np.where(good[..., None, None], J, np.nan)


def actuator_inertia(robot: SchoenfliesRobot, params: Par4DynamicParameters) -> NDArray[np.float64]:
    """Diagonal of ``I_act = diag(i_a + i_fa + i_m)``, ``i_fa = m5 L^2`` (seed 001 eq. (17)), shape (4,).

    ``m5`` at the elbow is the two forearm rods' halves (simplification i)).
    """
    return params.arm_inertia + params.motor_inertia + params.forearm_rod_mass * robot.arm_lengths**2


def _half_mass_matrices(params: Par4DynamicParameters) -> NDArray[np.float64]:
    """``M_1``, ``M_2`` of eqs. (24), (30): ``m_k + m3 + 2 m5`` and ``I_1`` = tool, ``I_2`` = 0; (2, 4)."""
    m1, m2 = params.half_plate_masses
    m3, m5 = params.plate_rod_mass, params.forearm_rod_mass
    return np.array([[m1 + params.tool_mass + m3 + 2 * m5] * 3 + [params.tool_inertia],
                     [m2 + m3 + 2 * m5] * 3 + [0.0]])


def inverse_dynamics(robot: SchoenfliesRobot, params: Par4DynamicParameters, pose: NDArray,
                     pose_dot: NDArray, pose_ddot: NDArray) -> Par4Torques:
    """Actuator torques along a trajectory, seed 001 eq. (35) (simplified model).

    ``tau = I_act Q_ddot + sum_k J_k^T M_k (X_ddot_k + g) + tau_4`` with eq. (17)
    (``tau_1``), eqs. (18)-(25) (``tau_2``), eqs. (26)-(33) (``tau_3``) and eq. (34)
    (``tau_4 = -g cos q (m4 L_G + m5 L)`` in our angle convention, see the module
    notes).  ``Q_dot, Q_ddot`` come from seed 002 sec. 3.4-3.5 (the H4 models
    apply to Par4, seed 001 sec. II).

    Parameters
    ----------
    robot : SchoenfliesRobot
        A Par4 (:func:`parakin.robots.par4.par4`).
    params : Par4DynamicParameters
    pose, pose_dot, pose_ddot : (..., 4) arrays
        ``(x, y, z, theta)`` of the plate centre and its derivatives.

    Returns
    -------
    Par4Torques
        NaN torques where a pose is unreachable or singular.
    """
    _check_par4(robot)
    pose, pose_dot, pose_ddot = np.broadcast_arrays(as_pose_array(pose), as_pose_array(pose_dot, "pose_dot"),
                                                    as_pose_array(pose_ddot, "pose_ddot"))
    q, ok, qd, qdd = joint_motion(robot, pose, pose_dot, pose_ddot)
    tau1 = actuator_inertia(robot, params) * qdd
    J = half_plate_jacobians(robot, pose, q)
    _, _, xdd = half_plate_accelerations(robot, pose, pose_dot, pose_ddot)
    gvec = np.array([0.0, 0.0, params.gravity, 0.0])
    F = _half_mass_matrices(params) * (xdd + gvec)  # eqs. (21), (29): F_k = M_k (X_ddot_k + g)
    tau_half = np.einsum("...kij,...ki->...kj", J, F)  # eqs. (25), (33): J_k^T F_k
    lever_mass = params.arm_mass * params.arm_com_distance + params.forearm_rod_mass * robot.arm_lengths
    tau4 = -params.gravity * np.cos(q) * lever_mass
    total = tau1 + tau_half[..., 0, :] + tau_half[..., 1, :] + tau4
    return Par4Torques(total=total, inertia=tau1, half_plate_1=tau_half[..., 0, :],
                       half_plate_2=tau_half[..., 1, :], gravity=tau4, q=q, q_dot=qd, q_ddot=qdd,
                       reachable=ok)


def lumped_energies(robot: SchoenfliesRobot, params: Par4DynamicParameters, pose: NDArray,
                    pose_dot: NDArray) -> tuple[NDArray, NDArray]:
    """Kinetic and potential energy of the lumped system behind eq. (35), each ``(...)`` (J).

    ``T = 1/2 sum_i I_act,i q_dot_i^2 + 1/2 sum_k m_k |D_dot_k|^2 + 1/2 I_1 theta_dot^2``,
    ``V = g (sum_k m_k z_k - sum_i (m4 L_G + m5 L) sin q_i)`` (arm centres of mass and
    elbows, zero at the motor axes).  Eq. (35) is the Lagrange equation of this
    system, so ``tau . q_dot = d(T + V)/dt`` (tested).
    """
    pose = as_pose_array(pose)
    pose_dot = as_pose_array(pose_dot, "pose_dot")
    q, _ = inverse_kinematics(robot, pose)
    qd = joint_velocities(robot, pose, pose_dot)
    _, xd, _ = half_plate_accelerations(robot, pose, pose_dot, np.zeros_like(pose_dot))
    Mk = _half_mass_matrices(params)
    T = 0.5 * np.sum(actuator_inertia(robot, params) * qd**2, -1) + 0.5 * np.sum(Mk * xd**2, axis=(-2, -1))
    lever_mass = params.arm_mass * params.arm_com_distance + params.forearm_rod_mass * robot.arm_lengths
    D = half_plate_positions(robot, pose)
    V = params.gravity * (np.sum(Mk[:, 0] * D[..., 2], -1) - np.sum(lever_mass * np.sin(q), -1))
    return T, V


def rod_inertia_correction(robot: SchoenfliesRobot, params: Par4DynamicParameters, pose: NDArray,
                           pose_dot: NDArray, pose_ddot: NDArray) -> NDArray[np.float64]:
    """Torque (..., 4) that simplifications i)-iii) of seed 001 sec. IV-A leave out.

    Not part of the seed: it measures the size of the simplifications.  A rod of
    mass ``m``, length ``l`` and radius of gyration ``k`` (about its centre,
    perpendicular) has the kinetic energy of two end masses ``m/2`` minus
    ``c |l_dot|^2`` with ``c = (m/2)(1/4 - k^2/l^2)`` (``l_dot`` the velocity of one
    end relative to the other; zero spin).  The Lagrange equation of
    ``-c |l_dot(q, q_dot)|^2`` adds ``-2 c (dl/dq)^T l_ddot`` to the actuator
    torques, summed over the 8 forearm rods (``l = B_i - A_i``) and the two plate
    rods (``l = D_2 - D_1 = h g(tau)``).  ``inverse_dynamics(...).total +
    rod_inertia_correction(...)`` is the torque of the full multibody model.
    """
    _check_par4(robot)
    pose, pose_dot, pose_ddot = np.broadcast_arrays(as_pose_array(pose), as_pose_array(pose_dot, "pose_dot"),
                                                    as_pose_array(pose_ddot, "pose_ddot"))
    q, _, qd, qdd = joint_motion(robot, pose, pose_dot, pose_ddot)
    J1 = half_plate_jacobians(robot, pose, q)[..., 0, :, :]
    T, _, xdd = half_plate_accelerations(robot, pose, pose_dot, pose_ddot)
    J = np.linalg.solve(T[..., 0, :, :], J1)  # dX/dq of the plate centre (T_1 is unit upper triangular)
    dA, ddA = actuator_point_derivatives(robot, q)
    dB, ddB = platform_point_derivatives(robot, pose)
    Add = dA * qdd[..., None] + ddA * qd[..., None] ** 2
    Bdd = np.einsum("...ikj,...j->...ik", dB, pose_ddot) + ddB * pose_dot[..., 3, None, None] ** 2
    ldd = Bdd - Add  # (..., 4, 3)
    dl = np.einsum("...ikj,...jm->...ikm", dB, J)  # (..., 4, 3, 4): d(B_i - A_i)/dq
    dl[..., np.arange(4), :, np.arange(4)] -= np.moveaxis(dA, -2, 0)
    M = robot.rod_lengths
    k5 = M / np.sqrt(12.0) if params.forearm_rod_gyration is None else params.forearm_rod_gyration
    c5 = 2 * 0.5 * params.forearm_rod_mass * (0.25 - (k5 / M) ** 2)  # two rods per parallelogram
    tau = -2 * np.einsum("i,...ikm,...ik->...m", c5, dl, ldd)
    h = plate_parallelogram_length(robot)
    k3 = h / np.sqrt(12.0) if params.plate_rod_gyration is None else params.plate_rod_gyration
    c3 = 2 * 0.5 * params.plate_rod_mass * (0.25 - (k3 / h) ** 2)  # two plate rods
    rel_dd = xdd[..., 1, :3] - xdd[..., 0, :3]
    _, dg, _ = _g(internal_coordinate(robot, pose[..., 3]))
    drel = h / robot.ratio * dg[..., :, None] * J[..., 3, None, :]
    return tau - 2 * c3 * np.einsum("...km,...k->...m", drel, rel_dd)
