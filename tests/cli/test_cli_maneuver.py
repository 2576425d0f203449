"""`parakin maneuver` (thesis 000 sec. 3.3, Alg. 3.1 BestViaPose): keys of issue #6 item 7."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from parakin.cli.main import app
from parakin.model.poses import parse_pose
from parakin.geometry.pose import TaskSpace
from parakin.planning.maneuvers import simulate_program
from parakin.robots import load_robot

runner = CliRunner()
START = '{"position": [0, 0, 0.42]}'
TURNED = '{"position": [0, 0, 0.42], "rpy": [0, 0, 0.05]}'


def test_maneuver_turns_a_level_platform_and_its_program_reaches_the_goal():
    res = runner.invoke(app, ["maneuver", "4brrps", "--from", START, "--to", TURNED, "--json"])
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["status"] == "ok" and body["robot"] == "4brrps"
    assert len(body["candidates"]) == 6
    for c in body["candidates"]:
        assert set(c) >= {"locked_first", "valid", "reason", "cost"}
        assert (c["reason"] is None) == c["valid"] and (c["cost"] is None) != c["valid"]
    valid = [c["cost"] for c in body["candidates"] if c["valid"]]
    assert body["best"]["cost"] == min(valid)
    robot = load_robot("4brrps")
    reached = simulate_program(robot, parse_pose(START, TaskSpace.SE3), body["best"]["program"], steps=40)
    goal = parse_pose(TURNED, TaskSpace.SE3)
    assert np.abs(reached.position[-1] - goal.position).max() < 1e-6 * robot.characteristic_length
    assert np.abs(reached.rotation[-1] - goal.rotation).max() < 1e-6
    assert all(len(m["locked"]) == 2 for m in body["best"]["program"])


def test_maneuver_input_errors_exit_2():
    other = runner.invoke(app, ["maneuver", "hexapod", "--from", START, "--to", TURNED])
    assert other.exit_code == 2 and "nbrrps" in other.stderr
    low = runner.invoke(app, ["maneuver", "4brrps", "--from", '{"position": [0, 0, 0.05]}', "--to", TURNED])
    assert low.exit_code == 2 and "--from" in low.stderr and "stroke" in low.stderr
