"""Rack-move sequence planning of the one-motor linapod (issue #8 deliverable 4).

Thesis 000_da51c03f9b928e57.txt ch. 2, sec. 2.3 and Fig. 2.3: six states and five transitions for the
Fig. 2.3 rearrangement; the naive (one housing at a time) and parking-state strategies; the shortest
sequence by breadth-first search (the optimum the thesis does not compute); the kinetostatic condition
(no singular 6-US structure along the sequence).
"""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest

from parakin.examples.linapod import EXAMPLES, FIG23_GOAL, FIG23_II_ALONE, FIG23_START, fig23_moves, fig23_sequence
from parakin.planning import rack_sequences as rs
from parakin.robots import load_robot
from parakin.robots.linapod import HousingState


@pytest.fixture(scope="module")
def robot():
    return load_robot("linapod")


def _example(name):
    return next(e for e in EXAMPLES if e.id == name)


@pytest.mark.parametrize("name", ["linapod-fig2.3-states", "linapod-fig2.3-transitions",
                                  "linapod-fig2.3-shortest", "linapod-fig2.3-housing-II-alone"])
def test_fig23_seed_examples(name):
    """Sec. 2.3: "the motion described in Fig. 2.3 is characterized by six states and five transitions"."""
    assert _example(name).evaluate()["agrees"]


def test_fig23_states_follow_the_caption(robot):
    """Fig. 2.3 (b): III touches rack II (at the crossing); (d): II at the crossing; (f) the final one."""
    states = fig23_sequence(robot)
    assert states[1].housings[2] == ("X", 0)
    assert states[3].housings[1] == ("X", 0)
    assert states[-1] == FIG23_GOAL
    assert all(s.aligned for s in states)


def test_housing_II_alone(robot):
    """The thesis quotes nine states for moving housing II alone with its automated recipe (not given).

    Under the hooking rules as modelled the optimum is 5 states: rack II brings the dotted hook to the
    crossing, rack I brings II there, and both racks move back; III passes through the crossing, which
    rule 3 allows when the other rack is aligned. So the published 9 is checked as an upper bound.
    """
    result = rs.plan(robot, FIG23_START, FIG23_II_ALONE, "shortest")
    assert result.status == "ok" and len(result.states) == 5
    assert rs.plan(robot, FIG23_START, FIG23_II_ALONE, "naive").transitions >= result.transitions


def _check_resimulated(robot, result, start, goal):
    assert result.status == "ok"
    states = rs.simulate(robot, start, result.moves)
    assert states == result.states and states[-1] == goal
    for a, b in zip(states, states[1:]):
        assert a != b  # every transition changes the state


@pytest.mark.parametrize("strategy", rs.STRATEGIES)
def test_strategies_reach_the_fig23_target(robot, strategy):
    result = rs.plan(robot, FIG23_START, FIG23_GOAL, strategy)
    _check_resimulated(robot, result, FIG23_START, FIG23_GOAL)
    if strategy == "parking":
        # The raw strategy visits a parking state of sec. 2.3: every housing on rack II, none at the
        # crossing (merging moves may skip it: a move of the then empty rack I changes no state).
        graph = rs.RackGraph(robot.hook_range)
        status, raw = rs.parking_moves(graph, FIG23_START, FIG23_GOAL)
        codes, parked = graph.encode(FIG23_START), False
        for mv in raw:
            codes = graph.apply(codes, mv)
            parked |= all(r == "II" for r, _ in graph.decode(codes).housings)
        assert status == "ok" and parked


def _random_goal(robot, rng, steps):
    graph = rs.RackGraph(robot.hook_range)
    codes = graph.encode(FIG23_START)
    for _ in range(steps):
        rack = ("I", "II")[rng.integers(2)]
        new, _, _ = graph.moves_from(codes[None], rack)
        if len(new):
            codes = new[rng.integers(len(new))]
    return graph.decode(codes)


def test_shortest_is_never_longer_on_random_instances(robot):
    rng = np.random.default_rng(8)
    compared = 0
    for _ in range(6):
        goal = _random_goal(robot, rng, 6)
        if goal == FIG23_START:
            continue
        results = {s: rs.plan(robot, FIG23_START, goal, s) for s in rs.STRATEGIES}
        for s, res in results.items():
            _check_resimulated(robot, res, FIG23_START, goal)
        assert results["shortest"].transitions <= 6
        assert results["shortest"].transitions <= min(results["naive"].transitions, results["parking"].transitions)
        compared += 1
    assert compared >= 4


def _plain_bfs(graph, start, goal):
    """Independent check of optimality: a textbook BFS over states (Python sets)."""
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


def test_bidirectional_search_is_optimal_on_a_small_graph():
    graph = rs.RackGraph([[-3, 3], [-2, 2]])
    start = HousingState.from_housings([("I", -3), ("I", -1), ("X", 0), ("I", 2), ("II", 1), ("II", -2)])
    rng = np.random.default_rng(3)
    codes = graph.encode(start)
    for trial in range(3):
        for _ in range(5):
            new, _, _ = graph.moves_from(codes[None], ("I", "II")[trial % 2 if _ % 2 else 1 - trial % 2])
            codes = new[rng.integers(len(new))] if len(new) else codes
        goal = graph.decode(codes)
        status, moves = rs.shortest_moves(graph, start, goal)
        assert status == "ok" and len(moves) == _plain_bfs(graph, start, goal)
        cur = graph.encode(start)
        for mv in moves:
            cur = graph.apply(cur, mv)
        assert graph.decode(cur) == goal


def test_compress_never_lengthens_and_keeps_the_end():
    graph = rs.RackGraph([[-6, 6], [-6, 6]])
    start = graph.encode(HousingState.from_housings([("II", 3), ("I", 4), ("I", 2), ("II", -2), ("I", -3), ("II", -1)]))
    moves = [("I", -1), ("I", -1), ("II", 1), ("II", -1), ("I", 2), ("II", -1)]
    out = rs.compress(graph, start, moves)
    assert len(out) < len(moves)
    end_a, end_b = start, start
    for mv in moves:
        end_a = graph.apply(end_a, mv)
    for mv in out:
        end_b = graph.apply(end_b, mv)
    assert np.array_equal(end_a, end_b)


def test_unreachable_state_is_reported(robot):
    """From home the rack-I housings at hooks -6, -5, +5 can never reach the crossing on +-10-hook guides."""
    goal = HousingState.from_housings([("II", 6), ("I", -6), ("II", -3), ("II", -2), ("I", -5), ("II", -7)])
    result = rs.plan(robot, robot.home_state, goal, "shortest")
    assert result.status == "unreachable" and result.states == [robot.home_state]


def test_kinetostatic_check_along_the_fig23_sequences(robot):
    """Sec. 2.3: every state of the Fig. 2.3 sequence (= the shortest one) keeps a non-singular 6-US
    structure while the platform follows the rack motions; the tracked poses assemble each state."""
    fig = rs.kinetostatic_check(robot, rs.RackPlan("fig2.3", "ok", fig23_sequence(robot), fig23_moves(robot)))
    assert fig.singular_states == []
    result = rs.kinetostatic_check(robot, rs.plan(robot, FIG23_START, FIG23_GOAL, "shortest"))
    assert result.singular_states == []
    assert len(result.singularity_measures) == len(result.states) == len(result.poses)
    for state, pose, m in zip(result.states, result.poses, result.singularity_measures):
        assert np.max(np.abs(robot.leg_length_residual(state, pose))) < 1e-9
        assert m == pytest.approx(float(robot.singularity_measure(state, pose)))
        assert m >= 0.05


@pytest.mark.parametrize("strategy", ["naive", "parking"])
def test_kinetostatic_flags_are_consistent(robot, strategy):
    """The longer strategies may carry housings where the legs cannot follow: such states are flagged."""
    result = rs.kinetostatic_check(robot, rs.plan(robot, FIG23_START, FIG23_GOAL, strategy))
    assert len(result.poses) == len(result.states)
    for k, (pose, m) in enumerate(zip(result.poses, result.singularity_measures)):
        assert (k in result.singular_states) == (pose is None or m < robot.singular_tolerance)


def test_kinetostatic_check_flags_states_that_do_not_assemble(robot):
    """A state whose U joints are out of reach of the legs cannot hold the platform: flagged."""
    far = HousingState.from_housings([("II", 10), ("I", 10), ("I", 9), ("II", 9), ("I", -10), ("II", -10)])
    result = rs.kinetostatic_check(robot, rs.RackPlan("shortest", "ok", [far], []))
    assert result.singular_states == [0] and result.poses == [None]


def test_state_from_json_names_the_bad_entry(robot):
    good = {"housings": [["II", -4], ["I", 5], ["I", 4], ["I", -5], ["I", 3], ["I", -3]]}
    assert rs.state_from_json(good, robot) == FIG23_START
    for bad, match in (
        ({"housings": good["housings"][:5]}, "six"),
        ({"housings": [["III", 1]] + good["housings"][1:]}, r"housings\[0\]"),
        ({"housings": good["housings"][:5] + [["X", 1]]}, r"housings\[5\]"),
        ({"housings": good["housings"][:5] + [["I", 3]]}, "already taken"),
        ({"housings": good["housings"][:5] + [["II", 12]]}, "off guide"),
    ):
        with pytest.raises(ValueError, match=match):
            rs.state_from_json(bad, robot)
