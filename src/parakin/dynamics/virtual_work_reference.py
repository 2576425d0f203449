"""Independent Par4 inverse dynamics: every body, virtual power, derivatives by finite differences.

The check of seed 001 sec. IV-C (the paper compared eq. (35) with Adams)
without a multibody package: the full robot is written as a set of bodies
whose configuration is a function of the pose ``x = (x, y, z, theta)`` only,
through the *geometric* model (inverse kinematics, rod end points), and the
actuator torques follow from the principle of virtual power (Kane's method)

``J_q(x)^T tau = sum_b mu_b J_b(x)^T (r_ddot_b + g_b)``

where each term is a "virtual point" ``r_b(x)`` of weight ``mu_b``:

* the centre of mass of every body (weight its mass, ``g_b = g e_z``);
* the rotation of the bodies that turn about a vertical or fixed axis (arms
  about their motor axis: ``r = q_i``, weight ``i_a - m4 L_G^2 + i_m``, the
  inertia about the centre of mass plus the rotor; the two plate rods: ``r =
  tau``, weight ``m3 k3^2``; the tool: ``r = theta``, weight ``I_1``);
* the swing of each forearm rod, ``r = u`` (its unit direction) with weight
  ``m5 k^2``, ``k`` its radius of gyration (an axisymmetric rod between two ball joints has
  ``T = 1/2 m |c_dot|^2 + 1/2 m k^2 |u_dot|^2``, its spin does not enter).

This is the Lagrange equation of ``T = 1/2 sum mu |r_dot|^2``, ``V = sum m g z``
for the 4-dof closed-loop system.  Nothing of eq. (35) is reused: no
``J_x``, ``J_q``, ``T_k`` nor acceleration relation.  ``J_b = dr_b/dx`` is a
central difference of the geometric model and ``r_ddot_b = J_b x_ddot +
d^2 r_b(x + s x_dot)/ds^2`` its second directional difference; ``J_q =
dq/dx`` a central difference of the inverse kinematics.  Truncation errors are
O(step^2), rounding errors O(eps / time_step^2); with the default steps the
torques agree with eq. (35) plus
:func:`parakin.dynamics.par4_dynamics.rod_inertia_correction` to about 1e-9
of the peak torque (tested).

Not a seed equation: this module is the independent computation that the
tests compare with :func:`parakin.dynamics.par4_dynamics.inverse_dynamics`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import NDArray

from parakin.dynamics.par4_dynamics import Par4DynamicParameters, plate_parallelogram_length
from parakin.robots.schoenflies import (
    SchoenfliesRobot,
    actuator_points,
    as_pose_array,
    internal_coordinate,
    inverse_kinematics,
    platform_points,
)

__all__ = ["VirtualWorkTorques", "body_points", "virtual_work_inverse_dynamics"]


@dataclass(frozen=True)
class VirtualWorkTorques:
    """Result of :func:`virtual_work_inverse_dynamics` (leading axes of the poses).

    ``torque`` (..., 4) N m; ``kinetic_energy``, ``potential_energy`` (...) J of
    the whole multibody system (potential zero at ``z = 0``); ``q_dot``
    (..., 4) actuator velocities (``J_q x_dot`` by differences).
    """

    torque: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    potential_energy: NDArray[np.float64]
    q_dot: NDArray[np.float64]


def _gyration(value: float | None, length: NDArray | float) -> NDArray | float:
    return np.asarray(length) / np.sqrt(12.0) if value is None else value


def body_points(robot: SchoenfliesRobot, params: Par4DynamicParameters
                ) -> tuple[NDArray[np.float64], NDArray[np.bool_], Callable[[NDArray], NDArray]]:
    """The virtual points of the full Par4: weights ``mu`` (n,), ``gravity`` flags (n,), ``r(pose)``.

    ``r(pose)`` maps poses (..., 4) to (..., n, 3) (scalar coordinates in the
    first component).  Bodies: 4 arms (centre of mass at ``L_G`` along the arm,
    rotation ``q``), 8 forearm rods (centre and ``u``), 2 half plates (their
    centre, the mean of their rod end points ``B_i``), the tool on half 1
    (``theta``; its mass is in half 1's) and 2 plate rods hinged on half 1 at ``+-spacing/2`` across
    the parallelogram (centre and rotation ``tau``).
    """
    h = plate_parallelogram_length(robot)
    L, M = robot.arm_lengths, robot.rod_lengths
    k5 = np.broadcast_to(_gyration(params.forearm_rod_gyration, M), (4,))
    k3 = float(_gyration(params.plate_rod_gyration, h))
    m1, m2 = params.half_plate_masses
    halves = [np.flatnonzero(robot.halves == k) for k in (0, 1)]
    w = params.plate_rod_spacing / 2
    mu = np.concatenate([
        np.full(4, params.arm_mass),
        np.full(4, params.arm_inertia - params.arm_mass * params.arm_com_distance**2 + params.motor_inertia),
        np.full(8, params.forearm_rod_mass), np.repeat(params.forearm_rod_mass * k5**2, 2),
        [m1 + params.tool_mass, m2, params.tool_inertia],
        np.full(2, params.plate_rod_mass), np.full(2, params.plate_rod_mass * k3**2)])
    grav = np.zeros(mu.size, dtype=bool)
    grav[:4] = grav[8:16] = grav[24:26] = grav[27:29] = True

    def r(pose: NDArray) -> NDArray:
        q, _ = inverse_kinematics(robot, pose)
        P = robot.base_points
        A, B = actuator_points(robot, q), platform_points(robot, pose)
        out = np.zeros(pose.shape[:-1] + (mu.size, 3))
        out[..., 0:4, :] = P + (params.arm_com_distance / L)[:, None] * (A - P)
        out[..., 4:8, 0] = q
        side = np.array([-0.5, 0.5])[:, None] * (robot.rod_pair_widths[:, None] * robot.rod_pair_axes)[:, None]
        out[..., 8:16, :] = (0.5 * (A + B)[..., :, None, :] + side).reshape(pose.shape[:-1] + (8, 3))
        u = (B - A) / M[:, None]
        out[..., 16:24, :] = np.repeat(u, 2, axis=-2)
        D = np.stack([B[..., halves[k], :].mean(-2) - robot.offsets[halves[k]].mean(0) for k in (0, 1)], -2)
        out[..., 24:26, :] = D
        out[..., 26, 0] = pose[..., 3]
        tau = internal_coordinate(robot, pose[..., 3])
        link = (h / 2) * np.stack([np.cos(tau), np.sin(tau), np.zeros_like(tau)], -1)
        across = np.array([[0.0, -w, 0.0], [0.0, w, 0.0]])
        out[..., 27:29, :] = D[..., 0, None, :] + across + link[..., None, :]
        out[..., 29:31, 0] = tau[..., None]
        return out

    return mu, grav, r


def _jacobian(f: Callable[[NDArray], NDArray], pose: NDArray, step: NDArray) -> NDArray:
    """Central differences ``df/dpose`` (..., *f.shape, 4)."""
    cols = []
    for j in range(4):
        dp = np.zeros(4)
        dp[j] = step[j]
        cols.append((f(pose + dp) - f(pose - dp)) / (2 * step[j]))
    return np.stack(cols, -1)


def virtual_work_inverse_dynamics(robot: SchoenfliesRobot, params: Par4DynamicParameters, pose: NDArray,
                                  pose_dot: NDArray, pose_ddot: NDArray, *, step: float = 1e-5,
                                  time_step: float = 1e-4) -> VirtualWorkTorques:
    """Actuator torques of the full multibody Par4 by virtual power (see the module notes).

    Parameters
    ----------
    pose, pose_dot, pose_ddot : (..., 4) arrays
        ``(x, y, z, theta)`` of the plate centre and its derivatives (SI).
    step : float
        Difference step of the Jacobians (m; ``step / characteristic_length``
        rad for theta).
    time_step : float
        ``s`` of the second directional difference ``r(x +- s x_dot)``, scaled so
        that the largest displacement is ``time_step`` (m or rad).
    """
    pose, pose_dot, pose_ddot = np.broadcast_arrays(as_pose_array(pose), as_pose_array(pose_dot, "pose_dot"),
                                                    as_pose_array(pose_ddot, "pose_ddot"))
    q, ok = inverse_kinematics(robot, pose)
    if not np.all(ok):
        raise ValueError(f"{int(np.sum(~ok))} pose(s) of the motion are out of reach")
    mu, grav, r = body_points(robot, params)
    steps = np.array([step, step, step, step / robot.characteristic_length])
    r0 = r(pose)
    Jr = _jacobian(r, pose, steps)  # (..., n, 3, 4)
    Jq = _jacobian(lambda p: inverse_kinematics(robot, p)[0], pose, steps)  # (..., 4, 4)
    speed = np.max(np.abs(pose_dot) * np.array([1, 1, 1, robot.characteristic_length]), -1, keepdims=True)
    s = time_step / np.where(speed > 0, speed, 1.0)
    d = s * pose_dot
    bias = (r(pose + d) - 2 * r0 + r(pose - d)) / (s[..., None, :] ** 2)
    rdd = np.einsum("...nkj,...j->...nk", Jr, pose_ddot) + bias
    rdd[..., grav, 2] += params.gravity
    Q = np.einsum("n,...nkj,...nk->...j", mu, Jr, rdd)  # generalised force on x
    tau = np.linalg.solve(np.swapaxes(Jq, -1, -2), Q[..., None])[..., 0]
    rd = np.einsum("...nkj,...j->...nk", Jr, pose_dot)
    kinetic = 0.5 * np.einsum("n,...nk,...nk->...", mu, rd, rd)
    potential = params.gravity * np.sum(mu[grav] * r0[..., grav, 2], -1)
    return VirtualWorkTorques(torque=tau, kinetic_energy=kinetic, potential_energy=potential,
                              q_dot=np.einsum("...ij,...j->...i", Jq, pose_dot))
