"""Linapod (thesis ch. 2): shortest rack-move sequence search time as the number of hook positions grows.

The parakin search (:func:`parakin.planning.rack_sequences.shortest_moves`, bidirectional
breadth-first search over whole layers of states as arrays) against a textbook one-directional BFS
over Python tuples. Instances: guides of +-n hooks, the same start and goal near the crossing (so
the optimum does not change while the state space grows as ~(4n)^6); both searches must find the
same, optimal, number of transitions.
"""

from __future__ import annotations

import time
from collections import deque

import numpy as np

from parakin.planning.rack_sequences import RackGraph, shortest_moves
from parakin.robots.linapod import HousingState

START = HousingState.from_housings([("II", -2), ("I", 3), ("I", 2), ("I", -3), ("I", 1), ("II", 1)])
#: The Fig. 2.3 rearrangement: II onto rack II (+2), III to where II was; V onto rack II (-1).
GOAL = HousingState.from_housings([("II", -2), ("II", 2), ("I", 3), ("I", -3), ("II", -1), ("II", 1)])
#: Housing II alone onto rack II (four transitions): small enough for the baseline.
GOAL_SHORT = HousingState.from_housings([("II", -2), ("II", 2), ("I", 2), ("I", -3), ("I", 1), ("II", 1)])


def plain_bfs(graph: RackGraph, start: HousingState, goal: HousingState) -> int | None:
    """One-directional BFS, one state at a time (the baseline)."""
    a, b = tuple(graph.encode(start)), tuple(graph.encode(goal))
    depth, queue = {a: 0}, deque([a])
    while queue:
        cur = queue.popleft()
        if cur == b:
            return depth[cur]
        for rack in ("I", "II"):
            new, _, _ = graph.moves_from(np.array(cur)[None], rack)
            for n in map(tuple, new):
                if n not in depth:
                    depth[n] = depth[cur] + 1
                    queue.append(n)
    return None


def _timed(graph: RackGraph, goal: HousingState) -> tuple[str, int, float]:
    t0 = time.perf_counter()
    status, moves = shortest_moves(graph, START, goal)
    return status, len(moves), time.perf_counter() - t0


def run(quick: bool = False) -> list[dict[str, str]]:
    rows = []
    for n in (6,) if quick else (6, 10):
        graph = RackGraph([[-n, n], [-n, n]])
        status, length, fast = _timed(graph, GOAL_SHORT)
        t0 = time.perf_counter()
        depth = plain_bfs(graph, START, GOAL_SHORT)
        slow = time.perf_counter() - t0
        if status != "ok" or depth != length:
            raise AssertionError(f"+-{n} hooks: BFS depth {depth} != shortest_moves {length} ({status})")
        rows.append({
            "benchmark": f"linapod shortest sequence, one housing, guides +-{n} hooks ({length} transitions)",
            "parakin": f"{fast:.3g} s",
            "baseline": f"{slow:.3g} s (plain Python BFS)",
            "ratio": f"{slow / fast:.0f}x",
            "target": ">= 10x",
            "met": "yes" if slow / fast >= 10 else "no",
        })
    for n in (6, 10) if quick else (6, 8, 10, 15, 20):
        graph = RackGraph([[-n, n], [-n, n]])
        status, length, fast = _timed(graph, GOAL)
        rows.append({
            "benchmark": f"linapod shortest sequence, Fig. 2.3-like, guides +-{n} hooks "
                         f"({graph.n_positions} positions, {length} transitions, {status})",
            "parakin": f"{fast:.3g} s",
            "baseline": "-",
            "ratio": "-",
            "target": "< 10 s",
            "met": "yes" if fast < 10 and status == "ok" else "no",
        })
    return rows


if __name__ == "__main__":
    for row in run(quick=True):
        print(row)
