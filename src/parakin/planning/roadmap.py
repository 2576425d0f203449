"""Probabilistic roadmap of nbRRPS maneuvers: Alg. 3.2 GenerateRoadmap and the query of thesis sec. 3.4.

Learning phase (sec. 3.4.1, Alg. 3.2): ``samples`` poses are drawn uniformly
(seeded RNG) in the robot's sampling region (x, y, z and roll-pitch-yaw about
home, thesis sec. 3.6); poses violating a stroke, a joint cone or the leg-leg
clearance are redrawn. Two samples are *neighbours* when the Euclidean norm of
their position difference is at most ``position_threshold`` and that of their
RPY difference at most ``orientation_threshold`` (the thesis' "Euclidean norm
between both their position and orientation components"; the defaults, both
infinite, make every pair neighbours, as the thesis' 4950 evaluated pairs of 100
samples are). Every neighbour pair is connected by Alg. 3.1 BestViaPose
(:func:`parakin.planning.maneuvers.evaluate_maneuvers`, batched over pairs and
run in chunks on an executor); the via pose and cost ``1 / n`` (3.25) of the best
maneuver are stored, cost infinite when none is valid. When a pair fails and
``intermediate`` is true, one intermediate configuration is added (sec. 3.4.1:
"add an intermediate configuration when two configurations fail to be connected
directly"); the thesis does not say how it is chosen, here it is the midpoint
(mean position, half-way slerp of the orientations) and it is connected to both
ends.

The roadmap graph is undirected: a maneuver ``I -> V -> F`` with locking
sequence ``(S, T)`` run backwards is ``F -> V -> I`` with ``(T, S)`` (at ``F`` the
legs of ``T`` are in the planes of ``phi_F[T]``, at ``V`` the legs of ``S`` in
those of ``phi_I[S]``), over the same poses, so it has the same limits and the
same cost. Every executed path is re-simulated independently
(:func:`execute_steps`), which also checks this.

Query (sec. 3.4.2): start and goal are connected by BestViaPose to their
``query_neighbours`` nearest roadmap nodes (homogenised distance ``|dp| + L
angle``) within the thresholds, and to each other directly; Dijkstra
(:func:`scipy.sparse.csgraph.dijkstra`) gives the cheapest path in total cost.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from parakin.fileio import atomic_path
from parakin.geometry.euler import matrix_to_rpy, rpy_to_matrix
from parakin.geometry.pose import Pose
from parakin.geometry.rotations import matrix_to_quat, quat_to_matrix, slerp, so3_log
from parakin.parallel import (  # noqa: F401  (ProcessExecutor: re-exported)
    Executor, ProcessExecutor, SerialExecutor, chunks, default_workers,
)
from parakin.planning.maneuvers import REASONS, evaluate_maneuvers
from parakin.robots.brrps import NBRRPS, _pose_distance_h

FloatArray = NDArray[np.float64]
Progress = Callable[[int, int], None]
FORMAT = "parakin-brrps-roadmap-1"

#: Table 3.2 of the thesis as reconstructed from its garbled extraction (values shifted one row up
#: at the two header rows "Connections" and "Manoeuvres"); the reconstruction is confirmed by the
#: text of sec. 3.6 (100 samples, 4950 pairs, 2275 failed, 644 after intermediates, 114,420
#: maneuvers checked, 92,245 discarded) and by 114,420 = 6 x 19,070. Keys are those of
#: :func:`Roadmap.statistics`. The text calls 3229 "the total number of configurations in the
#: roadmap", the table "intermediate configurations added"; the discard reasons overlap (a
#: maneuver can fail for several reasons), their sum exceeds the discarded count. The table's
#: "Established connections" (9356) exceeds the 4950 sample pairs, so it counts evaluated
#: connections that succeeded, intermediates' included: our ``edges``. The three reason rows
#: (64180, 87967, 201) follow the table's row order after the shift (limits, no convergence,
#: collisions); nothing in the text confirms that assignment.
TABLE_3_2: dict[str, int] = {
    "random_configurations": 100,
    "intermediate_configurations_added": 3229,
    "evaluated_connections": 19070,
    "possible_direct_connections": 4950,
    "failed_direct_connections": 2275,
    "failed_after_intermediate": 644,
    "edges": 9356,
    "maneuvers_evaluated": 114420,
    "maneuvers_discarded": 92245,
    "discarded_limits": 64180,
    "discarded_not_converged": 87967,
    "discarded_collision": 201,
}

#: Rates (numerator, denominator) in which Table 3.2 and a parakin roadmap are compared.
RATES: dict[str, tuple[str, str]] = {
    "failed direct / possible direct": ("failed_direct_connections", "possible_direct_connections"),
    "failed after intermediate / possible direct": ("failed_after_intermediate", "possible_direct_connections"),
    "edges / evaluated connections": ("edges", "evaluated_connections"),
    "intermediates / failed direct": ("intermediate_configurations_added", "failed_direct_connections"),
    "maneuvers discarded / evaluated": ("maneuvers_discarded", "maneuvers_evaluated"),
    "out of stroke or cone / evaluated": ("discarded_limits", "maneuvers_evaluated"),
    "not converged / evaluated": ("discarded_not_converged", "maneuvers_evaluated"),
    "collision / evaluated": ("discarded_collision", "maneuvers_evaluated"),
}


def rates(statistics: dict[str, int]) -> dict[str, float | None]:
    """The :data:`RATES` of a statistics dict (``None`` where the denominator is zero)."""
    return {name: (statistics[a] / statistics[b] if statistics[b] else None) for name, (a, b) in RATES.items()}


#: Which rows can be compared with ours as numbers (the rest depend on the unstated dimensions:
#: strokes, cone limits, leg radius, joint placement, and on the unstated intermediate strategy).
COMPARABLE = ("random_configurations", "possible_direct_connections")


def executor_for_workers(workers: int | None) -> Executor:
    """Serial for one worker, processes otherwise (``None``: all cores)."""
    workers = default_workers() if workers is None else workers
    return SerialExecutor() if workers == 1 else ProcessExecutor(workers)


# --------------------------------------------------------------------------- sampling


def pose_coordinates(pose: Pose) -> FloatArray:
    """``(x, y, z, roll, pitch, yaw)`` of a pose batch, shape (..., 6) (RPY: ``R = Rz Ry Rx``)."""
    return np.concatenate([pose.position, matrix_to_rpy(pose.rotation)], axis=-1)


def sample_poses(robot: NBRRPS, count: int, rng: np.random.Generator, *, max_rounds: int = 50) -> Pose:
    """``count`` poses uniform in the sampling region that satisfy every limit (Alg. 3.2 RandomPose).

    Drawn in batches of ``2 count``; infeasible draws are discarded. Raises
    ``ValueError`` when fewer than ``count`` feasible poses are found in
    ``max_rounds`` batches (the region is mostly outside the workspace).
    """
    if count < 0:
        raise ValueError(f"count must be >= 0, got {count}")
    region = robot.sampling_region()
    lo = np.array([b[0] for b in region.values()])
    hi = np.array([b[1] for b in region.values()])
    kept: list[FloatArray] = []
    have = 0
    for _ in range(max_rounds):
        if have >= count:
            break
        x = rng.uniform(lo, hi, (max(2 * count, 8), 6))
        pose = Pose(x[:, :3], rpy_to_matrix(x[:, 3:]))
        ok = np.all(np.stack(list(robot.limit_checks(pose).values())), axis=0)
        kept.append(x[ok])
        have += int(ok.sum())
    x = np.concatenate(kept)[:count] if kept else np.zeros((0, 6))
    if len(x) < count:
        raise ValueError(f"only {len(x)} of {count} sampled poses of {robot.name} satisfy the limits")
    return Pose(x[:, :3], rpy_to_matrix(x[:, 3:]))


def neighbour_pairs(poses: Pose, position_threshold: float = np.inf, orientation_threshold: float = np.inf
                    ) -> NDArray[np.int_]:
    """Pairs ``(i, j)``, ``i < j``, of neighbours (sec. 3.4.1), shape (m, 2), in row-major order.

    Neighbours: ``|p_i - p_j| <= position_threshold`` and ``|rpy_i - rpy_j| <= orientation_threshold``.
    """
    x = pose_coordinates(poses)
    i, j = np.triu_indices(len(x), k=1)
    dp = np.linalg.norm(x[i, :3] - x[j, :3], axis=-1)
    do = np.linalg.norm(x[i, 3:] - x[j, 3:], axis=-1)
    keep = (dp <= position_threshold) & (do <= orientation_threshold)
    return np.stack([i[keep], j[keep]], axis=-1).astype(int)


def midpoint(a: Pose, b: Pose) -> Pose:
    """The intermediate configuration of a failed pair: mean position, half-way slerp (batched)."""
    q = slerp(matrix_to_quat(a.rotation), matrix_to_quat(b.rotation), 0.5)
    return Pose(0.5 * (a.position + b.position), quat_to_matrix(q))


# --------------------------------------------------------------------------- connections


@dataclass(frozen=True)
class Connections:
    """Best maneuvers for a list of node pairs (rows): the record Alg. 3.2 stores.

    ``pairs`` (m, 2) node indices (from, to); ``sequence`` index of the best locking
    sequence in ``robot.locking_sequences()`` (-1: none valid); ``cost`` (inf: none);
    ``via_position`` / ``via_quaternion`` of the best via pose (NaN: none); ``flags``
    (m, S, 5) every candidate's rejection flags in the order of :data:`REASONS`.
    """

    pairs: NDArray[np.int_]
    sequence: NDArray[np.int_]
    cost: FloatArray
    via_position: FloatArray
    via_quaternion: FloatArray
    flags: NDArray[np.bool_]

    @property
    def valid(self) -> NDArray[np.bool_]:
        return self.sequence >= 0

    @staticmethod
    def concatenate(items: list["Connections"], n_sequences: int) -> "Connections":
        if not items:
            return Connections(np.zeros((0, 2), int), np.zeros(0, int), np.zeros(0), np.zeros((0, 3)),
                               np.zeros((0, 4)), np.zeros((0, n_sequences, len(REASONS)), bool))
        return Connections(*(np.concatenate([getattr(c, k) for c in items]) for k in
                             ("pairs", "sequence", "cost", "via_position", "via_quaternion", "flags")))


def _connect_chunk(args: tuple) -> Connections:
    """Evaluate BestViaPose for one chunk of pairs (module level so that processes can run it)."""
    robot, pairs, start_pos, start_rot, final_pos, final_rot, steps = args
    batch = evaluate_maneuvers(robot, Pose(start_pos, start_rot), Pose(final_pos, final_rot), steps=steps)
    best = batch.best
    rows = np.arange(len(best))
    pick = np.maximum(best, 0)
    found = best >= 0
    via_pos = np.where(found[:, None], batch.via.position[rows, pick], np.nan)
    via_q = np.where(found[:, None], matrix_to_quat(batch.via.rotation[rows, pick]), np.nan)
    cost = np.where(found, batch.cost[rows, pick], np.inf)
    return Connections(pairs, best, cost, via_pos, via_q, batch.flags)


def auto_chunk(count: int, executor: Executor | None) -> int:
    """Chunk size: one chunk per worker, at most 250 pairs.

    A call of :func:`evaluate_maneuvers` has a large fixed cost (its Newton and
    tracking loops run per call, not per pair: measured, about 50 times the cost of one more pair
    in a batch), so small builds split into as few chunks as there are workers; the
    cap keeps memory bounded and gives large builds many chunks to balance and to
    report progress with.
    """
    workers = int(getattr(executor, "workers", 1))
    return int(np.clip(np.ceil(count / max(workers, 1)), 1, 250))


def connect(robot: NBRRPS, nodes: Pose, pairs: NDArray[np.int_], *, steps: int = 16, chunk: int | None = None,
            executor: Executor | None = None, progress: Progress | None = None, done: int = 0,
            total: int | None = None) -> Connections:
    """BestViaPose (Alg. 3.1) for every pair of ``nodes`` in ``pairs``, in chunks on ``executor``.

    ``progress(done + k, total)`` is called after each chunk (``total`` defaults to
    ``done + len(pairs)``); ``chunk`` defaults to :func:`auto_chunk`.
    """
    executor = executor or SerialExecutor()
    pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
    chunk = chunk or auto_chunk(len(pairs), executor)
    total = done + len(pairs) if total is None else total
    jobs = [(robot, pairs[s], nodes.position[pairs[s, 0]], nodes.rotation[pairs[s, 0]],
             nodes.position[pairs[s, 1]], nodes.rotation[pairs[s, 1]], steps) for s in chunks(len(pairs), chunk)]
    out = []
    for result in executor.map(_connect_chunk, jobs):
        out.append(result)
        done += len(result.pairs)
        if progress is not None:
            progress(done, total)
    return Connections.concatenate(out, len(robot.locking_sequences()))


# --------------------------------------------------------------------------- the roadmap


@dataclass(frozen=True)
class Roadmap:
    """A roadmap of an nbRRPS robot: nodes (samples, then intermediates) and evaluated connections.

    ``direct`` holds the sample pairs of Alg. 3.2, ``bridged`` the connections of
    intermediate configurations to the ends of the failed pair they bridge
    (two rows per intermediate, in order); ``intermediate_of[k]`` is the failed
    pair (row of ``direct``) of intermediate node ``n_samples + k``.
    """

    robot_name: str
    nodes: Pose
    n_samples: int
    direct: Connections
    bridged: Connections
    intermediate_of: NDArray[np.int_]
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def connections(self) -> Connections:
        return Connections.concatenate([self.direct, self.bridged], self.direct.flags.shape[1])

    def edges(self) -> Connections:
        """The valid connections (the edges of the graph)."""
        c = self.connections
        keep = c.valid
        return Connections(*(getattr(c, k)[keep] for k in
                             ("pairs", "sequence", "cost", "via_position", "via_quaternion", "flags")))

    def statistics(self) -> dict[str, int]:
        """The counts of Table 3.2 (keys as :data:`TABLE_3_2`, plus ``edges`` and ``discarded_*`` per reason).

        ``discarded_limits`` counts maneuvers out of stroke or out of a joint cone (the
        thesis' "go outside joint limits"); ``discarded_joint_limits`` the cones alone.

        Discard counts per reason count every maneuver flagged with it (a maneuver
        may have several); ``maneuvers_discarded`` counts each rejected maneuver once.
        """
        direct, bridged = self.direct, self.bridged
        failed = ~direct.valid
        both = bridged.valid.reshape(-1, 2).all(axis=1) if len(bridged.pairs) else np.zeros(0, bool)
        flags = self.connections.flags
        rejected = flags.any(axis=-1)
        per_reason = flags.reshape(-1, len(REASONS)).sum(axis=0)
        names = ("not_converged", "branch_change", "stroke", "joint_limits", "collision")
        out = {
            "random_configurations": int(self.n_samples),
            "intermediate_configurations_added": int(len(self.intermediate_of)),
            "configurations": int(self.nodes.shape[0]),
            "evaluated_connections": int(len(direct.pairs) + len(bridged.pairs)),
            "possible_direct_connections": int(len(direct.pairs)),
            "failed_direct_connections": int(failed.sum()),
            "failed_after_intermediate": int(failed.sum() - both.sum()),
            "established_connections": int(direct.valid.sum() + both.sum()),
            "edges": int(self.connections.valid.sum()),
            "maneuvers_evaluated": int(rejected.size),
            "maneuvers_discarded": int(rejected.sum()),
        }
        out.update({f"discarded_{n}": int(c) for n, c in zip(names, per_reason)})
        # The thesis' "go outside joint limits" covers the stroke and the U/S cones together.
        out["discarded_limits"] = int((flags[..., 2] | flags[..., 3]).sum())
        return out

    def graph(self, extra: Connections | None = None, size: int | None = None):
        """The symmetric sparse cost matrix (CSR) of the valid connections (plus ``extra`` ones)."""
        edges = [self.edges()]
        if extra is not None:
            edges.append(extra)
        e = Connections.concatenate(edges, self.direct.flags.shape[1])
        e_valid = e.valid
        i, j, w = e.pairs[e_valid, 0], e.pairs[e_valid, 1], e.cost[e_valid]
        n = size or self.nodes.shape[0]
        return coo_matrix((np.concatenate([w, w]), (np.concatenate([i, j]), np.concatenate([j, i]))),
                          shape=(n, n)).tocsr()

    # ----------------------------------------------------------------- files

    def save(self, path: str | Path) -> Path:
        """Write the roadmap to an ``.npz`` file atomically (loadable by :meth:`load`)."""
        arrays = {"nodes_position": self.nodes.position, "nodes_quaternion": matrix_to_quat(self.nodes.rotation),
                  "intermediate_of": self.intermediate_of}
        for name, c in (("direct", self.direct), ("bridged", self.bridged)):
            for k in ("pairs", "sequence", "cost", "via_position", "via_quaternion", "flags"):
                arrays[f"{name}_{k}"] = getattr(c, k)
        meta = {"format": FORMAT, "robot": self.robot_name, "n_samples": self.n_samples, "options": self.options,
                "statistics": self.statistics()}
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                np.savez_compressed(fh, meta_json=np.array(json.dumps(meta)), **arrays)
        return Path(path)

    @classmethod
    def load(cls, path: str | Path) -> "Roadmap":
        """Read a roadmap written by :meth:`save`; ``ValueError`` names what is wrong with the file."""
        try:
            data = np.load(path, allow_pickle=False)
            meta = json.loads(str(data["meta_json"]))
        except (OSError, KeyError, ValueError) as exc:
            raise ValueError(f"{path}: not a parakin roadmap file ({exc})") from exc
        if meta.get("format") != FORMAT:
            raise ValueError(f"{path}: format {meta.get('format')!r}, expected {FORMAT!r}")

        def conn(name: str) -> Connections:
            return Connections(*(data[f"{name}_{k}"] for k in
                                 ("pairs", "sequence", "cost", "via_position", "via_quaternion", "flags")))

        nodes = Pose(data["nodes_position"], quat_to_matrix(data["nodes_quaternion"]))
        return cls(meta["robot"], nodes, int(meta["n_samples"]), conn("direct"), conn("bridged"),
                   data["intermediate_of"].astype(int), meta.get("options", {}))


def build_roadmap(
    robot: NBRRPS, samples: int, *, seed: int = 0, position_threshold: float = np.inf,
    orientation_threshold: float = np.inf, intermediate: bool = True, steps: int = 16, chunk: int | None = None,
    executor: Executor | None = None, progress: Progress | None = None, resume: Roadmap | None = None,
    checkpoint: str | Path | None = None,
) -> Roadmap:
    """Alg. 3.2 GenerateRoadmap (thesis sec. 3.4.1), plus one intermediate per failed pair.

    Samples are drawn by :func:`sample_poses` with ``numpy.random.default_rng(seed)``;
    the whole build is a deterministic function of its arguments (independent of the
    executor and the chunk size). ``progress(done, total)`` counts evaluated
    connections; ``total`` grows once the failed pairs are known. ``resume``: a
    roadmap built with the same robot and options whose direct stage finished
    (the ``checkpoint`` file of a run that stopped before the end); its
    connections are reused instead of being evaluated again. ``checkpoint``: a
    path where the roadmap is saved once the direct stage is done.
    """
    if samples < 2:
        raise ValueError(f"samples must be >= 2, got {samples}")
    options = {"samples": int(samples), "seed": int(seed), "position_threshold": _finite(position_threshold),
               "orientation_threshold": _finite(orientation_threshold), "intermediate": bool(intermediate),
               "steps": int(steps)}
    nodes = sample_poses(robot, samples, np.random.default_rng(seed))
    pairs = neighbour_pairs(nodes, position_threshold, orientation_threshold)
    if resume is not None:
        if resume.robot_name != robot.name or resume.options != options:
            raise ValueError(f"resume: roadmap of {resume.robot_name} with options {resume.options} does not "
                             f"match {robot.name} with {options}")
        direct = resume.direct
    else:
        direct = connect(robot, nodes, pairs, steps=steps, chunk=chunk, executor=executor, progress=progress)
        if checkpoint is not None:
            empty = Connections.concatenate([], len(robot.locking_sequences()))
            Roadmap(robot.name, nodes, samples, direct, empty, np.zeros(0, int), options).save(checkpoint)
    failed = np.flatnonzero(~direct.valid) if intermediate else np.zeros(0, int)
    if resume is not None and len(resume.intermediate_of) == len(failed):
        return resume
    mids = midpoint(nodes[pairs[failed, 0]], nodes[pairs[failed, 1]])
    mid_index = samples + np.arange(len(failed))
    bridge_pairs = np.stack([np.stack([pairs[failed, 0], mid_index], -1),
                             np.stack([mid_index, pairs[failed, 1]], -1)], axis=1).reshape(-1, 2)
    all_nodes = Pose(np.concatenate([nodes.position, mids.position]),
                     np.concatenate([nodes.rotation, mids.rotation]))
    bridged = connect(robot, all_nodes, bridge_pairs, steps=steps, chunk=chunk, executor=executor,
                      progress=progress, done=len(pairs), total=len(pairs) + len(bridge_pairs))
    return Roadmap(robot.name, all_nodes, samples, direct, bridged, failed, options)


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


# --------------------------------------------------------------------------- query and execution


@dataclass(frozen=True)
class Leg:
    """One maneuver of a path: from node pose to node pose through ``via``, clutches ``(first, second)``."""

    start: Pose
    end: Pose
    via: Pose
    first: tuple[int, ...]
    second: tuple[int, ...]
    cost: float


@dataclass(frozen=True)
class RoadmapPath:
    """The answer of a query: ``status`` ("ok" or why not), the maneuvers, total cost, node indices.

    Node indices refer to the roadmap's nodes; ``-1`` is the start, ``-2`` the goal.
    """

    status: str
    maneuvers: list[Leg]
    cost: float
    nodes: list[int]
    query_connections: int

    @property
    def found(self) -> bool:
        return self.status == "ok"


def _leg(robot: NBRRPS, conn: Connections, row: int, a: Pose, b: Pose, forward: bool) -> Leg:
    first, second = robot.locking_sequences()[int(conn.sequence[row])]
    via = Pose(conn.via_position[row], quat_to_matrix(conn.via_quaternion[row]))
    if forward:
        return Leg(a, b, via, first, second, float(conn.cost[row]))
    return Leg(a, b, via, second, first, float(conn.cost[row]))


def query(robot: NBRRPS, roadmap: Roadmap, start: Pose, goal: Pose, *, query_neighbours: int = 8,
          steps: int | None = None, executor: Executor | None = None) -> RoadmapPath:
    """Connect ``start`` and ``goal`` to the roadmap and find the cheapest path (sec. 3.4.2, Dijkstra)."""
    if roadmap.robot_name != robot.name:
        raise ValueError(f"roadmap is of {roadmap.robot_name}, not of {robot.name}")
    steps = steps or int(roadmap.options.get("steps", 16))
    n = roadmap.nodes.shape[0]
    pt = roadmap.options.get("position_threshold") or np.inf
    ot = roadmap.options.get("orientation_threshold") or np.inf
    nodes = Pose(np.concatenate([roadmap.nodes.position, start.position[None], goal.position[None]]),
                 np.concatenate([roadmap.nodes.rotation, start.rotation[None], goal.rotation[None]]))
    s, g = n, n + 1
    x = pose_coordinates(nodes)
    pairs = [[s, g]]
    for end in (s, g):
        dist = _pose_distance_h(nodes[end], roadmap.nodes, robot.characteristic_length)
        near = (np.linalg.norm(x[:n, :3] - x[end, :3], axis=-1) <= pt) & (
            np.linalg.norm(x[:n, 3:] - x[end, 3:], axis=-1) <= ot)
        order = [int(k) for k in np.argsort(dist) if near[k]][:query_neighbours]
        pairs += [[end, k] for k in order]
    extra = connect(robot, nodes, np.array(pairs), steps=steps, executor=executor)
    graph = roadmap.graph(extra, size=n + 2)
    dist, pred = dijkstra(graph, directed=False, indices=s, return_predecessors=True)
    if not np.isfinite(dist[g]):
        return RoadmapPath("no path: start and goal are not connected in the roadmap", [], float("inf"), [],
                           len(pairs))
    chain = [g]
    while chain[-1] != s:
        chain.append(int(pred[chain[-1]]))
    chain.reverse()
    table = Connections.concatenate([roadmap.edges(), extra], roadmap.direct.flags.shape[1])
    legs = []
    for a, b in zip(chain[:-1], chain[1:]):
        # The cheapest stored edge between a and b, in either direction.
        fwd = np.flatnonzero((table.pairs[:, 0] == a) & (table.pairs[:, 1] == b) & table.valid)
        rev = np.flatnonzero((table.pairs[:, 0] == b) & (table.pairs[:, 1] == a) & table.valid)
        cand = [(table.cost[r], r, True) for r in fwd] + [(table.cost[r], r, False) for r in rev]
        _, row, forward = min(cand)
        legs.append(_leg(robot, table, row, nodes[a], nodes[b], forward))
    labels = [{s: -1, g: -2}.get(k, k) for k in chain]
    return RoadmapPath("ok", legs, float(dist[g]), labels, len(pairs))


@dataclass(frozen=True)
class Execution:
    """A path turned into the actuator program and re-simulated (issue #6 item 5).

    ``steps``: one dict per motion (``locked``, ``released`` 1-based, ``leg_lengths``
    ``start``/``end``, ``pose`` the target); ``lengths`` (K, n) and ``poses`` (K,)
    the re-simulated samples along the whole path; ``motion`` (K,) the motion index
    of each sample (the start sample is motion 0); ``ok``: every motion tracked
    without failure or branch jump; ``reached`` the final simulated pose.
    """

    steps: list[dict[str, Any]]
    lengths: FloatArray
    poses: Pose
    motion: NDArray[np.int_]
    ok: bool
    reached: Pose


def program(robot: NBRRPS, legs: list[Leg]) -> list[dict[str, Any]]:
    """The actuator program of a path: per maneuver two motions (leg-length set points and clutches)."""
    out = []
    for leg in legs:
        for locked, a, b in ((leg.first, leg.start, leg.via), (leg.second, leg.via, leg.end)):
            out.append({
                "locked": [i + 1 for i in locked],
                "released": [i + 1 for i in range(robot.n_legs) if i not in locked],
                "leg_lengths": {"start": robot.legs(a)[0].tolist(), "end": robot.legs(b)[0].tolist()},
                "pose": b.to_json(),
            })
    return out


def execute_steps(robot: NBRRPS, start: Pose, steps: list[dict[str, Any]], samples: int = 40) -> Execution:
    """Re-simulate an actuator program from ``start`` by FK tracking, independently of the planner.

    Each motion engages its clutches at the angles ``phi`` the legs have when it
    starts (what a real clutch does), checks that exactly ``6 - n`` clutches are
    engaged, and tracks FK along the linear leg-length path with ``samples``
    samples (finer than the planner's).
    """
    pose = start
    lengths = [robot.legs(start)[0][None]]
    positions, rotations, motion = [start.position[None]], [start.rotation[None]], [0]
    ok = True
    for k, step in enumerate(steps):
        locked = tuple(i - 1 for i in step["locked"])
        if len(locked) != robot.n_locked:
            raise ValueError(f"step {k}: {len(locked)} clutches engaged, the robot needs {robot.n_locked}")
        mode = robot.mode(locked, robot.configuration(pose).angles[list(locked)])
        l0, l1 = np.asarray(step["leg_lengths"]["start"]), np.asarray(step["leg_lengths"]["end"])
        track = mode.track(pose, l0, l1, samples)
        ok &= bool(track.failed_at < 0)
        s = np.linspace(0.0, 1.0, samples + 1)[1:, None]
        lengths.append(l0 + (l1 - l0) * s)
        positions.append(track.poses.position[1:])
        rotations.append(track.poses.rotation[1:])
        motion += [k] * samples
        pose = Pose(track.poses.position[-1], track.poses.rotation[-1])
    poses = Pose(np.concatenate(positions), np.concatenate(rotations))
    return Execution(steps, np.concatenate(lengths), poses, np.array(motion), ok, pose)


def pose_errors(a: Pose, b: Pose) -> tuple[float, float]:
    """Position error (m) and orientation error (rad, angle of ``R_a R_b^T``) between two single poses."""
    angle = float(np.linalg.norm(so3_log(a.rotation @ b.rotation.T)))
    return float(np.linalg.norm(a.position - b.position)), angle
