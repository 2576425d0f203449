"""``parakin plan 4brrps`` (issue #6, item 7; thesis 000 sec. 3.3-3.4): payload keys, the re-simulated
program reaching the goal with two clutches engaged in every motion, exit codes 0 / 1 / 2."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import parakin.planning.brrps_cli  # noqa: F401  (registers the nbRRPS planner until planning/__init__ does)
from parakin import __version__
from parakin.cli.main import app
from parakin.geometry.pose import Pose, TaskSpace
from parakin.model.errors import InputError
from parakin.model.poses import parse_pose
from parakin.planning import maneuvers as M
from parakin.planning import roadmap as RM
from parakin.planning.brrps_cli import plan_nbrrps
from parakin.planning.registry import PlanRequest
from parakin.robots import load_robot

runner = CliRunner()
START = '{"position": [0.01, 0, 0.42], "rpy": [0, 0.01, 0]}'
GOAL = '{"position": [0, 0.012, 0.421], "rpy": [0.01, 0, 0.02]}'
FAR_START = '{"position": [-0.04, -0.04, 0.415], "rpy": [-0.05, -0.05, -0.05]}'
FAR_GOAL = '{"position": [0.04, 0.04, 0.425], "rpy": [0.05, 0.05, 0.05]}'
KEYS = {"status", "method", "from", "to", "direct", "maneuvers", "steps", "cost", "leg_lengths", "reached",
        "position_error", "orientation_error", "verified", "robot", "parakin_version"}
STEP_KEYS = {"locked", "released", "leg_lengths", "pose"}
MANEUVER_KEYS = {"from", "via", "to", "locked_first", "locked_second", "cost"}


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


def run_json(*args: str, code: int = 0) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == code, (result.stdout, result.stderr)
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def direct(tmp_path_factory):
    png = tmp_path_factory.mktemp("plot") / "plan.png"
    return run_json("plan", "4brrps", "--from", START, "--to", GOAL, "--plot", str(png)), png


def test_direct_plan_payload(direct, robot):
    """One BestViaPose maneuver (Alg. 3.1): documented keys, two motions with disjoint clutch pairs."""
    out, png = direct
    assert set(out) == KEYS | {"files"} and out["parakin_version"] == __version__
    assert out["status"] == "ok" and out["verified"] and out["method"] == "maneuver"
    assert len(out["maneuvers"]) == 1 and set(out["maneuvers"][0]) == MANEUVER_KEYS
    assert len(out["direct"]["reasons"]) == 6
    assert all(r is None or r in M.REASONS for r in out["direct"]["reasons"])
    steps = out["steps"]
    assert len(steps) == 2 and all(set(s) == STEP_KEYS for s in steps)
    assert all(len(s["locked"]) == 2 and sorted(s["locked"] + s["released"]) == [1, 2, 3, 4] for s in steps)
    assert not set(steps[0]["locked"]) & set(steps[1]["locked"])
    assert out["leg_lengths"][0] == steps[0]["leg_lengths"]["start"]
    assert out["leg_lengths"][-1] == steps[-1]["leg_lengths"]["end"]
    man = out["maneuvers"][0]
    assert man["locked_first"] == steps[0]["locked"] and man["via"] == steps[0]["pose"]
    assert out["cost"] == pytest.approx(man["cost"]) and out["cost"] > 0
    assert png.read_bytes()[:4] == b"\x89PNG" and out["files"] == {"plot": str(png)}


def test_direct_plan_resimulated_independently(direct, robot):
    """Every planned path re-simulated (maneuvers.simulate_program, not the planner's tracker) reaches
    the goal; the goal's leg lengths are the last set point (IK of the goal)."""
    out, _ = direct
    start = parse_pose(START, TaskSpace.SE3)
    goal = parse_pose(GOAL, TaskSpace.SE3)
    reached = M.simulate_program(robot, start, out["steps"], steps=80)
    assert np.linalg.norm(reached.position[-1] - goal.position) < 1e-7
    assert np.abs(reached.rotation[-1] - goal.rotation).max() < 1e-7
    assert np.allclose(out["leg_lengths"][-1], robot.legs(goal)[0], atol=1e-12)
    assert out["position_error"] < 1e-9 and out["orientation_error"] < 1e-9


def test_infeasible_maneuver_exits_1():
    """Opposite corners of the sampling region: no valid direct maneuver; exit 1, the reasons printed."""
    out = run_json("plan", "4brrps", "--from", FAR_START, "--to", FAR_GOAL, "--method", "maneuver", code=1)
    assert out["status"].startswith("no valid maneuver") and not out["verified"]
    assert out["steps"] == [] and out["reached"] is None and out["cost"] is None
    assert all(r in M.REASONS for r in out["direct"]["reasons"])


@pytest.mark.parametrize("args, message", [
    (("--method", "endogenous"), "endogenous"),
    (("--harmonics", "3"), "--harmonics"),
    (("--to", '{"position": [0, 0, 0.6]}'), "to: pose violates"),
])
def test_bad_input_exits_2(args, message):
    base = {"--from": START, "--to": GOAL}
    extra = list(args)
    if "--to" in extra:
        base["--to"] = extra[1]
        extra = []
    argv = ["plan", "4brrps", *sum(([k, v] for k, v in base.items()), []), *extra, "--json"]
    result = runner.invoke(app, argv)
    assert result.exit_code == 2 and result.stdout == ""
    assert message in result.stderr


def test_roadmap_method_with_file(robot, tmp_path):
    """``--method roadmap`` with a saved roadmap (option ``roadmap``): the query's path is verified and
    the payload carries the roadmap statistics; a roadmap of another robot is an input error."""
    rm = RM.build_roadmap(robot, 3, seed=5, steps=8)
    path = rm.save(tmp_path / "rm.npz")
    start = json.dumps({"position": (rm.nodes.position[0] + [0.001, 0, 0]).tolist(),
                        "quaternion": rm.nodes[0].to_json()["quaternion"]})
    goal = json.dumps(rm.nodes[2].to_json())
    outcome = plan_nbrrps(robot, PlanRequest(start, goal, "roadmap", {"roadmap": str(path)}))
    out = outcome.payload
    assert set(out["roadmap"]) == {"source", "statistics", "path_nodes", "query_connections"}
    assert out["roadmap"]["statistics"] == rm.statistics()
    assert outcome.ok and out["status"] == "ok" and out["roadmap"]["path_nodes"][0] == -1
    assert out["method"] == "roadmap" and len(out["steps"]) == 2 * len(out["maneuvers"])
    g = Pose.from_quaternion(rm.nodes.position[2], rm.nodes[2].to_json()["quaternion"])
    reached = M.simulate_program(robot, parse_pose(start, TaskSpace.SE3), out["steps"], steps=60)
    assert np.linalg.norm(reached.position[-1] - g.position) < 1e-7
    other = RM.Roadmap(
        "5brrps", rm.nodes, rm.n_samples, rm.direct, rm.bridged, rm.intermediate_of, rm.options)
    other_path = other.save(tmp_path / "other.npz")
    with pytest.raises(InputError, match="roadmap of 5brrps"):
        plan_nbrrps(robot, PlanRequest(start, goal, "roadmap", {"roadmap": str(other_path)}))


def test_roadmap_payload(robot, tmp_path):
    """The payload behind ``parakin roadmap`` (item 7): Table 3.2 statistics, rates beside the thesis',
    the saved file loads back equal; bad values are input errors."""
    from parakin.planning.brrps_cli import roadmap_payload

    calls = []
    out = roadmap_payload(robot, 2, seed=4, output=tmp_path / "rm.npz", plot=tmp_path / "rm.png",
                          progress=lambda d, t: calls.append((d, t)))
    assert set(out) == {"status", "samples", "seed", "workers", "options", "statistics", "rates", "seconds", "files"}
    assert out["statistics"]["possible_direct_connections"] == 1
    assert set(out["rates"]["parakin"]) == set(out["rates"]["thesis"]) == set(RM.RATES)
    assert RM.Roadmap.load(out["files"]["roadmap"]).statistics() == out["statistics"]
    assert (tmp_path / "rm.png").read_bytes()[:4] == b"\x89PNG"
    assert calls[-1][0] == calls[-1][1] == out["statistics"]["evaluated_connections"]
    for kwargs, message in (({"samples": 1}, "--samples"), ({"seed": -1}, "--seed"), ({"workers": 0}, "--workers")):
        args = {"samples": 2, "seed": 0, **kwargs}
        with pytest.raises(InputError, match=message):
            roadmap_payload(robot, args.pop("samples"), args.pop("seed"), **args)


def test_five_legged_plan_one_clutch_per_motion():
    """The 5-bRRPS (Table 3.1: 4UPS + RPS): a direct maneuver engages exactly one clutch per motion,
    20 locking sequences are evaluated, and the re-simulated program reaches the goal."""
    five = load_robot("5brrps")
    poses = RM.sample_poses(five, 2, np.random.default_rng(0))
    start, goal = (json.dumps(p.to_json()) for p in (poses[0], poses[1]))
    outcome = plan_nbrrps(five, PlanRequest(start, goal, "maneuver"))
    out = outcome.payload
    assert outcome.ok and len(out["direct"]["reasons"]) == 20
    assert [len(s["locked"]) for s in out["steps"]] == [1, 1] and out["steps"][0]["locked"] != out["steps"][1]["locked"]
    reached = M.simulate_program(five, poses[0], out["steps"], steps=60)
    assert np.linalg.norm(reached.position[-1] - poses[1].position) < 1e-7
