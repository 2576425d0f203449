"""Rack-move sequences of the one-motor linapod (thesis sec. 2.3): naive, parking-state and shortest.

A plan is a sequence of states joined by transitions, each transition moving
one rack (thesis sec. 2.3: "the transition from one state to the successive
one must be possible by moving only one rack"); plans are compared by their
number of states. Three strategies:

* ``naive``: one housing at a time, each brought to its target by a fixed
  recipe (four transitions across racks, five along one rack), or when the
  recipe does not apply by the shortest sequence that leaves every other
  housing where it was (the strategy the thesis calls easily automated, with
  many intermediate states);
* ``parking``: first all housings onto rack II, none at the crossing (the
  parking state of sec. 2.3), then each housing to its final position - a
  housing goes onto rack I with two intermediate states, and changes its
  position on rack II with four;
* ``shortest``: a breadth-first search over states from both ends (the
  transition graph is undirected: a rack move is undone by the opposite move
  of the same rack), the optimum the thesis does not compute.

Planning works on the aligned hook grid (integer shifts). A start or target
with sub-pitch rack offsets (an inverse-kinematics state) gets one aligning
move per rack before and one de-aligning move after, merged with its
neighbours. Consecutive moves of one rack are one transition
(:func:`merge_moves`); :func:`compress` shortcuts any sequence further.
The racks are assumed to carry hooks along their whole guides, so a rack can
move as long as its housings stay on the guide segment; a housing passes
through the crossing when the other rack is aligned (rule 3). Every plan is re-simulated under the hooking rules
(:meth:`parakin.robots.linapod.HousingState.move`) and checked to reach the
target; :func:`kinetostatic_check` then tracks the platform along the rack
motions and flags the singular states.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

from parakin.geometry.pose import Pose
from parakin.robots.linapod import HousingState, Linapod
from parakin.robots.linapod_ik import Arrangements, arrangements_to_json

IntArray = NDArray[np.int_]
Move = tuple[str, int]  # (rack, integer shift in hooks)
STRATEGIES = ("naive", "parking", "shortest")


class RackGraph:
    """The transition graph of aligned states on hook ranges ``[[lo_I, hi_I], [lo_II, hi_II]]``.

    A housing position is a code into the list of hook positions (rack I
    positions including the crossing, then rack II positions without it); a
    state is six codes, and its key ``sum_k code_k N^k`` (int64) identifies it.
    """

    def __init__(self, hook_range: IntArray | list[list[int]]):
        rng = np.asarray(hook_range, dtype=int)
        if rng.shape != (2, 2) or np.any(rng[:, 0] > 0) or np.any(rng[:, 1] < 0):
            raise ValueError(f"hook_range must be [[lo_I, hi_I], [lo_II, hi_II]] around 0, got {rng.tolist()}")
        (lo1, hi1), (lo2, hi2) = rng
        self.hook_range = rng
        us = list(range(lo1, hi1 + 1))
        vs = [v for v in range(lo2, hi2 + 1) if v != 0]
        self.u = np.array(us + [0] * len(vs))
        self.v = np.array([0] * len(us) + vs)
        self.n_positions = len(self.u)
        self._code = {(int(a), int(b)): i for i, (a, b) in enumerate(zip(self.u, self.v))}
        self.shifts: dict[str, IntArray] = {"I": np.array([d for d in range(lo1 - hi1, hi1 - lo1 + 1) if d]),
                                            "II": np.array([d for d in range(lo2 - hi2, hi2 - lo2 + 1) if d])}
        # table[rack][j, c]: code after shifting by shifts[rack][j] (-1 off the guide); unmoved codes kept.
        self.table: dict[str, IntArray] = {}
        for rack, (coord, other, lo, hi) in {"I": (self.u, self.v, lo1, hi1), "II": (self.v, self.u, lo2, hi2)}.items():
            tab = np.tile(np.arange(self.n_positions), (len(self.shifts[rack]), 1))
            for j, d in enumerate(self.shifts[rack]):
                for c in np.flatnonzero(other == 0):
                    new = coord[c] + d
                    pos = (int(new), 0) if rack == "I" else (0, int(new))
                    tab[j, c] = self._code[pos] if lo <= new <= hi else -1
            self.table[rack] = tab
        self._powers = self.n_positions ** np.arange(6, dtype=np.int64)

    def encode(self, state: HousingState) -> IntArray:
        try:
            return np.array([self._code[g] for g in state.grid])
        except KeyError:
            raise ValueError(f"state {state.name()} has a housing outside the hook range {self.hook_range.tolist()}") from None

    def decode(self, codes: IntArray) -> HousingState:
        return HousingState(tuple((int(self.u[c]), int(self.v[c])) for c in codes))

    def keys(self, codes: IntArray) -> NDArray[np.int64]:
        return codes.astype(np.int64) @ self._powers

    def moves_from(self, codes: IntArray, rack: str) -> tuple[IntArray, IntArray, IntArray]:
        """All valid shifts of ``rack`` from states (M, 6): new codes (K, 6), source rows (K,), shifts (K,)."""
        new = self.table[rack][:, codes]  # (n_shifts, M, 6)
        moved = np.any(new != codes[None], axis=-1)
        ok = np.all(new >= 0, axis=-1) & moved
        j, m = np.nonzero(ok)
        return new[j, m], m, self.shifts[rack][j]

    def apply(self, codes: IntArray, move: Move) -> IntArray | None:
        """Codes after one move, None when the move is not possible."""
        rack, d = move
        hits = np.flatnonzero(self.shifts[rack] == d)
        if hits.size == 0:
            return None
        new = self.table[rack][hits[0], codes]
        return None if np.any(new < 0) else new


@dataclass
class _Side:
    """One direction of the bidirectional search: layers of keys, codes, parents and moves."""

    keys: list[NDArray[np.int64]] = field(default_factory=list)
    codes: list[IntArray] = field(default_factory=list)
    parent: list[IntArray] = field(default_factory=list)
    rack: list[NDArray[np.int8]] = field(default_factory=list)
    shift: list[IntArray] = field(default_factory=list)
    visited: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def add(self, keys, codes, parent, rack, shift) -> None:  # type: ignore[no-untyped-def]
        self.keys.append(keys), self.codes.append(codes), self.parent.append(parent)
        self.rack.append(rack), self.shift.append(shift)
        self.visited = np.union1d(self.visited, keys)

    def depth_of(self, key: int) -> tuple[int, int]:
        for depth, layer in enumerate(self.keys):
            idx = np.searchsorted(layer, key)
            if idx < len(layer) and layer[idx] == key:
                return depth, int(idx)
        raise KeyError(key)

    def path_to(self, depth: int, idx: int) -> list[Move]:
        moves: list[Move] = []
        while depth > 0:
            moves.append(("I" if self.rack[depth][idx] == 0 else "II", int(self.shift[depth][idx])))
            idx = int(self.parent[depth][idx])
            depth -= 1
        return moves[::-1]


def _expand(graph: RackGraph, side: _Side, allowed: Callable[[IntArray], NDArray[np.bool_]] | None) -> None:
    # Both racks are tried from every state: pruning the rack that produced a state would be
    # wrong here, since a state is kept once per layer whichever rack reached it first.
    codes = side.codes[-1]
    parts = []
    for r, rack in enumerate(("I", "II")):
        new, src, shift = graph.moves_from(codes, rack)
        parts.append((new, src, np.full(len(src), r, dtype=np.int8), shift))
    new = np.concatenate([p[0] for p in parts])
    src = np.concatenate([p[1] for p in parts])
    rack = np.concatenate([p[2] for p in parts])
    shift = np.concatenate([p[3] for p in parts])
    keys = graph.keys(new)
    keys, first = np.unique(keys, return_index=True)
    fresh = ~np.isin(keys, side.visited, assume_unique=True)
    sel = first[fresh]
    keys, new, src, rack, shift = keys[fresh], new[sel], src[sel], rack[sel], shift[sel]
    if allowed is not None and len(keys):
        keep = np.asarray(allowed(new), dtype=bool)
        keys, new, src, rack, shift = keys[keep], new[keep], src[keep], rack[keep], shift[keep]
    side.add(keys, new, src, rack, shift)


def shortest_moves(
    graph: RackGraph,
    start: HousingState,
    goal: HousingState,
    *,
    max_states: int = 2_000_000,
    allowed: Callable[[IntArray], NDArray[np.bool_]] | None = None,
) -> tuple[str, list[Move]]:
    """A shortest move sequence between aligned states, by bidirectional breadth-first search.

    Layers are expanded in full, the smaller frontier first; when a new layer
    meets the other side's visited states the shortest total over the meeting
    states is optimal. ``allowed(codes)`` may exclude states (e.g. singular
    ones) from the search. Returns ``(status, moves)`` with status ``"ok"``,
    ``"unreachable"`` (the component of ``start`` was exhausted) or
    ``"limit"`` (more than ``max_states`` states visited).
    """
    a, b = graph.encode(start), graph.encode(goal)
    ka, kb = graph.keys(a[None]), graph.keys(b[None])
    if ka[0] == kb[0]:
        return "ok", []
    sides = (_Side(), _Side())
    for side, codes, key in ((sides[0], a, ka), (sides[1], b, kb)):
        side.add(key, codes[None], np.zeros(1, dtype=int), np.full(1, -1, dtype=np.int8), np.zeros(1, dtype=int))
    while True:
        i = 0 if len(sides[0].keys[-1]) <= len(sides[1].keys[-1]) else 1
        this, other = sides[i], sides[1 - i]
        if len(this.keys[-1]) == 0:
            return "unreachable", []
        _expand(graph, this, allowed)
        meet = np.intersect1d(this.keys[-1], other.visited, assume_unique=True)
        if meet.size:
            best = min(meet, key=lambda k: other.depth_of(int(k))[0])
            d_this, i_this = this.depth_of(int(best))
            d_other, i_other = other.depth_of(int(best))
            forward = this.path_to(d_this, i_this)
            backward = [(r, -d) for r, d in reversed(other.path_to(d_other, i_other))]
            return "ok", (forward + backward) if i == 0 else [(r, -d) for r, d in reversed(forward + backward)]
        if len(sides[0].visited) + len(sides[1].visited) > max_states:
            return "limit", []


def compress(graph: RackGraph, start: IntArray, moves: list[Move]) -> list[Move]:
    """Shorten a valid move sequence by shortcuts: from each visited state jump to the latest later
    state that one move (or none) reaches.

    Merging consecutive moves of one rack and dropping moves that leave the
    state unchanged are special cases. The result is valid (each move is a
    transition of ``graph``), visits a subsequence of the original states and
    ends at the same state; it is never longer.
    """
    states = [np.asarray(start)]
    for mv in moves:
        nxt = graph.apply(states[-1], mv)
        if nxt is None:
            raise ValueError(f"compress: move {mv} is not possible from state {graph.decode(states[-1]).name()}")
        states.append(nxt)
    keys = graph.keys(np.stack(states))
    out: list[Move] = []
    k, last = 0, len(states) - 1
    while k < last:
        later = np.flatnonzero(keys == keys[k])
        if later.max() > k:  # a loop back to this state: skip it
            k = int(later.max())
            continue
        best: tuple[int, Move] | None = None
        for rack in ("I", "II"):
            new, _, shift = graph.moves_from(states[k][None], rack)
            hits = np.flatnonzero(np.isin(keys, graph.keys(new)))
            hits = hits[hits > k]
            if hits.size and (best is None or hits.max() > best[0]):
                j = int(hits.max())
                idx = int(np.flatnonzero(graph.keys(new) == keys[j])[0])
                best = (j, (rack, int(shift[idx])))
        assert best is not None  # the recorded next move reaches states[k + 1]
        out.append(best[1])
        k = best[0]
    return out


def merge_moves(graph: RackGraph, start: IntArray, moves: list[Move]) -> list[Move]:
    """Join consecutive moves of one rack into one transition and drop moves that change nothing.

    Sec. 2.3 counts a state each time the actuation switches racks, so two
    successive moves of one rack are one transition. Unlike :func:`compress`
    this keeps every state a strategy visits otherwise (its parking state, say).
    """
    out: list[Move] = []
    state = np.asarray(start)
    for rack, d in moves:
        nxt = graph.apply(state, (rack, d)) if d else state
        if nxt is None:
            raise ValueError(f"merge_moves: move {(rack, d)} is not possible from {graph.decode(state).name()}")
        if np.array_equal(nxt, state):
            continue
        if out and out[-1][0] == rack:
            total = out.pop()[1] + d
            if total:
                out.append((rack, total))
        else:
            out.append((rack, d))
        state = nxt
    return out


def _free_positions(graph: RackGraph, occupied: set[tuple[int, int]]) -> list[tuple[int, int]]:
    cands = [(int(u), int(v)) for u, v in zip(graph.u, graph.v) if (u, v) != (0, 0) and (u, v) not in occupied]
    return sorted(cands, key=lambda g: (g[0] != 0, abs(g[0]) + abs(g[1])))


def _one_housing_recipes(graph: RackGraph, a: tuple[int, int], b: tuple[int, int]) -> list[list[Move]]:
    """Candidate move sequences taking one housing from ``a`` to ``b`` with the racks back where they were.

    From rack R at ``s`` to the other rack at ``t``: the other rack brings hook
    ``t`` to the crossing, R brings the housing there, both move back (four
    transitions). Within one rack from ``s`` to ``s'``: the housing goes to the
    crossing, the other rack takes it aside by ``d``, its own rack brings hook
    ``s'`` to the crossing, the other rack brings it back, its rack moves back
    (five transitions, one candidate per ``d``).
    """
    rack_a = "I" if a[1] == 0 and a[0] != 0 else "II"
    rack_b = "I" if b[1] == 0 and b[0] != 0 else "II"
    s, e = (a[0] if rack_a == "I" else a[1]), (b[0] if rack_b == "I" else b[1])
    other = {"I": "II", "II": "I"}
    if rack_a != rack_b:
        return [[(other[rack_a], -e), (rack_a, -s), (other[rack_a], e), (rack_a, s)]]
    o = other[rack_a]
    shifts = sorted(graph.shifts[o].tolist(), key=lambda d: (abs(d), d < 0))
    return [[(rack_a, -s), (o, d), (rack_a, s - e), (o, -d), (rack_a, e)] for d in shifts]


def _recipe_moves(graph: RackGraph, codes: IntArray, target: IntArray, leg: int, a, b) -> list[Move] | None:  # type: ignore[no-untyped-def]
    if a == (0, 0) or b == (0, 0) or (0, 0) in [(int(graph.u[c]), int(graph.v[c])) for c in codes]:
        return None  # the recipes assume an empty crossing at both ends
    for recipe in _one_housing_recipes(graph, a, b):
        cur: IntArray | None = codes
        for mv in recipe:
            cur = graph.apply(cur, mv) if mv[1] else cur
            if cur is None:
                break
        if cur is not None and np.array_equal(cur, target):
            return [mv for mv in recipe if mv[1]]
    return None


def naive_moves(graph: RackGraph, start: HousingState, goal: HousingState, *, max_states: int = 200_000) -> tuple[str, list[Move]]:
    """One housing at a time (thesis sec. 2.3): each leg in turn to its target, the others kept.

    Each housing is moved by a fixed recipe (:func:`_one_housing_recipes`,
    the "easily automated" sequence of the thesis) when it applies, else by
    the shortest sequence that leaves every other housing where it was
    (searching at most ``max_states`` states). A housing whose target is taken
    by one not yet moved waits; a cycle of such housings is broken by moving
    one of them to a free position first.
    """
    current = list(start.grid)
    moves: list[Move] = []
    todo = [i for i in range(6) if current[i] != goal.grid[i]]
    guard = 0
    while todo:
        guard += 1
        if guard > 24:
            return "failed", moves
        ready = [i for i in todo if goal.grid[i] not in current]
        if ready:
            candidates = [(i, goal.grid[i]) for i in ready]
        else:
            free = _free_positions(graph, set(current) | set(goal.grid))
            if not free:
                return "failed", moves
            candidates = [(i, free[0]) for i in todo]
        here = HousingState(tuple(current))
        # The first candidate housing that a recipe moves; else a search for the first one.
        sub, leg, target = None, candidates[0][0], candidates[0][1]
        for i, g in candidates:
            nxt = current.copy()
            nxt[i] = g
            sub = _recipe_moves(graph, graph.encode(here), graph.encode(HousingState(tuple(nxt))), i, current[i], g)
            if sub is not None:
                leg, target = i, g
                break
        nxt = current.copy()
        nxt[leg] = target
        there = HousingState(tuple(nxt))
        if sub is None:
            status, sub = shortest_moves(graph, here, there, max_states=max_states)
            if status != "ok":
                return status, moves
        moves += sub
        current = nxt
        todo = [i for i in range(6) if current[i] != goal.grid[i]]
    return "ok", moves


class _Sim:
    """Discrete simulation helper for the macro strategies: applies moves, fails on invalid ones."""

    def __init__(self, graph: RackGraph, state: HousingState):
        self.graph, self.codes, self.moves = graph, graph.encode(state), []  # type: list[Move]

    @property
    def grid(self) -> list[tuple[int, int]]:
        return [(int(self.graph.u[c]), int(self.graph.v[c])) for c in self.codes]

    def can(self, moves: list[Move]) -> bool:
        codes = self.codes
        for rack, d in moves:
            if d == 0:
                continue
            codes = self.graph.apply(codes, (rack, d))
            if codes is None:
                return False
        return True

    def after(self, moves: list[Move]) -> list[tuple[int, int]]:
        """The grid after valid ``moves`` (see :meth:`can`)."""
        codes = self.codes
        for rack, d in moves:
            if d:
                codes = self.graph.apply(codes, (rack, d))
        return [(int(self.graph.u[c]), int(self.graph.v[c])) for c in codes]

    def do(self, moves: list[Move]) -> None:
        for rack, d in moves:
            if d:
                self.codes = self.graph.apply(self.codes, (rack, d))
                self.moves.append((rack, d))


def _trial_shifts(graph: RackGraph, rack: str) -> list[int]:
    return sorted(graph.shifts[rack].tolist(), key=lambda d: (abs(d), d < 0))


def parking_moves(graph: RackGraph, start: HousingState, goal: HousingState) -> tuple[str, list[Move]]:
    """The parking-state strategy of thesis sec. 2.3.

    Phase 1: each housing on rack I (nearest to the crossing first) and the
    one at the crossing go onto rack II (the parking state: all on rack II,
    none at the crossing). Phase 2: the goal's rack-I housings are put on
    rack I (rack I pre-shifted so that the hook of the target is at the
    crossing, the housing brought to the crossing by rack II, both racks
    shifted back) and each rack-II housing is moved to its target through
    rack I, the goal's crossing housing last; when one order of these two
    sub-phases gets stuck at the guide ends the other is tried.
    """
    sim = _Sim(graph, start)
    for _ in range(12):  # phase 1 (a housing towed to the crossing on the way costs one more round)
        on_i = [i for i, (u, v) in enumerate(sim.grid) if v == 0]
        if not on_i:
            break
        for i in sorted(on_i, key=lambda i: abs(sim.grid[i][0])):
            pre = [("I", -sim.grid[i][0])]
            if not sim.can(pre):
                continue
            # Prefer a rack-II shift that leaves the crossing empty (else the next housing is towed off).
            ok = [t for t in _trial_shifts(graph, "II") if sim.can(pre + [("II", t)])]
            t = next((t for t in ok if (0, 0) not in sim.after(pre + [("II", t)])), ok[0] if ok else None)
            if t is not None:
                sim.do(pre + [("II", t)])
                break
        else:
            return "failed", sim.moves
    if any(v == 0 for _, v in sim.grid):
        return "failed", sim.moves
    parked = list(sim.moves)
    for order in ((_place_on_rack_i, _place_on_rack_ii), (_place_on_rack_ii, _place_on_rack_i)):
        trial = _Sim(graph, start)
        trial.do(parked)
        if all(phase(graph, trial, goal) for phase in order) and trial.grid == list(goal.grid):
            return "ok", trial.moves
    return "failed", sim.moves


def _place_on_rack_i(graph: RackGraph, sim: _Sim, goal: HousingState) -> bool:
    """Parking phase: each goal rack-I housing from rack II to its hook (rack I pre-shifted, 4 moves)."""
    for _ in range(6):
        todo = [i for i, (u, v) in enumerate(goal.grid) if v == 0 and u != 0 and sim.grid[i] != goal.grid[i]]
        if not todo:
            return True
        for i in todo:
            if sim.grid[i][0] != 0 or goal.grid[i] in sim.grid:
                continue
            ug, vh = goal.grid[i][0], sim.grid[i][1]
            step = [("I", -ug), ("II", -vh), ("I", ug), ("II", vh)]
            expected = [goal.grid[i] if k == i else g for k, g in enumerate(sim.grid)]
            if sim.can(step) and sim.after(step) == expected:
                sim.do(step)
                break
        else:
            return False
    return False


def _place_on_rack_ii(graph: RackGraph, sim: _Sim, goal: HousingState) -> bool:
    """Parking phase: each housing on rack II to its goal there (through rack I, 5 moves), the goal's
    crossing housing last; a housing whose target is taken first goes to a free hook."""
    for _ in range(24):
        grid = sim.grid
        todo = [i for i in range(6) if grid[i] != goal.grid[i] and grid[i][0] == 0 and goal.grid[i][0] == 0]
        if not todo:
            return True
        ready = [(i, goal.grid[i][1]) for i in todo if goal.grid[i] not in grid and goal.grid[i] != (0, 0)]
        if not ready and all(goal.grid[i] == (0, 0) for i in todo):
            ready = [(todo[0], 0)]
        if not ready:
            free = [g for g in _free_positions(graph, set(grid) | set(goal.grid)) if g[0] == 0]
            ready = [(i, g[1]) for i in todo for g in free[:3]]
        done = False
        for leg, target in ready:
            vh = grid[leg][1]
            for d in _trial_shifts(graph, "I"):
                step = [("II", -vh), ("I", d), ("II", vh - target), ("I", -d), ("II", target)]
                expected = [(0, target) if k == leg else g for k, g in enumerate(grid)]
                if sim.can(step) and sim.after(step) == expected:
                    sim.do(step)
                    done = True
                    break
            if done:
                break
        if not done:
            return False
    return False


@dataclass(frozen=True)
class RackPlan:
    """A rack-move sequence: ``states[0]`` is the start, ``moves[k] = (rack, distance in m)`` joins
    ``states[k]`` to ``states[k + 1]``. ``status`` is ``"ok"`` when the re-simulated sequence reaches
    the target; ``singular_states`` (indices into ``states``), ``singularity_measures`` and ``poses``
    (the tracked assembly mode per state, None where tracking failed) are filled by
    :func:`kinetostatic_check`."""

    strategy: str
    status: str
    states: list[HousingState]
    moves: list[tuple[str, float]]
    singular_states: list[int] = field(default_factory=list)
    singularity_measures: list[float] = field(default_factory=list)
    poses: list[Pose | None] = field(default_factory=list)

    @property
    def transitions(self) -> int:
        return len(self.moves)


def simulate(robot: Linapod, start: HousingState, moves: list[tuple[str, float]]) -> list[HousingState]:
    """The states visited by real rack moves under the hooking rules (raises ValueError on an invalid move)."""
    states = [start]
    for rack, distance in moves:
        states.append(robot.move(states[-1], rack, distance))
    return states


def _same(a: HousingState, b: HousingState, pitch: float) -> bool:
    return a.grid == b.grid and np.allclose(a.offsets, b.offsets, atol=1e-9 * pitch)


def plan(
    robot: Linapod,
    start: HousingState,
    goal: HousingState,
    strategy: str = "shortest",
    *,
    max_states: int = 2_000_000,
) -> RackPlan:
    """Plan the rack moves from ``start`` to ``goal`` with one of :data:`STRATEGIES` (thesis sec. 2.3).

    The discrete plan is framed by the aligning / de-aligning moves of racks
    with sub-pitch offsets, merged (:func:`merge_moves`), re-simulated with
    real distances under the hooking rules and checked to end at ``goal``.
    """
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
    for label, state in (("start", start), ("goal", goal)):
        try:
            robot.check_state(state)
        except ValueError as exc:
            raise ValueError(f"{label}: {exc}") from None
    graph = RackGraph(robot.hook_range)
    a, b = HousingState(start.grid), HousingState(goal.grid)
    if strategy == "shortest":
        status, moves = shortest_moves(graph, a, b, max_states=max_states)
    elif strategy == "naive":
        status, moves = naive_moves(graph, a, b, max_states=min(max_states, 50_000))
    else:
        status, moves = parking_moves(graph, a, b)
    if status != "ok":
        return RackPlan(strategy, status, [start], [])
    moves = merge_moves(graph, graph.encode(a), moves)
    p = robot.pitch
    real: list[tuple[str, float]] = [(r, d * p) for r, d in moves]
    first = {r: next((k for k, (rr, _) in enumerate(real) if rr == r), None) for r in ("I", "II")}
    last = {r: next((k for k in range(len(real) - 1, -1, -1) if real[k][0] == r), None) for r in ("I", "II")}
    prefix, suffix = [], []
    for r, axis in (("I", 0), ("II", 1)):
        s, g = start.offsets[axis], goal.offsets[axis]
        if first[r] is None:
            if s != g:
                # A rack that never moves in the aligned plan moves once, by the offset change.
                prefix.append((r, g - s))
            continue
        real[first[r]] = (r, real[first[r]][1] - s)  # type: ignore[index]
        real[last[r]] = (r, real[last[r]][1] + g)  # type: ignore[index]
    real = prefix + real + suffix
    try:
        states = simulate(robot, start, real)
    except ValueError:
        return RackPlan(strategy, "failed", [start], [])
    ok = _same(states[-1], goal, p)
    return RackPlan(strategy, "ok" if ok else "failed", states, real)


def _tracked_pose(robot: Linapod, base: NDArray[np.float64], guess: Pose) -> tuple[Pose | None, float]:
    fk = robot.six_us(base, guess).forward_kinematics(robot.leg_lengths, guess)
    return (fk.pose, float(fk.residual)) if bool(fk.converged) else (None, float(fk.residual))


def kinetostatic_check(
    robot: Linapod, result: RackPlan, start_pose: Pose | None = None, *, substeps_per_hook: int = 2
) -> RackPlan:
    """Track the platform along the rack motions and flag the singular states (thesis sec. 2.3).

    The platform follows the housings continuously, so its assembly mode is
    tracked by Newton continuation from ``start_pose`` (default: the assembly
    mode of the start state reached from the robot's home) in steps of at most
    ``pitch / substeps_per_hook``. A state is singular when its leg-line
    measure (:meth:`Linapod.singularity_measure`) is below the robot's
    ``singular_tolerance``, or when tracking to it fails (the platform passed a
    singularity on the way).
    """
    guess = start_pose or robot.home
    pose, _ = _tracked_pose(robot, robot.universal_joint_centres(result.states[0]), guess)
    if pose is None and start_pose is None:
        modes = robot.assembly_modes(result.states[0])
        if modes["poses"]:
            pos = np.array([m["position"] for m in modes["poses"]])
            best = int(np.argmin(np.linalg.norm(pos - robot.home.position, axis=1)))
            pose = Pose.from_quaternion(pos[best], modes["poses"][best]["quaternion"])
    poses: list[Pose | None] = []
    measures: list[float] = []
    singular: list[int] = []
    for k, state in enumerate(result.states):
        if k > 0 and pose is not None:
            rack, distance = result.moves[k - 1]
            axis = 0 if rack == "I" else 1
            before = robot.universal_joint_centres(result.states[k - 1])
            grid = np.asarray(result.states[k - 1].grid)
            moving = grid[:, 1 - axis] == 0
            n = max(1, int(np.ceil(abs(distance) / robot.pitch * substeps_per_hook)))
            for t in np.arange(1, n + 1) / n:
                base = before.copy()
                base[moving, axis] += t * distance
                pose, _ = _tracked_pose(robot, base, pose)
                if pose is None:
                    break
        if pose is None:
            poses.append(None)
            measures.append(0.0)
            singular.append(k)
            continue
        poses.append(pose)
        m = float(robot.singularity_measure(state, pose))
        measures.append(m)
        if m < robot.singular_tolerance:
            singular.append(k)
    return RackPlan(result.strategy, result.status, result.states, result.moves, singular, measures, poses)


def plan_to_json(result: RackPlan) -> dict[str, Any]:
    """``"status"``, ``"strategy"``, ``"states"``, ``"transitions"``, ``"moves"``, ``"singular_states"``."""
    return {
        "status": result.status,
        "strategy": result.strategy,
        "states": [s.to_json() for s in result.states],
        "transitions": result.transitions,
        "moves": [{"rack": r, "distance": float(d)} for r, d in result.moves],
        "singular_states": list(result.singular_states),
        "singularity_measures": list(result.singularity_measures),
    }


def ik_to_json(result: Arrangements) -> dict[str, Any]:
    """``{"arrangements": {"counts": {...}, "states": [...], ...}}`` (the ``parakin ik linapod`` keys)."""
    return {"pose": result.pose.to_json(), "arrangements": arrangements_to_json(result)}


def state_from_json(data: Any, robot: Linapod | None = None) -> HousingState:
    """Parse ``{"housings": [[rack, index], ...]}`` (optional ``"offsets": {"I": m, "II": m}``).

    Raises ValueError naming the bad entry (e.g. ``housings[2]``); with
    ``robot`` the housings are also checked to lie on their guides.
    """
    if not isinstance(data, dict) or "housings" not in data:
        raise ValueError(f"state must be an object with a 'housings' list, got {data!r}")
    housings = data["housings"]
    if not isinstance(housings, list) or len(housings) != 6:
        raise ValueError(f"housings must be a list of six [rack, index] entries, got {housings!r}")
    parsed: list[tuple[str, int]] = []
    for i, entry in enumerate(housings):
        if not (isinstance(entry, (list, tuple)) and len(entry) == 2):
            raise ValueError(f"housings[{i}] must be [rack, index], got {entry!r}")
        rack, index = entry
        if rack not in ("I", "II", "X"):
            raise ValueError(f"housings[{i}]: rack must be 'I', 'II' or 'X', got {rack!r}")
        if isinstance(index, bool) or not isinstance(index, int):
            raise ValueError(f"housings[{i}]: index must be an integer, got {index!r}")
        if (rack == "X") != (index == 0):
            raise ValueError(f"housings[{i}] = {entry!r}: index 0 is the crossing, rack 'X'")
        if (rack, index) in parsed:
            raise ValueError(f"housings[{i}] = {entry!r}: position already taken by housings[{parsed.index((rack, index))}]")
        parsed.append((rack, index))
    offsets = data.get("offsets", {})
    if not isinstance(offsets, dict) or set(offsets) - {"I", "II"}:
        raise ValueError(f"offsets must be {{'I': m, 'II': m}}, got {offsets!r}")
    try:
        state = HousingState.from_housings(parsed, (float(offsets.get("I", 0.0)), float(offsets.get("II", 0.0))))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"state: {exc}") from None
    if robot is not None:
        robot.check_state(state)
    return state
