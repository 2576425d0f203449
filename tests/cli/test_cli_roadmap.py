"""`parakin roadmap` (thesis Alg. 3.2) and the nbRRPS options of `parakin plan`."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from parakin.cli.main import app

runner = CliRunner()


def test_roadmap_command_builds_saves_and_reports(tmp_path):
    out = tmp_path / "rm.npz"
    res = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--seed", "1", "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    body = json.loads(res.stdout)
    assert body["status"] == "ok" and body["samples"] == 3 and body["seed"] == 1
    stats = body["statistics"]
    assert stats["random_configurations"] == 3 and stats["possible_direct_connections"] == 3  # C(3, 2)
    assert stats["edges"] <= stats["evaluated_connections"] + stats["possible_direct_connections"]
    assert set(body["rates"]) == {"parakin", "thesis"}
    assert out.exists() and body["files"]["roadmap"] == str(out)
    with np.load(out, allow_pickle=False) as data:
        assert len(data.files) > 0


def test_roadmap_resume_continues_a_saved_build(tmp_path):
    """--resume FILE: a saved build of the same robot, samples and seed is continued (here it is
    complete, so it comes back unchanged); other seeds, robots or missing files exit 2."""
    out = tmp_path / "rm.npz"
    first = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--seed", "2", "-o", str(out), "--json"])
    assert first.exit_code == 0, first.output
    again = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--seed", "2", "--resume", str(out), "--json"])
    assert again.exit_code == 0, again.output
    assert json.loads(again.stdout)["statistics"] == json.loads(first.stdout)["statistics"]
    other = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--seed", "3", "--resume", str(out)])
    assert other.exit_code == 2 and "--resume" in other.stderr
    robot = runner.invoke(app, ["roadmap", "5brrps", "--samples", "3", "--seed", "2", "--resume", str(out)])
    assert robot.exit_code == 2 and "4brrps" in robot.stderr
    missing = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--resume", str(tmp_path / "no.npz")])
    assert missing.exit_code == 2 and "no such file" in missing.stderr


def test_roadmap_rejects_other_architectures():
    res = runner.invoke(app, ["roadmap", "hexapod", "--samples", "3"])
    assert res.exit_code == 2 and "nbrrps" in res.stderr
