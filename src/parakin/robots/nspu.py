"""The under-actuated 3-nSPU robot: kinetostatics, statics and singularities (thesis ch. 5-6).

Three limbs join the frame to the platform. Limb ``i`` has a non-holonomic
spherical pair (nS) at ``A_i`` on the frame -- a sphere whose rotation about the
roller-plane normal ``r_i`` is forbidden by a rolling contact --, an actuated
prismatic pair of length ``l_i`` along the unit vector ``g_i``, and a universal
joint (U) at ``B_i`` on the platform, with limb-side axis ``w3_i`` and
platform-side axis ``w4_i``. Three leg rates drive a six-dimensional pose along
the paths the rollers allow (thesis sec. 5.2, Fig. 5.2).

Every function is a pure function of the pose ``(p, R)`` (``p`` of shape
(..., 3), ``R`` of shape (..., 3, 3)), batched over leading axes, and written
with operations that are complex-analytic (no ``abs``, no conjugation), so that
derivatives can be taken by the complex-step method
(:mod:`parakin.analysis.controllability`, :mod:`parakin.planning.endogenous`).

Lengths are in the unit of the design (the thesis example of sec. 5.3 uses an
"arbitrary unit of length", aul); nothing in the formulas depends on the unit
except the characteristic length used to make measures dimensionless.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from typing import Annotated, Literal

from pydantic import Field

from parakin.geometry.pose import Pose, TaskSpace
from parakin.model import registry
from parakin.model.errors import RobotFileError
from parakin.model.schema import Point3, RobotFile
from parakin.robots.protocols import RobotKind, describe_header

Array = NDArray[Any]

__all__ = ["NSPURobot", "LimbGeometry", "example_design"]


def _normalize(v: Array) -> Array:
    """Unit vector along the last axis, complex-analytic (sqrt of the sum of squares)."""
    return v / np.sqrt(np.sum(v * v, axis=-1, keepdims=True))


def _dot(a: Array, b: Array) -> Array:
    return np.sum(a * b, axis=-1)


def _cross(a: Array, b: Array) -> Array:
    """Cross product along the last axis (np.cross is several times slower on small batches)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _pose_arrays(p: ArrayLike, R: ArrayLike) -> tuple[Array, Array]:
    p = np.asarray(p)
    R = np.asarray(R)
    if p.ndim < 1 or p.shape[-1] != 3:
        raise ValueError(f"p must have shape (..., 3), got shape {p.shape}")
    if R.ndim < 2 or R.shape[-2:] != (3, 3):
        raise ValueError(f"R must have shape (..., 3, 3), got shape {R.shape}")
    return p, R


@dataclass(frozen=True)
class LimbGeometry:
    """Per-limb vectors at a pose, each of shape (..., 3, 3) with the limb on axis -2.

    ``b`` U-joint centres, ``g`` unit limb axes, ``w4`` platform-side U axes,
    ``w3`` limb-side U axes, ``h = w3 x w4``, ``r`` roller-plane normals,
    ``s`` of eq. (5.10); ``length`` (..., 3) the limb lengths ``l_i``.
    """

    b: Array
    g: Array
    w3: Array
    w4: Array
    h: Array
    r: Array
    s: Array
    length: Array


@dataclass(frozen=True, eq=False)
class NSPURobot:
    """A 3-nSPU robot: immutable description plus pure functions of the pose.

    Parameters
    ----------
    base_points : (3, 3) array
        ``a_i``, the sphere centres in the frame (rows).
    roller_normals : (3, 3) array
        ``r_i``, unit normals of the plane through the roller axis and the sphere
        centre (frame coordinates); normalised on construction.
    platform_points : (3, 3) array
        ``b_i^e``, the U-joint centres in the platform frame.
    platform_axes : (3, 3) array
        ``w4_i^e``, the platform-side U axes in the platform frame; normalised.
    characteristic_length : float, optional
        Length that makes the angular columns of ``M`` commensurate with the
        linear ones (see :meth:`singularity_measures`); default: the mean
        distance of the base points from their centroid (39.7 aul for the
        thesis example, of the order of the leg lengths and of the lever arms
        that appear in ``K`` and ``J``).
    """

    base_points: Array
    roller_normals: Array
    platform_points: Array
    platform_axes: Array
    characteristic_length: float = 0.0
    name: str = "3nspu"
    architecture: str = "3-nspu"
    units: str = "aul"
    description: str = ""
    reference: str = ""
    kind: RobotKind = field(default=RobotKind.NON_HOLONOMIC)
    task_space: TaskSpace = field(default=TaskSpace.SE3)

    def __post_init__(self) -> None:
        arrays = {}
        for key in ("base_points", "roller_normals", "platform_points", "platform_axes"):
            arr = np.array(getattr(self, key), dtype=float)
            if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
                raise ValueError(f"{key} must be a finite (3, 3) array (one row per limb), got shape {arr.shape}")
            arrays[key] = arr
        for key in ("roller_normals", "platform_axes"):
            norms = np.linalg.norm(arrays[key], axis=-1, keepdims=True)
            if np.any(norms < 1e-12):
                raise ValueError(f"{key} has a zero row; each row must be a direction")
            arrays[key] = arrays[key] / norms
        for key, arr in arrays.items():
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        length = float(self.characteristic_length)
        if length == 0.0:
            centroid = arrays["base_points"].mean(axis=0)
            length = float(np.linalg.norm(arrays["base_points"] - centroid, axis=-1).mean())
        if not np.isfinite(length) or length <= 0.0:
            raise ValueError(f"characteristic_length must be positive, got {self.characteristic_length!r}")
        object.__setattr__(self, "characteristic_length", length)

    # ------------------------------------------------------------------ protocol
    @property
    def dof(self) -> int:
        return 6

    @property
    def n_actuators(self) -> int:
        return 3

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description of the geometry."""
        return {
            **describe_header(self, self.units),
            "actuators": self.n_actuators,
            "characteristic_length": self.characteristic_length,
            "base_points": self.base_points.tolist(),
            "roller_normals": self.roller_normals.tolist(),
            "platform_points": self.platform_points.tolist(),
            "platform_axes": self.platform_axes.tolist(),
        }

    def singularity_report(self, pose: Pose, characteristic_length: float | None = None) -> dict[str, Any]:
        """The CLI's ``singularity`` payload at one pose: ``"measures"`` with ``det_M``, ``det_S``,
        ``det_Q``, ``normalised``, ``inverse_condition`` and ``characteristic_length``.

        ``characteristic_length`` overrides the robot's (see :meth:`singularity_measures`).
        """
        robot = self
        if characteristic_length is not None:
            from dataclasses import replace

            robot = replace(self, characteristic_length=characteristic_length)
        m = robot.singularity_measures(pose.position, pose.rotation)
        out: dict[str, Any] = {k: float(m[k]) for k in ("det_M", "det_S", "det_Q", "normalised", "inverse_condition")}
        out["characteristic_length"] = robot.characteristic_length
        return {"measures": out}

    # --------------------------------------------------------------- kinematics
    def limb_geometry(self, p: ArrayLike, R: ArrayLike) -> LimbGeometry:
        """Limb vectors at the pose (thesis eqs. (5.1) and (5.10)).

        ``w3_i = normalize(g_i x w4_i)``: the limb-side U axis is fixed to the
        limb perpendicular to its axis and, being a U joint, perpendicular to
        ``w4_i``. Its sign does not matter: flipping ``w3_i`` flips ``h_i``,
        hence ``s_i`` and the whole ``i``-th row of ``[S J]`` (both terms of
        (5.14) are linear in ``h_i``); the constraint (5.9) ``= 0`` is unchanged,
        and so are the motions, the forces ``tau`` (only ``tau_perp_i`` and the
        row of ``M`` change sign) and the zero set of ``det M``, whose sign alone
        flips. The convention is continuous except where ``g_i || w4_i``, a
        set of codimension 2 in pose space.
        """
        p, R = _pose_arrays(p, R)
        Rt = np.swapaxes(R, -1, -2)
        b = p[..., None, :] + self.platform_points @ Rt
        w4 = self.platform_axes @ Rt
        d = b - self.base_points
        length = np.sqrt(np.sum(d * d, axis=-1))
        g = d / length[..., None]
        w3 = _normalize(_cross(g, w4))
        h = _cross(w3, w4)
        r = np.broadcast_to(self.roller_normals, g.shape)
        hr = _cross(h, r)
        s = hr - _dot(g, hr)[..., None] * g
        return LimbGeometry(b=b, g=g, w3=w3, w4=w4, h=h, r=r, s=s, length=length)

    def actuator_coordinates(self, p: ArrayLike, R: ArrayLike) -> Array:
        """Leg lengths ``l_i = |b_i - a_i|``, shape (..., 3) (thesis eq. (5.1))."""
        return self.limb_geometry(p, R).length

    def blocks(self, p: ArrayLike, R: ArrayLike) -> tuple[Array, Array, Array, Array]:
        """The blocks ``G, K, S, J`` of eqs. (5.12)-(5.15), each (..., 3, 3).

        Row ``i``: ``G = g_i``, ``K = (b_i - p) x g_i``, ``S = s_i``,
        ``J = (b_i - p) x s_i - l_i (r_i . g_i) h_i``.
        """
        p, R = _pose_arrays(p, R)
        lg = self.limb_geometry(p, R)
        arm = lg.b - p[..., None, :]
        G = lg.g
        K = _cross(arm, lg.g)
        S = lg.s
        J = _cross(arm, lg.s) - (lg.length * _dot(lg.r, lg.g))[..., None] * lg.h
        return G, K, S, J

    def kinematic_matrix(self, p: ArrayLike, R: ArrayLike) -> Array:
        """``M = [[G, K], [S, J]]`` of eq. (5.11), shape (..., 6, 6).

        ``M @ (p_dot, omega) = (l_dot, 0)``: the first three rows are the leg
        rates (5.8), the last three the roller constraints (5.9); ``omega`` is
        the platform angular velocity in the frame (``R_dot = [omega]x R``).
        """
        G, K, S, J = self.blocks(p, R)
        top = np.concatenate([G, K], axis=-1)
        bottom = np.concatenate([S, J], axis=-1)
        return np.concatenate([top, bottom], axis=-2)

    def control_vector_fields(self, p: ArrayLike, R: ArrayLike) -> Array:
        """``[E; F]``, the first three columns of ``M^-1`` (thesis eqs. (6.3)-(6.4)), (..., 6, 3).

        The driftless system ``p_dot = E u``, ``R_dot = [F u]x R`` with
        ``u = l_dot``. Undefined (infinite) at type-II singularities (det M = 0).
        """
        M = self.kinematic_matrix(p, R)
        rhs = np.zeros(M.shape[:-2] + (6, 3), dtype=M.dtype)
        rhs[..., :3, :] = np.eye(3)
        return np.linalg.solve(M, rhs)

    def feedback_matrix(self, p: ArrayLike, R: ArrayLike) -> Array:
        """``u = G S^-1 (J - S G^-1 K) v``, the feedback (6.6), shape (..., 3, 3).

        Equal to ``G S^-1 J - K = -Q`` (eq. (5.27)); it needs only ``S``
        invertible (the ``G^-1`` cancels), so it is computed in that form.
        """
        G, K, S, J = self.blocks(p, R)
        return G @ np.linalg.solve(S, J) - K

    def feedback_vector_fields(self, p: ArrayLike, R: ArrayLike) -> Array:
        """Fields of the feedback-transformed system (6.7), shape (..., 6, 3).

        ``p_dot = S^-1 J v``, ``omega = -v`` (``R_dot = -[v]x R``): smooth
        wherever ``det S != 0``, including at type-II singularities.
        """
        _, _, S, J = self.blocks(p, R)
        top = np.linalg.solve(S, J)
        bottom = np.broadcast_to(-np.eye(3), top.shape).astype(top.dtype)
        return np.concatenate([top, bottom], axis=-2)

    def twist_from_leg_rates(self, p: ArrayLike, R: ArrayLike, leg_rates: ArrayLike) -> Array:
        """Platform twist ``(p_dot, omega)`` (..., 6) from leg rates by eq. (6.3)."""
        return np.einsum("...ij,...j->...i", self.control_vector_fields(p, R), np.asarray(leg_rates))

    def limb_rotations(self, p: ArrayLike, R: ArrayLike) -> Array:
        """Orientation of each limb body, columns ``(g_i, w3_i, g_i x w3_i)``, shape (..., 3, 3, 3).

        Used to verify the roller constraint independently of (5.11): the limb's
        angular velocity ``unskew(dR_i/dt R_i^T)`` must be orthogonal to ``r_i``.
        """
        lg = self.limb_geometry(p, R)
        return np.stack([lg.g, lg.w3, _cross(lg.g, lg.w3)], axis=-1)

    # ------------------------------------------------------------------ statics
    def statics(self, p: ArrayLike, R: ArrayLike, force: ArrayLike, moment: ArrayLike) -> dict[str, Array]:
        """Joint loads that balance an external wrench (thesis eqs. (5.16)-(5.25)).

        ``(f_ext, m_ext) = -M^T (tau, tau_perp)`` (5.25) is solved for the
        actuator forces ``tau`` and the passive shear forces ``tau_perp``; then
        ``f_b_i = tau_i g_i + tau_perp_i s_i`` (5.19), the U-joint torque
        ``m_h_i = -l_i tau_perp_i (r_i . g_i)`` (5.20) and the roller torque
        ``m_r_i = l_i tau_perp_i (h_i . g_i)`` (5.21). ``m_ext`` is taken about
        the platform point ``P`` at ``p``.

        Returns
        -------
        dict
            ``tau``, ``tau_perp``, ``m_h``, ``m_r`` of shape (..., 3) and
            ``f_b`` (force of the platform on each limb at ``B_i``) (..., 3, 3).
        """
        lg = self.limb_geometry(p, R)
        M = self.kinematic_matrix(p, R)
        wrench = np.concatenate(np.broadcast_arrays(np.asarray(force), np.asarray(moment)), axis=-1)
        loads = np.linalg.solve(np.swapaxes(M, -1, -2), -wrench[..., None])[..., 0]
        tau, tau_perp = loads[..., :3], loads[..., 3:]
        f_b = tau[..., None] * lg.g + tau_perp[..., None] * lg.s
        m_h = -lg.length * tau_perp * _dot(lg.r, lg.g)
        m_r = lg.length * tau_perp * _dot(lg.h, lg.g)
        return {"tau": tau, "tau_perp": tau_perp, "f_b": f_b, "m_h": m_h, "m_r": m_r}

    # ------------------------------------------------------------ singularities
    def singularity_measures(self, p: ArrayLike, R: ArrayLike) -> dict[str, Array]:
        """Type-II singularity measures (thesis sec. 5.2.3), each of shape (...).

        * ``det_M``: eq. (5.26), in length^3 (columns 4-6 of ``M`` carry a length).
        * ``det_S = s_1 . s_2 x s_3`` and ``det_Q`` with ``Q = K - G S^-1 J``
          (eqs. (5.27)-(5.28)); ``det_M = -det_S det_Q`` (moving the three
          ``S`` rows on top is an odd permutation). ``det_Q`` is NaN where
          ``det_S`` vanishes to rounding.
        * ``det_G = g_1 . g_2 x g_3``.
        * ``normalised``: the Hadamard ratio of ``M_n = M diag(1, 1, 1, 1/L,
          1/L, 1/L)`` with ``L`` = :attr:`characteristic_length`,
          ``det M_n / prod_i |row_i(M_n)|``; dimensionless, signed, in [-1, 1],
          zero exactly at type-II singularities, +-1 when the rows are
          orthogonal. Complex-analytic, so usable in gradient-based planners.
        * ``inverse_condition``: ``sigma_min / sigma_max`` of ``M_n`` (real
          inputs only), in [0, 1].
        """
        G, K, S, J = self.blocks(p, R)
        M = np.concatenate([np.concatenate([G, K], -1), np.concatenate([S, J], -1)], -2)
        det_M = np.linalg.det(M)
        det_S = np.linalg.det(S)
        det_G = np.linalg.det(G)
        L = self.characteristic_length
        Mn = np.concatenate([M[..., :3], M[..., 3:] / L], axis=-1)
        row_norms = np.sqrt(np.sum(Mn * Mn, axis=-1))
        normalised = np.linalg.det(Mn) / np.prod(row_norms, axis=-1)
        s_scale = np.prod(np.sqrt(np.sum(S * S, axis=-1)), axis=-1)
        regular = np.abs(det_S) > 1e-12 * np.maximum(np.abs(s_scale), 1e-300)
        S_safe = np.where(regular[..., None, None], S, np.eye(3))
        det_Q = np.linalg.det(K - G @ np.linalg.solve(S_safe, J))
        det_Q = np.where(regular, det_Q, np.nan)
        out = {"det_M": det_M, "det_S": det_S, "det_Q": det_Q, "det_G": det_G, "normalised": normalised}
        if not np.iscomplexobj(M):
            sv = np.linalg.svd(Mn, compute_uv=False)
            out["inverse_condition"] = sv[..., -1] / sv[..., 0]
        return out

    def singularity_conditions(self, p: ArrayLike, R: ArrayLike, tol: float = 1e-9) -> dict[str, Array]:
        """The geometric special cases of thesis sec. 5.2.3 (real poses), each (...) or (..., 3).

        * ``s_norm`` (..., 3): ``|s_i|``; ``det S = 0`` when some ``s_i = 0``
          (case a) or the ``s_i`` are coplanar (case b).
        * ``h_parallel_r`` (..., 3): case (a.1), ``h_i || r_i`` (the U axes
          parallel to the roller plane).
        * ``limb_on_plane_intersection`` (..., 3): case (a.2), ``s_i = 0`` with
          ``h_i`` not parallel to ``r_i`` (the limb axis is the intersection of
          the roller plane and the U plane).
        * ``limb_in_roller_plane`` (..., 3): ``r_i . g_i = 0``.
        * ``S_zero``: all ``h_i || r_i``; then ``det M = det G det J`` with
          ``det J = -l_1 l_2 l_3 prod(r_i . g_i) h_1 . h_2 x h_3``, returned as
          ``det_M_S_zero`` (meaningful only where ``S_zero``).
        * ``G_coplanar``, ``h_coplanar``: the factors of that product vanish.
        """
        lg = self.limb_geometry(p, R)
        s_norm = np.linalg.norm(lg.s, axis=-1)
        hxr = np.linalg.norm(_cross(lg.h, lg.r), axis=-1)
        h_par = hxr < tol
        det_G = np.linalg.det(lg.g)
        det_h = np.linalg.det(lg.h)
        rg = _dot(lg.r, lg.g)
        det_J_special = -np.prod(lg.length * rg, axis=-1) * det_h
        return {
            "s_norm": s_norm,
            "h_parallel_r": h_par,
            "limb_on_plane_intersection": (s_norm < tol) & ~h_par,
            "limb_in_roller_plane": np.abs(rg) < tol,
            "S_zero": np.all(h_par, axis=-1),
            "G_coplanar": np.abs(det_G) < tol,
            "h_coplanar": np.abs(det_h) < tol,
            "det_M_S_zero": det_G * det_J_special,
        }


def example_design() -> NSPURobot:
    """The 3-nSPU of thesis sec. 5.3 (Fig. 5.4 and its table), lengths in aul.

    ``A_i`` (``B_i``) at the vertices of equilateral triangles of circumradius
    39.7 (11.76) centred at ``O`` (``P``), with ``A_3``, ``B_3`` on the negative
    x axis; ``r_i = w4_i^e`` point radially outward at 45 degrees above the
    triangle plane. Here it is built exactly from the text; the printed table
    truncates the unit vectors to three decimals (norm 0.9995) and has two
    slips (a_1x = 19.84 for 19.85; b_1, b_2 at 11.766 from P, not 11.76): see
    :mod:`parakin.examples.nspu`.
    """
    phi = np.deg2rad([-60.0, 60.0, 180.0])
    radial = np.stack([np.cos(phi), np.sin(phi), np.zeros(3)], axis=-1)
    tilt = (radial + np.array([0.0, 0.0, 1.0])) / np.sqrt(2.0)
    return NSPURobot(
        base_points=39.7 * radial,
        roller_normals=tilt,
        platform_points=11.76 * radial,
        platform_axes=tilt,
        name="3nspu",
    )


# ---------------------------------------------------------------------- robot files


class NSPUFile(RobotFile):
    """Schema of a ``3-nspu`` robot file (thesis sec. 5.2.1): one row per limb.

    ``base_points`` are the sphere centres ``a_i`` (frame), ``roller_normals`` the
    ``r_i`` (frame; normalised on load), ``platform_points`` the U-joint centres
    ``b_i^e`` and ``platform_axes`` the platform-side U axes ``w4_i^e`` (platform
    frame; normalised). ``characteristic_length`` defaults to the mean distance of
    the base points from their centroid.
    """

    architecture: Literal["3-nspu"]
    base_points: Annotated[list[Point3], Field(min_length=3, max_length=3)]
    roller_normals: Annotated[list[Point3], Field(min_length=3, max_length=3)]
    platform_points: Annotated[list[Point3], Field(min_length=3, max_length=3)]
    platform_axes: Annotated[list[Point3], Field(min_length=3, max_length=3)]
    characteristic_length: float | None = Field(default=None, gt=0.0)


def build(desc: NSPUFile) -> NSPURobot:
    """The robot of a validated ``3-nspu`` file (lengths converted with the file's unit)."""
    ls = desc.length_scale()
    try:
        return NSPURobot(
            base_points=np.asarray(desc.base_points) * ls,
            roller_normals=np.asarray(desc.roller_normals),
            platform_points=np.asarray(desc.platform_points) * ls,
            platform_axes=np.asarray(desc.platform_axes),
            characteristic_length=(desc.characteristic_length or 0.0) * ls,
            name=desc.name,
            units=desc.units.length,
            description=desc.description,
            reference=desc.reference,
        )
    except ValueError as exc:
        raise RobotFileError(desc.name, [("", str(exc), ...)]) from None


registry.register("3-nspu", NSPUFile, build, "under-actuated 3-nSPU (non-holonomic spherical joints, thesis ch. 5-6)")
