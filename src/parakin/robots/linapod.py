"""The one-motor 6-PUS linapod: two racks on a cross of guides, six housings, hooking rules (thesis ch. 2).

Thesis sec. 2.2. One motor drives, one at a time, two racks that slide along two
orthogonal guides (rack I along the base x axis, rack II along y; they cross at
the base origin). Hooks at a fixed pitch ``p`` on the racks carry six
revolute-pair housings; the universal joint of leg ``i`` sits in housing ``i``
at the height ``h_i`` above the plane of the guides, so its centre lies on the
leg's own *T-path*, the cross of the lines ``{(x, 0, h_i)}`` and
``{(0, y, h_i)}`` (parallel, not coplanar T-paths). Each leg is a U-S link of
fixed length ``l_i`` ending at the spherical-pair centre ``b_i`` of the platform.

Hooking rules 1-3 of sec. 2.2, as simulated by :meth:`HousingState.move`:

1. a housing in contact with one rack only is fixed to that rack;
2. a housing at the crossing (rack label ``"X"``) is held by both racks;
3. when a rack moves, it tows the housing at the crossing with it; the other
   rack does not hinder the towing.

Reading of the rules used here (the figure is not in the seed text): a housing
on the moving rack may pass through the crossing while it is towed, which needs
the other rack to present a hook gap there, i.e. to be *aligned* (its hooks on
the pitch grid through the crossing); racks carry hooks along the whole extent
of their guides, so the only stroke limit is that every housing stays on its
guide's segment (the real extents of the T-path sides).

A *state* (:class:`HousingState`) is the set of the six housing positions: the
signed hook index counted from the crossing on each rack, plus the sub-pitch
displacement of each rack (``offsets``, zero for the aligned states that
planning works with). A *transition* moves one rack. With the housings fixed
the platform is held by a 6-US structure, a Gough-Stewart-like holonomic robot
(:meth:`Linapod.mode`), whose forward kinematics gives the assembly modes
(sec. 2.3, at most 40).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from parakin.geometry.lines import plucker_from_points
from parakin.geometry.pose import Pose, TaskSpace
from parakin.geometry.rotations import rotate_points
from parakin.model import registry
from parakin.model.poses import parse_pose
from parakin.model.schema import Point3, PoseSpec, RobotFile, StrictModel, points_array
from parakin.robots.gough_stewart import GoughStewart, cone_axes_at
from parakin.robots.protocols import ForwardKinematics, RobotKind, describe_header

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]

RACK_LABELS = ("I", "II", "X")


class GuideExtent(StrictModel):
    """The real segment of one T-path side, along its guide axis, in file length units."""

    min: float = Field(le=0.0, description="end on the negative side of the crossing (<= 0)")
    max: float = Field(ge=0.0, description="end on the positive side of the crossing (>= 0)")


class Guides(StrictModel):
    I: GuideExtent  # noqa: E741  (the thesis names the racks I and II)
    II: GuideExtent


class StateSpec(StrictModel):
    """A housing state in a robot file: ``housings: [[rack, index], ...]`` (leg order)."""

    housings: Annotated[list[tuple[Literal["I", "II", "X"], int]], Field(min_length=6, max_length=6)]


class LinapodFile(RobotFile):
    """Schema of a ``linapod`` robot file (thesis ch. 2).

    ``heights`` are the heights of the universal-joint centres above the plane
    of the guides (one T-path per leg; they must differ, sec. 2.3, or the
    all-on-one-rack states are singular). ``home`` must be reachable: it is
    checked against ``home_state`` (the 6-US structure of that state assembles
    at ``home`` within ``pitch_tolerance``).
    """

    architecture: Literal["linapod"]
    pitch: float = Field(gt=0.0, description="hook pitch of both racks")
    housing_width: float | None = Field(default=None, gt=0.0, description="side of a housing (default: the pitch)")
    guides: Guides
    heights: Annotated[list[float], Field(min_length=6, max_length=6)]
    platform_points: Annotated[list[Point3], Field(min_length=6, max_length=6)]
    leg_lengths: Annotated[list[Annotated[float, Field(gt=0.0)]], Field(min_length=6, max_length=6)]
    home_state: StateSpec
    home: PoseSpec
    parking_state: StateSpec | None = None
    pitch_tolerance: float | None = Field(default=None, gt=0.0)
    singular_tolerance: float = Field(default=1e-6, gt=0.0, lt=1.0)
    characteristic_length: float | None = Field(default=None, gt=0.0)

    @model_validator(mode="after")
    def _consistent(self) -> "LinapodFile":
        if self.home.position is None:
            raise ValueError("home: a linapod home pose needs a 'position'")
        if len({round(h, 12) for h in self.heights}) < 6:
            raise ValueError(f"heights must be six different values (thesis sec. 2.3), got {self.heights}")
        return self


def _wrap_offset(value: float, pitch: float) -> float:
    """A rack displacement modulo the pitch, in [-p/2, p/2); |value| < 1e-9 p snaps to 0."""
    wrapped = (value + 0.5 * pitch) % pitch - 0.5 * pitch
    return 0.0 if abs(wrapped) < 1e-9 * pitch else float(wrapped)


@dataclass(frozen=True)
class HousingState:
    """Positions of the six housings (leg order): a state of sec. 2.3.

    ``grid[i] = (u, v)``: housing ``i`` is ``u`` hooks along rack I (``v = 0``),
    ``v`` hooks along rack II (``u = 0``), or at the crossing (``u = v = 0``).
    ``offsets`` are the sub-pitch displacements (m) of rack I and rack II; a
    housing at the crossing needs both to be zero.
    """

    grid: tuple[tuple[int, int], ...]
    offsets: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if len(self.grid) != 6:
            raise ValueError(f"grid: a state has six housings, got {len(self.grid)}")
        for i, (u, v) in enumerate(self.grid):
            if u != 0 and v != 0:
                raise ValueError(f"grid[{i}] = {(u, v)}: a housing is on rack I (v = 0) or rack II (u = 0)")
        if len(set(self.grid)) != 6:
            raise ValueError(f"grid: two housings on the same hook position: {self.grid}")
        if (0, 0) in self.grid and self.offsets != (0.0, 0.0):
            raise ValueError(f"offsets {self.offsets}: a housing at the crossing needs both racks aligned")

    @classmethod
    def from_housings(
        cls, housings: list[tuple[str, int]] | list[list[Any]], offsets: tuple[float, float] = (0.0, 0.0)
    ) -> "HousingState":
        """From ``[(rack, index), ...]`` with rack ``"I"``, ``"II"`` or ``"X"`` (index 0)."""
        grid = []
        for i, (rack, index) in enumerate(housings):
            if rack == "I" and index != 0:
                grid.append((int(index), 0))
            elif rack == "II" and index != 0:
                grid.append((0, int(index)))
            elif rack == "X" or index == 0:
                if index != 0:
                    raise ValueError(f"housings[{i}] = {[rack, index]}: the crossing has index 0")
                grid.append((0, 0))
            else:
                raise ValueError(f"housings[{i}] = {[rack, index]}: rack must be 'I', 'II' or 'X'")
        return cls(tuple(grid), (float(offsets[0]), float(offsets[1])))

    @property
    def housings(self) -> list[tuple[str, int]]:
        """``[(rack, index), ...]``: the JSON form of the state (index counted from the crossing)."""
        out: list[tuple[str, int]] = []
        for u, v in self.grid:
            out.append(("I", u) if u != 0 else ("II", v) if v != 0 else ("X", 0))
        return out

    @property
    def aligned(self) -> bool:
        return self.offsets == (0.0, 0.0)

    def name(self) -> str:
        """Compact name, e.g. ``"I+3 II-2 X I-1 II+1 II+4"`` (the mode name of an aligned state)."""
        text = " ".join(r if r == "X" else f"{r}{k:+d}" for r, k in self.housings)
        if not self.aligned:
            text += f" @{self.offsets[0]:.9g},{self.offsets[1]:.9g}"
        return text

    @classmethod
    def from_name(cls, text: str) -> "HousingState":
        """Inverse of :meth:`name`."""
        body, _, off = text.partition("@")
        housings = []
        for token in body.split():
            if token == "X":
                housings.append(("X", 0))
            elif token.startswith("II"):
                housings.append(("II", int(token[2:])))
            elif token.startswith("I"):
                housings.append(("I", int(token[1:])))
            else:
                raise ValueError(f"state name {text!r}: bad housing token {token!r}")
        if len(housings) != 6:
            raise ValueError(f"state name {text!r}: six housings needed, got {len(housings)}")
        offsets = tuple(float(s) for s in off.split(",")) if off else (0.0, 0.0)
        return cls.from_housings(housings, offsets)  # type: ignore[arg-type]

    def to_json(self) -> dict[str, Any]:
        """``{"housings": [[rack, index], ...]}`` plus ``"offsets"`` (m) when a rack is not aligned."""
        out: dict[str, Any] = {"housings": [[r, int(k)] for r, k in self.housings]}
        if not self.aligned:
            out["offsets"] = {"I": self.offsets[0], "II": self.offsets[1]}
        return out

    def positions(self, pitch: float) -> FloatArray:
        """Housing centres ``(x, y)`` in the plane of the guides, shape (6, 2), metres."""
        grid = np.asarray(self.grid, dtype=float) * pitch
        on_i = (grid[:, 1] == 0) & (grid[:, 0] != 0)
        on_ii = (grid[:, 0] == 0) & (grid[:, 1] != 0)
        grid[on_i, 0] += self.offsets[0]
        grid[on_ii, 1] += self.offsets[1]
        return grid

    def move(self, rack: str, distance: float, pitch: float, extents: FloatArray) -> "HousingState":
        """The state after moving ``rack`` by ``distance`` (m), under hooking rules 1-3 of sec. 2.2.

        The housings on the moving rack and the one at the crossing move with it
        (rules 1 and 3); the others stay (rule 1). ``extents`` is ``[[xmin, xmax],
        [ymin, ymax]]`` (m), the T-path side segments.

        Raises
        ------
        ValueError
            When the move is not possible: a housing would leave its guide
            segment, or a housing would pass through or stop at the crossing
            while the other rack is not aligned.
        """
        if rack not in ("I", "II"):
            raise ValueError(f"rack must be 'I' or 'II', got {rack!r}")
        axis = 0 if rack == "I" else 1
        other = 1 - axis
        positions = self.positions(pitch)
        grid = np.asarray(self.grid)
        moving = grid[:, other] == 0
        start = positions[moving, axis]
        end = start + distance
        tol = 1e-9 * pitch
        lo, hi = extents[axis]
        if np.any(end < lo - tol) or np.any(end > hi + tol):
            raise ValueError(f"moving rack {rack} by {distance:.6g} m takes a housing off its guide")
        crosses = (np.minimum(start, end) <= tol) & (np.maximum(start, end) >= -tol) & (np.abs(start) > tol)
        if np.any(crosses) and self.offsets[other] != 0.0:
            raise ValueError(f"moving rack {rack}: a housing meets the crossing while the other rack is not aligned")
        offsets = list(self.offsets)
        offsets[axis] = _wrap_offset(self.offsets[axis] + distance, pitch)
        new_grid = grid.copy()
        steps = np.rint((end - offsets[axis]) / pitch).astype(int)
        new_grid[moving, axis] = steps
        new_grid[moving, other] = 0
        return HousingState(tuple((int(u), int(v)) for u, v in new_grid), (offsets[0], offsets[1]))


@dataclass(frozen=True, eq=False)
class Linapod:
    """The one-motor 6-PUS linapod of thesis ch. 2 (a switched robot: its modes are housing states).

    All lengths SI. ``heights`` (6,), ``platform_points`` (6, 3) (spherical-pair
    centres, platform frame), ``leg_lengths`` (6,), ``extents`` (2, 2): the
    guide I and guide II segments ``[min, max]`` along x and y.
    """

    name: str
    architecture: str
    description: str
    reference: str
    pitch: float
    housing_width: float
    extents: FloatArray
    heights: FloatArray
    platform_points: FloatArray
    leg_lengths: FloatArray
    home: Pose
    home_state: HousingState
    parking_state: HousingState | None
    pitch_tolerance: float
    singular_tolerance: float
    characteristic_length: float
    source: dict[str, Any] = field(default_factory=dict)

    kind = RobotKind.SWITCHED
    task_space = TaskSpace.SE3

    @property
    def dof(self) -> int:
        return 6

    @property
    def hook_range(self) -> IntArray:
        """``[[lo_I, hi_I], [lo_II, hi_II]]``: the aligned hook indices that lie on each guide segment."""
        scaled = self.extents / self.pitch
        lo = np.ceil(scaled[:, 0] - 1e-9).astype(int)
        hi = np.floor(scaled[:, 1] + 1e-9).astype(int)
        return np.column_stack([lo, hi])

    def universal_joint_centres(self, state: HousingState) -> FloatArray:
        """U-joint centres ``(x, y, h_i)`` of a state in the base frame, shape (6, 3) (sec. 2.2)."""
        xy = state.positions(self.pitch)
        return np.column_stack([xy, self.heights])

    def check_state(self, state: HousingState) -> None:
        """Raise ValueError naming the housing that lies off its guide segment."""
        xy = state.positions(self.pitch)
        tol = 1e-9 * self.pitch
        for i, (rack, index) in enumerate(state.housings):
            axis = 0 if rack == "I" else 1
            value = xy[i, axis]
            if rack != "X" and not (self.extents[axis, 0] - tol <= value <= self.extents[axis, 1] + tol):
                raise ValueError(f"housings[{i}] = {[rack, index]}: position {value:.6g} m is off guide {rack}")

    def move(self, state: HousingState, rack: str, distance: float) -> HousingState:
        """One transition: ``rack`` moved by ``distance`` (m) under the hooking rules (see HousingState.move)."""
        return state.move(rack, distance, self.pitch, self.extents)

    # ---- the switched-robot protocol: modes are states ---------------------------------
    def modes(self) -> list[str]:
        """Names of the named states of the file (home, parking); :meth:`mode` takes any state name."""
        names = [self.home_state.name()]
        if self.parking_state is not None and self.parking_state != self.home_state:
            names.append(self.parking_state.name())
        return names

    def state_of(self, name: str | HousingState) -> HousingState:
        """A state from a :class:`HousingState`, a state name, ``"home"``/``"parking"`` or state JSON text."""
        if isinstance(name, HousingState):
            return name
        if name == "home":
            return self.home_state
        if name == "parking":
            if self.parking_state is None:
                raise ValueError(f"robot {self.name!r} has no parking_state")
            return self.parking_state
        if name.lstrip().startswith("{"):
            data = json.loads(name)
            offsets = data.get("offsets", {})
            return HousingState.from_housings(data["housings"], (offsets.get("I", 0.0), offsets.get("II", 0.0)))
        return HousingState.from_name(name)

    def mode(self, name: str | HousingState) -> GoughStewart:
        """The 6-US structure of a state as a holonomic Gough-Stewart robot (thesis sec. 2.3).

        Its base points are the U-joint centres of the state, its joints the leg
        lengths (fixed here: FK at :attr:`leg_lengths` gives the assembly
        modes). Its home is the assembly mode reached by Newton from the robot's
        home pose (the robot's home when Newton does not converge).
        """
        state = self.state_of(name)
        self.check_state(state)
        robot = self._structure(state, self.home)
        fk = robot.forward_kinematics(self.leg_lengths, self.home)
        if bool(fk.converged):
            robot = self._structure(state, fk.pose)
        return robot

    def _structure(self, state: HousingState, home: Pose) -> GoughStewart:
        return self.six_us(self.universal_joint_centres(state), home, state)

    def six_us(self, base: FloatArray, home: Pose, state: HousingState | None = None) -> GoughStewart:
        """The 6-US structure with U-joint centres ``base`` (6, 3) as a Gough-Stewart robot."""
        label = state.name() if state is not None else "intermediate"
        base_axes, platform_axes = cone_axes_at(base, self.platform_points, home)
        return GoughStewart(
            name=f"{self.name}[{label}]",
            architecture="linapod-6US",
            description=f"6-US structure of {self.name} in state {label}",
            reference=self.reference,
            base_points=base,
            platform_points=self.platform_points,
            stroke_min=np.zeros(6),
            stroke_max=np.full(6, np.inf),
            base_cone=np.pi,
            platform_cone=np.pi,
            leg_radius=0.0,
            base_axes=base_axes,
            platform_axes=platform_axes,
            characteristic_length=self.characteristic_length,
            home=home,
            source={"state": state.to_json()} if state is not None else {},
        )

    # ---- kinematics of a state ----------------------------------------------------------
    def leg_lines(self, state: HousingState, pose: Pose) -> FloatArray:
        """Homogenised Plucker coordinates of the six leg axes, shape (..., 6, 6) (sec. 2.3).

        Moments are taken about the platform reference point and divided by the
        characteristic length, so the rank test does not depend on units.
        """
        u_centres = self.universal_joint_centres(state)
        s_centres = rotate_points(pose.rotation, self.platform_points) + pose.position[..., None, :]
        lines = plucker_from_points(u_centres - pose.position[..., None, :], s_centres - pose.position[..., None, :])
        return np.concatenate([lines[..., :3], lines[..., 3:] / self.characteristic_length], axis=-1)

    def singularity_measure(self, state: HousingState, pose: Pose) -> FloatArray:
        """``sigma_min / sigma_max`` of the leg-line matrix: 0 where the 6-US structure is singular.

        Thesis sec. 2.3: the structure is an uncertainty configuration exactly
        when the six leg axes are linearly dependent lines (conditions (a)-(c)).
        """
        sv = np.linalg.svd(self.leg_lines(state, pose), compute_uv=False)
        return sv[..., -1] / sv[..., 0]

    def leg_length_residual(self, state: HousingState, pose: Pose) -> FloatArray:
        """``|S_i - U_i| - l_i`` per leg, shape (..., 6)."""
        u_centres = self.universal_joint_centres(state)
        s_centres = rotate_points(pose.rotation, self.platform_points) + pose.position[..., None, :]
        return np.linalg.norm(s_centres - u_centres, axis=-1) - self.leg_lengths

    def forward_kinematics(
        self, state: HousingState | str, guess: Pose | None = None, *, tol: float = 1e-12, max_iter: int = 50
    ) -> ForwardKinematics:
        """The assembly mode of a state reached by damped Newton from ``guess`` (default: home)."""
        state = self.state_of(state)
        robot = self._structure(state, guess or self.home)
        return robot.forward_kinematics(self.leg_lengths, guess or self.home, tol=tol, max_iter=max_iter)

    def assembly_modes(self, state: HousingState | str, *, seed: int | None = 0) -> dict[str, Any]:
        """All assembly modes of the 6-US structure of a state (thesis sec. 2.3: at most 40).

        Uses the all-solutions Gough-Stewart solver (:mod:`parakin.solvers.allsolutions`).
        Returns the real modes (``"poses"``: list of pose JSON, ``"residual"``,
        ``"singularity_measure"``) with ``"count"``, ``"real_count"`` and
        ``"complete"`` from the solver.
        """
        from parakin.solvers.allsolutions import forward_kinematics_all

        state = self.state_of(state)
        self.check_state(state)
        sol = forward_kinematics_all(
            self.universal_joint_centres(state), self.platform_points, self.leg_lengths, seed=seed
        )
        real = np.flatnonzero(sol.real)
        poses = Pose.from_quaternion(sol.position[real], sol.quaternion[real])
        measure = self.singularity_measure(state, poses) if real.size else np.zeros(0)
        return {
            "state": state.to_json(),
            "count": sol.count,
            "real_count": sol.real_count,
            "complete": bool(sol.complete),
            "poses": [poses[i].to_json() for i in range(real.size)],
            "residual": sol.residual[real].tolist(),
            "singularity_measure": measure.tolist(),
        }

    def inverse_kinematics_report(self, pose: Pose) -> tuple[dict[str, Any], bool]:
        """The ``parakin ik`` payload: the housing arrangements of ``pose`` (thesis sec. 2.3).

        Keys ``"status"`` (``"ok"`` when at least one non-singular state
        survives, else ``"unreachable: ..."`` naming the first filter that left
        nothing), ``"pose"`` and ``"arrangements"`` (``"counts"`` after each
        filter of :data:`parakin.robots.linapod_ik.FILTERS`, ``"states"``,
        ``"singularity_measures"``, ``"rounding"``). ``ok`` is True when a state
        survives.
        """
        from parakin.robots.linapod_ik import FILTERS, arrangements, arrangements_to_json

        result = arrangements(self, pose)
        empty = next((key for key in FILTERS if result.counts[key] == 0), None)
        status = "ok" if empty is None else f"unreachable: no housing arrangement passes the {empty!r} filter"
        payload = {"status": status, "pose": pose.to_json(), "arrangements": arrangements_to_json(result)}
        return payload, empty is None

    def describe(self) -> dict[str, Any]:
        """The validated description in SI units (what ``parakin show`` prints)."""
        out: dict[str, Any] = {
            **describe_header(self),
            "pitch": self.pitch,
            "housing_width": self.housing_width,
            "guides": {"I": self.extents[0].tolist(), "II": self.extents[1].tolist()},
            "hook_range": {"I": self.hook_range[0].tolist(), "II": self.hook_range[1].tolist()},
            "heights": self.heights.tolist(),
            "platform_points": self.platform_points.tolist(),
            "leg_lengths": self.leg_lengths.tolist(),
            "pitch_tolerance": self.pitch_tolerance,
            "singular_tolerance": self.singular_tolerance,
            "characteristic_length": self.characteristic_length,
            "home": self.home.to_json(),
            "home_state": self.home_state.to_json(),
            "modes": self.modes(),
        }
        if self.parking_state is not None:
            out["parking_state"] = self.parking_state.to_json()
        out.update(self.source)
        return out


def build(desc: LinapodFile) -> Linapod:
    """The robot of a validated ``linapod`` file, in SI units.

    Raises ValueError when ``home`` is not an assembly mode of ``home_state``
    (leg-length residual above ``pitch_tolerance``), so a catalog home is
    always reachable.
    """
    ls, angle = desc.length_scale(), desc.angle_scale()
    pitch = desc.pitch * ls
    platform = points_array(desc.platform_points, ls)
    extents = np.array([[desc.guides.I.min, desc.guides.I.max], [desc.guides.II.min, desc.guides.II.max]]) * ls
    home = parse_pose(desc.home.as_json(ls, angle), TaskSpace.SE3, "home")
    length = desc.characteristic_length * ls if desc.characteristic_length else float(
        np.mean(np.linalg.norm(platform, axis=1))
    )
    parking = HousingState.from_housings(desc.parking_state.housings) if desc.parking_state else None  # type: ignore[arg-type]
    robot = Linapod(
        name=desc.name,
        architecture=desc.architecture,
        description=desc.description,
        reference=desc.reference,
        pitch=pitch,
        housing_width=(desc.housing_width or desc.pitch) * ls,
        extents=extents,
        heights=np.asarray(desc.heights, dtype=float) * ls,
        platform_points=platform,
        leg_lengths=np.asarray(desc.leg_lengths, dtype=float) * ls,
        home=home,
        home_state=HousingState.from_housings(desc.home_state.housings),  # type: ignore[arg-type]
        parking_state=parking,
        pitch_tolerance=(desc.pitch_tolerance * ls) if desc.pitch_tolerance else 1e-3 * pitch,
        singular_tolerance=desc.singular_tolerance,
        characteristic_length=length,
    )
    for name, state in (("home_state", robot.home_state), ("parking_state", robot.parking_state)):
        if state is not None:
            robot.check_state(state)
    residual = float(np.max(np.abs(robot.leg_length_residual(robot.home_state, home))))
    if residual > robot.pitch_tolerance:
        raise ValueError(
            f"home: not an assembly mode of home_state (leg-length residual {residual:.3g} m > pitch_tolerance)"
        )
    return robot


registry.register("linapod", LinapodFile, build, "one-motor 6-PUS linapod with racks and hooked housings (ch. 2)")
