"""Body-and-joint mechanisms and their bar-and-joint frameworks (seed 003 sec. II).

A :class:`Mechanism` is a set of rigid bodies (named point sets), joints
between pairs of bodies and locked prismatic actuators (bars).  It is the
common description from which both the framework of :mod:`.rigidity` and the
unreduced velocity system of :mod:`.unreduced` are built.

Translation to bar-and-joint (seed 003 sec. II):

- a rigid body becomes the **complete graph** on its vertices (simplest rigid
  subgraph, same rank as a minimal triangulation).  A complete graph on
  points that do not span the space is infinitesimally flexible (a flat
  K4 in R^3 flexes out of its plane), so a body whose vertices span fewer
  than ``min(n_vertices - 1, d)`` dimensions gets auxiliary vertices that
  complete the span;
- a spherical joint (revolute joint in the plane) is one vertex shared by the
  two bodies;
- a revolute joint in R^3 is two vertices on its axis, shared by both bodies;
- a universal joint is three vertices ``c, c + h u_a, c + h u_b``: a cross
  body (triangle), the first body holds ``c, c + h u_a`` (its revolute axis
  ``u_a``) and the second ``c, c + h u_b``;
- a locked prismatic actuator between two points is an edge (bar).

Vertices of one body that coincide are one vertex (one material point), which
is how joints that share a location (the 6-3 and 3-3 Gough-Stewart platforms,
the revolute joints S_i of the spatial redundant robot) are merged.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from parakin.analysis.rigidity import Framework

__all__ = [
    "Bar",
    "Joint",
    "Mechanism",
    "gough_stewart_framework",
    "gough_stewart_mechanism",
    "leg_mechanism",
    "mechanism_framework",
]

JOINT_KINDS = ("spherical", "revolute", "universal")


@dataclass(frozen=True)
class Joint:
    """A passive joint between two bodies.

    Parameters
    ----------
    kind : {"spherical", "revolute", "universal"}
        In the plane only "revolute" (a point joint) is allowed.
    body_a, body_b : str
        The bodies it connects.
    point : str
        Name of the joint centre (a point of the mechanism).
    axes : tuple of str
        Names of the unit axes: none (spherical, planar revolute), one
        (spatial revolute), two (universal: axis fixed in ``body_a``, then
        axis fixed in ``body_b``).
    """

    kind: str
    body_a: str
    body_b: str
    point: str
    axes: tuple[str, ...] = ()


@dataclass(frozen=True)
class Bar:
    """A locked prismatic actuator (or any binary link with point ends) between two points."""

    point_a: str
    point_b: str


@dataclass(frozen=True, eq=False)
class Mechanism:
    """Immutable body-and-joint description at one configuration.

    Parameters
    ----------
    dimension : int
        2 or 3.
    points : mapping str -> (d,) array
        Named points (joint centres, bar ends, body points).
    bodies : mapping str -> sequence of str
        Points attached to each body; joint centres are added automatically.
    joints : sequence of Joint
    bars : sequence of Bar
    ground : str
        The fixed body (base).
    axes : mapping str -> (d,) array
        Named joint axes (normalised on construction).
    """

    dimension: int
    points: Mapping[str, NDArray[np.float64]]
    bodies: Mapping[str, tuple[str, ...]]
    joints: tuple[Joint, ...] = ()
    bars: tuple[Bar, ...] = ()
    ground: str = "base"
    axes: Mapping[str, NDArray[np.float64]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        d = self.dimension
        if d not in (2, 3):
            raise ValueError(f"dimension: expected 2 or 3, got {d!r}")
        pts = {}
        for name, p in self.points.items():
            a = np.asarray(p, dtype=float)
            if a.shape != (d,) or not np.all(np.isfinite(a)):
                raise ValueError(f"points[{name!r}]: expected {d} finite coordinates, got {p!r}")
            pts[str(name)] = a
        axes = {}
        for name, u in self.axes.items():
            a = np.asarray(u, dtype=float)
            nrm = np.linalg.norm(a) if a.shape == (d,) else 0.0
            if not nrm > 0 or not np.isfinite(nrm):
                raise ValueError(f"axes[{name!r}]: expected a non-zero {d}-vector, got {u!r}")
            axes[str(name)] = a / nrm
        bodies: dict[str, list[str]] = {str(b): [] for b in self.bodies}
        for b, names in self.bodies.items():
            for nm in names:
                if nm not in pts:
                    raise ValueError(f"bodies[{b!r}]: unknown point {nm!r}")
                if nm not in bodies[str(b)]:
                    bodies[str(b)].append(nm)
        if self.ground not in bodies:
            raise ValueError(f"ground: unknown body {self.ground!r}")
        joints = tuple(self.joints)
        for k, j in enumerate(joints):
            if j.kind not in JOINT_KINDS:
                raise ValueError(f"joints[{k}]: unknown kind {j.kind!r}; expected one of {JOINT_KINDS}")
            for b in (j.body_a, j.body_b):
                if b not in bodies:
                    raise ValueError(f"joints[{k}]: unknown body {b!r}")
            if j.body_a == j.body_b:
                raise ValueError(f"joints[{k}]: joins body {j.body_a!r} to itself")
            if j.point not in pts:
                raise ValueError(f"joints[{k}]: unknown point {j.point!r}")
            need = {"spherical": 0, "revolute": 1 if d == 3 else 0, "universal": 2}[j.kind]
            if d == 2 and j.kind != "revolute":
                raise ValueError(f"joints[{k}]: a planar mechanism has only revolute joints, got {j.kind!r}")
            if len(j.axes) != need:
                raise ValueError(f"joints[{k}]: a {j.kind} joint needs {need} axes, got {j.axes!r}")
            for ax in j.axes:
                if ax not in axes:
                    raise ValueError(f"joints[{k}]: unknown axis {ax!r}")
            for b in (j.body_a, j.body_b):
                if j.point not in bodies[b]:
                    bodies[b].append(j.point)
        bars = tuple(self.bars)
        owner = self.point_owners_from(bodies)
        for k, bar in enumerate(bars):
            for nm in (bar.point_a, bar.point_b):
                if nm not in pts:
                    raise ValueError(f"bars[{k}]: unknown point {nm!r}")
                if nm not in owner:
                    raise ValueError(f"bars[{k}]: point {nm!r} belongs to no body")
            if np.linalg.norm(pts[bar.point_a] - pts[bar.point_b]) == 0:
                raise ValueError(f"bars[{k}]: zero-length bar {bar.point_a!r}-{bar.point_b!r}")
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "axes", axes)
        object.__setattr__(self, "bodies", {b: tuple(v) for b, v in bodies.items()})
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "bars", bars)

    @staticmethod
    def point_owners_from(bodies: Mapping[str, Sequence[str]]) -> dict[str, str]:
        """First body holding each point."""
        owner: dict[str, str] = {}
        for b, names in bodies.items():
            for nm in names:
                owner.setdefault(nm, b)
        return owner

    @property
    def point_owners(self) -> dict[str, str]:
        """Map point name -> the first body that holds it."""
        return self.point_owners_from(self.bodies)

    @property
    def length_scale(self) -> float:
        """RMS distance of the points from their centroid (1.0 if degenerate)."""
        p = np.array(list(self.points.values()))
        r = float(np.sqrt(((p - p.mean(axis=0)) ** 2).sum(axis=1).mean())) if len(p) else 0.0
        return r if r > 0 else 1.0


class _UnionFind:
    def __init__(self, n: int) -> None:
        self.parent = list(range(n))

    def find(self, i: int) -> int:
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def union(self, i: int, j: int) -> None:
        ri, rj = self.find(i), self.find(j)
        if ri != rj:
            self.parent[max(ri, rj)] = min(ri, rj)


def mechanism_framework(
    mechanism: Mechanism,
    *,
    axis_offset: float | None = None,
    pin_ground: bool = False,
    merge_tol: float = 1e-9,
) -> tuple[Framework, tuple[str, ...]]:
    """Bar-and-joint framework of a mechanism (seed 003 sec. II).

    Parameters
    ----------
    axis_offset : float, optional
        Distance h of the second vertex on a revolute or universal axis from
        the joint centre; default a quarter of the mechanism's length scale.
    pin_ground : bool
        Pin the vertices of the ground body instead of keeping it as a free
        rigid subgraph (default: free, so that S(n, d) of eq. (2) applies).
    merge_tol : float
        Vertices of one body closer than ``merge_tol * length_scale`` are one
        vertex.

    Returns
    -------
    framework : Framework
    names : tuple of str
        Name of each vertex: a point name, ``"point+axis"`` for axis
        vertices, ``"<aux body k>"`` for auxiliary vertices.
    """
    d = mechanism.dimension
    scale = mechanism.length_scale
    h = 0.25 * scale if axis_offset is None else float(axis_offset)
    if not h > 0:
        raise ValueError(f"axis_offset: expected a positive length, got {axis_offset!r}")
    names: list[str] = []
    pos: list[NDArray[np.float64]] = []
    index: dict[str, int] = {}

    def vertex(name: str, p: NDArray[np.float64]) -> int:
        if name not in index:
            index[name] = len(names)
            names.append(name)
            pos.append(np.asarray(p, dtype=float))
        return index[name]

    members: dict[str, list[int]] = {b: [vertex(nm, mechanism.points[nm]) for nm in pts]
                                     for b, pts in mechanism.bodies.items()}
    for k, j in enumerate(mechanism.joints):
        c = mechanism.points[j.point]
        if d == 3 and j.kind == "revolute":
            ax = j.axes[0]
            v = vertex(f"{j.point}+{ax}", c + h * mechanism.axes[ax])
            members[j.body_a].append(v)
            members[j.body_b].append(v)
        elif j.kind == "universal":
            ua, ub = j.axes
            va = vertex(f"{j.point}+{ua}", c + h * mechanism.axes[ua])
            vb = vertex(f"{j.point}+{ub}", c + h * mechanism.axes[ub])
            members[j.body_a].append(va)
            members[j.body_b].append(vb)
            members[f"<cross {k}>"] = [index[j.point], va, vb]
    # One material point per location within a body.
    uf = _UnionFind(len(names))
    p_all = np.array(pos)
    for mem in members.values():
        mem_u = np.array(sorted(set(mem)), dtype=np.int64)
        if mem_u.size < 2:
            continue
        q = p_all[mem_u]
        close = np.linalg.norm(q[:, None, :] - q[None, :, :], axis=-1) <= merge_tol * scale
        for a, b in zip(*np.nonzero(np.triu(close, 1))):
            uf.union(int(mem_u[a]), int(mem_u[b]))
    roots = sorted({uf.find(i) for i in range(len(names))})
    new_id = {r: k for k, r in enumerate(roots)}
    vid = [new_id[uf.find(i)] for i in range(len(names))]
    vnames = [names[r] for r in roots]
    vpos = [p_all[r] for r in roots]
    edges: set[tuple[int, int]] = set()
    for body, mem in members.items():
        verts = sorted({vid[i] for i in mem})
        if len(verts) >= 2:
            q = np.array([vpos[i] for i in verts])
            q0 = q - q.mean(axis=0)
            _, s, vt = np.linalg.svd(q0, full_matrices=True)
            r = int(np.sum(s > 1e-9 * scale))
            if r < min(len(verts) - 1, d):
                # Complete the affine span so the complete graph is rigid.
                for k in range(r, d):
                    # Fixed orientation (largest component positive) so the
                    # auxiliary vertex moves continuously with the body.
                    u = vt[k] * np.sign(vt[k][np.argmax(np.abs(vt[k]))])
                    vnames.append(f"<aux {body} {k - r}>")
                    vpos.append(q.mean(axis=0) + h * u)
                    verts.append(len(vpos) - 1)
        for a in range(len(verts)):
            for b in range(a + 1, len(verts)):
                edges.add((min(verts[a], verts[b]), max(verts[a], verts[b])))
    for k, bar in enumerate(mechanism.bars):
        i, j = vid[index[bar.point_a]], vid[index[bar.point_b]]
        if i == j:
            raise ValueError(f"bars[{k}]: both ends are the same vertex {vnames[i]!r}")
        edges.add((min(i, j), max(i, j)))
    pinned: tuple[int, ...] = ()
    if pin_ground:
        pinned = tuple(sorted({vid[i] for i in members[mechanism.ground]}))
    fw = Framework(d, np.array(vpos), np.array(sorted(edges), dtype=np.int64).reshape(-1, 2), pinned)
    return fw, tuple(vnames)


def leg_mechanism(
    base_points: ArrayLike,
    platform_points: ArrayLike,
    *,
    centre: ArrayLike | None = None,
    tol: float = 1e-9,
) -> Mechanism:
    """Mechanism of a platform on n locked SPS/UPS legs, optionally on a central spherical joint.

    The base and the platform are rigid bodies; each locked leg is a bar
    between its base and platform joint centres (a UPS or SPS leg constrains
    only the distance between them; its spin is not a vertex motion).
    Coincident joint points of one body (6-3, 3-3 geometries) become one
    point, so legs that share a spherical joint share its vertex.  ``centre``
    adds a spherical joint between base and platform (the S-3SPS), which is
    a vertex shared by both bodies (seed 003 sec. II).

    Parameters
    ----------
    base_points, platform_points : array_like, shape (n, 3)
        Joint centres in the world frame.
    """
    a = np.asarray(base_points, dtype=float)
    b = np.asarray(platform_points, dtype=float)
    for nm, x in (("base_points", a), ("platform_points", b)):
        if x.ndim != 2 or x.shape[1] != 3 or x.shape[0] < 1 or not np.all(np.isfinite(x)):
            raise ValueError(f"{nm}: expected a finite (n, 3) array, got shape {x.shape}")
    if a.shape != b.shape:
        raise ValueError(f"platform_points: shape {b.shape} differs from base_points' {a.shape}")
    scale = max(float(np.ptp(np.vstack([a, b]), axis=0).max()), 1e-300)
    points: dict[str, NDArray[np.float64]] = {}

    def unique(prefix: str, x: NDArray[np.float64]) -> list[str]:
        out: list[str] = []
        reps: list[tuple[str, NDArray[np.float64]]] = []
        for i, p in enumerate(x):
            for nm, q in reps:
                if np.linalg.norm(p - q) <= tol * scale:
                    out.append(nm)
                    break
            else:
                nm = f"{prefix}{i + 1}"
                reps.append((nm, p))
                points[nm] = p
                out.append(nm)
        return out

    an, bn = unique("a", a), unique("b", b)
    bars = []
    for i in range(a.shape[0]):
        if np.linalg.norm(a[i] - b[i]) <= tol * scale:
            raise ValueError(f"leg {i + 1}: base and platform joints coincide (zero leg length)")
        bars.append(Bar(an[i], bn[i]))
    joints: tuple[Joint, ...] = ()
    if centre is not None:
        points["centre"] = np.asarray(centre, dtype=float)
        joints = (Joint("spherical", "base", "platform", "centre"),)
    return Mechanism(
        3,
        points,
        {"base": tuple(dict.fromkeys(an)), "platform": tuple(dict.fromkeys(bn))},
        joints=joints,
        bars=tuple(bars),
        ground="base",
    )


def gough_stewart_mechanism(
    base_points: ArrayLike, platform_points: ArrayLike, *, tol: float = 1e-9
) -> Mechanism:
    """Mechanism of a 6-SPS/6-UPS platform with locked legs (:func:`leg_mechanism` with six legs)."""
    for nm, x in (("base_points", base_points), ("platform_points", platform_points)):
        if np.shape(x) != (6, 3):
            raise ValueError(f"{nm}: expected a finite (6, 3) array, got shape {np.shape(x)}")
    return leg_mechanism(base_points, platform_points, tol=tol)


def gough_stewart_framework(base_points_world: ArrayLike, platform_points_world: ArrayLike) -> Framework:
    """Framework of a 6-SPS/6-UPS platform with locked legs (see :func:`gough_stewart_mechanism`).

    Rigid (rank S(n, 3)) iff the 6 leg lines are linearly independent, i.e.
    iff the usual Gough-Stewart Jacobian is regular.
    """
    return mechanism_framework(gough_stewart_mechanism(base_points_world, platform_points_world))[0]
