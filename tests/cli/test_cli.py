"""The CLI contract of docs/cli.md: JSON keys, exit codes 0 / 1 / 2, errors without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import yaml
from typer.testing import CliRunner

from parakin import __version__
from parakin.cli.main import app

runner = CliRunner()
HOME = '{"position": [0, 0, 0.75], "rpy": [0, 0, 0]}'


def run(*args: str):
    result = runner.invoke(app, list(args))
    return result


def run_json(*args: str, code: int = 0) -> dict:
    result = run(*args, "--json")
    assert result.exit_code == code, (result.stdout, result.stderr)
    body = json.loads(result.stdout)
    assert body["parakin_version"] == __version__
    return body


def test_robots():
    body = run_json("robots")
    names = {r["name"] for r in body["robots"]}
    assert {"hexapod", "stewart-6-3", "octahedral-3-3", "s-3sps", "dietmeier"} <= names
    for row in body["robots"]:
        assert set(row) == {"name", "architecture", "dof", "description"}


def test_show():
    body = run_json("show", "hexapod")
    assert body["robot"] == "hexapod"
    assert body["architecture"] == "gough-stewart"
    assert len(body["base_points"]) == 6
    assert body["stroke"]["min"][0] == pytest.approx(0.6)


def test_ik_and_fk_round_trip():
    ik = run_json("ik", "hexapod", "--pose", HOME)
    assert ik["status"] == "ok" and len(ik["joints"]) == 6
    fk = run_json("fk", "hexapod", "--joints", json.dumps(ik["joints"]), "--guess", '{"position": [0.01, 0, 0.7]}')
    assert fk["converged"] is True
    assert fk["pose"]["position"] == pytest.approx([0, 0, 0.75], abs=1e-9)
    assert fk["pose"]["quaternion"] == pytest.approx([1, 0, 0, 0], abs=1e-9)
    assert fk["residual"] < 1e-10 and fk["iterations"] >= 1


def test_unreachable_pose_exits_1_with_status():
    body = run_json("ik", "hexapod", "--pose", '{"position": [0, 0, 2.0]}', code=1)
    assert body["status"].startswith("unreachable")
    assert body["limits"]["stroke"] is False
    assert len(body["joints"]) == 6


def test_fk_not_converged_exits_1():
    body = run_json("fk", "hexapod", "--joints", "[0.01, 3, 3, 3, 3, 3]", "--max-iter", "20", code=1)
    assert body["converged"] is False
    assert body["status"].startswith("not converged")
    assert body["residual"] > 1e-3


def test_jacobian_and_singularity():
    jac = run_json("jacobian", "hexapod", "--pose", HOME)
    assert len(jac["inverse_jacobian"]) == 6 and len(jac["inverse_jacobian"][0]) == 6
    sing = run_json("singularity", "octahedral-3-3", "--pose", '{"position": [0, 0, 0.7], "rpy": [0, 0, 1.5707963267948966]}')
    m = sing["measures"]
    assert set(m) == {"determinant", "inverse_condition", "min_singular_value", "characteristic_length"}
    assert m["inverse_condition"] < 1e-12
    sph = run_json("singularity", "s-3sps", "--pose", '{"rpy": [0.1, 0, 0]}', "--characteristic-length", "0.5")
    assert sph["measures"]["characteristic_length"] == 0.5


def test_workspace_json_and_files(tmp_path):
    body = run_json("workspace", "hexapod", "--resolution", "7", "--output", str(tmp_path))
    summary = body["summary"]
    assert summary["points"] == 343 and summary["robot"] == "hexapod"
    for key in ("npz", "png", "html"):
        assert (tmp_path / body["files"][key].split("/")[-1]).exists()
    orient = run_json("workspace", "s-3sps", "--resolution", "5")
    assert orient["summary"]["sweep"] == "orientation"


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["ik", "no-such-robot", "--pose", HOME], "not a catalog robot"),
        (["ik", "hexapod", "--pose", "{bad json"], "not valid JSON"),
        (["ik", "hexapod", "--pose", '{"position": [0, 0]}'], "'position' must be a list of 3"),
        (["fk", "hexapod", "--joints", "[1, 2]"], "6 finite numbers"),
        (["singularity", "hexapod", "--pose", HOME, "--characteristic-length", "-1"], "must be positive"),
        (["workspace", "s-3sps", "--sweep", "position"], "does not translate"),
        (["workspace", "hexapod", "--x", "1", "0"], "MIN must be smaller"),
    ],
)
def test_bad_input_exits_2_with_a_message(args, fragment):
    result = run(*args)
    assert result.exit_code == 2
    assert fragment in " ".join(result.stderr.split())
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


@pytest.mark.parametrize(
    "change, fragment",
    [
        ({"base_points": None}, "base_points: Field required"),
        ({"leg_radius": "thick"}, "leg_radius"),
        ({"architecture": "pentapod"}, "unknown architecture"),
        ({"stroke": {"min": -0.1, "max": 1.0}}, "stroke"),
    ],
)
def test_bad_robot_files_exit_2(tmp_path, change, fragment):
    data = {
        "name": "bad",
        "architecture": "gough-stewart",
        "base_points": [[1, 0, 0]] * 6,
        "platform_points": [[0.5, 0, 0]] * 6,
    }
    for key, value in change.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = value
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    result = run("show", str(path), "--json")
    assert result.exit_code == 2
    text = " ".join(result.stderr.split())
    assert str(path) in text and fragment in text
    assert result.stdout == ""


def test_real_process_keeps_stdout_clean():
    """One JSON object on stdout and nothing else, in a real process."""
    out = subprocess.run(
        [sys.executable, "-m", "parakin.cli.main", "ik", "s-3sps", "--pose", '{"rpy": [0, 0.1, 0]}', "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    body = json.loads(out.stdout)
    assert body["robot"] == "s-3sps" and len(body["joints"]) == 3


def test_tour_writes_every_robot(tmp_path):
    body = run_json("tour", "--output", str(tmp_path), "--resolution", "5")
    names = {e["robot"] for e in body["robots"]}
    assert {"hexapod", "s-3sps", "dietmeier"} <= names
    summary = json.loads((tmp_path / "hexapod" / "summary.json").read_text())
    assert summary["summary"]["points"] == 125
    assert (tmp_path / "hexapod" / "workspace.png").stat().st_size > 1000
