"""Alg. 3.2 GenerateRoadmap and the query of thesis 000 sec. 3.4 for the 4-bRRPS (small runs; the
100-sample roadmap of Table 3.2 is built by benchmarks/bench_brrps.py)."""

import numpy as np
import pytest

import parakin.robots.brrps  # noqa: F401  (registration)
from parakin.examples import brrps as brrps_examples
from parakin.geometry.pose import Pose
from parakin.planning import roadmap as RM
from parakin.planning.maneuvers import REASONS
from parakin.robots import load_robot

SAMPLES, SEED, STEPS = 4, 3, 8


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


@pytest.fixture(scope="module")
def built(robot, tmp_path_factory):
    calls = []
    path = tmp_path_factory.mktemp("roadmap") / "checkpoint.npz"
    rm = RM.build_roadmap(robot, SAMPLES, seed=SEED, steps=STEPS, chunk=4,
                          progress=lambda d, t: calls.append((d, t)), checkpoint=path)
    return rm, calls, path


@pytest.mark.parametrize("example", brrps_examples.EXAMPLES, ids=lambda e: e.id)
def test_seed_examples(example):
    """Thesis 000 sec. 3.1 Table 3.1, sec. 3.6 and Table 3.2 (rows independent of the unstated dimensions)."""
    result = example.evaluate()
    assert result["agrees"], result


def test_sampling_is_seeded_and_feasible(robot):
    """RandomPose of Alg. 3.2: same seed, same poses; inside the sampling region; every limit satisfied."""
    a = RM.sample_poses(robot, 20, np.random.default_rng(7))
    b = RM.sample_poses(robot, 20, np.random.default_rng(7))
    c = RM.sample_poses(robot, 20, np.random.default_rng(8))
    assert np.array_equal(a.position, b.position) and not np.allclose(a.position, c.position)
    region = np.array(list(robot.sampling_region().values()))
    x = RM.pose_coordinates(a)
    assert np.all(x >= region[:, 0] - 1e-12) and np.all(x <= region[:, 1] + 1e-12)
    assert all(np.all(v) for v in robot.limit_checks(a).values())


def test_neighbour_pairs_against_loops(robot):
    """Sec. 3.4.1 neighbours (position norm and RPY norm below thresholds) against a plain double loop."""
    poses = RM.sample_poses(robot, 30, np.random.default_rng(1))
    x = RM.pose_coordinates(poses)
    pairs = RM.neighbour_pairs(poses, 0.03, 0.05)
    expected = [(i, j) for i in range(30) for j in range(i + 1, 30)
                if np.linalg.norm(x[i, :3] - x[j, :3]) <= 0.03 and np.linalg.norm(x[i, 3:] - x[j, 3:]) <= 0.05]
    assert [tuple(p) for p in pairs] == expected
    assert 0 < len(expected) < 435
    assert len(RM.neighbour_pairs(poses)) == 435


def test_statistics_identities(built, robot):
    """Table 3.2's bookkeeping: 6 maneuvers per connection, two connections per intermediate, counts add up."""
    rm, calls, _ = built
    s = rm.statistics()
    assert s["random_configurations"] == SAMPLES
    assert s["possible_direct_connections"] == SAMPLES * (SAMPLES - 1) // 2
    assert s["intermediate_configurations_added"] == s["failed_direct_connections"]
    assert s["configurations"] == SAMPLES + s["intermediate_configurations_added"]
    assert s["evaluated_connections"] == s["possible_direct_connections"] + 2 * s["intermediate_configurations_added"]
    assert s["maneuvers_evaluated"] == 6 * s["evaluated_connections"]
    assert s["established_connections"] == s["possible_direct_connections"] - s["failed_after_intermediate"]
    flags = rm.connections.flags
    assert s["maneuvers_discarded"] == int(flags.any(-1).sum())
    assert sum(s[k] for k in s if k.startswith("discarded_")) >= s["maneuvers_discarded"]
    # Cost = 1/n of the best valid candidate, infinite exactly when no candidate is valid.
    c = rm.connections
    assert np.array_equal(np.isfinite(c.cost), c.valid) and np.all(c.cost[c.valid] > 0)
    assert np.array_equal(c.valid, ~flags.any(-1).all(-1))
    # Progress: monotone, ends at the total number of evaluated connections.
    done = [d for d, _ in calls]
    assert done == sorted(done) and calls[-1] == (s["evaluated_connections"], s["evaluated_connections"])


def test_via_poses_satisfy_their_planes(built, robot):
    """Every stored via pose keeps the first pair in the start's planes and the second in the end's (Fig. 3.3)."""
    rm, _, _ = built
    e = rm.edges()
    seqs = robot.locking_sequences()
    for (a, b), k, vp, vq in zip(e.pairs, e.sequence, e.via_position, e.via_quaternion):
        first, second = seqs[k]
        via = Pose.from_quaternion(vp, vq)
        phi_v = robot.configuration(via).angles
        assert np.allclose(phi_v[list(first)], robot.configuration(rm.nodes[int(a)]).angles[list(first)], atol=1e-8)
        assert np.allclose(phi_v[list(second)], robot.configuration(rm.nodes[int(b)]).angles[list(second)], atol=1e-8)


def test_chunking_and_processes_do_not_change_results(robot):
    """The build is a function of its arguments: chunk size and executor (serial / 2 processes) do not matter."""
    nodes = RM.sample_poses(robot, 3, np.random.default_rng(11))
    pairs = RM.neighbour_pairs(nodes)
    one = RM.connect(robot, nodes, pairs, steps=STEPS, chunk=10)
    many = RM.connect(robot, nodes, pairs, steps=STEPS, chunk=1, executor=RM.ProcessExecutor(2))
    assert np.array_equal(one.sequence, many.sequence) and np.array_equal(one.flags, many.flags)
    assert np.array_equal(one.cost, many.cost) and np.array_equal(one.via_position, many.via_position, equal_nan=True)


def test_save_load_and_resume(built, robot, tmp_path):
    """A saved roadmap loads equal; resuming from the direct-stage checkpoint evaluates only the bridges."""
    rm, _, checkpoint = built
    path = rm.save(tmp_path / "rm.npz")
    back = RM.Roadmap.load(path)
    assert back.statistics() == rm.statistics() and back.options == rm.options
    assert np.allclose(back.nodes.rotation, rm.nodes.rotation) and np.array_equal(back.direct.flags, rm.direct.flags)
    calls = []
    resumed = RM.build_roadmap(robot, SAMPLES, seed=SEED, steps=STEPS, resume=RM.Roadmap.load(checkpoint),
                               progress=lambda d, t: calls.append(d))
    assert resumed.statistics() == rm.statistics()
    assert len(calls) == (1 if rm.statistics()["intermediate_configurations_added"] else 0)
    with pytest.raises(ValueError, match="does not match"):
        RM.build_roadmap(robot, SAMPLES, seed=SEED + 1, steps=STEPS, resume=back)
    bad = tmp_path / "bad.npz"
    np.savez(bad, x=np.zeros(2))
    with pytest.raises(ValueError, match="not a parakin roadmap"):
        RM.Roadmap.load(bad)


def test_reversed_edge_executes(built, robot):
    """The graph is undirected: an edge run backwards (F -> V -> I, clutch pairs swapped) reaches I."""
    rm, _, _ = built
    e = rm.edges()
    assert len(e.pairs), "the small roadmap has no edge"
    a, b = (int(v) for v in e.pairs[0])
    first, second = robot.locking_sequences()[int(e.sequence[0])]
    via = Pose.from_quaternion(e.via_position[0], e.via_quaternion[0])
    leg = RM.Leg(rm.nodes[b], rm.nodes[a], via, second, first, float(e.cost[0]))
    run = RM.execute_steps(robot, rm.nodes[b], RM.program(robot, [leg]))
    pos, ori = RM.pose_errors(run.reached, rm.nodes[a])
    assert run.ok and pos < 1e-8 and ori < 1e-8


def test_query_path_resimulates_to_goal(built, robot, tmp_path):
    """Sec. 3.4.2: start and goal linked to the roadmap, Dijkstra; the program re-simulated independently
    reaches the goal with exactly two clutches engaged in every motion; the cost is the sum of 1/n."""
    rm, _, _ = built
    # A pair with no direct maneuver that its intermediate configuration connects: the path must
    # leave the direct line (the query's own start-goal attempt is the same failing evaluation).
    rescued = np.flatnonzero(rm.bridged.valid.reshape(-1, 2).all(axis=1))
    assert rescued.size, "the small roadmap has no pair rescued by an intermediate"
    a, b = (int(v) for v in rm.direct.pairs[rm.intermediate_of[rescued[0]]])
    start, goal = rm.nodes[a], rm.nodes[b]
    path = RM.query(robot, rm, start, goal, query_neighbours=2)
    assert path.found, path.status
    assert path.nodes[0] == -1 and path.nodes[-1] == -2 and len(path.maneuvers) >= 2
    assert path.cost == pytest.approx(sum(leg.cost for leg in path.maneuvers))
    steps = RM.program(robot, path.maneuvers)
    assert len(steps) == 2 * len(path.maneuvers)
    assert all(len(s["locked"]) == 2 and len(s["released"]) == 2 for s in steps)
    run = RM.execute_steps(robot, start, steps, samples=30)
    pos, ori = RM.pose_errors(run.reached, goal)
    assert run.ok and pos < 1e-8 and ori < 1e-8
    # Every motion keeps its locked legs in the planes they had when the motion started.
    for k, step in enumerate(steps):
        idx = np.flatnonzero(run.motion == k)
        locked = [i - 1 for i in step["locked"]]
        first = idx[0] - 1 if k else 0
        phi0 = robot.configuration(run.poses[first]).angles[locked]
        res = robot.plane_residual(run.poses[idx], tuple(locked), phi0)
        assert np.abs(res).max() < 1e-9

    from parakin.viz.brrps_figures import plot_execution, plot_roadmap_statistics

    for out in (plot_execution(robot, run, tmp_path / "run.png"),
                plot_roadmap_statistics(rm, tmp_path / "stats.png", RM.TABLE_3_2)):
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_table_3_2_reconstruction_is_consistent():
    """The reconstructed Table 3.2 (module docstring of parakin.planning.roadmap) matches the sec. 3.6 text:
    6 maneuvers per evaluated connection, 100 * 99 / 2 pairs, fewer failures after intermediates."""
    t = RM.TABLE_3_2
    assert t["maneuvers_evaluated"] == 6 * t["evaluated_connections"]
    assert t["possible_direct_connections"] == t["random_configurations"] * (t["random_configurations"] - 1) // 2
    assert t["failed_after_intermediate"] < t["failed_direct_connections"] < t["possible_direct_connections"]
    assert t["maneuvers_discarded"] < t["maneuvers_evaluated"]
    assert set(RM.COMPARABLE) <= set(t) and len(REASONS) == 5
