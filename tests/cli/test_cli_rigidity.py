"""``parakin rigidity`` (issue #3 deliverable 6; seed 003 sec. II and V, /work/shared/seeds/003_80e174555dacf005.txt)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import parakin.cli.rigidity  # noqa: F401  (registers `rigidity` until main.py imports it)
import parakin.robots.redundant as R
from parakin import __version__
from parakin.cli.main import app

runner = CliRunner()
FRAMEWORK_KEYS = {"n_vertices", "n_edges", "n_pinned", "dimension", "rank", "expected_rank", "full_rank", "rigid",
                  "flexes", "min_nontrivial_singular_value", "singular_values", "spectrum_complete", "tolerance", "rtol"}
REPORT_KEYS = {"jacobian", "unreduced", "rigidity", "verdict"}


def run_json(*args: str, code: int = 0) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == code, (result.stdout, result.stderr)
    return json.loads(result.stdout)


def _points_json(points):
    return {k: np.asarray(v).tolist() for k, v in points.items()}


def test_framework_file(tmp_path):
    """The square of sec. II flexes once; braced it is rigid; pinned vertices are honoured."""
    sq = {"dimension": 2, "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]], "edges": [[0, 1], [1, 2], [2, 3], [3, 0]]}
    path = tmp_path / "square.json"
    path.write_text(json.dumps(sq))
    body = run_json("rigidity", str(path))
    assert set(body) == FRAMEWORK_KEYS | {"parakin_version", "source"} and body["parakin_version"] == __version__
    assert (body["rank"], body["expected_rank"], body["flexes"], body["rigid"], body["full_rank"]) == (4, 5, 1, False, False)
    assert len(body["singular_values"]) == 4 and body["min_nontrivial_singular_value"] < 1e-12
    path.write_text(json.dumps({**sq, "edges": sq["edges"] + [[0, 2]], "pinned": [0, 1]}))
    body = run_json("rigidity", str(path))
    assert body["rigid"] and body["n_pinned"] == 2 and body["rank"] == body["expected_rank"] == 4


def test_framework_file_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"dimension": 2, "vertices": [[0, 0], [1, 0]], "edges": [[0, 7]]}))
    result = runner.invoke(app, ["rigidity", str(bad), "--json"])
    assert result.exit_code == 2 and result.stdout == "" and "edges[0]" in result.stderr
    bad.write_text("{not json")
    result = runner.invoke(app, ["rigidity", str(bad), "--json"])
    assert result.exit_code == 2 and "not valid JSON" in result.stderr
    result = runner.invoke(app, ["rigidity", str(tmp_path / "missing.json"), "--json"])
    assert result.exit_code == 2 and "cannot read" in result.stderr
    result = runner.invoke(app, ["rigidity", str(bad), "--rtol", "0", "--json"])
    assert result.exit_code == 2 and "--rtol" in result.stderr


def test_robot_at_pose_hexapod_turned_90_degrees():
    """The semi-regular hexapod turned by 90 deg about its axis: one flex (the Jacobian agrees)."""
    body = run_json("rigidity", "hexapod")
    assert body["robot"] == "hexapod" and body["rigid"] and body["full_rank"]
    turned = run_json("rigidity", "hexapod", "--pose", '{"position": [0, 0, 0.75], "rpy": [0, 0, 1.5707963267948966]}')
    assert turned["flexes"] == 1 and turned["rank"] == turned["expected_rank"] - 1 and not turned["rigid"]
    assert set(turned) == FRAMEWORK_KEYS | {"parakin_version", "robot", "pose"}


def test_robot_without_home_pose_needs_pose():
    result = runner.invoke(app, ["rigidity", "3nspu", "--json"])
    assert result.exit_code == 2 and "has no home pose" in result.stderr


def test_binary_robot_at_the_singular_pose():
    """Seed 003 sec. V-C through --pose: x of b1 = 3.5 <=> reference point (1.75, 8.5)."""
    body = run_json("rigidity", "redundant-planar-binary", "--pose", '{"position": [1.75, 8.5]}')
    assert body["flexes"] == 1 and not body["rigid"]


def test_points_and_path_with_plot(tmp_path):
    """--points gives the four report keys; --path one per step, and --plot a PNG (Fig. 10-like)."""
    xs, path = R.example_c_path([3.3, 3.4, 3.5, 3.6])
    pfile = tmp_path / "c.json"
    pfile.write_text(json.dumps(_points_json(path[2])))
    body = run_json("rigidity", "redundant-planar-binary", "--points", str(pfile))
    assert set(body) == REPORT_KEYS | {"robot", "parakin_version"}
    assert set(body["jacobian"]) == {"inverse_condition", "determinant"}
    assert set(body["unreduced"]) == {"inverse_condition", "min_singular_value"}
    assert set(body["rigidity"]) == {"rank", "full_rank", "singular", "min_singular_value"}
    assert body["verdict"]["false_negative"] and body["rigidity"]["rank"] == 12
    steps = tmp_path / "path.json"
    steps.write_text(json.dumps([_points_json(p) for p in path]))
    png = tmp_path / "c.png"
    body = run_json("rigidity", "redundant-planar-binary", "--path", str(steps), "--plot", str(png))
    assert [s["rigidity"]["singular"] for s in body["steps"]] == [False, False, True, False]
    assert body["files"]["png"] == str(png) and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--points", '{"a1": [0, 0]}'], "missing point"),
        (["--points", "{}", "--path", "[]"], "exactly one"),
        (["--path", "[]"], "non-empty"),
        (["--points", "{}", "--plot", "x.png"], "--plot needs --path"),
        (["--pose", '{"position": [0, 0]}', "--points", "{}"], "cannot be combined with --points"),
    ],
)
def test_points_errors(args, fragment):
    result = runner.invoke(app, ["rigidity", "redundant-planar-binary", *args, "--json"])
    assert result.exit_code == 2 and fragment in result.stderr and result.stdout == ""


def test_singularity_hook_shows_false_positive():
    """``parakin singularity`` on the ternary robot's home (the exact Fig. 6 configuration): measures
    carry the generic keys and the three tests, and the verdict is a false positive."""
    home = run_json("show", "redundant-planar-ternary")["home"]
    body = run_json("singularity", "redundant-planar-ternary", "--pose", json.dumps({"position": home["position"]}))
    m = body["measures"]
    assert {"determinant", "inverse_condition", "min_singular_value", "characteristic_length"} <= set(m)
    assert m["verdict"] == {"jacobian_singular": True, "rigidity_singular": False, "false_positive": True,
                            "false_negative": False}
    assert set(body["configuration"]) == set(R.ROBOT_POINTS["redundant-planar-ternary"])
