"""Maneuvers of nbRRPS robots through via poses: Alg. 3.1 BestViaPose (thesis sec. 3.3).

A maneuver from ``X_I = (l_I, phi_I)`` to ``X_F = (l_F, phi_F)`` with locking
sequence ``(S, T)`` (Fig. 3.3): with the clutches of ``S`` engaged at
``phi_I[S]`` the actuators go linearly from ``l_I`` to ``l_V``; the clutches are
switched (``T`` engaged at ``phi_F[T]``, ``S`` released); the actuators go
linearly from ``l_V`` to ``l_F``. The via pose ``V`` must keep the legs of ``S``
in their initial planes and put the legs of ``T`` in their final planes:
``4`` (n = 4) plane conditions on six pose coordinates, solved by Newton with
minimum-norm steps from ``X_I`` (the thesis' "local optimization ... starting
from the initial pose", function Candidate).

A candidate is rejected, with the first reason in this order, when the via
Newton or the forward kinematics along the path does not converge ("did not
converge"), the tracked solution jumps branch or ends away from ``V`` / ``F``
("changed branch"), a leg leaves its stroke ("out of stroke"), a U or S joint
leaves its cone ("joint limit") or two legs come closer than two leg radii
("collision"). Every reason found is also kept in ``flags``. The cost of a
valid maneuver is ``1 / n`` with ``n`` of eq. (3.25) at the via pose (the
smaller of the two structures the via pose belongs to; for the 5-bRRPS, whose
structures are not 2RS-2US, the inverse condition number of the closure
Jacobian stands in for ``n``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose
from parakin.geometry.rotations import so3_exp
from parakin.robots.brrps import NBRRPS, BRRPSMode, _pose_distance_h, _twist_update, axis_direction

FloatArray = NDArray[np.float64]
REASONS = ("did not converge", "changed branch", "out of stroke", "joint limit", "collision")


def _last(poses: Pose) -> Pose:
    """The last sample of a tracked path (poses with a trailing sample axis)."""
    return Pose(poses.position[..., -1, :], poses.rotation[..., -1, :, :])


#: Tilts (rad) of the restart seeds of :func:`via_pose`: roll and pitch of either sign.
VIA_TILT = 0.02


def via_pose(
    robot: NBRRPS, start: Pose, first: tuple[int, ...], first_angles: NDArray, second: tuple[int, ...],
    second_angles: NDArray, *, tol: float = 1e-11, max_iter: int = 30,
) -> tuple[Pose, NDArray[np.bool_], FloatArray]:
    """The via pose of Alg. 3.1 (function Candidate): Newton with minimum-norm steps from ``start``.

    Solves ``(p + R b_i - a_i) . w_1i = 0`` for ``i`` in ``first`` (angles
    ``first_angles``) and in ``second`` (``second_angles``); the step is
    ``d = -C^+ c`` in homogenised twist coordinates (``C`` the constraint
    Jacobian), i.e. the least change of pose. Returns (pose, converged, residual).

    Restarts. The leg planes are vertical (they hold ``z``), so at a level
    platform (roll = pitch = 0) the rows ``[w_i, (R b_i) x w_i]`` of ``C`` have no
    roll, pitch or heave entries (``R b_i`` and ``w_i`` are horizontal): ``C`` has
    rank 3 < 4 and tilting the platform changes the residual only to second
    order, so Newton from a level start cannot move towards a via pose that needs
    a tilt (e.g. every maneuver that turns a level platform about ``z``, the
    prototype's normal maneuver of sec. 3.5). Where Newton from ``start`` fails it
    is restarted from ``start`` tilted by :data:`VIA_TILT` in roll or pitch (four
    seeds); of the converged restarts the one nearest to ``start`` is kept.
    """
    legs = tuple(first) + tuple(second)
    angles = np.concatenate([np.asarray(first_angles, float), np.asarray(second_angles, float)], axis=-1)
    shape = np.broadcast_shapes(start.shape, angles.shape[:-1])
    position = np.broadcast_to(start.position, shape + (3,)).copy()
    rotation = np.broadcast_to(start.rotation, shape + (3, 3)).copy()
    angles = np.broadcast_to(angles, shape + angles.shape[-1:])
    position, rotation, err = _via_newton(robot, position, rotation, legs, angles, tol, max_iter)
    scale = robot.characteristic_length
    failed = ~(err <= tol * scale)
    if failed.any():
        # The four tilted seeds of every failed entry, solved as one batch (seed axis first).
        s0 = Pose(np.broadcast_to(start.position, shape + (3,))[failed],
                  np.broadcast_to(start.rotation, shape + (3, 3))[failed])
        tilts = VIA_TILT * np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0], [0, -1.0, 0]])
        seed_r = so3_exp(tilts)[:, None] @ s0.rotation
        seed_p = np.broadcast_to(s0.position, (4,) + s0.position.shape).copy()
        ang = np.broadcast_to(angles[failed], (4,) + angles[failed].shape)
        p, r, e = _via_newton(robot, seed_p, seed_r, legs, ang, tol, max_iter)
        d = np.where(e <= tol * scale, _pose_distance_h(Pose(p, r), s0, scale), np.inf)
        best = np.argmin(d, axis=0)
        found = np.isfinite(np.take_along_axis(d, best[None], axis=0)[0])
        cols = np.arange(best.size)
        idx = np.flatnonzero(failed.reshape(-1))[found]
        flat_p, flat_r, flat_e = position.reshape(-1, 3).copy(), rotation.reshape(-1, 3, 3).copy(), err.reshape(-1).copy()
        flat_p[idx] = p[best, cols][found]
        flat_r[idx] = r[best, cols][found]
        flat_e[idx] = e[best, cols][found]
        position, rotation, err = flat_p.reshape(shape + (3,)), flat_r.reshape(shape + (3, 3)), flat_e.reshape(shape)
    return Pose(position, rotation), err <= tol * scale, err


def _via_newton(robot: NBRRPS, position: FloatArray, rotation: FloatArray, legs: tuple[int, ...], angles: FloatArray,
                tol: float, max_iter: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Minimum-norm Newton on the plane conditions of :func:`via_pose` from one seed per entry (batched)."""
    scale = robot.characteristic_length
    w = axis_direction(angles)
    residual = robot.plane_residual(Pose(position, rotation), legs, angles)
    err = np.linalg.norm(residual, axis=-1)
    for _ in range(max_iter):
        if np.all(err <= tol * scale):
            break
        lever = robot.legs(Pose(position, rotation))[2][..., list(legs), :]
        jac = np.concatenate([w, np.cross(lever, w) / scale], axis=-1)
        gram = jac @ np.swapaxes(jac, -1, -2)
        ok = np.abs(np.linalg.det(gram)) > 1e-24
        gram = np.where(ok[..., None, None], gram, np.eye(len(legs)))
        step = -np.einsum("...ji,...j->...i", jac, np.linalg.solve(gram, residual[..., None])[..., 0])
        norm = np.linalg.norm(step, axis=-1, keepdims=True)
        step = np.where(ok[..., None], step * np.minimum(1.0, 0.25 * scale / np.maximum(norm, 1e-300)), 0.0)
        # Backtracking: halve the step until the residual norm decreases (at most 4 times).
        for _half in range(5):
            new_p, new_r = _twist_update(position, rotation, step, scale)
            new_res = robot.plane_residual(Pose(new_p, new_r), legs, angles)
            new_err = np.linalg.norm(new_res, axis=-1)
            better = new_err < err
            if np.all(better | (err <= tol * scale)):
                break
            step = np.where(better[..., None], step, 0.5 * step)
        accept = better & (err > tol * scale)
        position = np.where(accept[..., None], new_p, position)
        rotation = np.where(accept[..., None, None], new_r, rotation)
        residual = np.where(accept[..., None], new_res, residual)
        err = np.where(accept, new_err, err)
    return position, rotation, err


def structure_objective(mode: BRRPSMode, pose: Pose) -> FloatArray:
    """Distance-to-singularity objective of a mode at a pose: ``n`` of (3.25) for 4 legs, else 1/cond."""
    if mode.robot.n_legs == 4:
        from parakin.analysis.brrps_singularity import rsrs_indices

        return rsrs_indices(mode, pose).objective
    scale = mode.characteristic_length
    sv = np.linalg.svd(mode.full_jacobian(pose) * np.array([1, 1, 1, 1 / scale, 1 / scale, 1 / scale]),
                       compute_uv=False)
    return sv[..., -1] / sv[..., 0]


@dataclass(frozen=True)
class ManeuverBatch:
    """All locking sequences evaluated for a batch of (start, final) pairs.

    Arrays have shape ``batch + (n_sequences, ...)``: ``valid``, ``flags``
    (..., S, 5) in the order of :data:`REASONS`, ``reason`` (index of the first
    flag, -1 if valid), ``cost`` (inf if rejected), ``objective``, ``via``
    (poses, batch + (S,)), ``via_lengths`` (..., S, n), ``paths`` (tracked poses,
    batch + (S, 2 steps + 1)).
    """

    sequences: list[tuple[tuple[int, ...], tuple[int, ...]]]
    valid: NDArray[np.bool_]
    flags: NDArray[np.bool_]
    reason: NDArray[np.int_]
    cost: FloatArray
    objective: FloatArray
    via: Pose
    via_lengths: FloatArray
    start_lengths: FloatArray
    final_lengths: FloatArray
    paths: Pose
    steps: int

    @property
    def best(self) -> NDArray[np.int_]:
        """Index of the cheapest valid sequence per pair (-1 when none is valid)."""
        idx = np.argmin(self.cost, axis=-1)
        return np.where(np.any(self.valid, axis=-1), idx, -1)


def evaluate_maneuvers(
    robot: NBRRPS, start: Pose, final: Pose, *, steps: int = 16, end_tol: float = 1e-6
) -> ManeuverBatch:
    """Evaluate every locking sequence of Alg. 3.1 for a batch of pose pairs (batched over pairs).

    ``steps`` samples per motion of the linear leg-length interpolation
    ``I -> V`` and ``V -> F``; a tracked motion "changes branch" when it jumps
    (:meth:`BRRPSMode.track`) or ends farther than ``end_tol * L`` from the
    pose it should reach.
    """
    shape = np.broadcast_shapes(start.shape, final.shape)
    cfg_i = robot.configuration(start)
    cfg_f = robot.configuration(final)
    scale = robot.characteristic_length
    out: dict[str, list[Any]] = {k: [] for k in ("flags", "cost", "objective", "via", "lv", "paths")}
    sequences = robot.locking_sequences()
    for first, second in sequences:
        ang1 = np.broadcast_to(cfg_i.angles[..., list(first)], shape + (len(first),))
        ang2 = np.broadcast_to(cfg_f.angles[..., list(second)], shape + (len(second),))
        via, via_ok, _ = via_pose(robot, start, first, ang1, second, ang2)
        lv = robot.legs(via)[0]
        mode1 = BRRPSMode(robot, first, ang1)
        mode2 = BRRPSMode(robot, second, ang2)
        t1 = mode1.track(start, cfg_i.lengths, lv, steps)
        t2 = mode2.track(via, lv, cfg_f.lengths, steps)
        end1 = _pose_distance_h(_last(t1.poses), via, scale) > end_tol * scale
        end2 = _pose_distance_h(_last(t2.poses), final, scale) > end_tol * scale
        no_conv = ~via_ok | ~t1.converged | ~t2.converged
        branch = ~no_conv & (t1.branch_jump | t2.branch_jump | end1 | end2)
        path = Pose(
            np.concatenate([t1.poses.position, t2.poses.position[..., 1:, :]], axis=-2),
            np.concatenate([t1.poses.rotation, t2.poses.rotation[..., 1:, :, :]], axis=-3),
        )
        limits = robot.limit_checks(path)
        stroke = ~np.all(limits["stroke"], axis=-1)
        cones = ~np.all(limits["joint_cones"], axis=-1)
        collision = ~np.all(limits["leg_clearance"], axis=-1)
        flags = np.stack([no_conv, branch, stroke, cones, collision], axis=-1)
        objective = np.minimum(structure_objective(mode1, via), structure_objective(mode2, via))
        with np.errstate(divide="ignore"):
            cost = np.where(np.any(flags, axis=-1), np.inf, 1.0 / objective)
        for key, value in zip(out, (flags, cost, objective, via, lv, path)):
            out[key].append(value)
    flags = np.stack(out["flags"], axis=-2)
    valid = ~np.any(flags, axis=-1)
    reason = np.where(valid, -1, np.argmax(flags, axis=-1))
    via = Pose(np.stack([p.position for p in out["via"]], axis=-2), np.stack([p.rotation for p in out["via"]], axis=-3))
    paths = Pose(
        np.stack([p.position for p in out["paths"]], axis=-3), np.stack([p.rotation for p in out["paths"]], axis=-4)
    )
    return ManeuverBatch(
        sequences=sequences,
        valid=valid,
        flags=flags,
        reason=reason,
        cost=np.stack(out["cost"], axis=-1),
        objective=np.stack(out["objective"], axis=-1),
        via=via,
        via_lengths=np.stack(out["lv"], axis=-2),
        start_lengths=np.broadcast_to(cfg_i.lengths, shape + (robot.n_legs,)),
        final_lengths=np.broadcast_to(cfg_f.lengths, shape + (robot.n_legs,)),
        paths=paths,
        steps=steps,
    )


@dataclass(frozen=True)
class Maneuver:
    """The result of BestViaPose for one pair (Alg. 3.1): all candidates and the best index (-1: none)."""

    robot: NBRRPS
    start: Pose
    final: Pose
    batch: ManeuverBatch

    @property
    def best(self) -> int:
        return int(self.batch.best)

    @property
    def found(self) -> bool:
        return self.best >= 0

    @property
    def cost(self) -> float:
        return float(self.batch.cost[self.best]) if self.found else float("inf")

    @property
    def via(self) -> Pose | None:
        return self.batch.via[self.best] if self.found else None

    def program(self, index: int | None = None) -> list[dict[str, Any]]:
        """The actuator program of a candidate (default: the best): two motions with their clutches."""
        index = self.best if index is None else index
        if index < 0:
            return []
        first, second = self.batch.sequences[index]
        b = self.batch
        poses = (b.via[index], self.final)
        ends = (b.via_lengths[index], b.final_lengths)
        starts = (b.start_lengths, b.via_lengths[index])
        return [
            {
                "locked": [i + 1 for i in locked],
                "released": [i + 1 for i in range(self.robot.n_legs) if i not in locked],
                "leg_lengths": {"start": starts[k].tolist(), "end": ends[k].tolist()},
                "pose": poses[k].to_json(),
            }
            for k, locked in enumerate((first, second))
        ]


def best_via_pose(robot: NBRRPS, start: Pose, final: Pose, *, steps: int = 16) -> Maneuver:
    """Alg. 3.1 BestViaPose(X_I, X_F): the cheapest valid maneuver over all locking sequences."""
    if start.shape != () or final.shape != ():
        raise ValueError("best_via_pose takes single poses; use evaluate_maneuvers for batches")
    return Maneuver(robot, start, final, evaluate_maneuvers(robot, start, final, steps=steps))


def simulate_program(robot: NBRRPS, start: Pose, program: list[dict[str, Any]], steps: int = 40) -> Pose:
    """Re-simulate an actuator program by forward kinematics from ``start`` (an independent run).

    Each motion engages its clutches at the angles the legs have when it starts
    (what a real clutch does) and tracks FK along the linear leg-length path with
    ``steps`` samples (a finer discretisation than the planner's). Returns the
    poses at the end of each motion (batch shape (len(program),)).
    """
    pose = start
    reached = []
    for motion in program:
        locked = tuple(i - 1 for i in motion["locked"])
        angles = robot.configuration(pose).angles[list(locked)]
        mode = robot.mode(locked, angles)
        track = mode.track(pose, np.asarray(motion["leg_lengths"]["start"]), np.asarray(motion["leg_lengths"]["end"]),
                           steps)
        pose = _last(track.poses)
        reached.append(pose)
    return Pose(np.stack([p.position for p in reached]), np.stack([p.rotation for p in reached]))


def maneuver_to_json(maneuver: Maneuver) -> dict[str, Any]:
    """JSON of a maneuver with the CLI keys of issue #6 (``parakin maneuver``).

    ``status`` ("ok" / "no valid maneuver"), ``candidates`` (one per locking
    sequence: ``locked_first``, ``locked_second``, ``valid``, ``status``,
    ``reason``, ``reasons``, ``cost``, ``objective``, ``via_pose``, ``samples``
    of leg lengths), ``best`` (``sequence``, ``via``, ``cost``, ``program``),
    and top-level ``sequence``, ``via_pose``, ``cost``. 1-based leg numbers.
    """
    b = maneuver.batch
    candidates = []
    for k, (first, second) in enumerate(b.sequences):
        valid = bool(b.valid[k])
        samples = np.concatenate([
            np.linspace(b.start_lengths, b.via_lengths[k], b.steps + 1),
            np.linspace(b.via_lengths[k], b.final_lengths, b.steps + 1)[1:],
        ])
        candidates.append({
            "locked_first": [i + 1 for i in first],
            "locked_second": [i + 1 for i in second],
            "locked": [[i + 1 for i in first], [i + 1 for i in second]],
            "valid": valid,
            "status": "valid" if valid else "rejected",
            "reason": None if valid else REASONS[int(b.reason[k])],
            "reasons": [r for r, f in zip(REASONS, b.flags[k]) if f],
            "cost": float(b.cost[k]) if valid else None,
            "objective": float(b.objective[k]) if np.isfinite(b.objective[k]) else None,
            "via_pose": b.via[k].to_json(),
            "samples": samples.tolist(),
        })
    best = None
    if maneuver.found:
        first, second = b.sequences[maneuver.best]
        best = {
            "sequence": [i + 1 for i in first + second],
            "via": maneuver.via.to_json(),
            "cost": maneuver.cost,
            "program": maneuver.program(),
        }
    return {
        "status": "ok" if maneuver.found else "no valid maneuver",
        "robot": maneuver.robot.name,
        "from": maneuver.start.to_json(),
        "to": maneuver.final.to_json(),
        "candidates": candidates,
        "best": best,
        "sequence": best["sequence"] if best else None,
        "via_pose": best["via"] if best else None,
        "cost": best["cost"] if best else None,
    }
