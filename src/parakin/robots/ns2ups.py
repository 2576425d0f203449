"""The nS-2UPS non-holonomic parallel orienting robot (thesis ch. 7).

A platform fixed to a sphere centred at the origin is oriented by two prismatic
legs ``a_i -> b_i = R b_i^e`` (U joint on the base, S joint on the platform);
a disk rolling without slipping on the sphere forbids any rotation about the
base-fixed unit vector ``r_hat`` (thesis eq. (7.2)). The spatial angular
velocity ``omega`` (``dR/dt = [omega]x R``) therefore satisfies
``J omega = (l1_dot, l2_dot, 0)`` with ``J`` of eq. (7.3).

The state is the unit quaternion ``q`` (scalar first) of the platform
orientation, ``R = quat_to_matrix(q)`` of eq. (7.9). The robot is the driftless
control system ``q_dot = G(q) u`` with ``u`` the two leg rates
(:meth:`NS2UPSRobot.control_vector_fields`) and the actuator map ``q -> (l1, l2)``
(:meth:`NS2UPSRobot.actuator_coordinates`). Everything is batched over leading axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.geometry import quat_multiply, quat_to_matrix, matrix_to_quat, rot_z
from parakin.geometry.pose import Pose, TaskSpace
from parakin.robots.protocols import RobotKind, describe_header

FloatArray = NDArray[np.float64]

__all__ = [
    "NS2UPSRobot",
    "SingularityMeasures",
    "SINGULARITY_TYPES",
    "from_design",
    "bilinear_design",
    "example_design",
    "workspace_example_design",
]

#: Labels returned by :meth:`NS2UPSRobot.classify_singularity` (thesis sec. 7.6.2).
SINGULARITY_TYPES = ("regular", "I", "II", "III-a", "III-b", "III-c", "III-d")


def _quats(q: ArrayLike, name: str = "q") -> FloatArray:
    arr = np.asarray(q, dtype=float)
    if arr.ndim < 1 or arr.shape[-1] != 4:
        raise ValueError(f"{name} must have shape (..., 4) (scalar-first quaternions), got shape {arr.shape}")
    return arr


def _unit(v: FloatArray) -> FloatArray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        return v / n


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.sum(a * b, axis=-1)


@dataclass(frozen=True)
class SingularityMeasures:
    """Distance-to-singularity measures of ``J`` (eq. (7.3)) at a batch of orientations.

    ``det`` is ``det J``, ``inverse_condition`` is ``sigma_min / sigma_max``
    (2-norm, in [0, 1]; 0 at a singularity), ``sigma_min`` the smallest
    singular value of ``J``.
    """

    det: FloatArray
    inverse_condition: FloatArray
    sigma_min: FloatArray


@dataclass(frozen=True, eq=False)
class NS2UPSRobot:
    """An nS-2UPS orienting robot (thesis sec. 7.2, Fig. 7.1 right).

    Parameters
    ----------
    base_points : array_like, shape (2, 3)
        ``a_i``, the U-joint centres on the base (base frame, sphere centre at
        the origin).
    platform_points : array_like, shape (2, 3)
        ``b_i^e``, the S-joint centres in the platform frame.
    r_hat : array_like, shape (3,)
        Direction about which the rolling disk forbids rotation (normalised here).
    strokes : array_like, shape (2, 2)
        ``(min, max)`` leg length of each leg.
    cone_half_angle : float
        Half-aperture (rad) of the working cone of each U and S joint, measured
        from the leg direction at ``reference_orientation`` (thesis sec. 7.6.3:
        a 70 degree cone, i.e. 35 degrees).
    reference_orientation : array_like, shape (4,)
        Pose at which all four joints are centred in their cones.
    characteristic_length : float, optional
        Length ``L`` that makes ``J`` dimensionless: its first two rows
        ``b_i x g_i`` are lengths, the third (``r_hat``) is not, so the measures
        of :meth:`singularity_measures` use ``diag(1/L, 1/L, 1) J``. Default
        (0): the base radius, the mean ``|a_i|``. The thesis normalises
        ``|a_i| = 1`` and works with ``J`` itself; this default reproduces its
        condition numbers for any unit of length.
    description, reference : str
        Free text of the robot file (shown by ``parakin robots`` / ``show``).
    source : dict
        How the file gave the geometry (e.g. the design parameters of sec. 7.6),
        added to :meth:`describe`.
    """

    base_points: FloatArray
    platform_points: FloatArray
    r_hat: FloatArray
    strokes: FloatArray
    cone_half_angle: float
    reference_orientation: FloatArray
    name: str = "ns2ups"
    architecture: str = "ns2ups"
    units: str = "aul"
    characteristic_length: float = 0.0
    description: str = ""
    reference: str = ""
    source: dict[str, Any] = field(default_factory=dict)
    kind: RobotKind = field(default=RobotKind.NON_HOLONOMIC)
    task_space: TaskSpace = field(default=TaskSpace.SO3)

    def __post_init__(self) -> None:
        checks = {"base_points": (2, 3), "platform_points": (2, 3), "r_hat": (3,), "strokes": (2, 2),
                  "reference_orientation": (4,)}
        arrays = {}
        for key, shape in checks.items():
            arr = np.array(getattr(self, key), dtype=float)
            if arr.shape != shape or not np.all(np.isfinite(arr)):
                raise ValueError(f"{key} must be a finite array of shape {shape}, got {arr.shape}")
            arrays[key] = arr
        n = np.linalg.norm(arrays["r_hat"])
        if n < 1e-12:
            raise ValueError("r_hat must be a non-zero direction")
        arrays["r_hat"] = arrays["r_hat"] / n
        nq = np.linalg.norm(arrays["reference_orientation"])
        if nq < 1e-12:
            raise ValueError("reference_orientation must be a non-zero quaternion")
        arrays["reference_orientation"] = arrays["reference_orientation"] / nq
        if np.any(arrays["strokes"][:, 0] >= arrays["strokes"][:, 1]) or np.any(arrays["strokes"] < 0):
            raise ValueError(f"strokes must be rows (min, max) with 0 <= min < max, got {arrays['strokes'].tolist()}")
        if np.any(np.linalg.norm(np.cross(arrays["base_points"][0], arrays["base_points"][1])) < 1e-12):
            raise ValueError("base_points a_1 and a_2 must not be parallel (thesis sec. 7.6.2)")
        angle = float(self.cone_half_angle)
        if not 0.0 < angle <= np.pi:
            raise ValueError(f"cone_half_angle must be in (0, pi], got {self.cone_half_angle!r}")
        object.__setattr__(self, "cone_half_angle", angle)
        length = float(self.characteristic_length)
        if length == 0.0:
            length = float(np.mean(np.linalg.norm(arrays["base_points"], axis=-1)))
        if not np.isfinite(length) or length <= 0.0:
            raise ValueError(f"characteristic_length must be a positive length, got {self.characteristic_length!r}")
        object.__setattr__(self, "characteristic_length", length)
        for key, arr in arrays.items():
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)

    # ------------------------------------------------------------------ protocol
    @property
    def dof(self) -> int:
        return 3

    @property
    def n_actuators(self) -> int:
        return 2

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description of the geometry and limits (SI units; the ``parakin show`` payload)."""
        out: dict[str, Any] = {
            **describe_header(self, self.units),
            "actuators": self.n_actuators,
            "base_points": self.base_points.tolist(),
            "platform_points": self.platform_points.tolist(),
            "r_hat": self.r_hat.tolist(),
            "strokes": {"min": self.strokes[:, 0].tolist(), "max": self.strokes[:, 1].tolist()},
            "cone_half_angle": self.cone_half_angle,
            "reference_orientation": {"quaternion": self.reference_orientation.tolist()},
            "characteristic_length": self.characteristic_length,
        }
        out.update(self.source)
        return out

    # ---------------------------------------------------------------- kinematics
    def platform_points_world(self, q: ArrayLike) -> FloatArray:
        """``b_i = R b_i^e`` in the base frame, shape (..., 2, 3) (thesis sec. 7.2.1)."""
        R = quat_to_matrix(_quats(q))
        return np.einsum("...jk,ik->...ij", R, self.platform_points)

    def leg_vectors(self, q: ArrayLike) -> FloatArray:
        """``b_i - a_i``, shape (..., 2, 3)."""
        return self.platform_points_world(q) - self.base_points

    def leg_lengths(self, q: ArrayLike) -> FloatArray:
        """``l_i = ||R b_i^e - a_i||``, shape (..., 2) (thesis sec. 7.2.1 and 8.6.4)."""
        return np.linalg.norm(self.leg_vectors(q), axis=-1)

    def actuator_coordinates(self, state: ArrayLike) -> FloatArray:
        """Actuator coordinates of a state: the two leg lengths, shape (..., 2)."""
        return self.leg_lengths(state)

    def leg_directions(self, q: ArrayLike) -> FloatArray:
        """``g_i = (b_i - a_i) / l_i``, shape (..., 2, 3)."""
        return _unit(self.leg_vectors(q))

    def unscaled_jacobian(self, q: ArrayLike) -> FloatArray:
        """``M = (a_1 x R b_1^e, a_2 x R b_2^e, r_hat)^T``, shape (..., 3, 3).

        The matrix of eq. (7.4) without its diagonal factor:
        ``J = diag(1/l_1, 1/l_2, 1) M``, so ``det M = l_1 l_2 det J``.
        """
        b = self.platform_points_world(q)
        rows = np.cross(self.base_points, b)
        r = np.broadcast_to(self.r_hat, rows.shape[:-2] + (1, 3))
        return np.concatenate([rows, r], axis=-2)

    def jacobian(self, q: ArrayLike) -> FloatArray:
        """``J = (b_1 x g_1, b_2 x g_2, r_hat)^T`` of thesis eq. (7.3), shape (..., 3, 3).

        ``J omega = (l1_dot, l2_dot, 0)`` for the spatial angular velocity ``omega``.
        """
        b = self.platform_points_world(q)
        g = _unit(b - self.base_points)
        rows = np.cross(b, g)
        r = np.broadcast_to(self.r_hat, rows.shape[:-2] + (1, 3))
        return np.concatenate([rows, r], axis=-2)

    def k_matrix(self, q: ArrayLike) -> FloatArray:
        """``K = M^{-1} [[1, 0], [0, 1], [0, 0]]`` of thesis eq. (7.6), shape (..., 3, 2).

        ``omega = K (l_1 l1_dot, l_2 l2_dot)`` (eq. (7.5)). Written with the
        cross-product form of the inverse, ``M^{-1} = [m2 x m3, m3 x m1, m1 x m2] / det M``,
        so a singular orientation gives inf/nan entries rather than an exception.
        """
        M = self.unscaled_jacobian(q)
        return self._first_two_inverse_columns(M)

    @staticmethod
    def _first_two_inverse_columns(M: FloatArray) -> FloatArray:
        m1, m2, m3 = M[..., 0, :], M[..., 1, :], M[..., 2, :]
        det = _dot(m1, np.cross(m2, m3))
        with np.errstate(divide="ignore", invalid="ignore"):
            cols = np.stack([np.cross(m2, m3), np.cross(m3, m1)], axis=-1) / det[..., None, None]
        return cols

    def angular_velocity(self, q: ArrayLike, leg_rates: ArrayLike) -> FloatArray:
        """Spatial angular velocity from leg rates, ``omega = J^{-1} (l1_dot, l2_dot, 0)``, shape (..., 3).

        The result satisfies ``omega . r_hat = 0`` (thesis eqs. (7.2), (7.3)).
        """
        rates = np.asarray(leg_rates, dtype=float)
        if rates.ndim < 1 or rates.shape[-1] != 2:
            raise ValueError(f"leg_rates must have shape (..., 2), got shape {rates.shape}")
        Jinv = self._first_two_inverse_columns(self.jacobian(q))
        return np.einsum("...ij,...j->...i", Jinv, rates)

    def leg_rates(self, q: ArrayLike, omega: ArrayLike, atol: float = 1e-9) -> FloatArray:
        """Leg rates of an allowed angular velocity, ``l_i_dot = omega . (b_i x g_i)`` (eq. (7.1)), shape (..., 2).

        Raises
        ------
        ValueError
            If some ``omega`` violates the rolling constraint ``omega . r_hat = 0``
            (eq. (7.2)) by more than ``atol * max(1, |omega|)``.
        """
        w = np.asarray(omega, dtype=float)
        if w.ndim < 1 or w.shape[-1] != 3:
            raise ValueError(f"omega must have shape (..., 3), got shape {w.shape}")
        violation = np.abs(w @ self.r_hat) > atol * np.maximum(1.0, np.linalg.norm(w, axis=-1))
        if np.any(violation):
            raise ValueError("omega has a component along r_hat, which the rolling disk forbids (eq. (7.2))")
        J = self.jacobian(q)
        return np.einsum("...ij,...j->...i", J[..., :2, :], w)

    def control_vector_fields(self, state: ArrayLike) -> FloatArray:
        """``G(q)`` of ``q_dot = G(q) u`` with ``u`` the leg rates, shape (..., 4, 2).

        Column ``i`` is ``(1/2) (0, omega_i) * q`` (Hamilton product, spatial
        angular velocity) with ``omega_i = J^{-1} e_i`` the angular velocity per
        unit rate of leg ``i`` (eqs. (7.3), (7.5)).
        """
        q = _quats(state, "state")
        Jinv = self._first_two_inverse_columns(self.jacobian(q))
        w = np.moveaxis(Jinv, -1, -2)  # (..., 2, 3)
        pure = np.concatenate([np.zeros(w.shape[:-1] + (1,)), w], axis=-1)
        qdot = 0.5 * quat_multiply(pure, q[..., None, :])
        return np.moveaxis(qdot, -2, -1)

    # ------------------------------------------------------------- singularities
    def homogenised_jacobian(self, q: ArrayLike, characteristic_length: float | None = None) -> FloatArray:
        """``diag(1/L, 1/L, 1) J`` with ``J`` of eq. (7.3), shape (..., 3, 3): every entry dimensionless.

        ``L`` is ``characteristic_length`` (default: the robot's). For the
        thesis designs (``|a_i| = 1``) and the default ``L`` it equals ``J``.
        """
        L = self.characteristic_length if characteristic_length is None else float(characteristic_length)
        if not np.isfinite(L) or L <= 0.0:
            raise ValueError(f"characteristic_length must be a positive length, got {characteristic_length!r}")
        return self.jacobian(q) * np.array([1.0 / L, 1.0 / L, 1.0])[:, None]

    def condition_number(self, q: ArrayLike, characteristic_length: float | None = None) -> FloatArray:
        """2-norm condition number of the homogenised ``J`` (eq. (7.3)); inf at a singularity (sec. 7.6.2)."""
        s = np.linalg.svd(self.homogenised_jacobian(q, characteristic_length), compute_uv=False)
        with np.errstate(divide="ignore"):
            return s[..., 0] / s[..., -1]

    def singularity_measures(self, q: ArrayLike, characteristic_length: float | None = None) -> SingularityMeasures:
        """``det``, inverse condition number and ``sigma_min`` of the homogenised ``J`` (eq. (7.3)).

        ``det = det J / L^2`` has the sign of ``det J``; its zeros are the
        singularities of sec. 7.6.2. The inverse condition number is
        ``sigma_min / sigma_max`` in [0, 1] (0 at a singularity).
        """
        J = self.homogenised_jacobian(q, characteristic_length)
        s = np.linalg.svd(J, compute_uv=False)
        with np.errstate(divide="ignore", invalid="ignore"):
            ic = np.where(s[..., 0] > 0, s[..., -1] / s[..., 0], 0.0)
        return SingularityMeasures(det=np.linalg.det(J), inverse_condition=ic, sigma_min=s[..., -1])

    def singularity_report(self, pose: Pose, characteristic_length: float | None = None) -> dict[str, Any]:
        """The ``parakin singularity`` payload at one orientation (``pose`` of task space SO(3)).

        ``"measures"``: ``determinant``, ``inverse_condition`` and
        ``min_singular_value`` of ``diag(1/L, 1/L, 1) J`` (eq. (7.3)),
        ``characteristic_length`` ``L``, ``type`` (:meth:`classify_singularity`,
        sec. 7.6.2: ``"regular"``, ``"I"``, ``"II"``, ``"III-a"`` ... ``"III-d"``)
        and ``condition_number``; also the ``leg_lengths`` at the pose.
        """
        if pose.shape != ():
            raise ValueError(f"singularity_report needs a single pose, got batch shape {pose.shape}")
        q = pose.quaternion
        m = self.singularity_measures(q, characteristic_length)
        L = self.characteristic_length if characteristic_length is None else float(characteristic_length)
        ic = float(m.inverse_condition)
        measures = {
            "determinant": float(m.det),
            "inverse_condition": ic,
            "min_singular_value": float(m.sigma_min),
            "condition_number": 1.0 / ic if ic > 0 else None,
            "characteristic_length": L,
            "type": str(self.classify_singularity(q)),
        }
        return {"measures": measures, "leg_lengths": self.leg_lengths(q).tolist()}

    def classify_singularity(self, q: ArrayLike, tol: float = 1e-6) -> NDArray[np.str_]:
        """Type of singularity at each orientation (thesis sec. 7.6.2), one of :data:`SINGULARITY_TYPES`.

        With ``n_i = a_i x b_i / |a_i x b_i|`` (the normals that swivel in the
        plane ``Pi_i`` normal to ``a_i``): Type I if ``a_i || b_i`` (``n_i``
        undefined); otherwise singular when ``n_1, n_2, r_hat`` are coplanar
        (``|n_1 . (n_2 x r_hat)| < tol``), Type III-a if ``n_1 || n_2``, III-b if
        ``n_1 || r_hat``, III-c if ``n_2 || r_hat``, III-d if all three are
        parallel, and Type II for a coplanar triple with no two parallel.
        """
        b = self.platform_points_world(q)
        c = np.cross(self.base_points, b)
        scale = np.linalg.norm(self.base_points, axis=-1) * np.linalg.norm(self.platform_points, axis=-1)
        type1 = np.any(np.linalg.norm(c, axis=-1) < tol * scale, axis=-1)
        n = _unit(c)
        n1, n2 = n[..., 0, :], n[..., 1, :]
        r = self.r_hat
        with np.errstate(invalid="ignore"):
            coplanar = np.abs(_dot(n1, np.cross(n2, r))) < tol
            p12 = np.linalg.norm(np.cross(n1, n2), axis=-1) < tol
            p1r = np.linalg.norm(np.cross(n1, r), axis=-1) < tol
            p2r = np.linalg.norm(np.cross(n2, r), axis=-1) < tol
        labels = np.select(
            [type1, coplanar & p12 & p1r, coplanar & p12, coplanar & p1r, coplanar & p2r, coplanar],
            ["I", "III-d", "III-a", "III-b", "III-c", "II"],
            default="regular",
        )
        return labels

    # ------------------------------------------------------------------- limits
    def joint_cone_angles(self, q: ArrayLike) -> FloatArray:
        """Angles (rad) of the four joints from their centred directions, shape (..., 4).

        Order: U joint of leg 1, U joint of leg 2 (base side: angle between
        ``g_i`` and ``g_i`` at the reference pose), S joint of leg 1, S joint of
        leg 2 (platform side: the same angle measured in the platform frame,
        ``R^T g_i`` against its reference value), thesis sec. 7.6.3.
        """
        q = _quats(q)
        g = self.leg_directions(q)
        g_ref = self.leg_directions(self.reference_orientation)
        R = quat_to_matrix(q)
        R_ref = quat_to_matrix(self.reference_orientation)
        g_body = np.einsum("...kj,...ik->...ij", R, g)
        g_body_ref = np.einsum("kj,ik->ij", R_ref, g_ref)
        cos = np.concatenate([_dot(g, g_ref), _dot(g_body, g_body_ref)], axis=-1)
        return np.arccos(np.clip(cos, -1.0, 1.0))

    def within_strokes(self, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether each leg length lies in its stroke, shape (..., 2)."""
        l = self.leg_lengths(q)
        return (l >= self.strokes[:, 0]) & (l <= self.strokes[:, 1])

    def within_joint_cones(self, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether each of the four joints lies in its cone, shape (..., 4) (order of :meth:`joint_cone_angles`)."""
        return self.joint_cone_angles(q) <= self.cone_half_angle

    # --------------------------------------------------- (e, gamma) representation
    def _platform_frame(self) -> FloatArray:
        """Body frame ``[u_m, u_d, u_m x u_d]`` (columns) of the midpoint and b1->b2 directions."""
        m = self.platform_points.sum(axis=0)
        if np.linalg.norm(m) < 1e-12:
            raise ValueError("b_1^e + b_2^e = 0: the midpoint direction e of sec. 7.6.1 is undefined")
        u_m = m / np.linalg.norm(m)
        d = self.platform_points[1] - self.platform_points[0]
        d = d - (d @ u_m) * u_m
        u_d = d / np.linalg.norm(d)
        return np.stack([u_m, u_d, np.cross(u_m, u_d)], axis=-1)

    @staticmethod
    def _horizontal(e: FloatArray) -> FloatArray:
        """``z x e / |z x e|``; at ``e = z`` (the representation's singularity) the x axis is used."""
        c = np.cross([0.0, 0.0, 1.0], e)
        n = np.linalg.norm(c, axis=-1, keepdims=True)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(n > 1e-12, c / n, np.array([1.0, 0.0, 0.0]))

    def orientation_from_midpoint(self, ex: ArrayLike, ey: ArrayLike, gamma: ArrayLike) -> FloatArray:
        """Quaternion of the orientation ``(e_x, e_y, gamma)`` of thesis sec. 7.6.1, shape (...,4).

        ``e`` (with ``e_z = +sqrt(1 - e_x^2 - e_y^2)``) is the unit vector to the
        midpoint of ``b_1 b_2``; at ``gamma = 0`` the segment ``b_1 b_2`` is
        horizontal, along ``z x e``; ``gamma`` rotates it about ``e``
        (right-handed). Undefined at ``e = z`` (the representation's singularity).
        """
        ex, ey, gamma = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (ex, ey, gamma)))
        rho2 = ex**2 + ey**2
        if np.any(rho2 > 1.0 + 1e-12):
            raise ValueError("(e_x, e_y) must lie in the unit disk")
        e = np.stack([ex, ey, np.sqrt(np.clip(1.0 - rho2, 0.0, None))], axis=-1)
        d0 = self._horizontal(e)
        t = np.cross(e, d0)
        cg, sg = np.cos(gamma)[..., None], np.sin(gamma)[..., None]
        d = cg * d0 + sg * t
        world = np.stack([e, d, np.cross(e, d)], axis=-1)
        R = world @ self._platform_frame().T
        return matrix_to_quat(R)

    def midpoint_representation(self, q: ArrayLike) -> FloatArray:
        """``(e_x, e_y, gamma)`` of orientations (inverse of :meth:`orientation_from_midpoint`), shape (..., 3)."""
        R = quat_to_matrix(_quats(q))
        F = self._platform_frame()
        e = R @ F[:, 0]
        d = R @ F[:, 1]
        d0 = self._horizontal(e)
        gamma = np.arctan2(_dot(d, np.cross(e, d0)), _dot(d, d0))
        return np.stack([e[..., 0], e[..., 1], gamma], axis=-1)


def design_points(alpha: float, beta: float, k: float, base_radius: float = 1.0) -> tuple[FloatArray, FloatArray]:
    """``(a_i, b_i^e)`` of the design parametrisation of thesis sec. 7.6 (Fig. 7.4), shapes (2, 3).

    ``a_1 = base_radius (1, 0, 0)``, ``a_2 = Rz(alpha) a_1``, ``b_1^e = k a_1``,
    ``b_2^e = Rz(beta) b_1^e`` (the thesis takes ``base_radius = 1``).
    """
    if not np.isfinite(k) or k <= 0.0:
        raise ValueError(f"k must be positive, got {k!r}")
    if not np.isfinite(base_radius) or base_radius <= 0.0:
        raise ValueError(f"base_radius must be positive, got {base_radius!r}")
    a1 = np.array([base_radius, 0.0, 0.0])
    b1 = k * a1
    return np.stack([a1, rot_z(alpha) @ a1]), np.stack([b1, rot_z(beta) @ b1])


def default_reference_orientation(robot: NS2UPSRobot) -> FloatArray:
    """Reference pose of the joint cones when none is given (the thesis names none for its examples).

    ``(e_x, e_y, gamma) = (0.5 cos phi, 0.5 sin phi, 0)`` in the representation
    of sec. 7.6.1, ``phi`` the azimuth of ``b_1^e + b_2^e`` (``beta / 2`` for
    the design parametrisation): the platform tilted 60 degrees up from the base
    plane, inside the well-conditioned region ``e_z > 0.6`` found for
    ``r_hat = z`` (sec. 7.6.2).
    """
    m = robot.platform_points.sum(axis=0)
    phi = float(np.arctan2(m[1], m[0])) if np.hypot(m[0], m[1]) > 1e-12 else 0.0
    return robot.orientation_from_midpoint(0.5 * np.cos(phi), 0.5 * np.sin(phi), 0.0)


def from_design(
    alpha: float,
    beta: float,
    k: float,
    r_hat: ArrayLike,
    strokes: ArrayLike = ((0.5, 1.0), (0.5, 1.0)),
    cone_half_angle: float = np.deg2rad(35.0),
    reference_orientation: ArrayLike | None = None,
    name: str = "ns2ups",
    **kwargs: Any,
) -> NS2UPSRobot:
    """Robot of the design parameters ``(alpha, beta, k, r_hat)`` of thesis sec. 7.6 (Fig. 7.4).

    Points from :func:`design_points` (``|a_i| = 1``); the default reference pose
    of the joint cones is :func:`default_reference_orientation`. Further keyword
    arguments (``description``, ``characteristic_length``, ...) go to
    :class:`NS2UPSRobot`.
    """
    a, b = design_points(alpha, beta, k)
    robot = NS2UPSRobot(a, b, np.asarray(r_hat, dtype=float), np.asarray(strokes, dtype=float),
                        cone_half_angle, np.array([1.0, 0.0, 0.0, 0.0]), name=name, **kwargs)
    if reference_orientation is None:
        reference_orientation = default_reference_orientation(robot)
    return replace(robot, reference_orientation=np.asarray(reference_orientation, dtype=float))


def bilinear_design(k: float = 0.5) -> NS2UPSRobot:
    """The special arrangement of thesis sec. 7.3 / 8.2 with a bilinear model.

    ``a_1 = (1,0,0)``, ``a_2 = (0,1,0)``, ``b_i^e = k a_i``,
    ``r_hat = (1/sqrt2, 1/sqrt2, 0)``. The thesis gives no strokes or joint
    cones for it, so none are imposed: the strokes are the geometric range
    ``[1 - k, 1 + k]`` that every orientation satisfies (the sec. 8.2 example
    spans 0.57 to 1.18 and the thesis only remarks that few actuators have such
    a stroke) and the cones are unlimited (half-angle pi). The catalog robot
    ``ns2ups-bilinear`` is this design.
    """
    return from_design(np.pi / 2, np.pi / 2, k, [1.0, 1.0, 0.0], strokes=((1.0 - k, 1.0 + k), (1.0 - k, 1.0 + k)),
                       cone_half_angle=np.pi, name="ns2ups-bilinear")


def example_design() -> NS2UPSRobot:
    """The robot of the thesis example, sec. 8.6 (Fig. 8.3).

    ``a_1 = (1,0,0)``, ``a_2 = (0,1,0)``, ``b_1^e = (0.5,0,0)``,
    ``b_2^e = (0,0.5,0)``, ``r_hat = z``. The thesis gives no strokes for this
    example; the strokes ``[0.5, 1.0]`` of the sec. 7.6.3 workspace example
    (same ``k`` and base points) and its 70 degree joint cones are used.
    """
    return from_design(np.pi / 2, np.pi / 2, 0.5, [0.0, 0.0, 1.0], name="ns2ups")


def workspace_example_design(r_hat: ArrayLike = (0.0, 0.0, 1.0)) -> NS2UPSRobot:
    """The workspace example of thesis sec. 7.6: ``k = 0.5, alpha = pi/2, beta = pi/4``.

    ``r_hat = (1,1,1)/sqrt3`` gives Fig. 7.5, ``z`` Fig. 7.6 and 7.8-7.10,
    ``(0.1, 0.1, sqrt(0.6))`` Fig. 7.7 (normalised here). Strokes ``[0.5, 1]``
    and 70 degree joint cones as in sec. 7.6.3.
    """
    return from_design(np.pi / 2, np.pi / 4, 0.5, r_hat, name="ns2ups-workspace-example")


# The robot-file schema lives in its own module (it needs the designs above); importing it
# registers the ``ns2ups`` architecture, so importing this module is enough to load robot files.
from parakin.robots import ns2ups_file as _ns2ups_file  # noqa: E402,F401
