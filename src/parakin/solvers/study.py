"""Forward kinematics of the Gough-Stewart platform in Study (soma) coordinates.

A pose ``x_base = p + R x_platform`` with unit quaternion ``q`` is the point
``(E, G)`` of ``P^7`` with ``E = q`` and ``G = p q / 2`` (quaternion product,
``p`` a pure quaternion); conversely ``p = 2 vec(G E*) / (E . E)``. The Study
quadric ``E . G = 0`` (the scalar part of ``G E*``) says that ``p`` is a pure
quaternion. Since

    (E . E) (p + R b - a) = (2 G + E b - a E) E*,

leg ``i`` (base point ``a_i``, platform point ``b_i``, length ``l_i``) is the
quadric

    w_i . w_i - l_i^2 E . E = 0,    w_i = K_i E + 2 G,    K_i = R(b_i) - L(a_i),

with ``L(u)``, ``R(u)`` the matrices of left and right multiplication by the
pure quaternion ``u``. Six leg quadrics and the Study quadric cut out 40
points for a general 6-6 platform (Husty, Mech. Mach. Theory 31(4), 1996;
Wampler, ASME J. Mech. Des. 118, 1996), plus the exceptional set ``E = 0``
(``G . G = 0``), on which every leg quadric reduces to ``4 G . G = 0``.
The affine patch ``c . E = 1`` (random complex ``c``) involves ``E`` only,
so the exceptional set is at infinity of the chart and never attracts a
path: the parameter homotopy tracks exactly the generic solutions.

Degenerate families (seed 000, thesis sec. 5.2: the 6-3 platform, "at most sixteen
end-effector poses correspond to a given set of limb lengths", Innocenti and
Parenti-Castelli) are the same equations with coincident points; they get
their own start systems. Canonical leg orders:

* ``6-3``: platform points 0=1, 2=3, 4=5; base points distinct (a 3-6
  platform is solved as the inverse 6-3);
* ``3-3`` (octahedral): base points 0=1, 2=3, 4=5; platform points 1=2, 3=4, 5=0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.solvers.homotopy import TrackerOptions, TrackResult, gamma_arc, track_paths

ComplexArray = NDArray[np.complex128]
FloatArray = NDArray[np.float64]

#: Generic number of isolated solutions of each family.
GENERIC_COUNT: dict[str, int] = {"6-6": 40, "6-3": 16, "3-3": 16}
#: Coincident (base, platform) point pairs of the canonical leg order of each family.
COINCIDENT_PAIRS: dict[str, tuple[tuple[tuple[int, int], ...], tuple[tuple[int, int], ...]]] = {
    "6-6": ((), ()),
    "6-3": ((), ((0, 1), (2, 3), (4, 5))),
    "3-3": (((0, 1), (2, 3), (4, 5)), ((1, 2), (3, 4), (5, 0))),
}


def _left_tensor() -> FloatArray:
    """Tensor T with ``(u * v)_r = sum_{k,c} T[r, k, c] u_k v_c`` (Hamilton product)."""
    T = np.zeros((4, 4, 4))
    table = {  # (k, c) -> (r, sign) for basis products e_k e_c
        (0, 0): (0, 1), (0, 1): (1, 1), (0, 2): (2, 1), (0, 3): (3, 1),
        (1, 0): (1, 1), (1, 1): (0, -1), (1, 2): (3, 1), (1, 3): (2, -1),
        (2, 0): (2, 1), (2, 1): (3, -1), (2, 2): (0, -1), (2, 3): (1, 1),
        (3, 0): (3, 1), (3, 1): (2, 1), (3, 2): (1, -1), (3, 3): (0, -1),
    }
    for (k, c), (r, sg) in table.items():
        T[r, k, c] = sg
    return T


_T = _left_tensor()


def quat_mul(p: ArrayLike, q: ArrayLike) -> ComplexArray:
    """Hamilton product of (possibly complex) scalar-first quaternions, batched."""
    return np.einsum("rkc,...k,...c->...r", _T, np.asarray(p), np.asarray(q))


def left_matrix(u: ArrayLike) -> ComplexArray:
    """Matrix ``L(u)`` with ``u * v = L(u) v``, shape (..., 4, 4)."""
    return np.einsum("rkc,...k->...rc", _T, np.asarray(u))


def right_matrix(u: ArrayLike) -> ComplexArray:
    """Matrix ``R(u)`` with ``v * u = R(u) v``, shape (..., 4, 4)."""
    return np.einsum("rkc,...c->...rk", _T, np.asarray(u))


def _pure(v: ArrayLike) -> ComplexArray:
    v = np.asarray(v)
    return np.concatenate([np.zeros(v.shape[:-1] + (1,), dtype=v.dtype), v], axis=-1)


def _conj(q: ComplexArray) -> ComplexArray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def pose_to_study(position: ArrayLike, quaternion: ArrayLike) -> ComplexArray:
    """Study parameters ``(E, G) = (q, p q / 2)`` of a pose, shape (..., 8)."""
    q = np.asarray(quaternion)
    return np.concatenate([q, 0.5 * quat_mul(_pure(position), q)], axis=-1)


def study_to_pose(x: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
    """Pose of Study parameters, scaled so that ``E . E = 1`` (bilinear, also for complex).

    Returns ``position`` (..., 3) and ``quaternion`` (..., 4), complex; a real
    pose comes back with zero imaginary parts whatever the complex scale of
    ``x``. The quaternion sign is fixed by ``Re(w) >= 0``.
    """
    x = np.asarray(x, dtype=complex)
    E, G = x[..., :4], x[..., 4:]
    nrm = np.sqrt(np.sum(E * E, axis=-1))[..., None]
    E, G = E / nrm, G / nrm
    flip = np.where(E[..., :1].real < 0, -1.0, 1.0)
    E, G = E * flip, G * flip
    position = 2.0 * quat_mul(G, _conj(E))[..., 1:]
    return position, E


def quat_matrix(q: ArrayLike) -> ComplexArray:
    """Rotation matrix of a quaternion with ``q . q = 1``; polynomial, so valid for complex ``q``."""
    q = np.asarray(q)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def leg_matrices(base_points: ArrayLike, platform_points: ArrayLike) -> ComplexArray:
    """``K_i = R(b_i) - L(a_i)`` of the leg quadrics (module docstring), shape (..., 6, 4, 4)."""
    return right_matrix(_pure(platform_points)) - left_matrix(_pure(base_points))


def leg_lengths_squared(x: ArrayLike, base_points: ArrayLike, platform_points: ArrayLike) -> ComplexArray:
    """``l_i^2 = w_i . w_i / E . E`` at Study parameters ``x`` (..., 8), shape (..., 6)."""
    x = np.asarray(x, dtype=complex)
    K = leg_matrices(base_points, platform_points)
    E, G = x[..., None, :4], x[..., None, 4:]
    w = np.einsum("...ij,...j->...i", K, E) + 2.0 * G
    return np.sum(w * w, axis=-1) / np.sum(E * E, axis=-1)


def _leg_bilinear(K: ComplexArray) -> ComplexArray:
    """``W_i = [K_i, 2 I]`` (..., 6, 4, 8), so that ``w_i = W_i x``."""
    eye2 = np.broadcast_to(2.0 * np.eye(4), K.shape)
    return np.concatenate([K, eye2], axis=-1)


def quadric_matrices(base_points: ArrayLike, platform_points: ArrayLike, leg_lengths_sq: ArrayLike) -> ComplexArray:
    """The 6 leg quadrics and the Study quadric as symmetric matrices, shape (..., 7, 8, 8)."""
    W = _leg_bilinear(leg_matrices(base_points, platform_points))
    l2 = np.asarray(leg_lengths_sq)
    Q = np.zeros(W.shape[:-3] + (7, 8, 8), dtype=complex)
    Q[..., :6, :, :] = np.einsum("...kri,...krj->...kij", W, W)
    Q[..., :6, :4, :4] -= l2[..., None, None] * np.eye(4)
    Q[..., 6, :4, 4:] = 0.5 * np.eye(4)
    Q[..., 6, 4:, :4] = 0.5 * np.eye(4)
    return Q


def parameter_coefficients(
    start: tuple[ArrayLike, ArrayLike, ArrayLike],
    target: tuple[ArrayLike, ArrayLike, ArrayLike],
    patch: ArrayLike,
) -> ComplexArray:
    """Coefficients ``Q[j]`` of the system along the straight line of parameters.

    The parameters ``(a, b, l^2)`` move as ``(1 - s) start + s target``; since
    ``K`` is linear in ``(a, b)``, every quadric is quadratic in ``s``:
    ``W(s)^T W(s) = W0^T W0 + s (W0^T dW + dW^T W0) + s^2 dW^T dW``. The eighth
    equation is the patch ``c . E - 1``. The matrices act on ``z = (x, 1)``, the
    form of :class:`~parakin.solvers.homotopy.QuadraticParameterHomotopy`.

    Returns
    -------
    ndarray, shape (3, 8, 9, 9), complex
    """
    a0, b0, l0 = (np.asarray(v, dtype=complex) for v in start)
    a1, b1, l1 = (np.asarray(v, dtype=complex) for v in target)
    W0 = _leg_bilinear(leg_matrices(a0, b0))
    dW = _leg_bilinear(leg_matrices(a1, b1)) - W0
    dW[..., 4:] = 0.0
    Q = np.zeros((3, 8, 9, 9), dtype=complex)
    Q[0, :6, :8, :8] = np.einsum("kri,krj->kij", W0, W0)
    cross = np.einsum("kri,krj->kij", W0, dW)
    Q[1, :6, :8, :8] = cross + np.swapaxes(cross, 1, 2)
    Q[2, :6, :8, :8] = np.einsum("kri,krj->kij", dW, dW)
    eye = np.eye(4)
    Q[0, :6, :4, :4] -= l0[:, None, None] * eye
    Q[1, :6, :4, :4] -= (l1 - l0)[:, None, None] * eye
    Q[0, 6, :4, 4:8] = Q[0, 6, 4:8, :4] = 0.5 * eye
    c = np.asarray(patch, dtype=complex)
    Q[0, 7, 8, :4] = Q[0, 7, :4, 8] = 0.5 * c
    Q[0, 7, 8, 8] = -1.0
    return Q


def study_system(x: ComplexArray, Q: ComplexArray, patch: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
    """Values and Jacobian of the 7 quadrics of :func:`quadric_matrices` plus the patch.

    Parameters
    ----------
    x : ndarray, shape (m, 8)
    Q : ndarray, shape (7, 8, 8) or (m, 7, 8, 8)
        Quadrics, possibly one set per point.
    patch : array_like, shape (4,) or (m, 4)
        Patch ``c . E = 1``, possibly one per point.

    Returns
    -------
    F : ndarray, shape (m, 8); J : ndarray, shape (m, 8, 8)
    """
    x = np.asarray(x)
    m = x.shape[0]
    c = np.broadcast_to(np.asarray(patch), (m, 4))
    Qx = np.einsum("...kij,mj->mki", Q, x) if Q.ndim == 3 else np.einsum("mkij,mj->mki", Q, x)
    F = np.concatenate([np.einsum("mki,mi->mk", Qx, x), np.sum(c * x[:, :4], axis=1, keepdims=True) - 1.0], axis=1)
    J = np.concatenate([2.0 * Qx, np.concatenate([c, np.zeros((m, 4))], axis=1)[:, None, :]], axis=1)
    return F, J


def leg_vectors(position: ArrayLike, quaternion: ArrayLike, base_points: ArrayLike, platform_points: ArrayLike) -> ComplexArray:
    """Leg vectors ``p + R b_i - a_i`` (inverse kinematics), shape (..., 6, 3)."""
    R = quat_matrix(quaternion)
    Rb = np.einsum("...ij,...kj->...ki", R, np.asarray(platform_points))
    return np.asarray(position)[..., None, :] + Rb - np.asarray(base_points)


def leg_length_residual(
    position: ArrayLike, quaternion: ArrayLike, base_points: ArrayLike, platform_points: ArrayLike, leg_lengths: ArrayLike
) -> FloatArray:
    """Max leg-length residual of poses (..., ) against the given lengths.

    For a real pose this is ``max_i | |v_i| - l_i |``; for a complex pose, where
    ``|v_i|`` is not defined, the first-order equivalent ``|v_i . v_i - l_i^2| / (2 l_i)``.
    """
    v = leg_vectors(position, quaternion, base_points, platform_points)
    lengths = np.asarray(leg_lengths, dtype=float)
    if np.isrealobj(v) or np.all(v.imag == 0):
        return np.max(np.abs(np.linalg.norm(v.real, axis=-1) - lengths), axis=-1)
    return np.max(np.abs(np.sum(v * v, axis=-1) - lengths**2) / (2.0 * lengths), axis=-1)


def study_leg_residual(x: ArrayLike, base_points: ArrayLike, platform_points: ArrayLike, leg_lengths: ArrayLike) -> FloatArray:
    """Max leg residual ``|w_i . w_i - l_i^2 E . E| / (2 l_i |E|^2)`` at Study parameters (..., 8).

    Equal to the leg-length residual ``| |v_i| - l_i |`` to first order at a real
    pose, and well defined at every complex solution, including those with
    ``E . E`` near 0 where the complex pose ``p = 2 vec(G E*) / E . E`` is
    ill-conditioned. ``|E|^2`` is the Hermitian norm.
    """
    x = np.asarray(x, dtype=complex)
    K = leg_matrices(base_points, platform_points)
    E, G = x[..., None, :4], x[..., None, 4:]
    w = np.einsum("...ij,...j->...i", K, E) + 2.0 * G
    lengths = np.asarray(leg_lengths, dtype=float)
    num = np.abs(np.sum(w * w, axis=-1) - lengths**2 * np.sum(E * E, axis=-1))
    return np.max(num / (2.0 * lengths * np.sum(np.abs(E) ** 2, axis=-1)), axis=-1)


def kinematic_condition(position: ArrayLike, quaternion: ArrayLike, base_points: ArrayLike, platform_points: ArrayLike) -> FloatArray:
    """2-norm condition number of the 6x6 Jacobian ``dl/d(p, omega)`` at poses (...,).

    Row ``i`` is ``[n_i, (R b_i) x n_i]`` with ``n_i`` the unit leg vector and
    ``omega`` the rotation increment in the base frame (``dl_i = n_i . (dp +
    omega x R b_i)``). Infinite at a singularity of the parallel robot.
    """
    R = quat_matrix(quaternion)
    Rb = np.einsum("...ij,...kj->...ki", R, np.asarray(platform_points))
    v = np.asarray(position)[..., None, :] + Rb - np.asarray(base_points)
    n = v / np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    J = np.concatenate([n, np.cross(Rb, n)], axis=-1)
    sv = np.linalg.svd(J, compute_uv=False)
    return sv[..., 0] / np.maximum(sv[..., -1], 1e-300)


@dataclass(frozen=True)
class FamilyLayout:
    """How a given robot maps onto a family with a stored start system.

    Attributes
    ----------
    family : str
        ``"6-6"``, ``"6-3"`` or ``"3-3"``.
    permutation : tuple of int
        Leg order that puts the coincidences in canonical position.
    inverted : bool
        True when base and platform swap roles (a 3-6 platform solved as 6-3).
    exact : bool
        False when the coincidence pattern is none of the families (solved as 6-6).
    """

    family: str
    permutation: tuple[int, ...]
    inverted: bool = False
    exact: bool = True


def _pairs(points: FloatArray, tol: float) -> list[list[int]]:
    """Classes of coincident points (indices), in order of first occurrence."""
    classes: list[list[int]] = []
    for i in range(points.shape[0]):
        for cls in classes:
            if np.linalg.norm(points[i] - points[cls[0]]) <= tol:
                cls.append(i)
                break
        else:
            classes.append([i])
    return classes


def detect_family(base_points: ArrayLike, platform_points: ArrayLike, tol: float = 1e-9) -> FamilyLayout:
    """Family of a Gough-Stewart platform from its coincident attachment points.

    Points closer than ``tol`` times the size of the robot coincide.
    """
    a = np.asarray(base_points, dtype=float)
    b = np.asarray(platform_points, dtype=float)
    scale = tol * max(1.0, float(np.max(np.abs(a))), float(np.max(np.abs(b))))
    ca, cb = _pairs(a, scale), _pairs(b, scale)
    ident = tuple(range(6))
    if len(ca) == 6 and len(cb) == 6:
        return FamilyLayout("6-6", ident)
    three_pairs = lambda c: len(c) == 3 and all(len(g) == 2 for g in c)  # noqa: E731
    if len(ca) == 6 and three_pairs(cb):
        return FamilyLayout("6-3", tuple(i for g in cb for i in g))
    if len(cb) == 6 and three_pairs(ca):
        return FamilyLayout("6-3", tuple(i for g in ca for i in g), inverted=True)
    if three_pairs(ca) and three_pairs(cb):
        partner_a = {i: j for g in ca for i, j in (g, g[::-1])}
        partner_b = {i: j for g in cb for i, j in (g, g[::-1])}
        order = [0]
        while len(order) < 6:
            step = partner_a if len(order) % 2 == 1 else partner_b
            nxt = step[order[-1]]
            if nxt in order:
                break
            order.append(nxt)
        if len(order) == 6 and partner_b[order[-1]] == order[0]:
            return FamilyLayout("3-3", tuple(order))
    return FamilyLayout("6-6", ident, exact=False)


def random_family_points(family: str, rng: np.random.Generator) -> tuple[ComplexArray, ComplexArray]:
    """Random complex base and platform points (6, 3) with the coincidences of ``family``."""
    if family not in GENERIC_COUNT:
        raise ValueError(f"family must be one of {sorted(GENERIC_COUNT)}, got {family!r}")

    def cplx(shape: tuple[int, ...]) -> ComplexArray:
        return rng.normal(size=shape) + 1j * rng.normal(size=shape)

    a, b = cplx((6, 3)), cplx((6, 3))
    pairs_a, pairs_b = COINCIDENT_PAIRS[family]
    for i, j in pairs_a:
        a[j] = a[i]
    for i, j in pairs_b:
        b[j] = b[i]
    return a, b


def random_study_point(patch: ArrayLike, rng: np.random.Generator) -> ComplexArray:
    """A random complex point of the Study quadric on the patch ``c . E = 1``, shape (8,)."""
    c = np.asarray(patch, dtype=complex)
    E = rng.normal(size=4) + 1j * rng.normal(size=4)
    E = E / np.sum(c * E)
    G = rng.normal(size=4) + 1j * rng.normal(size=4)
    G = G - np.sum(E * G) / np.sum(E * E) * E
    return np.concatenate([E, G])


def _cross(u: ComplexArray, v: ComplexArray) -> ComplexArray:
    """Cross product over the last axis (broadcast), cheaper than np.cross on small stacks."""
    u0, u1, u2 = u[..., 0], u[..., 1], u[..., 2]
    v0, v1, v2 = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0], axis=-1)


class StudyHomotopy:
    """Parameter homotopy of the Study-coordinate system, evaluated in structured form.

    ``H(x, t) = F(x; (1 - s) p0 + s p1)`` with ``s = gamma_arc(t, gamma)``,
    ``p = (a, b, l^2)`` and ``F`` the 6 leg quadrics, the Study quadric and the
    patch ``c . E = 1`` (module docstring). The leg quadric
    ``w . w - l^2 E . E`` with ``w = K(s) E + 2 G`` has the gradient
    ``(2 K^T w - 2 l^2 E, 4 w)`` and ``s``-derivative
    ``2 w . (dK E) - dl^2 E . E``, which costs a few 4x4 products per leg
    instead of the dense 9x9 quadrics of :func:`parameter_coefficients` (same
    system; the tests check one against the other).

    Parameters
    ----------
    start, target : tuple
        ``(base_points (..., 6, 3), platform_points (..., 6, 3), leg_lengths_sq (..., 6))``;
        a leading batch axis ``B`` tracks ``B`` instances at once.
    patch : array_like, shape (4,) or (B, 4)
    gamma : complex
    instance : array_like of int, shape (npaths,), optional
        Instance of each tracked path (required with a batch axis).
    predictor_order : int
        Number ``p >= 2`` of Taylor coefficients of the paths computed at each step
        by :meth:`predict` (the [p-1/1] Pade predictor).

    The object is also a :class:`~parakin.solvers.homotopy.PathPredictor`
    (:meth:`predict`, :meth:`system`, :meth:`values`): passed as
    ``track_paths(hom.evaluate, x0, predictor=hom)`` it replaces the RK4
    predictor (four evaluations per step) by the exact series of the path.
    """

    def __init__(
        self,
        start: tuple[ArrayLike, ArrayLike, ArrayLike],
        target: tuple[ArrayLike, ArrayLike, ArrayLike],
        patch: ArrayLike,
        gamma: complex = 1.0,
        instance: ArrayLike | None = None,
        predictor_order: int = 4,
    ) -> None:
        a0, b0, l0 = (np.asarray(v, dtype=complex) for v in start)
        a1, b1, l1 = (np.asarray(v, dtype=complex) for v in target)
        K0 = leg_matrices(a0, b0)
        dK = leg_matrices(a1, b1) - K0
        batch = np.broadcast_shapes(K0.shape[:-3], dK.shape[:-3], l0.shape[:-1], l1.shape[:-1])
        if len(batch) > 1:
            raise ValueError(f"at most one batch axis of instances is supported, got batch shape {batch}")
        nb = batch[0] if batch else 1
        self._K0 = np.broadcast_to(K0, (nb, 6, 4, 4))
        self._dK = np.broadcast_to(dK, (nb, 6, 4, 4))
        self._l0 = np.broadcast_to(l0, (nb, 6))
        self._dl = np.broadcast_to(l1 - l0, (nb, 6))
        self._c = np.broadcast_to(np.asarray(patch, dtype=complex), (nb, 4))
        if instance is None:
            if nb != 1:
                raise ValueError("instance is required when tracking a batch of instances")
            self._instance = None
        else:
            self._instance = np.asarray(instance, dtype=np.int64)
        self.gamma = complex(gamma)
        self.order = int(predictor_order)
        if self.order < 2:
            raise ValueError(f"predictor_order must be at least 2, got {predictor_order}")
        # Shared-instance operands: x @ _WT stacks K0 E + 2 G and dK E; w @ _BD stacks K0^T w and dK^T w.
        W0 = _leg_bilinear(self._K0[0]).reshape(24, 8)
        dW = np.concatenate([self._dK[0], np.zeros((6, 4, 4))], axis=-1).reshape(24, 8)
        self._WT = np.concatenate([W0, dW]).T.copy()
        eye6 = np.eye(6)
        bd0 = np.einsum("kl,kij->kilj", eye6, self._K0[0]).reshape(24, 24)
        bd1 = np.einsum("kl,kij->kilj", eye6, self._dK[0]).reshape(24, 24)
        self._BD = np.concatenate([bd0, bd1], axis=1)
        # Operands of :meth:`system`: [w, E] @ _LT = [2 K0^T w - 2 l0^2 E, 2 dK^T w - 2 dl^2 E].
        LT = np.zeros((28, 48), dtype=complex)
        LT[:24, :24] = 2.0 * bd0
        LT[:24, 24:] = 2.0 * bd1
        eye4 = np.eye(4)
        LT[24:, :24] = np.concatenate([-2.0 * self._l0[0, k] * eye4 for k in range(6)], axis=1)
        LT[24:, 24:] = np.concatenate([-2.0 * self._dl[0, k] * eye4 for k in range(6)], axis=1)
        self._LT = LT
        self._patch_row = np.concatenate([self._c[0], np.zeros(4)])
        self._half = np.array([0.5] * 7 + [1.0])
        self._unit7 = np.array([0.0] * 7 + [1.0])
        diff0, sum0 = a0 - b0, a0 + b0
        self._diff = np.broadcast_to(diff0, (nb, 6, 3))
        self._sum = np.broadcast_to(sum0, (nb, 6, 3))
        self._ddiff = np.broadcast_to(a1 - b1 - diff0, (nb, 6, 3))
        self._dsum = np.broadcast_to(a1 + b1 - sum0, (nb, 6, 3))

    def _leg_operators(
        self, s: ComplexArray, paths: NDArray[np.int64]
    ) -> tuple[Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]], ComplexArray, ComplexArray]:
        """``(apply, l^2(s), dl^2/ds)`` at parameter ``s`` (m,) for a batch of paths.

        ``apply(y)`` gives ``K(s) E + 2 G`` and ``dK E`` (m, 6, 4) for points ``y`` (m, 8).
        """
        m = s.shape[0]
        sc = s[:, None, None]
        if self._instance is None:
            WT = self._WT

            def apply(y: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
                W = np.dot(y, WT).reshape(m, 2, 6, 4)
                return W[:, 0] + sc * W[:, 1], W[:, 1]

            return apply, self._l0[0] + s[:, None] * self._dl[0], self._dl[0]
        idx = self._instance[paths]
        dd, du = self._ddiff[idx], self._dsum[idx]
        d = self._diff[idx] + sc * dd
        u = self._sum[idx] + sc * du

        def apply_many(y: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
            E0, Ev = y[:, None, :1], y[:, None, 1:4]
            w = np.empty((m, 6, 4), dtype=complex)
            w[..., 0] = (Ev * d).sum(axis=2)
            w[..., 1:] = _cross(Ev, u) - E0 * d
            w += 2.0 * y[:, None, 4:]
            dKE = np.empty((m, 6, 4), dtype=complex)
            dKE[..., 0] = (Ev * dd).sum(axis=2)
            dKE[..., 1:] = _cross(Ev, du) - E0 * dd
            return w, dKE

        return apply_many, self._l0[idx] + s[:, None] * self._dl[idx], self._dl[idx]

    def predict(
        self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64], Hx_inv: ComplexArray
    ) -> tuple[FloatArray, Callable[[FloatArray], ComplexArray]]:
        """Taylor-Pade predictor along the paths (``predictor.predict`` of :func:`track_paths`).

        The path ``x(s)`` through ``x = y_0`` at ``s_0 = s(t)`` has the Taylor
        series ``sum_k y_k sigma^k``, ``sigma = s - s_0``. Writing
        ``w = sum_k w_k sigma^k`` with ``w_k = K(s_0) E_k + 2 G_k + dK E_{k-1}``
        (``K`` is linear in ``s``), the coefficient of ``sigma^k`` of every
        equation is ``H_x y_k`` plus terms in ``y_0 .. y_{k-1}`` only:

            leg:   2 w_0 . dK E_{k-1} + sum_{0<i<k} w_i . w_{k-i}
                   - l^2(s_0) sum_{0<i<k} E_i . E_{k-i} - dl^2 sum_{i<k} E_i . E_{k-1-i},
            Study: sum_{0<i<k} E_i . G_{k-i},      patch: 0,

        so each order costs one product with ``H_x^{-1}`` (exact derivatives, no
        extra evaluation of the system). With ``p`` = :attr:`order` coefficients
        the prediction at ``sigma = s(t_new) - s_0`` is the ``[p-1/1]`` Pade
        approximant of each coordinate (``y_0 + ... `` over ``1 + beta sigma``,
        ``beta = -y_p / y_{p-1}``), which follows the growth of the path near a
        branch point far better than the series (as in HomotopyContinuation.jl,
        Timme 2021); where ``|beta sigma| >= 0.9`` (a pole in reach) the Taylor
        polynomial of degree ``p`` is used instead. Error ``O(sigma^(p+1))`` either way.
        """
        p = self.order
        m = x.shape[0]
        g = self.gamma
        s0, ds = gamma_arc(np.asarray(t, dtype=float), g)
        apply, l2, dl = self._leg_operators(s0, paths)
        Y = np.empty((p + 1, m, 8), dtype=complex)
        Y[0] = x
        E, G = Y[:, :, :4], Y[:, :, 4:]
        # w_0 .. w_p; while y_k is unknown, w_k holds its known part dK E_{k-1}, so that the
        # order-k coefficient of w . w without the H_x y_k term is one sum over all pairs.
        Wk = np.empty((p + 1, m, 6, 4), dtype=complex)
        Wk[0], b = apply(x)
        negR = np.zeros((m, 8, 1), dtype=complex)
        for k in range(1, p + 1):
            Wk[k] = b
            ww = np.einsum("imlc,imlc->ml", Wk[: k + 1], Wk[k::-1])
            ee0 = np.einsum("imc,imc->m", E[:k], E[k - 1 :: -1])  # order k-1 of E . E
            if k == 1:
                negR[:, :6, 0] = dl * ee0[:, None] - ww
            else:
                ee1 = np.einsum("imc,imc->m", E[1:k], E[k - 1 : 0 : -1])  # order k of E . E without y_k
                negR[:, :6, 0] = l2 * ee1[:, None] + dl * ee0[:, None] - ww
                negR[:, 6, 0] = np.einsum("imc,imc->m", E[1:k], G[k - 1 : 0 : -1])
                np.negative(negR[:, 6, 0], out=negR[:, 6, 0])
            np.matmul(Hx_inv, negR, out=Y[k, :, :, None])
            if k < p:
                a_k, b = apply(Y[k])
                Wk[k] += a_k
        # Distance to the nearest singularity of the path (the radius of convergence of the
        # series), from the growth of its coefficients: Domb-Sykes extrapolation of the ratio
        # |y_k| / |y_(k-1)| (exact for poles and square-root branch points), at least that ratio.
        nrm = np.sqrt(np.einsum("kmi,kmi->km", Y[p - 2 :].view(np.float64), Y[p - 2 :].view(np.float64)))
        r1, r0 = nrm[2] / nrm[1], nrm[1] / nrm[0]
        inv_rho = np.maximum(r1, p * r1 - (p - 1) * r0)
        # NaN (vanishing coefficients: a constant path) or no positive estimate: no bound.
        radius = np.where(inv_rho > 0, 1.0 / (inv_rho * np.abs(ds)), np.inf)

        def extrapolate(t_new: FloatArray) -> ComplexArray:
            """The ``[p-1/1]`` Pade approximant (or the Taylor polynomial) at ``t_new``."""
            sigma = (g * t_new / (1.0 + (g - 1.0) * t_new) - s0)[:, None]
            beta = -Y[p] / Y[p - 1]
            bs = beta * sigma
            A = Y[1:p] + beta * Y[: p - 1]  # numerator y_0 + sum_j (y_j + beta y_(j-1)) sigma^j, j < p
            num = A[p - 2]
            for j in range(p - 3, -1, -1):
                num = num * sigma + A[j]
            pade = (Y[0] + num * sigma) / (1.0 + bs)
            use = np.abs(bs) < 0.9  # False for NaN
            if np.all(use):
                return pade
            taylor = Y[p]
            for k in range(p - 1, -1, -1):
                taylor = taylor * sigma + Y[k]
            return np.where(use, pade, taylor)

        return radius, extrapolate

    def values(self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64]) -> ComplexArray:
        """``H`` only (``predictor.values`` of :func:`track_paths`), for chord Newton iterations."""
        if self._instance is not None:
            return self.evaluate(x, t, paths)[0]
        m = x.shape[0]
        g = self.gamma
        s = g * t / (1.0 + (g - 1.0) * t)  # gamma_arc without its derivative
        W = np.dot(x, self._WT)
        w = (W[:, :24] + s[:, None] * W[:, 24:]).reshape(m, 6, 4)
        E = x[:, :4]
        H = np.empty((m, 8), dtype=complex)
        l2 = self._l0[0] + s[:, None] * self._dl[0]
        H[:, :6] = np.einsum("mlc,mlc->ml", w, w) - l2 * np.einsum("mc,mc->m", E, E)[:, None]
        H[:, 6] = np.einsum("mc,mc->m", E, x[:, 4:])
        H[:, 7] = E @ self._c[0] - 1.0
        return H

    def system(self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64]) -> tuple[ComplexArray, ComplexArray]:
        """``H`` and ``H_x`` only (``predictor.system`` of :func:`track_paths`), cheaper than :meth:`evaluate`.

        Every equation but the patch is a quadratic form, so ``H = H_x x / 2``
        (Euler's identity), and the patch row gives ``H_7 = c . E - 1``.
        """
        if self._instance is not None:
            H, Hx, _ = self.evaluate(x, t, paths)
            return H, Hx
        m = x.shape[0]
        g = self.gamma
        sc = (g * t / (1.0 + (g - 1.0) * t))[:, None]  # gamma_arc without its derivative
        W = np.dot(x, self._WT)  # [K0 E + 2 G, dK E], (m, 48)
        w = W[:, :24] + sc * W[:, 24:]
        # [2 K0^T w - 2 l0^2 E, 2 dK^T w - 2 dl^2 E] from one product with [w, E].
        L = np.dot(np.concatenate([w, x[:, :4]], axis=1), self._LT)
        Hx = np.empty((m, 8, 8), dtype=complex)
        np.add(L[:, :24].reshape(m, 6, 4), (sc * L[:, 24:]).reshape(m, 6, 4), out=Hx[:, :6, :4])
        np.multiply(w.reshape(m, 6, 4), 4.0, out=Hx[:, :6, 4:])
        Hx[:, 6, :4] = x[:, 4:]
        Hx[:, 6, 4:] = x[:, :4]
        Hx[:, 7] = self._patch_row
        H = np.matmul(Hx, x[:, :, None])[:, :, 0] * self._half - self._unit7
        return H, Hx

    def evaluate(
        self, x: ComplexArray, t: FloatArray, paths: NDArray[np.int64]
    ) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
        """``H``, ``H_x``, ``H_t`` for a batch of paths (protocol of :func:`track_paths`)."""
        m = x.shape[0]
        E, G = x[:, :4], x[:, 4:]
        s, ds = gamma_arc(np.asarray(t, dtype=float), self.gamma)
        sc = s[:, None, None]
        if self._instance is None:
            # One instance: every product is a small dense one over the whole batch.
            W = np.dot(x, self._WT).reshape(m, 2, 6, 4)
            dKE = W[:, 1]
            w = W[:, 0] + sc * dKE
            KTw = np.dot(w.reshape(m, 24), self._BD).reshape(m, 2, 6, 4)
            KTw = KTw[:, 0] + sc * KTw[:, 1]
            l2 = self._l0[0] + s[:, None] * self._dl[0]
            dl = self._dl[0]
            c = self._c[0]
        else:
            # Many instances: with d = a - b and u = a + b (pure quaternions), K E = E b - a E is
            # (Ev . d, -E0 d + Ev x u) and K^T w = a w - w b is (-wv . d, w0 d + u x wv), which
            # needs 2 x 18 parameters per path instead of gathering two 6x4x4 blocks.
            idx = self._instance[paths]
            dd, du = self._ddiff[idx], self._dsum[idx]
            d = self._diff[idx] + sc * dd
            u = self._sum[idx] + sc * du
            E0, Ev = E[:, None, :1], E[:, None, 1:]
            w = np.empty((m, 6, 4), dtype=complex)
            w[..., 0] = (Ev * d).sum(axis=2)
            w[..., 1:] = _cross(Ev, u) - E0 * d
            w += 2.0 * G[:, None, :]
            KTw = np.empty((m, 6, 4), dtype=complex)
            KTw[..., 0] = -(w[..., 1:] * d).sum(axis=2)
            KTw[..., 1:] = w[..., :1] * d + _cross(u, w[..., 1:])
            dKE = np.empty((m, 6, 4), dtype=complex)
            dKE[..., 0] = (Ev * dd).sum(axis=2)
            dKE[..., 1:] = _cross(Ev, du) - E0 * dd
            l2 = self._l0[idx] + s[:, None] * self._dl[idx]
            dl = self._dl[idx]
            c = self._c[idx]
        EE = (E * E).sum(axis=1)[:, None]
        H = np.empty((m, 8), dtype=complex)
        H[:, :6] = (w * w).sum(axis=2) - l2 * EE
        H[:, 6] = (E * G).sum(axis=1)
        H[:, 7] = (c * E).sum(axis=1) - 1.0
        Hx = np.zeros((m, 8, 8), dtype=complex)
        Hx[:, :6, :4] = 2.0 * (KTw - l2[:, :, None] * E[:, None, :])
        Hx[:, :6, 4:] = 4.0 * w
        Hx[:, 6, :4] = G
        Hx[:, 6, 4:] = E
        Hx[:, 7, :4] = c
        Ht = np.zeros((m, 8), dtype=complex)
        Ht[:, :6] = ds[:, None] * (2.0 * (w * dKE).sum(axis=2) - dl * EE)
        return H, Hx, Ht


def track_between(
    start: tuple[ArrayLike, ArrayLike, ArrayLike],
    target: tuple[ArrayLike, ArrayLike, ArrayLike],
    patch: ArrayLike,
    x0: ArrayLike,
    gamma: complex = 1.0,
    options: TrackerOptions | None = None,
) -> TrackResult:
    """Parameter homotopy from the solutions ``x0`` of ``start`` to ``target``.

    ``start`` and ``target`` are ``(base_points, platform_points, leg_lengths_sq)``
    with the same coincidence pattern; the parameters move on the straight
    line between them, traversed along the gamma arc (:func:`gamma_arc`).
    """
    hom = StudyHomotopy(start, target, patch, gamma)
    return track_paths(hom.evaluate, np.asarray(x0, dtype=complex), options, predictor=hom)
