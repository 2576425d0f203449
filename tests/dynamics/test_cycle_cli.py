"""``parakin cycle`` (seed 001 sec. V): JSON keys, exit codes, plot (the command module is imported
directly; cli/main.py registers it for the installed command)."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import parakin.cli.dynamics  # noqa: F401  (registers `cycle`)
from parakin.cli.main import app
from parakin.planning.pick_and_place import cycle_profile

runner = CliRunner()


def _run(*args):
    return runner.invoke(app, ["cycle", *args])


def test_cycle_json_for_par4():
    """One JSON object: cycle time of the time law, peak torque = max |tau| of the sampled torques,
    the paper's measured 0.28 s next to it."""
    res = _run("par4", "--vmax", "3.8", "--amax", "130", "--samples", "101", "--json")
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["robot"] == "par4" and body["status"] == "ok" and "parakin_version" in body
    assert body["cycle_time"] == pytest.approx(cycle_profile(3.8, 130.0).cycle_time, rel=1e-12)
    tau = np.asarray(body["samples"]["torque"])
    assert tau.shape == (101, 4)
    np.testing.assert_allclose(body["peak_torque"], np.abs(tau).max(0))
    assert body["paper"]["measured_cycle_time"] == 0.28
    assert body["parameters"]["torque_model"] == "seed 001 eq. (35)"


def test_cycle_jerk_plot_and_other_robots(tmp_path):
    out = tmp_path / "cycle.png"
    res = _run("par4", "--vmax", "2.5", "--amax", "100", "--jmax", "1e4", "--samples", "51", "--plot", str(out),
               "--json")
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["parameters"]["path"]["blend_radius"] == 0.0 and body["files"]["png"] == str(out)
    assert out.stat().st_size > 10_000
    res = _run("i4", "--vmax", "2.5", "--amax", "100", "--samples", "31", "--json")
    assert res.exit_code == 0 and json.loads(res.stdout)["peak_torque"] is None
    res = _run("h4-example", "--vmax", "2.5", "--amax", "100", "--samples", "31", "--json")  # a 305 mm path
    assert res.exit_code == 1 and json.loads(res.stdout)["status"].startswith("unreachable")


@pytest.mark.parametrize("args, word", [
    (("delta", "--vmax", "1", "--amax", "10"), "four-rod"),
    (("par4", "--vmax", "0", "--amax", "10"), "--vmax"),
    (("par4", "--vmax", "1", "--amax", "10", "--blend-radius", "0.1"), "--blend-radius"),
    (("par4", "--vmax", "1", "--amax", "10", "--jmax", "100", "--blend-radius", "0.01"), "--jmax"),
    (("no-such-robot", "--vmax", "1", "--amax", "10"), "no-such-robot"),
])
def test_cycle_bad_input_exits_2(args, word):
    res = _run(*args, "--json")
    assert res.exit_code == 2 and res.stdout == ""
    assert word in res.stderr
