"""The stagnation case of the nbRRPS robots (thesis 000 sec. 3.5): leg planes, the detector, the program.

What the thesis reports
-----------------------
Sec. 3.5 (second video of the prototype): "the special case where all leg
planes, defined by ``w_1i`` (see Fig. 3.1), intersect on a line and the legs
move with the same vertical velocity. In this case there is a stagnation of the
rotation, no matter neither the number of maneuver iterations, nor which pair of
clutches are engaged. In theory they could all be engaged or not and the effect
will still occur." No numbers are printed; the claim is qualitative.

What is reproduced here, in parakin's model of the legs
-------------------------------------------------------
The *plane of leg i* is the plane through the base joint ``a_i`` normal to
``w_1i(phi_i)``; it holds the leg, and a locked clutch keeps the leg in it
(:mod:`parakin.robots.brrps`). *The same vertical velocity* means that every
platform joint ``P_i`` moves with one common velocity along the shared line:
the platform translates along it, and the actuator program is
``l_i(s) = |p + s lambda + R b_i - a_i|`` (:func:`translation_program`; for legs
with equal lengths and equal horizontal offsets, as in
:func:`relocate_legs_through_line`, the programs of all legs are the same: equal
leg speeds).

The statement proved and tested (tests/robots/test_brrps_stagnation.py): if a
direction ``lambda`` lies in every leg plane, then ``lambda . w_1i = 0`` for every
leg, so the translation ``p -> p + s lambda`` keeps *every* leg in its plane: it
lies on the motion manifold of every clutch mode, of every switching sequence and
of all clutches engaged at once. It gives exactly the program's leg lengths, so
wherever the clutch mode is not singular along it, forward kinematics tracked in
any mode follows this translation: the orientation and every angle ``phi_i``
stay constant (the clutches never have anything to hold, so engaging or releasing
them changes nothing). Planes through one line share its direction; this is the
thesis' condition.

What the model adds to the thesis' statement
--------------------------------------------
In this package's model the clutch axes are all the base normal ``z`` (Fig. 3.1),
so every leg plane is vertical and *always* contains ``z``: vertical translation
is admissible in every mode at every pose, whether or not the planes share a line
(:attr:`StagnationCheck.shares_direction` is always true, ``lambda = z``). Hence,
kinematically, the condition that decides stagnation is the program (every
platform joint rising at one vertical speed), not the shared line; the line
(:attr:`StagnationCheck.shares_line`) is reported as the thesis states it. A
program that differs from the translation (e.g. equal leg speeds where the legs
have unequal lengths) turns the platform and, with clutch switching, accumulates
a rotation; the tests show both sides.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose
from parakin.model.errors import InputError
from parakin.robots.brrps import NBRRPS, NBRRPSFile, build

__all__ = [
    "LegPlanes", "leg_planes", "StagnationCheck", "stagnation_check", "translation_program",
    "relocate_legs_through_line", "ProgramRun", "track_program",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class LegPlanes:
    """The planes of the legs at a pose: ``normals . x = offsets`` (thesis sec. 3.5, Fig. 3.1).

    ``normals`` (..., n, 3) are the axes ``w_1i(phi_i)`` (unit), ``offsets``
    (..., n) are ``w_1i . a_i`` (m): the plane of leg ``i`` passes through its
    base joint ``a_i`` and contains the leg.
    """

    normals: FloatArray
    offsets: FloatArray


def leg_planes(robot: NBRRPS, pose: Pose) -> LegPlanes:
    """The leg planes of an nbRRPS robot at ``pose`` (batched), from :meth:`NBRRPS.configuration`."""
    normals = robot.configuration(pose).plane_normal
    offsets = np.einsum("...ik,ik->...i", normals, robot.base_points)
    return LegPlanes(normals, offsets)


@dataclass(frozen=True)
class StagnationCheck:
    """The conditions of the stagnation case of thesis sec. 3.5 at a batch of poses.

    ``direction`` (..., 3): the unit direction closest to lying in every leg plane
    (the right singular vector of the stacked normals for the smallest singular
    value; its sign makes the largest component positive), ``direction_residual``
    that smallest singular value (the largest ``|w_1i . direction|`` is at most
    this; 0 when every plane contains ``direction``). ``line_point`` (..., 3): the
    least-squares point of the planes (the point of the shared line nearest the
    origin when there is one), ``line_residual`` (m) its largest distance from a
    plane. ``shares_direction`` / ``shares_line``: the residuals within the
    tolerances (``shares_line`` is the thesis' "all leg planes intersect on a
    line"). ``translation_rates`` (..., n): leg rates ``g_i . direction`` of a
    unit-speed translation along ``direction`` ("the same vertical velocity").

    With ``leg_rates`` given: ``program_residual`` (relative distance of the rates
    from a multiple of ``translation_rates``), ``program_translates`` and
    ``stagnant`` = ``shares_direction & program_translates`` (the condition under
    which no clutch mode can rotate the platform, see the module docstring);
    otherwise these three are ``None``.
    """

    direction: FloatArray
    direction_residual: FloatArray
    line_point: FloatArray
    line_residual: FloatArray
    shares_direction: NDArray[np.bool_]
    shares_line: NDArray[np.bool_]
    translation_rates: FloatArray
    program_residual: FloatArray | None = None
    program_translates: NDArray[np.bool_] | None = None
    stagnant: NDArray[np.bool_] | None = None

    def to_json(self) -> dict[str, Any]:
        """Plain lists and floats (single pose or batch)."""
        out = {k: np.asarray(getattr(self, k)).tolist() for k in (
            "direction", "direction_residual", "line_point", "line_residual", "shares_direction", "shares_line",
            "translation_rates")}
        for key in ("program_residual", "program_translates", "stagnant"):
            value = getattr(self, key)
            out[key] = None if value is None else np.asarray(value).tolist()
        return out


def stagnation_check(
    robot: NBRRPS, pose: Pose, leg_rates: NDArray | None = None, *, angle_tol: float = 1e-9,
    length_tol: float = 1e-9, rate_tol: float = 1e-9,
) -> StagnationCheck:
    """Detect the stagnation case of thesis 000 sec. 3.5 at ``pose`` (batched over leading axes).

    The leg planes (:func:`leg_planes`) share a direction when the stacked
    normals ``W`` (n x 3) have a null vector: ``direction_residual`` = smallest
    singular value of ``W`` <= ``angle_tol``. They pass through one line when,
    moreover, ``W x = offsets`` has a solution: ``line_residual`` <=
    ``length_tol * L`` (``L`` the characteristic length). ``leg_rates`` (..., n),
    optional, is the actuators' velocity; it is a translation along the shared
    direction when ``leg_rates = v * translation_rates`` for one scalar ``v``
    (relative residual <= ``rate_tol``).

    The check is instantaneous (a velocity condition). A whole program stagnates
    when it is :func:`translation_program` of its start pose and the clutch modes
    it uses are not singular along it (then forward kinematics has no other
    branch to follow). See the module docstring for what the model implies.
    """
    planes = leg_planes(robot, pose)
    normals, offsets = planes.normals, planes.offsets
    _, sv, vh = np.linalg.svd(normals)
    direction = vh[..., -1, :]
    largest = np.take_along_axis(direction, np.argmax(np.abs(direction), axis=-1)[..., None], axis=-1)
    direction = direction * np.where(largest < 0, -1.0, 1.0)
    direction_residual = sv[..., -1]
    point = np.einsum("...ij,...j->...i", np.linalg.pinv(normals, rcond=max(angle_tol, 1e-15)), offsets)
    line_residual = np.max(np.abs(np.einsum("...ik,...k->...i", normals, point) - offsets), axis=-1)
    shares_direction = direction_residual <= angle_tol
    shares_line = shares_direction & (line_residual <= length_tol * robot.characteristic_length)
    unit = robot.legs(pose)[1]
    rates = np.einsum("...ik,...k->...i", unit, direction)
    residual = translates = stagnant = None
    if leg_rates is not None:
        given = np.asarray(leg_rates, dtype=float)
        if given.shape[-1:] != (robot.n_legs,):
            raise InputError(f"leg_rates must have shape (..., {robot.n_legs}), got {given.shape}")
        speed = np.einsum("...i,...i->...", given, rates) / np.einsum("...i,...i->...", rates, rates)
        scale = np.maximum(np.max(np.abs(given), axis=-1), 1e-300)
        residual = np.max(np.abs(given - speed[..., None] * rates), axis=-1) / scale
        translates = residual <= rate_tol
        stagnant = shares_direction & translates
    return StagnationCheck(direction, direction_residual, point, line_residual, shares_direction, shares_line,
                           rates, residual, translates, stagnant)


def translation_program(robot: NBRRPS, pose: Pose, distances: NDArray, direction: NDArray | None = None) -> FloatArray:
    """Leg lengths of the platform translated from ``pose`` by ``s * direction`` for each ``s`` in ``distances``.

    The actuator program of thesis sec. 3.5 "the legs move with the same vertical
    velocity": every platform joint moves by the same ``s * direction``
    (default: the base normal ``z``, which every leg plane of this model
    contains). ``pose`` is a single pose; returns shape (len(distances), n).
    """
    if pose.shape != ():
        raise InputError(f"translation_program takes a single pose, got batch shape {pose.shape}")
    s = np.atleast_1d(np.asarray(distances, dtype=float))
    if s.ndim != 1:
        raise InputError(f"distances must be a 1-D sequence, got shape {s.shape}")
    lam = np.array([0.0, 0.0, 1.0]) if direction is None else np.asarray(direction, dtype=float)
    norm = float(np.linalg.norm(lam)) if lam.shape == (3,) else 0.0
    if norm == 0.0:
        raise InputError(f"direction must be a non-zero 3-vector, got {np.asarray(direction).tolist()}")
    moved = Pose(pose.position + s[:, None] * (lam / norm), np.broadcast_to(pose.rotation, (len(s), 3, 3)))
    return robot.legs(moved)[0]


def relocate_legs_through_line(robot: NBRRPS, line_point: Sequence[float], name: str | None = None) -> NBRRPS:
    """A copy of ``robot`` with its platform joints moved so that, at home, every leg plane holds one vertical line.

    The thesis' prototype has legs on magnetic fixtures "to simplify any leg
    rearrangement" (sec. 3.5); this is such a rearrangement. At the home pose,
    platform joint ``i`` is put on the vertical plane through ``a_i`` and the
    vertical line through ``line_point = (x, y)`` (metres, base frame), on the
    side of the line, keeping its height and its horizontal distance from
    ``a_i``: leg lengths at home, strokes, cones, leg radius, home pose and
    sampling region are unchanged. With the equal horizontal offsets of the
    catalog robots, "the same vertical velocity" is then equal leg speeds.
    Raises ``InputError`` when a base joint lies on the line or the strokes
    differ between legs (a robot file holds one stroke).
    """
    c = np.asarray(line_point, dtype=float)
    if c.shape != (2,):
        raise InputError(f"line_point must be (x, y), got {np.asarray(line_point).tolist()}")
    home = robot.home
    world = robot.legs(home)[3]
    a = robot.base_points
    towards = c - a[:, :2]
    reach = np.linalg.norm(towards, axis=1)
    if np.any(reach < 1e-9 * robot.characteristic_length):
        raise InputError(f"line_point {c.tolist()}: a base joint lies on the line")
    offset = np.linalg.norm(world[:, :2] - a[:, :2], axis=1)
    moved = world.copy()
    moved[:, :2] = a[:, :2] + (offset / reach)[:, None] * towards
    platform = (moved - home.position) @ home.rotation
    if np.ptp(robot.stroke_min) > 0 or np.ptp(robot.stroke_max) > 0:
        raise InputError(f"{robot.name}: strokes differ between legs; relocate_legs_through_line needs one stroke")
    region = {key: robot.sampling_offsets[k].tolist() for k, key in enumerate(("x", "y", "z", "roll", "pitch", "yaw"))}
    desc = NBRRPSFile(
        name=name or f"{robot.name}-line-x{1e3 * c[0]:g}mm-y{1e3 * c[1]:g}mm",
        architecture="nbrrps",
        description=f"{robot.name} with every leg plane through the vertical line at {c.tolist()} m at home "
                    "(thesis 000 sec. 3.5, stagnation case).",
        reference="Thesis 000 sec. 3.5.",
        base_points=a.tolist(),
        platform_points=platform.tolist(),
        home={"position": home.position.tolist(), "quaternion": home.quaternion.tolist()},
        stroke=None if not np.isfinite(robot.stroke_max[0]) else {"min": float(robot.stroke_min[0]),
                                                                   "max": float(robot.stroke_max[0])},
        joint_limits={"base_cone": None if robot.base_cone >= np.pi else robot.base_cone,
                      "platform_cone": None if robot.platform_cone >= np.pi else robot.platform_cone},
        leg_radius=robot.leg_radius,
        characteristic_length=robot.characteristic_length,
        sampling_region=region,
    )
    return build(desc)


@dataclass(frozen=True)
class ProgramRun:
    """A sampled actuator program tracked by forward kinematics (:func:`track_program`).

    ``poses`` (K + 1,) and ``angles`` (K + 1, n, the ``phi_i`` of every leg) at
    each sample; ``locked`` the engaged clutch set (0-based) of each of the K
    segments; ``ok``: no segment failed to converge or jumped branch.
    """

    poses: Pose
    angles: FloatArray
    locked: list[tuple[int, ...]]
    ok: bool


def track_program(
    robot: NBRRPS, start: Pose, lengths: NDArray, locked: Sequence[Sequence[int]] | Sequence[int],
) -> ProgramRun:
    """Forward kinematics along a sampled leg-length program with a clutch set per segment.

    ``lengths`` (K + 1, n) are the set points (the first must be the start's
    leg lengths); ``locked`` is one clutch set (0-based legs) for every segment
    or a list of K sets. A clutch set is engaged at the angles ``phi`` the legs
    have when it is switched in (what a clutch does) and kept while it stays;
    each segment is one :meth:`BRRPSMode.track` step (Newton from the previous
    pose, branch checks), so the samples are exact solutions of the program
    (unlike a linear interpolation between far set points).
    """
    program = np.asarray(lengths, dtype=float)
    if program.ndim != 2 or program.shape[1] != robot.n_legs or len(program) < 2:
        raise InputError(f"lengths must have shape (K + 1, {robot.n_legs}) with K >= 1, got {program.shape}")
    if locked and np.ndim(locked[0]) == 0:
        sets = [tuple(int(i) for i in locked)] * (len(program) - 1)  # type: ignore[union-attr]
    else:
        sets = [tuple(int(i) for i in s) for s in locked]  # type: ignore[union-attr]
    if len(sets) != len(program) - 1:
        raise InputError(f"locked: {len(sets)} clutch sets for {len(program) - 1} segments")
    pose = start
    positions, rotations = [start.position], [start.rotation]
    angles = [robot.configuration(start).angles]
    ok = True
    mode = None
    for k, engaged in enumerate(sets):
        if mode is None or engaged != mode.locked:
            mode = robot.mode(engaged, robot.configuration(pose).angles[list(engaged)])
        track = mode.track(pose, program[k], program[k + 1], 1)
        ok &= bool(track.failed_at < 0)
        pose = Pose(track.poses.position[-1], track.poses.rotation[-1])
        positions.append(pose.position)
        rotations.append(pose.rotation)
        angles.append(robot.configuration(pose, angles[-1]).angles)
    return ProgramRun(Pose(np.stack(positions), np.stack(rotations)), np.stack(angles), sets, ok)
