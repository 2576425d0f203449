"""The CLI contract of issue #8 deliverable 6 for the one-motor linapod (thesis 000_da51c03f9b928e57.txt ch. 2).

``import parakin.planning.linapod_cli`` registers the planner, so these tests do not depend on
``parakin.planning.__init__`` importing it.
"""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

import parakin.planning.linapod_cli  # noqa: F401  (registers the linapod planner)
from parakin import __version__
from parakin.cli.main import app
from parakin.examples.linapod import FIG23_GOAL, FIG23_START
from parakin.robots import load_robot

runner = CliRunner()


def run_json(*args: str, code: int = 0) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == code, (result.stdout, result.stderr)
    return json.loads(result.stdout)


def state(s) -> str:
    return json.dumps(s.to_json())


def test_show_has_a_reachable_home():
    out = run_json("show", "linapod")
    assert out["robot"] == "linapod" and out["parakin_version"] == __version__
    assert out["kind"] == "switched" and "home" in out and "home_state" in out
    ik = run_json("ik", "linapod", "--pose", json.dumps(out["home"]))
    assert out["home_state"] in ik["arrangements"]["states"]


def test_ik_counts_after_each_filter():
    robot = load_robot("linapod")
    out = run_json("ik", "linapod", "--pose", json.dumps(robot.home.to_json()))
    assert out["status"] == "ok"
    counts = out["arrangements"]["counts"]
    assert list(counts) == ["intersections", "segments", "distinct", "pitch", "non_singular"]
    assert counts["non_singular"] == len(out["arrangements"]["states"]) >= 1
    assert list(counts.values()) == sorted(counts.values(), reverse=True)


def test_ik_unreachable_pose_exits_1():
    out = run_json("ik", "linapod", "--pose", '{"position": [0.01, 0.0, 0.35]}', code=1)
    assert out["status"].startswith("unreachable") and out["arrangements"]["states"] == []


@pytest.mark.parametrize("strategy", ["naive", "parking", "shortest"])
def test_plan_fig23_payload(strategy):
    result = runner.invoke(app, ["plan", "linapod", "--from", state(FIG23_START), "--to", state(FIG23_GOAL),
                                 "--method", strategy, "--json"])
    out = json.loads(result.stdout)
    assert {"status", "states", "transitions", "singular_states", "moves", "strategy"} <= set(out)
    assert out["strategy"] == strategy
    assert out["states"][0] == FIG23_START.to_json() and out["states"][-1] == FIG23_GOAL.to_json()
    assert out["transitions"] == len(out["states"]) - 1 == len(out["moves"])
    assert (result.exit_code == 0) == (out["status"] == "ok")
    assert (out["status"] == "singular") == bool(out["singular_states"])
    if strategy == "shortest":
        assert out["status"] == "ok" and out["transitions"] == 5 and out["singular_states"] == []


def test_plan_strategy_option_and_default():
    args = ["plan", "linapod", "--from", state(FIG23_START), "--to", state(FIG23_GOAL)]
    assert run_json(*args)["strategy"] == "shortest"
    assert run_json(*args, "--strategy", "shortest")["transitions"] == 5
    bad = runner.invoke(app, [*args, "--strategy", "naive", "--method", "shortest", "--json"])
    assert bad.exit_code == 2 and bad.stdout == "" and "disagree" in bad.stderr
    bad = runner.invoke(app, [*args, "--strategy", "fastest", "--json"])
    assert bad.exit_code == 2 and "--strategy" in bad.stderr


def test_plan_bad_state_names_the_entry():
    bad = runner.invoke(app, ["plan", "linapod", "--from", '{"housings": [["I", 1]]}', "--to", state(FIG23_GOAL), "--json"])
    assert bad.exit_code == 2 and bad.stdout == "" and "--from" in bad.stderr and "six" in bad.stderr


def test_plan_unreachable_exits_1():
    robot = load_robot("linapod")
    goal = {"housings": [["II", 6], ["I", -6], ["II", -3], ["II", -2], ["I", -5], ["II", -7]]}
    out = run_json("plan", "linapod", "--from", state(robot.home_state), "--to", json.dumps(goal), code=1)
    assert out["status"] == "unreachable" and out["transitions"] == 0


def test_plan_writes_figure_and_3d_view(tmp_path):
    png, html = tmp_path / "seq.png", tmp_path / "view.html"
    out = run_json("plan", "linapod", "--from", state(FIG23_START), "--to", state(FIG23_GOAL),
                   "--plot", str(png), "--animate", str(html))
    assert out["files"] == {"plot": str(png), "animation": str(html)}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = html.read_text()
    assert "plotly" in text.lower() and (tmp_path / "plotly.min.js").exists()
