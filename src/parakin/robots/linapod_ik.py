"""Inverse kinematics of the one-motor linapod: housing arrangements of a platform pose (thesis sec. 2.3).

For a pose ``(p, R)`` the spherical-pair centre of leg ``i`` is ``s_i = p + R b_i``
and its universal-joint centre must lie on the leg's T-path at distance
``l_i`` from ``s_i``: the intersections of the sphere ``|x - s_i| = l_i`` with the
two sides of the T (at most 4 per leg),

* on guide I, ``x = s_x +- sqrt(l^2 - s_y^2 - (h_i - s_z)^2)``, ``y = 0``;
* on guide II, ``y = s_y +- sqrt(l^2 - s_x^2 - (h_i - s_z)^2)``, ``x = 0``.

The at most ``4^6 = 4096`` leg arrangements are filtered, in the order of the
thesis, by

1. ``segments``: the intersection lies on the real segment of its T-path side;
2. ``distinct``: no two housings overlap (axis-aligned squares of side
   ``housing_width`` centred at the housing positions);
3. ``pitch``: on each rack the housings are a multiple of the pitch apart
   (within ``pitch_tolerance``: an exact match has measure zero for a generic
   pose, so the tolerance says how close to the asked pose the realised one
   must be); a housing at the crossing belongs to both racks;
4. ``non_singular``: the six leg axes are independent lines, i.e. the
   homogenised Plucker matrix has ``sigma_min / sigma_max >= singular_tolerance``
   (no arrangement of the singular kinds (a)-(c) of sec. 2.3).

All filters are evaluated on arrays of arrangements (no loop over arrangements).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.lines import plucker_from_points
from parakin.geometry.pose import Pose
from parakin.robots.linapod import HousingState, Linapod, _wrap_offset

FloatArray = NDArray[np.float64]

#: Filter names, in the order they are applied (the CLI ``"counts"`` keys).
FILTERS = ("intersections", "segments", "distinct", "pitch", "non_singular")

_PAIRS = np.array(list(combinations(range(6), 2)))


@dataclass(frozen=True)
class LegIntersections:
    """The four sphere / T-path candidates of each leg, arrays of shape (6, 4).

    Columns 0-1 are on guide I (``x = s_x -+ root``), 2-3 on guide II. ``position``
    is the coordinate along the guide (m), NaN where ``real`` is False.
    """

    rack: NDArray[np.int_]
    position: FloatArray
    real: NDArray[np.bool_]
    on_segment: NDArray[np.bool_]


def leg_intersections(robot: Linapod, pose: Pose) -> LegIntersections:
    """Sphere / T-path intersections of every leg (thesis sec. 2.3: at most four per leg)."""
    if pose.shape != () or pose.position is None:
        raise ValueError(f"pose must be a single SE(3) pose, got batch shape {pose.shape}")
    s = pose.position + robot.platform_points @ pose.rotation.T
    dz2 = (robot.heights - s[:, 2]) ** 2
    disc = np.stack([robot.leg_lengths**2 - s[:, 1] ** 2 - dz2, robot.leg_lengths**2 - s[:, 0] ** 2 - dz2], axis=1)
    real2 = disc >= 0.0
    root = np.sqrt(np.where(real2, disc, 0.0))
    centre = s[:, :2]
    position = np.stack([centre[:, 0] - root[:, 0], centre[:, 0] + root[:, 0],
                         centre[:, 1] - root[:, 1], centre[:, 1] + root[:, 1]], axis=1)
    real = np.repeat(real2, 2, axis=1)
    position = np.where(real, position, np.nan)
    rack = np.tile(np.array([0, 0, 1, 1]), (6, 1))
    tol = 1e-9 * robot.pitch
    lo, hi = robot.extents[rack, 0], robot.extents[rack, 1]
    with np.errstate(invalid="ignore"):
        on_segment = real & (position >= lo - tol) & (position <= hi + tol)
    return LegIntersections(rack, position, real, on_segment)


@dataclass(frozen=True)
class Arrangements:
    """Result of the linapod inverse kinematics for one pose.

    ``counts`` holds the number of arrangements left after each filter (keys
    :data:`FILTERS`); ``states`` the surviving housing states, with per state
    the leg-line ``singularity_measure``, the ``rounding`` (largest distance,
    m, between a housing's exact position and the hook-grid position of the
    state) and the ``universal_joint_centres`` (K, 6, 3).
    """

    pose: Pose
    counts: dict[str, int]
    states: list[HousingState]
    singularity_measure: FloatArray
    rounding: FloatArray
    universal_joint_centres: FloatArray


def _pitch_residual(delta: FloatArray, pitch: float) -> FloatArray:
    return np.abs(delta - pitch * np.rint(delta / pitch))


def _states_from(robot: Linapod, rack: NDArray[np.int_], position: FloatArray) -> tuple[list[HousingState], FloatArray]:
    """Hook-grid states of arrangements (M, 6) and their rounding distances (M,)."""
    pitch, tol = robot.pitch, robot.pitch_tolerance
    crossing = np.abs(position) <= tol
    states, rounding = [], np.zeros(len(rack))
    for m in range(len(rack)):
        offsets = [0.0, 0.0]
        if not crossing[m].any():
            for r in (0, 1):
                pos = position[m][rack[m] == r]
                if pos.size:
                    ref = pos[0] - pitch * np.rint(pos[0] / pitch)
                    folded = pos - pitch * np.rint((pos - ref) / pitch)
                    offsets[r] = _wrap_offset(float(np.mean(folded)), pitch)
        grid, worst = [], 0.0
        for i in range(6):
            if crossing[m, i]:
                grid.append((0, 0))
                worst = max(worst, abs(position[m, i]))
                continue
            r = int(rack[m, i])
            k = int(np.rint((position[m, i] - offsets[r]) / pitch))
            worst = max(worst, abs(k * pitch + offsets[r] - position[m, i]))
            grid.append((k, 0) if r == 0 else (0, k))
        states.append(HousingState(tuple(grid), (offsets[0], offsets[1])))
        rounding[m] = worst
    return states, rounding


def arrangements(robot: Linapod, pose: Pose) -> Arrangements:
    """All housing states that put the platform at ``pose``, with the count after each filter.

    Thesis sec. 2.3 (inverse kinematics of the linapod; filters in the module
    docstring). Only arrangements that pass the ``segments`` filter are built
    explicitly (``intersections`` is the product of the per-leg numbers of real
    intersections).
    """
    legs = leg_intersections(robot, pose)
    counts = {"intersections": int(np.prod(legs.real.sum(axis=1))),
              "segments": int(np.prod(legs.on_segment.sum(axis=1)))}
    choices = [np.flatnonzero(legs.on_segment[i]) for i in range(6)]
    if counts["segments"] == 0:
        combos = np.zeros((0, 6), dtype=int)
    else:
        grids = np.meshgrid(*choices, indexing="ij")
        combos = np.stack([g.ravel() for g in grids], axis=1)
    leg_index = np.arange(6)
    rack = legs.rack[leg_index, combos]
    position = legs.position[leg_index, combos]

    # Housing centres in the guide plane: squares of side w overlap iff max(|dx|, |dy|) < w.
    xy = np.zeros(position.shape + (2,))
    xy[rack == 0, 0] = position[rack == 0]
    xy[rack == 1, 1] = position[rack == 1]
    gap = np.max(np.abs(xy[:, _PAIRS[:, 0]] - xy[:, _PAIRS[:, 1]]), axis=-1)
    keep = np.all(gap >= robot.housing_width - robot.pitch_tolerance, axis=1)
    counts["distinct"] = int(keep.sum())
    rack, position = rack[keep], position[keep]

    tol = robot.pitch_tolerance
    crossing = np.abs(position) <= tol
    ri, rj = rack[:, _PAIRS[:, 0]], rack[:, _PAIRS[:, 1]]
    ci, cj = crossing[:, _PAIRS[:, 0]], crossing[:, _PAIRS[:, 1]]
    same_rack = (ri == rj) | ci | cj
    residual = _pitch_residual(position[:, _PAIRS[:, 0]] - position[:, _PAIRS[:, 1]], robot.pitch)
    # Across racks, a crossing housing ties the other one to the hook grid through the crossing.
    residual = np.where(ri == rj, residual, np.where(ci, _pitch_residual(position[:, _PAIRS[:, 1]], robot.pitch),
                                                     _pitch_residual(position[:, _PAIRS[:, 0]], robot.pitch)))
    keep = np.all(~same_rack | (residual <= tol), axis=1)
    counts["pitch"] = int(keep.sum())
    rack, position = rack[keep], position[keep]

    u_centres = np.zeros(position.shape + (3,))
    u_centres[..., 0] = np.where(rack == 0, position, 0.0)
    u_centres[..., 1] = np.where(rack == 1, position, 0.0)
    u_centres[..., 2] = robot.heights
    s_centres = pose.position + robot.platform_points @ pose.rotation.T
    if len(position):
        lines = plucker_from_points(u_centres - pose.position, np.broadcast_to(s_centres - pose.position, u_centres.shape))
        lines[..., 3:] /= robot.characteristic_length
        sv = np.linalg.svd(lines, compute_uv=False)
        measure = sv[:, -1] / sv[:, 0]
    else:
        measure = np.zeros(0)
    keep = measure >= robot.singular_tolerance
    counts["non_singular"] = int(keep.sum())
    states, rounding = _states_from(robot, rack[keep], position[keep])
    return Arrangements(pose, counts, states, measure[keep], rounding, u_centres[keep])


def arrangements_to_json(result: Arrangements) -> dict[str, Any]:
    """``{"counts": {...}, "states": [...], "singularity_measures": [...], "rounding": [...]}``."""
    return {
        "counts": {key: int(result.counts[key]) for key in FILTERS},
        "states": [s.to_json() for s in result.states],
        "singularity_measures": [float(v) for v in result.singularity_measure],
        "rounding": [float(v) for v in result.rounding],
    }
