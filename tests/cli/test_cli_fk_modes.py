"""`parakin fk --mode`: a clutch mode of a switched robot, Newton and all assembly modes (2RS-2US)."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from parakin.cli.main import app
from parakin.model import load_robot

runner = CliRunner()


def _home_joints(mode):
    robot = load_robot("4brrps")
    return robot, robot.mode(mode).inverse_kinematics(robot.home).joints


def test_fk_all_in_a_clutch_mode_finds_home_among_32():
    """Thesis sec. 3.2.1: up to 32 assembly modes of the 2RS-2US structure; home is one of the real ones."""
    robot, q = _home_joints("locked-1-2")
    res = runner.invoke(app, ["fk", "4brrps", "--mode", "locked-1-2", "--joints", json.dumps(q.tolist()), "--all", "--json"])
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["robot"] == "4brrps" and body["mode"] == "locked-1-2"
    assert body["count"] == 32 and body["complete"] and body["paths_failed"] == 0
    real = [s["pose"]["position"] for s in body["solutions"] if s["real"]]
    assert len(real) == body["real_count"] >= 1
    assert min(np.linalg.norm(np.subtract(real, robot.home.position), axis=1)) < 1e-9


def test_fk_newton_in_a_mode_and_mode_errors():
    robot, q = _home_joints("locked-2-3")
    res = runner.invoke(app, ["fk", "4brrps", "--mode", "locked-2-3", "--joints", json.dumps(q.tolist()), "--json"])
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["converged"] and body["mode"] == "locked-2-3"
    np.testing.assert_allclose(body["pose"]["position"], robot.home.position, atol=1e-9)
    no_mode = runner.invoke(app, ["fk", "4brrps", "--joints", json.dumps(q.tolist()), "--json"])
    assert no_mode.exit_code == 2 and "--mode" in no_mode.stderr
    bad = runner.invoke(app, ["fk", "4brrps", "--mode", "locked-9-9", "--joints", json.dumps(q.tolist())])
    assert bad.exit_code == 2 and "locked-1-2" in bad.stderr
    holo = runner.invoke(app, ["fk", "hexapod", "--mode", "locked-1-2", "--joints", "[0.8, 0.8, 0.8, 0.8, 0.8, 0.8]"])
    assert holo.exit_code == 2 and "switched" in holo.stderr
