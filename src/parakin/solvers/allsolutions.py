"""All assembly modes of a Gough-Stewart platform: every forward-kinematics solution.

:func:`forward_kinematics_all` tracks the generic number of paths (40 for the
6-6 platform, 16 for the 6-3 and octahedral 3-3 ones) of a parameter
homotopy in Study coordinates (:mod:`parakin.solvers.study`) from the shipped
start system of the family (:mod:`parakin.solvers.start_systems`) to the given
robot, then makes the result trustworthy (issue #9, deliverable 3):

1. every endpoint is refined by Newton's method in the real chart
   ``E_k = 1`` (``k`` its largest rotational coordinate), where the system has
   real coefficients and real solutions have real coordinates; a solution is
   real when its imaginary part vanishes and Newton in real arithmetic
   converges from its real part;
2. the distinct regular solutions are counted against the generic count; when
   some are missing (a path that failed or jumped), all paths are tracked
   again through a random complex intermediate instance of the family, with
   new gamma constants, and the union is kept (not when the missing ones are
   exactly the paths that diverged to ``E = 0`` as ``t -> 1``: those solutions
   are at infinity for this robot);
3. optionally (``certify=True``) each solution gets Smale's alpha test
   (Blum, Cucker, Shub and Smale, *Complexity and Real Computation*, ch. 8;
   Hauenstein and Sottile, ACM TOMS 38(4), 2012): for a quadratic system
   ``gamma(F, x) <= ||DF(x)^-1|| sqrt(sum_k ||Q_k||^2)``, and
   ``alpha = beta gamma < (13 - 3 sqrt 17) / 4`` proves that Newton's method
   converges quadratically from ``x`` to a regular root within ``2 beta``.
   Disjoint balls prove the roots distinct; since a member of the family has
   at most the generic number of regular isolated roots, certifying that many
   proves completeness. The test is evaluated in floating point (not interval
   arithmetic), so it certifies up to rounding errors.

Solutions equal up to the sign of the quaternion are the same pose (the Study
coordinates are projective, so they are never counted twice).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.solvers.homotopy import REGULAR, TrackerOptions, batched_solve, distinct_points, track_paths
from parakin.solvers.start_systems import StartSystem, load_start_system
from parakin.solvers.study import (
    GENERIC_COUNT,
    FamilyLayout,
    StudyHomotopy,
    detect_family,
    kinematic_condition,
    leg_length_residual,
    quadric_matrices,
    quat_matrix,
    random_family_points,
    study_leg_residual,
    study_system,
    study_to_pose,
)

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
BoolArray = NDArray[np.bool_]

def solutions_payload(sol: Any, joints: ArrayLike, limit_checks: Any, what: str, family: str, generic_count: int,
                      extra: dict[str, Any] | None = None) -> tuple[dict[str, Any], bool]:
    """The ``parakin fk --all`` payload of a solution set (keys of docs/fk_all.md), and whether it is complete.

    Shared by the Gough-Stewart families and the 2RS-2US modes. ``sol`` has the
    fields of :class:`AllSolutions`; ``limit_checks(poses)`` gives the robot's
    limit masks for the real solutions; ``what`` names the structure in the
    status (``"6-6 platform"``); ``extra`` keys follow ``family``. Each solution:
    ``real``, ``pose`` (of a complex one: the real parts), ``pose_imag`` and
    ``imag_norm`` (complex), ``residual``, ``condition`` (``None`` if infinite),
    ``certified``, ``limits`` (real).
    """
    from parakin.geometry.pose import Pose

    real_idx = np.flatnonzero(sol.real)
    limits: dict[str, NDArray[np.bool_]] = {}
    if real_idx.size:
        limits = limit_checks(Pose.from_quaternion(sol.position[real_idx], sol.quaternion[real_idx]))
    row_of = {int(i): k for k, i in enumerate(real_idx)}
    out = []
    for i in range(sol.count):
        item: dict[str, Any] = {"real": bool(sol.real[i])}
        if sol.real[i]:
            item["pose"] = Pose.from_quaternion(sol.position[i], sol.quaternion[i]).to_json()
        else:
            item["pose"] = {"position": sol.position[i].tolist(), "quaternion": sol.quaternion[i].tolist()}
            item["pose_imag"] = {"position": sol.position_imag[i].tolist(),
                                 "quaternion": sol.quaternion_imag[i].tolist()}
            item["imag_norm"] = float(sol.imag_norm[i])
        item["residual"] = float(sol.residual[i])
        item["condition"] = float(sol.condition[i]) if np.isfinite(sol.condition[i]) else None
        item["certified"] = bool(sol.certified[i])
        if sol.real[i]:
            item["limits"] = {k: bool(np.asarray(v)[row_of[i]]) for k, v in limits.items()}
        out.append(item)
    if sol.complete:
        status = "ok"
    else:
        status = (f"incomplete: {sol.count} of the {generic_count} solutions of a generic {what} "
                  f"found and verified ({sol.paths_failed} paths failed")
        if sol.paths_at_infinity:
            status += f", {sol.paths_at_infinity} of them diverged to infinity: a non-generic geometry"
        status += ")"
    payload = {"status": status, "joints": np.asarray(joints, dtype=float).tolist(), "family": family,
               **(extra or {}), "generic_count": generic_count, "count": sol.count, "real_count": sol.real_count,
               "solutions": out, "complete": bool(sol.complete), "paths_failed": int(sol.paths_failed),
               "paths_at_infinity": int(sol.paths_at_infinity), "passes": int(sol.passes)}
    return payload, bool(sol.complete)


#: Smale's constant: ``alpha < ALPHA0`` certifies an approximate zero.
ALPHA0 = (13.0 - 3.0 * np.sqrt(17.0)) / 4.0


@dataclass(frozen=True)
class AllSolutions:
    """Every forward-kinematics solution of one robot configuration.

    Arrays have one row per distinct solution, real solutions first.

    Attributes
    ----------
    position : ndarray, shape (k, 3)
        Platform position (real part for a complex solution).
    quaternion : ndarray, shape (k, 4)
        Orientation ``[w, x, y, z]`` with ``w >= 0`` (real part for a complex solution).
    real : ndarray, shape (k,), bool
    residual : ndarray, shape (k,)
        Max leg-length residual ``| |p + R b_i - a_i| - l_i |`` of a real
        solution; for a complex one its first-order equivalent in Study
        coordinates (:func:`~parakin.solvers.study.study_leg_residual`).
    condition : ndarray, shape (k,)
        Condition number of the 6x6 leg-length Jacobian at the pose
        (:func:`~parakin.solvers.study.kinematic_condition`), lengths measured in
        units of the robot's size (its largest point coordinate or leg length).
    imag_norm : ndarray, shape (k,)
        Norm of the imaginary part of ``(position, quaternion)`` (0 for real solutions).
    certified : ndarray, shape (k,), bool
        Passed the alpha test and is separated from the others (all False unless certified).
    complete : bool
        The generic count of distinct regular solutions was found (and certified,
        when certification was asked for).
    paths_failed : int
        Paths of the first pass that did not end at a regular solution.
    paths_at_infinity : int
        Those of them that diverged towards the exceptional set ``E = 0`` as
        ``t -> 1`` (ending at ``t > 1 - 1e-3`` with ``|E| < 1e-2 |x|``, the
        platform position beyond about 100 robot sizes). When the missing
        solutions are exactly those paths, they are at infinity for this
        (non-generic) robot and no re-tracking is attempted: it would end there
        again.
    family : str
        Family whose start system was used.
    generic_count : int
        Generic number of solutions of that family.
    passes : int
        Tracking passes (1 + re-trackings through intermediate instances).
    exact_family : bool
        False when the coincidences match no family and the 6-6 system was used.
    position_imag, quaternion_imag : ndarray
        Imaginary parts of the complex solutions.
    """

    position: FloatArray
    quaternion: FloatArray
    real: BoolArray
    residual: FloatArray
    condition: FloatArray
    imag_norm: FloatArray
    certified: BoolArray
    complete: bool
    paths_failed: int
    family: str
    generic_count: int
    passes: int = 1
    exact_family: bool = True
    paths_at_infinity: int = 0
    position_imag: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    quaternion_imag: FloatArray = field(default_factory=lambda: np.zeros((0, 4)))

    @property
    def count(self) -> int:
        """Number of distinct solutions."""
        return int(self.position.shape[0])

    @property
    def real_count(self) -> int:
        """Number of distinct real solutions."""
        return int(np.count_nonzero(self.real))

    @property
    def solutions(self) -> list[dict[str, Any]]:
        """One dictionary per solution, as in :meth:`to_json`."""
        out = []
        for i in range(self.count):
            item: dict[str, Any] = {
                "pose": {"position": self.position[i].tolist(), "quaternion": self.quaternion[i].tolist()},
                "real": bool(self.real[i]),
                "residual": float(self.residual[i]),
                "condition": float(self.condition[i]),
            }
            if not self.real[i]:
                item["imag_norm"] = float(self.imag_norm[i])
            if self.certified.any():
                item["certified"] = bool(self.certified[i])
            out.append(item)
        return out

    def to_json(self) -> dict[str, Any]:
        """JSON-ready summary: count, real_count, solutions, complete, paths_failed (issue #9)."""
        return {
            "count": self.count,
            "real_count": self.real_count,
            "solutions": self.solutions,
            "complete": bool(self.complete),
            "paths_failed": int(self.paths_failed),
            "paths_at_infinity": int(self.paths_at_infinity),
            "family": self.family,
            "generic_count": self.generic_count,
        }


def _layout_for(base: FloatArray, platform: FloatArray, family: str, tol: float) -> FamilyLayout:
    detected = detect_family(base, platform, tol)
    if family == "auto":
        return detected
    if family not in GENERIC_COUNT:
        raise ValueError(f"family must be 'auto' or one of {sorted(GENERIC_COUNT)}, got {family!r}")
    if family == "6-6":
        return FamilyLayout("6-6", tuple(range(6)), exact=detected.family == "6-6" and detected.exact)
    if detected.family != family:
        raise ValueError(f"family={family!r} but the coincident points give {detected.family!r}")
    return detected


def _check_inputs(base: ArrayLike, platform: ArrayLike, lengths: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    a = np.asarray(base, dtype=float)
    b = np.asarray(platform, dtype=float)
    ell = np.asarray(lengths, dtype=float)
    if a.shape[-2:] != (6, 3) or b.shape[-2:] != (6, 3):
        raise ValueError(f"base_points and platform_points must have shape (..., 6, 3), got {a.shape} and {b.shape}")
    if ell.shape[-1:] != (6,):
        raise ValueError(f"leg_lengths must have shape (..., 6), got {ell.shape}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)) and np.all(np.isfinite(ell))):
        raise ValueError("base_points, platform_points and leg_lengths must be finite")
    if np.any(ell <= 0):
        raise ValueError(f"leg_lengths must be positive, got {ell}")
    return a, b, ell


def _track(
    start: StartSystem,
    targets: tuple[ComplexArray, ComplexArray, ComplexArray],
    rng: np.random.Generator,
    options: TrackerOptions | None,
    via: bool,
) -> tuple[ComplexArray, NDArray[np.int64], NDArray[np.int64], FloatArray]:
    """Track the start solutions to every target instance, optionally via random instances.

    Returns endpoints (B N, 8), status (B N,), instance index (B N,) and the
    ``t`` reached on the last leg (B N,).
    """
    nb = targets[0].shape[0]
    n = start.solutions.shape[0]
    inst = np.repeat(np.arange(nb), n)
    x = np.tile(start.solutions, (nb, 1))
    status = np.full(inst.size, REGULAR)
    legs = [(start.parameters, targets)]
    if via:
        pts = [random_family_points(start.family, rng) for _ in range(nb)]
        mid = (
            np.stack([p[0] for p in pts]),
            np.stack([p[1] for p in pts]),
            rng.normal(size=(nb, 6)) + 1j * rng.normal(size=(nb, 6)),
        )
        legs = [(start.parameters, mid), (mid, targets)]
    alive = np.arange(inst.size)
    t_end = np.zeros(inst.size)
    for src, dst in legs:
        gamma = np.exp(2j * np.pi * rng.uniform())
        sub = inst[alive] if nb > 1 else None
        hom = StudyHomotopy(src, dst, start.patch, gamma, instance=sub)
        res = track_paths(hom.evaluate, x[alive], options, predictor=hom)
        x[alive] = res.x
        status[alive] = res.status
        t_end[alive] = res.t
        alive = alive[res.status == REGULAR]
    return x, status, inst, t_end


def _refine(
    x: ComplexArray, Q: ComplexArray, iterations: int = 4
) -> tuple[ComplexArray, BoolArray, ComplexArray]:
    """Newton in the real chart ``E_k = 1`` of each point; real points refined in real arithmetic.

    Returns the points in their real charts, the realness mask and the charts.
    """
    rows = np.arange(x.shape[0])
    k = np.argmax(np.abs(x[:, :4]), axis=1)
    chart = np.eye(4)[k]
    y = x / x[rows, k][:, None]
    for _ in range(iterations):
        F, J = study_system(y, Q, chart)
        y = y - batched_solve(J, F)
    imag = np.linalg.norm(y.imag, axis=1) / np.linalg.norm(y, axis=1)
    cand = np.flatnonzero(imag < 1e-6)
    real = np.zeros(x.shape[0], dtype=bool)
    if cand.size:
        yr = y[cand].real.copy()
        Qr = Q[cand].real
        for _ in range(2):
            F, J = study_system(yr, Qr, chart[cand])
            yr = yr - batched_solve(J, F).real
        F, _ = study_system(yr, Qr, chart[cand])
        ok = np.max(np.abs(F), axis=1) < 1e-9 * (1.0 + np.linalg.norm(yr, axis=1) ** 2)
        y[cand[ok]] = yr[ok]
        real[cand[ok]] = True
    return y, real, chart


def _alpha(z: ComplexArray, Q: ComplexArray, patch: ComplexArray) -> tuple[FloatArray, FloatArray]:
    """``(alpha, beta)`` of the Study system at points ``z`` in the chart ``patch``."""
    F, J = study_system(z, Q, patch)
    Jinv = np.linalg.inv(J)
    beta = np.linalg.norm(np.einsum("mij,mj->mi", Jinv, F), axis=1)
    qnorm = np.sqrt(np.sum(np.linalg.norm(Q, ord=2, axis=(-2, -1)) ** 2, axis=-1))
    gamma = np.linalg.norm(Jinv, ord=2, axis=(-2, -1)) * qnorm
    return beta * gamma, beta


def _invert_pose(position: ComplexArray, quaternion: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
    q = quaternion * np.array([1.0, -1.0, -1.0, -1.0])
    p = -np.einsum("...ij,...j->...i", quat_matrix(q), position)
    return p, q


def _solve_group(
    a: FloatArray,
    b: FloatArray,
    ell: FloatArray,
    layouts: list[FamilyLayout],
    rng: np.random.Generator,
    options: TrackerOptions | None,
    certify: bool,
    max_retracks: int,
    distinct_tol: float,
    start: StartSystem | None = None,
) -> list[AllSolutions]:
    """Solve instances (B, ...) that share the family of ``layouts`` (from ``start``, default the shipped one)."""
    family = layouts[0].family
    start = load_start_system(family) if start is None else start
    generic = GENERIC_COUNT[family]
    nb = a.shape[0]
    perms = np.array([lay.permutation for lay in layouts])
    inv = np.array([lay.inverted for lay in layouts])
    rows = np.arange(nb)[:, None]
    # Solve in units of the robot's size, the scale of the start systems (any unit works).
    size = np.maximum(np.max(np.abs(np.concatenate([a, b], axis=1)), axis=(1, 2)), np.max(ell, axis=1))
    unit = size[:, None, None]
    pa, pb = a[rows, perms] / unit, b[rows, perms] / unit
    ta = np.where(inv[:, None, None], pb, pa).astype(complex)
    tb = np.where(inv[:, None, None], pa, pb).astype(complex)
    tl = ((ell[rows, perms] / size[:, None]) ** 2).astype(complex)
    Qs = quadric_matrices(ta, tb, tl)  # (B, 7, 8, 8)

    found: list[ComplexArray] = [np.zeros((0, 8), dtype=complex) for _ in range(nb)]
    failed = np.zeros(nb, dtype=int)
    diverged = np.zeros(nb, dtype=int)
    passes = np.zeros(nb, dtype=int)
    todo = np.arange(nb)
    for attempt in range(1 + max_retracks):
        if todo.size == 0:
            break
        x, status, inst, t_end = _track(start, (ta[todo], tb[todo], tl[todo]), rng, options, via=attempt > 0)
        if attempt == 0:
            bad = status != REGULAR
            failed[todo] = np.bincount(inst[bad], minlength=todo.size)
            with np.errstate(invalid="ignore"):
                far = np.linalg.norm(x[:, :4], axis=1) < 1e-2 * np.linalg.norm(x, axis=1)
            # Diverging as t -> 1 (a solution at infinity), not a failure half-way that a re-track fixes.
            far &= t_end > 1.0 - 1e-3
            diverged[todo] = np.bincount(inst[bad & far], minlength=todo.size)
        passes[todo] += 1
        good = status == REGULAR
        x, inst = x[good], todo[inst[good]]
        # The common (start) chart makes copies of a solution comparable.
        z = x / np.sum(start.patch * x[:, :4], axis=1, keepdims=True)
        for i in np.unique(inst):
            both = np.concatenate([found[i], z[inst == i]])
            found[i] = both[distinct_points(both, distinct_tol)]
        # Re-track where solutions are missing (a path failed or two paths jumped to one
        # solution), unless every missing one is a path that diverged (deliverable 3).
        todo = np.array([i for i in todo if found[i].shape[0] + diverged[i] < generic], dtype=int)

    results = []
    counts = [f.shape[0] for f in found]
    allz = np.concatenate(found)
    owner = np.repeat(np.arange(nb), counts)
    y, real, _ = _refine(allz, Qs[owner])
    pos, quat = study_to_pose(y)
    pos = np.where(inv[owner, None], _invert_pose(pos, quat)[0], pos) * size[owner, None]
    quat = np.where(inv[owner, None], quat * np.array([1.0, -1.0, -1.0, -1.0]), quat)
    pos = np.where(real[:, None], pos.real, pos)
    quat = np.where(real[:, None], quat.real, quat)
    alpha = np.full(allz.shape[0], np.inf)
    beta = np.full(allz.shape[0], np.inf)
    if certify and allz.shape[0]:
        zc = y / np.sum(start.patch * y[:, :4], axis=1, keepdims=True)
        alpha, beta = _alpha(zc, Qs[owner], np.broadcast_to(start.patch, (zc.shape[0], 4)))
    for i in range(nb):
        sel = np.flatnonzero(owner == i)
        p, q, r = pos[sel], quat[sel], real[sel]
        resid = np.empty(sel.size)
        if r.any():
            resid[r] = leg_length_residual(p[r].real, q[r].real, a[i], b[i], ell[i])
        if (~r).any():
            cplx = sel[~r]
            resid[~r] = size[i] * study_leg_residual(y[cplx], ta[i], tb[i], np.sqrt(tl[i].real))
        # In units of the robot's size, so that the condition number does not depend on the unit.
        cond = kinematic_condition(p / size[i], q, a[i] / size[i], b[i] / size[i]) if sel.size else np.zeros(0)
        imag = np.sqrt(np.sum(np.abs(p.imag) ** 2, axis=1) + np.sum(np.abs(q.imag) ** 2, axis=1))
        cert = np.zeros(sel.size, dtype=bool)
        if certify and sel.size:
            zc = y[sel] / np.sum(start.patch * y[sel, :4], axis=1, keepdims=True)
            sep = np.linalg.norm(zc[:, None] - zc[None], axis=2)
            rad = 2.0 * (beta[sel][:, None] + beta[sel][None])
            np.fill_diagonal(sep, np.inf)
            cert = (alpha[sel] < ALPHA0) & np.all(sep > rad, axis=1)
        order = np.lexsort((p.real[:, 2], p.real[:, 1], p.real[:, 0], ~r))
        regular_ok = np.isfinite(cond) & (resid < 1e-8 * size[i])
        complete = sel.size == generic and bool(np.all(regular_ok)) and (bool(np.all(cert)) if certify else True)
        results.append(
            AllSolutions(
                position=p.real[order],
                quaternion=q.real[order],
                real=r[order],
                residual=resid[order],
                condition=cond[order],
                imag_norm=imag[order],
                certified=cert[order],
                complete=complete,
                paths_failed=int(failed[i]),
                paths_at_infinity=int(diverged[i]),
                family=family,
                generic_count=generic,
                passes=int(passes[i]),
                exact_family=layouts[i].exact,
                position_imag=p.imag[order],
                quaternion_imag=q.imag[order],
            )
        )
    return results


def forward_kinematics_all_many(
    base_points: ArrayLike,
    platform_points: ArrayLike,
    leg_lengths: ArrayLike,
    family: str = "auto",
    *,
    certify: bool = False,
    max_retracks: int = 2,
    seed: int | None = 0,
    options: TrackerOptions | None = None,
    coincidence_tol: float = 1e-9,
    distinct_tol: float = 1e-8,
    start_system: StartSystem | None = None,
) -> list[AllSolutions]:
    """:func:`forward_kinematics_all` for a batch of robots (B, 6, 3), (B, 6, 3), (B, 6).

    Instances of one family are tracked together, all their paths in one array.
    """
    a, b, ell = _check_inputs(base_points, platform_points, leg_lengths)
    if a.ndim != 3 or b.shape != a.shape or ell.shape != a.shape[:2]:
        raise ValueError(f"expected shapes (B, 6, 3), (B, 6, 3), (B, 6); got {a.shape}, {b.shape}, {ell.shape}")
    rng = np.random.default_rng(seed)
    if start_system is not None:
        if start_system.family not in GENERIC_COUNT:
            raise ValueError(f"start_system.family must be one of {sorted(GENERIC_COUNT)}, got {start_system.family!r}")
        if family not in ("auto", start_system.family):
            raise ValueError(f"family={family!r} but start_system is of family {start_system.family!r}")
        family = start_system.family
    layouts = [_layout_for(a[i], b[i], family, coincidence_tol) for i in range(a.shape[0])]
    out: list[AllSolutions | None] = [None] * a.shape[0]
    for fam in sorted({lay.family for lay in layouts}):
        idx = np.array([i for i, lay in enumerate(layouts) if lay.family == fam])
        group = _solve_group(
            a[idx], b[idx], ell[idx], [layouts[i] for i in idx], rng, options, certify, max_retracks, distinct_tol,
            start_system,
        )
        for i, res in zip(idx, group):
            out[i] = res
    return [r for r in out if r is not None]


def forward_kinematics_all(
    base_points: ArrayLike,
    platform_points: ArrayLike,
    leg_lengths: ArrayLike,
    family: str = "auto",
    *,
    certify: bool = False,
    max_retracks: int = 2,
    seed: int | None = 0,
    options: TrackerOptions | None = None,
    coincidence_tol: float = 1e-9,
    distinct_tol: float = 1e-8,
    start_system: StartSystem | None = None,
) -> AllSolutions:
    """Every assembly mode of a Gough-Stewart platform with given leg lengths.

    Solves ``|p + R b_i - a_i| = l_i``, ``i = 1..6``, for all poses
    ``(p, R)`` by a parameter homotopy in Study coordinates (module docstring;
    Husty 1996 for the 40 solutions of the 6-6 platform, seed 000 (thesis) sec. 5.2 for the
    16 of the 6-3).

    Parameters
    ----------
    base_points : array_like, shape (6, 3)
        Leg attachment points ``a_i`` in the base frame.
    platform_points : array_like, shape (6, 3)
        Leg attachment points ``b_i`` in the platform frame.
    leg_lengths : array_like, shape (6,)
        Leg lengths ``l_i`` (positive).
    family : {"auto", "6-6", "6-3", "3-3"}
        Start system; ``"auto"`` reads it from the coincident points (a 3-6
        platform is solved as the inverse 6-3). ``"6-6"`` works for any data.
    certify : bool
        Run the alpha test on each solution (module docstring).
    max_retracks : int
        Passes through random intermediate instances when solutions are missing.
    seed : int or None
        Seed of the gamma constants and intermediate instances.
    options : TrackerOptions, optional
        Path-tracker settings.
    coincidence_tol : float
        Relative distance under which attachment points coincide.
    distinct_tol : float
        Relative distance under which two solutions are the same.
    start_system : StartSystem, optional
        Start system to track from (e.g. one regenerated by
        ``python -m parakin.solvers.start_systems``); default: the shipped one
        of the family. It fixes the family (``family`` must be ``"auto"`` or the same).

    Returns
    -------
    AllSolutions

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(1)
    >>> a, b = rng.uniform(-1, 1, (6, 3)), rng.uniform(-0.5, 0.5, (6, 3))
    >>> p, R = np.array([0.1, 0.0, 1.0]), np.eye(3)
    >>> lengths = np.linalg.norm(p + b @ R.T - a, axis=1)
    >>> sol = forward_kinematics_all(a, b, lengths)
    >>> sol.count, sol.complete
    (40, True)
    >>> bool(np.any(np.all(np.abs(sol.position - p) < 1e-9, axis=1)))
    True
    """
    a, b, ell = _check_inputs(base_points, platform_points, leg_lengths)
    if a.shape != (6, 3) or b.shape != (6, 3) or ell.shape != (6,):
        raise ValueError(f"expected shapes (6, 3), (6, 3), (6,); got {a.shape}, {b.shape}, {ell.shape}")
    return forward_kinematics_all_many(
        a[None],
        b[None],
        ell[None],
        family,
        certify=certify,
        max_retracks=max_retracks,
        seed=seed,
        options=options,
        coincidence_tol=coincidence_tol,
        distinct_tol=distinct_tol,
        start_system=start_system,
    )[0]
