"""The bilinear model of the nS-2UPS robot (thesis sec. 7.3-7.5).

For ``a_1 = (1,0,0)``, ``a_2 = (0,1,0)``, ``b_i^e = k a_i`` and
``r_hat = (1/sqrt2, 1/sqrt2, 0)`` two local feedback transformations of the
leg rates, (7.13) and (7.14), turn the kinematics into the driftless bilinear
system ``p_dot = (A v_1 + B v_2) p`` of eqs. (7.15)-(7.17), with ``A``, ``B`` and
``C = A B`` a quaternion algebra (7.22)-(7.24) of right-isoclinic rotations of
R^4 (7.28)-(7.32).

Conventions and errata (checked numerically in ``tests/robots/test_ns2ups_bilinear.py``)
---------------------------------------------------------------------------------------
* ``A p = p * (0, u_A)`` and ``B p = p * (0, z)`` (right Hamilton products) with
  ``u_A = (-1, 1, 0)/sqrt2``. A right product is a body-frame angular velocity,
  while the disk constrains the *spatial* one (eq. (7.2), ``r_hat`` fixed in
  the base). The bilinear state is therefore ``p = q*``, the conjugate of the
  platform orientation ``q`` of eq. (7.9): ``q_dot = (1/2)(0, omega) * q`` gives
  ``p_dot = p * (0, -omega/2)``, so ``omega = -2 (v_1 u_A + v_2 z)``. Printed eq.
  (7.11) is the body-frame relation ``q_dot = (1/2) q * (0, omega)``.
* Printed (7.10) is ``-K`` of eq. (7.6) with its two columns exchanged and a
  factor ``l_1 l_2``: ``K = sqrt2 k / det(M) [[bc-ad, ad+bc], [ad-bc, -ad-bc],
  [ab+cd, ac-bd]]`` with ``M = diag(l_1, l_2, 1) J``. The corrected
  transformations are :func:`input_transform_713` and :func:`input_transform_714`;
  the matrix of (7.14) becomes ``P(q) = [[bc-ad, ad+bc], [ab+cd, ac-bd]]`` (the
  printed one with its columns exchanged and second row negated), whose
  determinant is still the singularity polynomial (7.21).
* The fourth row of printed (7.31) repeats the second; the inverse of (7.32) has
  ``gamma_4 = -(r_2 + r_3)/sqrt2`` (:data:`GAMMA_FROM_R`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.geometry import quat_conjugate
from parakin.robots.ns2ups import NS2UPSRobot

FloatArray = NDArray[np.float64]

__all__ = [
    "A",
    "B",
    "C",
    "U_A",
    "GAMMA_FROM_R",
    "R_FROM_GAMMA",
    "is_bilinear_arrangement",
    "bilinear_state",
    "platform_orientation",
    "bilinear_exp",
    "left_isoclinic",
    "right_isoclinic",
    "right_isoclinic_from_gamma",
    "gamma_between",
    "three_move_angles",
    "three_move_gamma",
    "bilinear_vector_fields",
    "angular_velocity_of_inputs",
    "singularity_polynomial",
    "singularity_polynomial_axis_angle",
    "input_matrix_714",
    "input_transform_713",
    "input_transform_714",
    "leg_rates_from_inputs",
    "inputs_from_leg_rates",
]

_S = 1.0 / np.sqrt(2.0)

#: ``A`` of thesis eq. (7.16).
A = _S * np.array([[0.0, 1, -1, 0], [-1, 0, 0, -1], [1, 0, 0, -1], [0, 1, 1, 0]])
#: ``B`` of thesis eq. (7.17).
B = np.array([[0.0, 0, 0, -1], [0, 0, 1, 0], [0, -1, 0, 0], [1, 0, 0, 0]])
#: ``C = A B`` of thesis eq. (7.22).
C = A @ B
#: Body axis of ``A``: ``A p = p * (0, U_A)``; ``B p = p * (0, 0, 0, 1)``.
U_A = np.array([-_S, _S, 0.0])
#: ``gamma = GAMMA_FROM_R @ r``, the corrected inverse of (7.32) (printed (7.31) repeats row 2 as row 4).
GAMMA_FROM_R = np.array([[1.0, 0, 0, 0], [0, -_S, _S, 0], [0, 0, 0, 1], [0, -_S, -_S, 0]])
#: ``r = R_FROM_GAMMA @ gamma``, thesis eq. (7.32).
R_FROM_GAMMA = np.array([[1.0, 0, 0, 0], [0, -_S, 0, -_S], [0, _S, 0, -_S], [0, 0, 1, 0]])
for _m in (A, B, C, U_A, GAMMA_FROM_R, R_FROM_GAMMA):
    _m.setflags(write=False)

_BASIS = {"A": A, "B": B, "C": C}


def is_bilinear_arrangement(robot: NS2UPSRobot, atol: float = 1e-9) -> bool:
    """Whether the robot has the arrangement of sec. 7.3 (``a_i`` at pi/2, ``b_i^e = k a_i``, ``r_hat`` at 45 deg)."""
    a_ok = np.allclose(robot.base_points, np.eye(3)[:2], atol=atol)
    k = robot.platform_points[0, 0]
    b_ok = k > 0 and np.allclose(robot.platform_points, k * np.eye(3)[:2], atol=atol)
    r_ok = np.allclose(robot.r_hat, [_S, _S, 0.0], atol=atol)
    return bool(a_ok and b_ok and r_ok)


def _k(robot: NS2UPSRobot) -> float:
    if not is_bilinear_arrangement(robot):
        raise ValueError(f"robot {robot.name!r} does not have the bilinear arrangement of thesis sec. 7.3")
    return float(robot.platform_points[0, 0])


def bilinear_state(q: ArrayLike) -> FloatArray:
    """Bilinear state ``p = q*`` of platform orientations ``q`` (see the module notes)."""
    return quat_conjugate(q)


def platform_orientation(p: ArrayLike) -> FloatArray:
    """Platform orientation ``q = p*`` of bilinear states ``p``."""
    return quat_conjugate(p)


def bilinear_exp(omega: ArrayLike, which: str = "A") -> FloatArray:
    """``exp(omega X) = sin(omega) X + cos(omega) I`` for ``X`` in A, B, C, eqs. (7.25)-(7.27), shape (..., 4, 4)."""
    if which not in _BASIS:
        raise ValueError(f"which must be 'A', 'B' or 'C', got {which!r}")
    w = np.asarray(omega, dtype=float)[..., None, None]
    return np.sin(w) * _BASIS[which] + np.cos(w) * np.eye(4)


def left_isoclinic(l: ArrayLike) -> FloatArray:
    """Left-isoclinic rotation matrix ``R^L(l)`` of eq. (7.28), shape (..., 4, 4): ``R^L(l) x = l * x``."""
    l1, l2, l3, l4 = np.moveaxis(np.asarray(l, dtype=float), -1, 0)
    return np.stack([np.stack([l1, -l2, -l3, -l4], -1), np.stack([l2, l1, -l4, l3], -1),
                     np.stack([l3, l4, l1, -l2], -1), np.stack([l4, -l3, l2, l1], -1)], -2)


def right_isoclinic(r: ArrayLike) -> FloatArray:
    """Right-isoclinic rotation matrix ``R^R(r)`` of eq. (7.29), shape (..., 4, 4): ``R^R(r) x = x * r``."""
    r1, r2, r3, r4 = np.moveaxis(np.asarray(r, dtype=float), -1, 0)
    return np.stack([np.stack([r1, -r2, -r3, -r4], -1), np.stack([r2, r1, r4, -r3], -1),
                     np.stack([r3, -r4, r1, r2], -1), np.stack([r4, r3, -r2, r1], -1)], -2)


def right_isoclinic_from_gamma(gamma: ArrayLike) -> FloatArray:
    """``gamma_1 I + gamma_2 A + gamma_3 B + gamma_4 C``, eq. (7.30), shape (..., 4, 4)."""
    g = np.asarray(gamma, dtype=float)[..., None, None]
    return g[..., 0, :, :] * np.eye(4) + g[..., 1, :, :] * A + g[..., 2, :, :] * B + g[..., 3, :, :] * C


def gamma_between(p_start: ArrayLike, p_target: ArrayLike) -> FloatArray:
    """``gamma`` with ``(gamma_1 I + ... + gamma_4 C) p_I = p_F``, shape (..., 4) (sec. 8.2, solution of (8.4)).

    ``r = p_I* p_F`` solves (8.4) (``R^R(r) p_I = p_I * r``); ``gamma`` follows
    from the corrected inverse of (7.32). Equal to the printed closed-form
    matrix of sec. 8.2 applied to ``p_F``.
    """
    pI = np.asarray(p_start, dtype=float)
    pF = np.asarray(p_target, dtype=float)
    a, b, c, d = np.moveaxis(pI, -1, 0)
    aF, bF, cF, dF = np.moveaxis(pF, -1, 0)
    r = np.stack([a * aF + b * bF + c * cF + d * dF, a * bF - b * aF - c * dF + d * cF,
                  a * cF + b * dF - c * aF - d * bF, a * dF - b * cF + c * bF - d * aF], axis=-1)
    return r @ GAMMA_FROM_R.T


def three_move_angles(gamma: ArrayLike) -> FloatArray:
    """``(omega_1, omega_2, omega_3)`` with ``exp(w3 A) exp(w2 B) exp(w1 A) = sum gamma_i X_i``, eqs. (7.38)-(7.40).

    (7.40) is evaluated as ``omega_2 = atan2(|(g3, g4)|, |(g1, g2)|)``, equal to
    the printed ``arctan(g3/g1 cos(atan2(g2,g1)) / cos(atan2(g4,g3)))`` wherever
    that is defined and also valid when ``gamma_1 = 0`` or ``gamma_3 = 0``.
    """
    g = np.asarray(gamma, dtype=float)
    s_plus = np.arctan2(g[..., 1], g[..., 0])
    s_minus = np.arctan2(g[..., 3], g[..., 2])
    w2 = np.arctan2(np.hypot(g[..., 2], g[..., 3]), np.hypot(g[..., 0], g[..., 1]))
    return np.stack([0.5 * (s_plus - s_minus), w2, 0.5 * (s_plus + s_minus)], axis=-1)


def three_move_gamma(omega: ArrayLike) -> FloatArray:
    """``gamma`` of ``exp(w3 A) exp(w2 B) exp(w1 A)``, eq. (7.33), shape (..., 4)."""
    w1, w2, w3 = np.moveaxis(np.asarray(omega, dtype=float), -1, 0)
    return np.stack([np.cos(w2) * np.cos(w3 + w1), np.cos(w2) * np.sin(w3 + w1),
                     np.sin(w2) * np.cos(w3 - w1), np.sin(w2) * np.sin(w3 - w1)], axis=-1)


def bilinear_vector_fields(p: ArrayLike) -> FloatArray:
    """``(A p, B p)`` as columns, shape (..., 4, 2): ``p_dot = [A p, B p] (v_1, v_2)``, eq. (7.15)."""
    p = np.asarray(p, dtype=float)
    return np.stack([p @ A.T, p @ B.T], axis=-1)


def angular_velocity_of_inputs(v: ArrayLike) -> FloatArray:
    """Spatial angular velocity ``omega = -2 (v_1 u_A + v_2 z)`` of generalized inputs, shape (..., 3)."""
    v = np.asarray(v, dtype=float)
    return -2.0 * (v[..., :1] * U_A + v[..., 1:2] * np.array([0.0, 0.0, 1.0]))


def singularity_polynomial(q: ArrayLike) -> FloatArray:
    """Left side of thesis eq. (7.21) for platform orientations ``q = (a, b, c, d)``.

    ``det M = -(4 k^2 / sqrt2) * (7.21)`` with ``M`` the matrix of (7.4), so its
    zeros are the mechanical singularities ``det J = 0``.
    """
    a, b, c, d = np.moveaxis(np.asarray(q, dtype=float), -1, 0)
    return d * d * a * (b - c) + c * c * b * (a - d) - b * b * c * (a + d) - a * a * d * (b + c)


def singularity_polynomial_axis_angle(phi: ArrayLike, axis: ArrayLike) -> FloatArray:
    """``(cos phi - 1)(p cos phi + q sin phi + r)`` of sec. 7.4 (equals 4 times (7.21))."""
    phi = np.asarray(phi, dtype=float)
    nx, ny, nz = np.moveaxis(np.asarray(axis, dtype=float), -1, 0)
    p = nx * nz * (1 - ny**2) + ny * nz * (1 - nx**2)
    q = ny * (1 - ny**2) - nx * (1 - nx**2)
    r = nx * nz * (1 + ny**2) + ny * nz * (1 + nx**2)
    return (np.cos(phi) - 1.0) * (p * np.cos(phi) + q * np.sin(phi) + r)


def input_matrix_714(q: ArrayLike) -> FloatArray:
    """Corrected matrix ``P(q) = [[bc-ad, ad+bc], [ab+cd, ac-bd]]`` of the transformation (7.14), shape (..., 2, 2).

    ``det P = (7.21)``: the transformation adds no singularity (sec. 7.4).
    """
    a, b, c, d = np.moveaxis(np.asarray(q, dtype=float), -1, 0)
    return np.stack([np.stack([b * c - a * d, a * d + b * c], -1),
                     np.stack([a * b + c * d, a * c - b * d], -1)], -2)


def input_transform_713(robot: NS2UPSRobot, q: ArrayLike, leg_rates: ArrayLike) -> FloatArray:
    """``u_i = sqrt2 k l_i l_i_dot / det M`` (corrected eq. (7.13)), so that ``omega = K' u``.

    ``K' = [[bc-ad, ad+bc], [ad-bc, -ad-bc], [ab+cd, ac-bd]]`` is ``K`` of (7.6)
    without the factor ``sqrt2 k / det M``.
    """
    k = _k(robot)
    rates = np.asarray(leg_rates, dtype=float)
    det = np.linalg.det(robot.unscaled_jacobian(q))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt(2.0) * k * robot.leg_lengths(q) * rates / det[..., None]


def input_transform_714(q: ArrayLike, u: ArrayLike) -> FloatArray:
    """Generalized inputs ``v = diag(1/sqrt2, -1/2) P(q) u`` (corrected eq. (7.14)), shape (..., 2).

    With these, ``p_dot = (A v_1 + B v_2) p`` for ``p = q*`` (eq. (7.15)).
    """
    w = np.einsum("...ij,...j->...i", input_matrix_714(q), np.asarray(u, dtype=float))
    return w * np.array([_S, -0.5])


def inputs_from_leg_rates(robot: NS2UPSRobot, q: ArrayLike, leg_rates: ArrayLike) -> FloatArray:
    """``v`` from the leg rates: (7.13) followed by (7.14), shape (..., 2)."""
    return input_transform_714(q, input_transform_713(robot, q, leg_rates))


def leg_rates_from_inputs(robot: NS2UPSRobot, q: ArrayLike, v: ArrayLike) -> FloatArray:
    """Leg rates producing the generalized inputs ``v`` (the corrected eq. (8.2)), shape (..., 2).

    ``l_i_dot = omega . (b_i x g_i)`` (eq. (7.1)) with ``omega = -2 (v_1 u_A + v_2 z)``;
    algebraically the inverse of (7.14) then (7.13).
    """
    _k(robot)
    return robot.leg_rates(q, angular_velocity_of_inputs(v))
