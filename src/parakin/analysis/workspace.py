"""Workspace sweeps of holonomic robots: which poses of a grid satisfy which constraint.

Two sweeps, each counting every constraint separately and then together:

* :func:`constant_orientation_workspace` -- positions on an ``x, y, z`` grid at
  one platform orientation (SE(3) and Schoenflies robots);
* :func:`orientation_workspace` -- orientations on a roll-pitch-yaw grid at one
  position (SE(3) robots) or alone (SO(3) robots).

The constraints are the robot's own :meth:`limit_checks` (``stroke``,
``joint_cones``, ``leg_clearance`` for leg robots), ``reachable`` (the inverse
kinematics has a real solution) and ``singularity``: the inverse condition
number of the homogenised inverse Jacobian (see
:mod:`parakin.analysis.singularity`) is at least ``singularity_threshold``.
Work is done in chunks, on ``workers`` threads (default: every core; see
:mod:`parakin.parallel`); an optional ``progress(done, total)`` callback lets a
caller show a progress bar (the library itself never prints).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

from parakin import __version__
from parakin.analysis.singularity import singularity_measures
from parakin.fileio import atomic_path
from parakin.geometry.euler import rpy_to_matrix
from parakin.geometry.pose import Pose, TaskSpace
from parakin.parallel import SerialExecutor, chunks, executor_for

Progress = Callable[[int, int], None]
FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WorkspaceRequest:
    """What ``parakin workspace`` asks of a family with its own workspace representation."""

    resolution: int
    singularity_threshold: float
    output: Path | None = None
    progress: Progress | None = None
    options: dict[str, Any] = field(default_factory=dict)


CustomWorkspace = Callable[[Any, WorkspaceRequest], dict[str, Any]]
_CUSTOM: dict[str, CustomWorkspace] = {}


def register_workspace(architecture: str, sweep: CustomWorkspace) -> None:
    """Register the workspace sweep of a family whose workspace is not a pose grid.

    The function returns the CLI payload: ``"summary"`` (self-describing, with
    ``"robot"``, ``"sweep"``, ``"points"``, ``"satisfied"``, ``"feasible"``,
    ``"feasible_fraction"``, ``"parameters"``, ``"parakin_version"``) and, when
    ``request.output`` is set, ``"files"``. Example: the nS-2UPS orientation
    workspace in the (e_x, e_y, gamma) representation of thesis sec. 7.6.1.
    """
    _CUSTOM[architecture] = sweep


def custom_workspace(architecture: str) -> CustomWorkspace | None:
    """The registered sweep of an architecture, if it has its own."""
    import parakin.analysis  # noqa: F401  (the package registers the built-in ones)

    return _CUSTOM.get(architecture)


@dataclass(frozen=True)
class WorkspaceResult:
    """Masks over a grid, one per constraint, plus the inverse condition number.

    ``axes`` maps axis names (``x``, ``y``, ``z`` or ``roll``, ``pitch``, ``yaw``)
    to 1-D coordinate arrays; every mask has the grid shape
    ``tuple(len(a) for a in axes.values())``.
    """

    robot: str
    sweep: str
    axes: dict[str, FloatArray]
    masks: dict[str, NDArray[np.bool_]]
    inverse_condition: FloatArray
    parameters: dict[str, Any] = field(default_factory=dict)

    @property
    def feasible(self) -> NDArray[np.bool_]:
        out = np.ones(self.inverse_condition.shape, dtype=bool)
        for mask in self.masks.values():
            out &= mask
        return out

    @property
    def cell_measure(self) -> float:
        """Volume (m^3) or angular volume (rad^3) of one grid cell (uniform spacing)."""
        measure = 1.0
        for values in self.axes.values():
            measure *= float(values[1] - values[0]) if len(values) > 1 else 1.0
        return measure

    def summary(self) -> dict[str, Any]:
        """Self-describing summary (the CLI's ``"summary"`` key)."""
        total = int(self.inverse_condition.size)
        feasible = int(self.feasible.sum())
        return {
            "robot": self.robot,
            "sweep": self.sweep,
            "grid": {
                name: {"min": float(v[0]), "max": float(v[-1]), "count": int(len(v))} for name, v in self.axes.items()
            },
            "points": total,
            "satisfied": {name: int(mask.sum()) for name, mask in self.masks.items()},
            "feasible": feasible,
            "feasible_fraction": feasible / total if total else 0.0,
            "feasible_measure": feasible * self.cell_measure,
            "measure_unit": "m^3" if self.sweep == "constant-orientation" else "rad^3",
            "parameters": self.parameters,
            "parakin_version": __version__,
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        }

    def save_npz(self, path: str | Path) -> Path:
        """Save axes, masks, feasibility, inverse condition and the JSON summary (atomically)."""
        import json

        arrays: dict[str, Any] = {f"axis_{k}": v for k, v in self.axes.items()}
        arrays.update({f"mask_{k}": v for k, v in self.masks.items()})
        arrays["feasible"] = self.feasible
        arrays["inverse_condition"] = self.inverse_condition
        arrays["summary_json"] = np.array(json.dumps(self.summary()))
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                np.savez_compressed(fh, **arrays)
        return Path(path)


def _evaluate_chunk(item: tuple[Any, Pose, float, float | None]) -> tuple[dict[str, NDArray[np.bool_]], FloatArray]:
    """One chunk of a sweep (module level, so that worker processes can run it)."""
    robot, pose, singularity_threshold, characteristic_length = item
    ik = robot.inverse_kinematics(pose)
    checks = {"reachable": ik.reachable, **robot.limit_checks(pose, ik)}
    ic = singularity_measures(robot, pose, characteristic_length, ik).inverse_condition
    ic = np.where(ik.reachable, np.nan_to_num(ic, nan=0.0), 0.0)
    checks["singularity"] = ic >= singularity_threshold
    return checks, ic


def _sweep(
    robot: Any,
    poses: Callable[[slice], Pose],
    total: int,
    grid_shape: tuple[int, ...],
    singularity_threshold: float,
    characteristic_length: float | None,
    chunk: int,
    progress: Progress | None,
    workers: int | None,
) -> tuple[dict[str, NDArray[np.bool_]], FloatArray]:
    """Evaluate the grid in chunks of ``chunk`` poses, on :func:`parakin.parallel.executor_for` ``(workers)``
    (worker processes when there is more than one chunk: numpy's small batched LAPACK calls keep
    the GIL, so threads do not scale)."""
    parts = chunks(total, chunk)
    executor = executor_for(workers) if len(parts) > 1 else SerialExecutor()
    items = ((robot, poses(part), singularity_threshold, characteristic_length) for part in parts)
    masks: dict[str, NDArray[np.bool_]] = {}
    inverse_condition = np.empty(total)
    for part, (checks, ic) in zip(parts, executor.map(_evaluate_chunk, items)):
        inverse_condition[part] = ic
        for name, value in checks.items():
            masks.setdefault(name, np.empty(total, dtype=bool))[part] = value
        if progress is not None:
            progress(part.stop, total)
    return {k: v.reshape(grid_shape) for k, v in masks.items()}, inverse_condition.reshape(grid_shape)


def _axis(values: FloatArray, name: str) -> FloatArray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise ValueError(f"grid axis {name!r} must be a non-empty 1-D array of finite numbers")
    return arr


def constant_orientation_workspace(
    robot: Any,
    x: FloatArray,
    y: FloatArray,
    z: FloatArray,
    rotation: FloatArray | None = None,
    *,
    theta: float = 0.0,
    singularity_threshold: float = 0.01,
    characteristic_length: float | None = None,
    chunk: int = 20_000,
    progress: Progress | None = None,
    workers: int | None = None,
) -> WorkspaceResult:
    """Positions of an ``x, y, z`` grid at a fixed orientation.

    ``rotation`` (3x3) is the platform orientation for SE(3) robots (default:
    that of the home pose); Schoenflies robots use ``theta``.
    """
    if robot.task_space not in (TaskSpace.SE3, TaskSpace.SCHOENFLIES):
        raise ValueError(f"a constant-orientation sweep needs a robot that translates; {robot.name} is {robot.task_space.value}")
    axes = {"x": _axis(x, "x"), "y": _axis(y, "y"), "z": _axis(z, "z")}
    grid = np.stack(np.meshgrid(axes["x"], axes["y"], axes["z"], indexing="ij"), axis=-1).reshape(-1, 3)
    shape = tuple(len(a) for a in axes.values())
    if robot.task_space is TaskSpace.SCHOENFLIES:
        make = lambda part: Pose.schoenflies(grid[part], np.full(len(grid[part]), theta))  # noqa: E731
        orientation: Any = {"theta": theta}
    else:
        rot = robot.home.rotation if rotation is None else np.asarray(rotation, dtype=float)
        make = lambda part: Pose(grid[part], np.broadcast_to(rot, (len(grid[part]), 3, 3)))  # noqa: E731
        orientation = {"matrix": rot.tolist()}
    masks, ic = _sweep(robot, make, len(grid), shape, singularity_threshold, characteristic_length, chunk, progress, workers)
    params = {
        "orientation": orientation,
        "singularity_threshold": singularity_threshold,
        "characteristic_length": robot.characteristic_length if characteristic_length is None else characteristic_length,
    }
    return WorkspaceResult(robot.name, "constant-orientation", axes, masks, ic, params)


def orientation_workspace(
    robot: Any,
    roll: FloatArray,
    pitch: FloatArray,
    yaw: FloatArray,
    position: FloatArray | None = None,
    *,
    singularity_threshold: float = 0.01,
    characteristic_length: float | None = None,
    chunk: int = 20_000,
    progress: Progress | None = None,
    workers: int | None = None,
) -> WorkspaceResult:
    """Orientations ``R = Rz(yaw) Ry(pitch) Rx(roll)`` of a grid at a fixed position.

    ``position`` is used by SE(3) robots (default: the home position) and must be
    omitted for SO(3) robots.
    """
    if robot.task_space not in (TaskSpace.SE3, TaskSpace.SO3):
        raise ValueError(f"an orientation sweep needs an SE(3) or SO(3) robot; {robot.name} is {robot.task_space.value}")
    axes = {"roll": _axis(roll, "roll"), "pitch": _axis(pitch, "pitch"), "yaw": _axis(yaw, "yaw")}
    rpy = np.stack(np.meshgrid(axes["roll"], axes["pitch"], axes["yaw"], indexing="ij"), axis=-1).reshape(-1, 3)
    shape = tuple(len(a) for a in axes.values())
    params: dict[str, Any] = {"orientation_parametrisation": "R = Rz(yaw) Ry(pitch) Rx(roll)"}
    if robot.task_space is TaskSpace.SE3:
        pos = robot.home.position if position is None else np.asarray(position, dtype=float)
        params["position"] = pos.tolist()
        make = lambda part: Pose(np.broadcast_to(pos, (len(rpy[part]), 3)), rpy_to_matrix(rpy[part]))  # noqa: E731
    else:
        if position is not None:
            raise ValueError(f"{robot.name} is an orientation-only robot: give no position")
        make = lambda part: Pose(None, rpy_to_matrix(rpy[part]))  # noqa: E731
    masks, ic = _sweep(robot, make, len(rpy), shape, singularity_threshold, characteristic_length, chunk, progress, workers)
    params["singularity_threshold"] = singularity_threshold
    params["characteristic_length"] = robot.characteristic_length if characteristic_length is None else characteristic_length
    return WorkspaceResult(robot.name, "orientation", axes, masks, ic, params)
