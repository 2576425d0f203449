"""The unreduced velocity system of a mechanism: a smooth singularity measure.

Seed 003 sec. VI traces the false positives and negatives of the Jacobian to
the *elimination* of the redundant passive variables (inverting H_i in
eq. (20), N in eq. (11), H in eq. (37)).  The unreduced system keeps every
unknown: with the actuators locked, the velocity equations of all joints of a
:class:`~parakin.analysis.bodies.Mechanism` are

    joint between bodies A and B at centre c (rates theta_k, unit axes u_k):
        v_B(c) - v_A(c) = 0                                 (d rows)
        omega_B - omega_A - sum_k theta_k u_k = 0            (1 or 3 rows)
    bar (locked prismatic actuator) from point p of A to q of B:
        (p - q)^T (v_A(p) - v_B(q)) / |p - q| = 0            (1 row)

with ``v_X(x) = v_X + omega_X x (x - r_X)`` the velocity of point x of body X
(twist taken at the body's own centroid r_X), the ground twist zero, and the
rates of a spherical joint on the three coordinate axes.  The unknowns are
all moving-body twists and all passive joint rates; a bar eliminates only the
leg's own angles, which are always determined by its end velocities (the
leg has non-zero length).  The matrix K has a non-trivial kernel exactly when
the locked mechanism has an instantaneous motion -- at every
forward-kinematic singularity, including those where only a redundant
passive part moves, and nowhere else (as long as the model has no idle
freedoms such as the spin of an SPS leg modelled as a body).

Units are removed by multiplying angular velocities and joint rates by the
mechanism's length scale L, then every column and then every row is scaled
to unit 2-norm.  The measures are the smallest singular value
``sigma_min(K)`` and the inverse condition number ``sigma_min / sigma_max``
(0 if K has more columns than rows).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from parakin.analysis.bodies import Mechanism

__all__ = ["UnreducedMeasures", "UnreducedSystem", "unreduced_measures", "unreduced_system"]


@dataclass(frozen=True)
class UnreducedSystem:
    """The normalised unreduced velocity matrix and the meaning of its columns.

    Attributes
    ----------
    matrix : ndarray, shape (rows, cols)
    columns : tuple of str
        ``"body:vx"``, ``"body:wz"``, ``"joint k (kind @ point):rate i"``.
    rows : tuple of str
    """

    matrix: NDArray[np.float64]
    columns: tuple[str, ...]
    rows: tuple[str, ...]


@dataclass(frozen=True)
class UnreducedMeasures:
    """Smallest singular value and inverse condition number of the unreduced system."""

    inverse_condition: float
    min_singular_value: float
    shape: tuple[int, int]


def _cross_matrix(r: NDArray[np.float64]) -> NDArray[np.float64]:
    """[r]_x such that [r]_x w = r x w."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def unreduced_system(mechanism: Mechanism, *, normalize: bool = True) -> UnreducedSystem:
    """Build the unreduced velocity matrix K of a mechanism with locked actuators.

    See the module docstring for the equations.  Columns: the twists
    ``(v, L omega)`` of every moving body at its centroid, then ``L theta``
    for every passive joint rate.  Rows: joint equations, then bars.
    """
    d = mechanism.dimension
    L = mechanism.length_scale
    nw = 1 if d == 2 else 3
    tw = d + nw
    moving = [b for b in mechanism.bodies if b != mechanism.ground]
    col0 = {b: k * tw for k, b in enumerate(moving)}
    refs = {
        b: np.mean([mechanism.points[p] for p in pts], axis=0) if pts else np.zeros(d)
        for b, pts in mechanism.bodies.items()
    }
    columns: list[str] = []
    comp = ["vx", "vy", "vz"][:d] + (["w"] if d == 2 else ["wx", "wy", "wz"])
    for b in moving:
        columns += [f"{b}:{c}" for c in comp]
    rates = []
    for k, j in enumerate(mechanism.joints):
        if d == 2:
            axes = [np.ones(1)]
        elif j.kind == "spherical":
            axes = list(np.eye(3))
        else:
            axes = [mechanism.axes[a] for a in j.axes]
        rates.append(axes)
        columns += [f"joint {k} ({j.kind} @ {j.point}):rate {i}" for i in range(len(axes))]
    ncols = len(columns)
    blocks: list[NDArray[np.float64]] = []
    rows: list[str] = []

    def point_velocity_block(body: str, x: NDArray[np.float64], sign: float, out: NDArray[np.float64]) -> None:
        """Add sign * d(v_body(x))/d(unknowns) into out (d rows)."""
        if body == mechanism.ground:
            return
        c = col0[body]
        out[:, c : c + d] += sign * np.eye(d)
        r = (x - refs[body]) / L
        if d == 2:
            # omega E r with E the 90-degree rotation.
            out[:, c + d] += sign * np.array([-r[1], r[0]])
        else:
            # omega x r = -[r]_x omega
            out[:, c + d : c + tw] += -sign * _cross_matrix(r)

    rate_col = len(moving) * tw
    for k, j in enumerate(mechanism.joints):
        c = mechanism.points[j.point]
        lin = np.zeros((d, ncols))
        point_velocity_block(j.body_b, c, 1.0, lin)
        point_velocity_block(j.body_a, c, -1.0, lin)
        ang = np.zeros((nw, ncols))
        for body, sign in ((j.body_b, 1.0), (j.body_a, -1.0)):
            if body != mechanism.ground:
                ang[:, col0[body] + d : col0[body] + tw] += sign * np.eye(nw)
        for i, u in enumerate(rates[k]):
            ang[:, rate_col + i] = -u
        rate_col += len(rates[k])
        blocks += [lin, ang]
        rows += [f"joint {k} ({j.kind} @ {j.point}):v{i}" for i in range(d)]
        rows += [f"joint {k} ({j.kind} @ {j.point}):w{i}" for i in range(nw)]
    owner = mechanism.point_owners
    for k, bar in enumerate(mechanism.bars):
        p, q = mechanism.points[bar.point_a], mechanism.points[bar.point_b]
        vel = np.zeros((d, ncols))
        point_velocity_block(owner[bar.point_a], p, 1.0, vel)
        point_velocity_block(owner[bar.point_b], q, -1.0, vel)
        u = (p - q) / np.linalg.norm(p - q)
        blocks.append((u @ vel)[None, :])
        rows.append(f"bar {k} ({bar.point_a}-{bar.point_b})")
    mat = np.vstack(blocks) if blocks else np.zeros((0, ncols))
    if normalize and mat.size:
        cn = np.linalg.norm(mat, axis=0)
        mat = mat / np.where(cn > 0, cn, 1.0)
        rn = np.linalg.norm(mat, axis=1)
        mat = mat / np.where(rn > 0, rn, 1.0)[:, None]
    return UnreducedSystem(mat, tuple(columns), tuple(rows))


def unreduced_measures(system: UnreducedSystem | Mechanism | NDArray[np.float64]) -> UnreducedMeasures:
    """``sigma_min`` and ``sigma_min / sigma_max`` of the unreduced system.

    Accepts a mechanism (the system is built with normalisation), an
    :class:`UnreducedSystem`, or a matrix (batched over leading axes is not
    needed here: one configuration).
    """
    if isinstance(system, Mechanism):
        mat = unreduced_system(system).matrix
    elif isinstance(system, UnreducedSystem):
        mat = system.matrix
    else:
        mat = np.asarray(system, dtype=float)
        if mat.ndim != 2:
            raise ValueError(f"system: expected a 2-D matrix, got shape {mat.shape}")
    r, c = mat.shape
    if c == 0:
        raise ValueError("system: the unreduced system has no unknowns")
    s = np.linalg.svd(mat, compute_uv=False)
    smin = float(s[c - 1]) if r >= c else 0.0
    smax = float(s[0]) if s.size else 0.0
    return UnreducedMeasures(smin / smax if smax > 0 else 0.0, smin, (r, c))
