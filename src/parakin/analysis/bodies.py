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
from parakin.geometry.pose import TaskSpace

__all__ = [
    "Bar",
    "Joint",
    "Mechanism",
    "brrps_mechanism",
    "gough_stewart_framework",
    "gough_stewart_mechanism",
    "leg_mechanism",
    "linapod_mechanism",
    "mechanism_framework",
    "ns2ups_mechanism",
    "nspu_mechanism",
    "prismatic_bars",
    "robot_framework",
    "robot_mechanism",
    "schoenflies_mechanism",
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
    released: Sequence[int] = (),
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
    released : sequence of int
        Legs (0-based) whose actuator is released: their bar is left out (a
        free UPS/SPS leg constrains nothing).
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
    free = _check_released(released, a.shape[0])
    bars = []
    for i in range(a.shape[0]):
        if i in free:
            continue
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


# ---------------------------------------------------------------------------------------------
# The frameworks of the other families (docs/robots/redundant.md, "Frameworks of the other
# families").  Each builder reads only the robot's public attributes and methods.
# ---------------------------------------------------------------------------------------------

_EZ = np.array([0.0, 0.0, 1.0])


def _check_released(released: Sequence[int], n: int) -> frozenset[int]:
    """Released actuator indices (0-based), each in ``range(n)``."""
    out = set()
    for k in released:
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= int(k) < n:
            raise ValueError(f"released: expected actuator indices in 0..{n - 1}, got {k!r}")
        out.add(int(k))
    return frozenset(out)


def _unit(v: ArrayLike, what: str) -> NDArray[np.float64]:
    a = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(a))
    if not n > 0 or not np.isfinite(n):
        raise ValueError(f"{what}: expected a non-zero finite direction, got {a.tolist()}")
    return a / n


def _normal_frame(axis: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Two unit vectors completing ``axis`` to a right-handed orthonormal frame ``(axis, t1, t2)``."""
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    t1 = np.cross(axis, helper)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(axis, t1)


def prismatic_bars(
    prefix: str, centre: ArrayLike, axis: ArrayLike, size: float
) -> tuple[dict[str, NDArray[np.float64]], tuple[str, ...], tuple[str, ...], tuple[Bar, ...]]:
    """A prismatic joint as five bars normal to its axis (first-order equivalent, seed 003 sec. II).

    Seed 003 sec. II lists no rule for a *passive* (or released) prismatic
    joint; infinitesimally it is this: a bar along the unit ``u`` between two
    bodies forbids every relative twist that is not reciprocal to the bar's
    line ``(u, p x u)``.  Five bars whose lines are independent and all normal
    to the slide axis ``a`` span the 5-dimensional space of lines normal to
    ``a``, whose only reciprocal twist is the translation along ``a``: to first
    order (which is all the rank test sees) the two bodies slide along ``a``
    and nothing else.  The lines used (frame ``(a, t1, t2)``, ``s = size``):
    ``t1`` and ``t2`` through ``c``, ``t1`` and ``t2`` through ``c + s a``, ``t1``
    through ``c + s t2``; their screws differ by the moments ``s t2, -s t1, -s a``
    and have the directions ``t1, t2``, so they are independent.

    Returns
    -------
    points : dict
        The new points.
    first, second : tuple of str
        The points to add to the first body (the bar ends ``p + s u``) and to
        the second (the line points ``p``).
    bars : tuple of Bar
    """
    c = np.asarray(centre, dtype=float)
    a = _unit(axis, f"{prefix}: prismatic axis")
    if not size > 0:
        raise ValueError(f"{prefix}: prismatic bar size must be positive, got {size!r}")
    t1, t2 = _normal_frame(a)
    s = float(size)
    lines = ((c, t1), (c, t2), (c + s * a, t1), (c + s * a, t2), (c + s * t2, t1))
    points: dict[str, NDArray[np.float64]] = {}
    first: list[str] = []
    second: list[str] = []
    bars = []
    for k, (p, u) in enumerate(lines):
        pa, pb = f"{prefix}:a{k}", f"{prefix}:b{k}"
        points[pa], points[pb] = p + s * u, p
        first.append(pa)
        second.append(pb)
        bars.append(Bar(pa, pb))
    return points, tuple(first), tuple(second), tuple(bars)


class _Builder:
    """Mutable collector of points, bodies, joints, bars and axes that ends as a :class:`Mechanism`."""

    def __init__(self) -> None:
        self.points: dict[str, NDArray[np.float64]] = {}
        self.bodies: dict[str, list[str]] = {}
        self.joints: list[Joint] = []
        self.bars: list[Bar] = []
        self.axes: dict[str, NDArray[np.float64]] = {}

    def point(self, name: str, p: ArrayLike, *bodies: str) -> str:
        self.points[name] = np.asarray(p, dtype=float)
        for b in bodies:
            self.bodies.setdefault(b, []).append(name)
        return name

    def body(self, name: str) -> None:
        self.bodies.setdefault(name, [])

    def revolute(self, body_a: str, body_b: str, point: str, axis_name: str, axis: ArrayLike) -> None:
        self.body(body_a)
        self.body(body_b)
        self.axes[axis_name] = np.asarray(axis, dtype=float)
        self.joints.append(Joint("revolute", body_a, body_b, point, (axis_name,)))

    def universal(self, body_a: str, body_b: str, point: str, axes: tuple[tuple[str, ArrayLike], ...]) -> None:
        self.body(body_a)
        self.body(body_b)
        for nm, u in axes:
            self.axes[nm] = np.asarray(u, dtype=float)
        self.joints.append(Joint("universal", body_a, body_b, point, tuple(nm for nm, _ in axes)))

    def prismatic(self, prefix: str, body_a: str, body_b: str, centre: ArrayLike, axis: ArrayLike,
                  size: float) -> None:
        pts, first, second, bars = prismatic_bars(prefix, centre, axis, size)
        self.points.update(pts)
        self.bodies.setdefault(body_a, []).extend(first)
        self.bodies.setdefault(body_b, []).extend(second)
        self.bars.extend(bars)

    def mechanism(self) -> Mechanism:
        return Mechanism(3, self.points, {b: tuple(v) for b, v in self.bodies.items()}, joints=tuple(self.joints),
                         bars=tuple(self.bars), ground="base", axes=self.axes)


def _single(x: NDArray[np.float64], what: str) -> NDArray[np.float64]:
    if not np.all(np.isfinite(x)):
        raise ValueError(f"pose: {what} is not reachable (no real joint values)")
    return x


def schoenflies_mechanism(robot: Any, pose: Any, *, released: Sequence[int] = ()) -> Mechanism:
    """Mechanism of an H4, I4, Par4 or Delta at a pose (seed 001 Fig. 5, seed 002 sec. 3; seed 003 sec. II).

    Each chain's forearm is the spatial parallelogram of seed 001 Fig. 5: two
    bars ``A_ij B_ij`` (``A_ij = A_i +- f_i/2``, ``B_ij = B_i +- f_i/2``,
    :func:`parakin.robots.schoenflies_singularity.rod_endpoints`) between the
    actuator-side bar (on the slide carriage or the arm) and the plate-side bar
    (on a plate half).  The traveling plate:

    - H4: a central bar ``C_1 C_2`` (``C_k = X + sigma_k g(tau)``) with
      revolute joints of vertical axis to the two lateral bars (halves);
    - I4: two halves on a prismatic joint along the slide axis
      (:func:`prismatic_bars`); the rack and pinion only turns the tool with the
      slide, it adds no constraint between the halves;
    - Par4: two halves joined by a planar parallelogram, two rods ``C_1 C_2``
      offset by ``+-w/2`` normal to ``g(tau0)`` (``w`` the span of the joint
      offsets) with four vertical revolute joints; the belt and pulleys turn the
      tool, they add no constraint;
    - Delta: one rigid plate, forearm parallelograms along the motor axes, and
      the tool shaft RUPUR (base motor R at the origin, Cardan U at the origin,
      telescopic P, Cardan U at the plate point X with yokes in phase, tool R
      about the vertical through X).

    Actuators: a locked slide or arm is part of the base; a released slide is
    a carriage on a prismatic joint (five bars, :func:`prismatic_bars`), a
    released arm a revolute joint about its motor axis ``e_z x a_i``; the
    Delta's fourth motor (index 3) is the revolute joint of the shaft.
    """
    if getattr(robot, "architecture", None) == "delta":
        return _delta_mechanism(robot, pose, released)
    from parakin.robots.schoenflies import internal_coordinate
    from parakin.robots.schoenflies_robot import pose_array
    from parakin.robots.schoenflies_singularity import rod_endpoints

    g = robot.geometry
    free = _check_released(released, 4)
    x = pose_array(pose)
    if x.shape != (4,):
        raise ValueError(f"pose: expected a single pose, got batch shape {x.shape[:-1]}")
    q = _single(robot.inverse_kinematics(pose).joints, "the pose")
    A, B = rod_endpoints(g, x, q)
    size = 0.25 * float(robot.characteristic_length)
    tau = float(internal_coordinate(g, x[3]))
    gv = np.array([np.cos(tau), np.sin(tau), 0.0]) if g.platform == "circular" else tau * g.internal_direction
    halves = np.asarray(g.halves, dtype=int)
    lever = np.array([g.lever[halves == k][0] for k in (0, 1)])
    if not np.allclose(g.lever, lever[halves]):
        raise ValueError(f"geometry.lever: the chains of one plate half need one lever, got {g.lever.tolist()}")
    centres = x[:3] + lever[:, None] * gv
    m = _Builder()
    m.body("base")
    for k in (0, 1):
        m.point(f"C{k + 1}", centres[k], f"half{k + 1}")
    for i in range(4):
        half = f"half{halves[i] + 1}"
        act = "base" if i not in free else f"actuator{i + 1}"
        for j in (0, 1):
            m.point(f"A{i + 1}{j + 1}", A[i, j], act)
            m.point(f"B{i + 1}{j + 1}", B[i, j], half)
            m.bars.append(Bar(f"A{i + 1}{j + 1}", f"B{i + 1}{j + 1}"))
        if i in free:
            if g.actuator == "linear":
                m.prismatic(f"slide{i + 1}", "base", act, A[i].mean(axis=0), g.actuator_axes[i], size)
            else:
                m.point(f"P{i + 1}", g.base_points[i], "base", act)
                m.revolute("base", act, f"P{i + 1}", f"motor{i + 1}", np.cross(_EZ, g.actuator_axes[i]))
    if not g.coupled_halves:  # H4: central bar, revolute joints of vertical axis at C1, C2
        for k in (0, 1):
            m.bodies.setdefault("central bar", []).append(f"C{k + 1}")
            m.revolute("central bar", f"half{k + 1}", f"C{k + 1}", f"z{k + 1}", _EZ)
    elif g.platform == "linear":  # I4: prismatic joint between the halves
        m.prismatic("plate slide", "half1", "half2", centres.mean(axis=0), g.internal_direction, size)
    else:  # Par4: planar parallelogram of two rods C1 -> C2 offset along the normal of g(tau0)
        normal = np.array([-np.sin(g.tau0), np.cos(g.tau0), 0.0])
        offset = max(float(np.max(np.abs(g.offsets @ normal))), 0.5 * size)
        for r, sign in enumerate((1.0, -1.0)):
            rod = f"plate rod {r + 1}"
            for k in (0, 1):
                nm = m.point(f"E{k + 1}{r + 1}", centres[k] + sign * offset * normal, rod)
                m.revolute(f"half{k + 1}", rod, nm, f"e{k + 1}{r + 1}", _EZ)
    return m.mechanism()


def _delta_mechanism(robot: Any, pose: Any, released: Sequence[int]) -> Mechanism:
    """The Delta of :func:`schoenflies_mechanism`: arms, parallelograms, plate and the RUPUR tool shaft."""
    from parakin.robots.schoenflies_robot import pose_array

    g = robot.geometry
    free = _check_released(released, 4)
    x = pose_array(pose)
    if x.shape != (4,):
        raise ValueError(f"pose: expected a single pose, got batch shape {x.shape[:-1]}")
    ik = robot.inverse_kinematics(pose)
    q = _single(ik.joints, "the pose")
    A, B = ik.details["actuator_points"], ik.details["platform_points"]
    motor = np.cross(_EZ, g.axes)
    size = 0.25 * float(robot.characteristic_length)
    width = float(robot.parallelogram_width) if robot.parallelogram_width > 0 else 2.0 * size
    m = _Builder()
    m.body("base")
    m.point("X", x[:3], "plate")
    for i in range(3):
        arm = "base" if i not in free else f"arm{i + 1}"
        for j, sign in enumerate((0.5, -0.5)):
            m.point(f"A{i + 1}{j + 1}", A[i] + sign * width * motor[i], arm)
            m.point(f"B{i + 1}{j + 1}", B[i] + sign * width * motor[i], "plate")
            m.bars.append(Bar(f"A{i + 1}{j + 1}", f"B{i + 1}{j + 1}"))
        if i in free:
            m.point(f"P{i + 1}", g.base_radius * g.axes[i], "base", arm)
            m.revolute("base", arm, f"P{i + 1}", f"motor{i + 1}", motor[i])
    # Tool shaft R-U-P-U-R: Cardan crosses with in-phase yokes (theta = q4).
    origin = np.zeros(3)
    drive = "base" if 3 not in free else "tool motor"
    m.point("O", origin, "base", drive)
    if 3 in free:
        m.revolute("base", drive, "O", "motor4", _EZ)
    shaft = _unit(x[:3] - origin, "pose: the tool shaft (plate point X at the base centre)")
    ya = np.array([np.cos(q[3]), np.sin(q[3]), 0.0])
    yb = _unit(np.cross(shaft, ya), "pose: the tool shaft along its yoke axis")
    yd = _unit(np.cross(_EZ, yb), "pose: the tool shaft Cardan axis")
    m.universal(drive, "upper shaft", "O", (("yoke1", ya), ("cross1", yb)))
    m.prismatic("shaft slide", "upper shaft", "lower shaft", 0.5 * (origin + x[:3]), shaft, size)
    m.universal("lower shaft", "tool", "X", (("cross2", yb), ("yoke2", yd)))
    m.revolute("plate", "tool", "X", "tool axis", _EZ)
    return m.mechanism()


def brrps_mechanism(mode: Any, pose: Any, *, released: Sequence[int] = ()) -> Mechanism:
    """Mechanism of a 4- or 5-bRRPS clutch mode at a pose (thesis sec. 3.1, Fig. 3.1; seed 003 sec. II).

    Leg ``i`` is the body ``{a_i, b_i}`` (cylinder and locked piston), spherical
    at ``b_i`` on the platform.  Clutch engaged (``i`` in ``mode.locked``): the
    first revolute joint (about ``z``) is rigid, the leg turns on the base by
    the revolute joint of axis ``w_1i(phi_i)`` at ``a_i`` (an RPS leg, which stays
    in its plane).  Clutch released: a U joint, and with a locked actuator the
    UPS leg constrains only ``|b_i - a_i|``, a bar.  The locked angles are those
    of the pose (:meth:`NBRRPS.configuration`), so the pose is on the mode's
    manifold by construction.  A released actuator of an RPS leg splits it into
    cylinder and piston on a prismatic joint along the leg
    (:func:`prismatic_bars`); a released UPS leg constrains nothing.
    """
    robot = mode.robot
    free = _check_released(released, robot.n_legs)
    world = np.asarray(robot.legs(pose)[3], dtype=float)
    if world.shape != (robot.n_legs, 3):
        raise ValueError(f"pose: expected a single pose, got platform points of shape {world.shape}")
    angles = robot.configuration(pose).angles
    a = np.asarray(robot.base_points, dtype=float)
    size = 0.25 * float(robot.characteristic_length)
    m = _Builder()
    m.body("base")
    for i in range(robot.n_legs):
        ai = m.point(f"a{i + 1}", a[i], "base")
        bi = m.point(f"b{i + 1}", world[i], "platform")
        if i not in mode.locked:
            if i not in free:
                m.bars.append(Bar(ai, bi))
            continue
        leg = f"leg{i + 1}"
        piston = leg if i not in free else f"piston{i + 1}"
        m.bodies.setdefault(leg, []).append(ai)
        m.bodies.setdefault(piston, []).append(bi)
        w = np.array([np.cos(angles[i]), np.sin(angles[i]), 0.0])
        m.revolute("base", leg, ai, f"w{i + 1}", w)
        if i in free:
            m.prismatic(f"leg slide {i + 1}", leg, piston, 0.5 * (a[i] + world[i]), world[i] - a[i], size)
        m.joints.append(Joint("spherical", piston, "platform", bi))
    return m.mechanism()


def linapod_mechanism(robot: Any, state: Any, pose: Any, *, released: Sequence[str] = ()) -> Mechanism:
    """Mechanism of the linapod in a housing state at a pose: the 6-US structure (thesis sec. 2.3).

    With the housings fixed, leg ``i`` is a U-S link of fixed length between
    the U-joint centre ``(x, y, h_i)`` of its housing and the platform's
    spherical joint ``b_i``: a bar (:func:`leg_mechanism`).  ``released`` names
    racks (``"I"``, ``"II"``) that the motor drives: a released rack is a body
    on a prismatic joint along its guide (x for I, y for II) that carries the
    U joints of its housings and, by rule 3 of sec. 2.2, of the housing at the
    crossing.  The one motor drives one rack at a time, so at most one rack is
    released in a real transition; both are allowed here.
    """
    st = robot.state_of(state)
    robot.check_state(st)
    racks = set()
    for r in released:
        if r not in ("I", "II"):
            raise ValueError(f"released: expected rack 'I' or 'II', got {r!r}")
        racks.add(r)
    centres = np.asarray(robot.universal_joint_centres(st), dtype=float)
    pose_points = np.asarray(pose.position, dtype=float)[None, :] + robot.platform_points @ np.asarray(pose.rotation).T
    if not racks:
        return leg_mechanism(centres, pose_points)
    size = 0.25 * float(robot.characteristic_length)
    m = _Builder()
    m.body("base")
    towed = {"X"}
    for r in sorted(racks):
        axis = np.eye(3)[0 if r == "I" else 1]
        m.prismatic(f"rack {r}", "base", f"rack {r}", np.zeros(3), axis, size)
    for i, (rack, _) in enumerate(st.housings):
        holder = f"rack {rack}" if rack in racks else "base"
        if rack in towed:
            # At the crossing the housing follows the moving rack (rule 3); both moving is not a transition.
            holder = f"rack {sorted(racks)[0]}"
        u = m.point(f"u{i + 1}", centres[i], holder)
        b = m.point(f"b{i + 1}", pose_points[i], "platform")
        m.bars.append(Bar(u, b))
    return m.mechanism()


def nspu_mechanism(robot: Any, pose: Any, *, released: Sequence[int] = ()) -> Mechanism:
    """Mechanism of the 3-nSPU with its legs locked: the holonomic part only (thesis ch. 5).

    Limb ``i`` runs from the centre ``a_i`` of its ball (the nS joint) through the
    actuated prismatic joint to the U joint ``b_i`` on the platform.  The ball
    turns freely as a spherical joint as far as positions go; the rollers'
    no-slip condition (eq. (5.9)) bounds only the velocities, a non-holonomic
    constraint that is not a bar.  With the leg locked, the S-P-U limb is a bar
    ``a_i b_i`` (the U joint takes the limb's spin).  The framework is
    therefore never rigid: it has ``6 - 3 = 3`` flexes, the platform twists that
    the roller rows ``[S J]`` of ``M`` (eq. (5.11)) then restrict.
    """
    R = np.asarray(pose.rotation, dtype=float)
    b = np.asarray(pose.position, dtype=float)[None, :] + robot.platform_points @ R.T
    return leg_mechanism(robot.base_points, b, released=released)


def ns2ups_mechanism(robot: Any, pose: Any, *, released: Sequence[int] = ()) -> Mechanism:
    """Mechanism of the nS-2UPS with its legs locked: central spherical joint and two bars (thesis sec. 7.2).

    The sphere at the origin is a spherical joint as far as positions go; the
    rolling disk's condition ``r_hat . omega = 0`` (third row of ``J``, eq. (7.3))
    is non-holonomic, not a bar.  Two locked UPS legs are two bars, so the
    framework has ``3 - 2 = 1`` flex, the rotation that the disk forbids only
    instantaneously.
    """
    R = np.asarray(pose.rotation, dtype=float)
    b = robot.platform_points @ R.T
    return leg_mechanism(robot.base_points, b, centre=np.zeros(3), released=released)


def robot_mechanism(robot: Any, pose: Any, *, mode: str | None = None, released: Sequence[Any] = ()) -> Mechanism:
    """The mechanism of any parakin robot at one pose, by architecture (seed 003 sec. II).

    Parameters
    ----------
    robot
        A robot of the catalog (or a bRRPS mode).
    pose : Pose
        One pose in the robot's task space.
    mode : str, optional
        Switched robots: the bRRPS clutch mode (``locked-1-2``; default the
        first of ``robot.modes()``) or the linapod housing state (default its
        home state).
    released : sequence
        Actuators left free: 0-based indices, or rack labels for the linapod.

    Raises ValueError for robots without a framework and for unreachable poses.
    """
    arch = getattr(robot, "architecture", "")
    if arch in ("h4", "i4", "par4", "delta"):
        return schoenflies_mechanism(robot, pose, released=released)
    if arch == "nbrrps":
        name = mode if mode is not None else robot.modes()[0]
        if name not in robot.modes():
            raise ValueError(f"mode: {name!r} is not a mode of {robot.name} (modes: {', '.join(robot.modes())})")
        return brrps_mechanism(robot.mode(name), pose, released=released)
    if arch == "nbrrps-mode":
        return brrps_mechanism(robot, pose, released=released)
    if arch == "linapod":
        return linapod_mechanism(robot, robot.home_state if mode is None else mode, pose, released=released)
    if arch == "3-nspu":
        return nspu_mechanism(robot, pose, released=released)
    if arch == "ns2ups":
        return ns2ups_mechanism(robot, pose, released=released)
    if mode is not None:
        raise ValueError(f"mode: {robot.name} ({arch}) has no modes")
    base = getattr(robot, "base_points", None)
    world = getattr(robot.inverse_kinematics(pose), "details", {}).get("platform_points_world")
    if world is None or base is None or np.shape(base)[-1:] != (3,):
        raise ValueError(f"robot: {robot.name} ({arch}) has no bar-and-joint framework")
    centre = np.zeros(3) if robot.task_space is TaskSpace.SO3 else None
    return leg_mechanism(base, world, centre=centre, released=released)


def robot_framework(robot: Any, pose: Any, *, mode: str | None = None,
                    released: Sequence[Any] = ()) -> tuple[Framework, tuple[str, ...]]:
    """Framework of any parakin robot at one pose (:func:`robot_mechanism` then :func:`mechanism_framework`).

    The redundant robots of seed 003 build their own (``robot.framework(pose)``).
    """
    if hasattr(robot, "framework"):
        if mode is not None or released:
            raise ValueError(f"{robot.name}: mode and released do not apply to its framework")
        return robot.framework(pose)
    return mechanism_framework(robot_mechanism(robot, pose, mode=mode, released=released))
