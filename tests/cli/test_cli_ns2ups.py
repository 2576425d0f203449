"""The CLI contract of issue #4 deliverable 6 for the nS-2UPS robot (thesis ch. 7-8, seed 000_da51c03f9b928e57.txt).

The three imports register the architecture, its planner and its workspace sweep, so these tests do not
depend on the package ``__init__`` files importing them.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import parakin.analysis.orientation_workspace  # noqa: F401  (registers the ns2ups workspace)
import parakin.planning.orienting_cli  # noqa: F401  (registers the ns2ups planner)
import parakin.robots.ns2ups  # noqa: F401  (registers the ns2ups architecture)
from parakin import __version__
from parakin.cli.main import app
from parakin.geometry import quat_conjugate, quat_distance, quat_multiply
from parakin.planning import orienting as o
from parakin.robots.ns2ups import bilinear_design, example_design

runner = CliRunner()

# Sec. 8.6, platform orientations (printed to 4 digits: norm 1 + 1e-5, so normalised for the CLI's 1e-6).
Q_I = np.array([0.9355, 0.0233, -0.2188, 0.2765])
Q_F = np.array([0.9664, 0.2543, 0.0335, -0.0188])
# Sec. 8.2, printed quaternions: bilinear states p = q* (see docs/robots/ns2ups.md).
P_I = np.array([0.9537, 0.2300, -0.1835, 0.0624])
P_F = np.array([0.9537, 0.1835, -0.2300, -0.0624])


def pose(q: np.ndarray) -> str:
    return json.dumps({"quaternion": (np.asarray(q) / np.linalg.norm(q)).tolist()})


def run_json(*args: str, code: int = 0) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == code, (result.stdout, result.stderr)
    body = json.loads(result.stdout)
    assert body["parakin_version"] == __version__
    return body


PLAN_KEYS = {"status", "method", "target", "reached", "orientation_error", "parameters", "leg_lengths", "samples"}


def check_plan_payload(body: dict, method: str, target: np.ndarray) -> None:
    assert PLAN_KEYS <= set(body)
    assert body["method"] == method
    assert quat_distance(np.array(body["target"]["quaternion"]), target / np.linalg.norm(target)) < 1e-12
    reached = np.array(body["reached"]["quaternion"])
    assert abs(quat_distance(reached, np.array(body["target"]["quaternion"])) - body["orientation_error"]) < 1e-9
    samples = body["samples"]
    assert set(samples) >= {"t", "quaternion", "leg_lengths"}
    n = len(samples["t"])
    assert n >= 100 and len(samples["quaternion"]) == n and len(samples["leg_lengths"]) == n
    legs = np.array(samples["leg_lengths"])
    assert np.allclose(body["leg_lengths"]["min"], legs.min(axis=0)) and len(body["leg_lengths"]["max"]) == 2
    assert np.allclose(body["leg_lengths"]["max"], legs.max(axis=0))


def test_show():
    body = run_json("show", "ns2ups")
    for key in ("name", "architecture", "kind", "task_space", "dof", "description", "reference"):
        assert key in body, key
    assert body["architecture"] == "ns2ups" and body["kind"] == "non-holonomic" and body["task_space"] == "SO(3)"
    assert body["dof"] == 3
    assert body["base_points"] == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    assert body["platform_points"] == [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]]
    assert body["r_hat"] == [0.0, 0.0, 1.0]
    assert run_json("show", "ns2ups-bilinear")["design"]["k"] == 0.5


def test_singularity_matches_the_library():
    """Measures of diag(1/L, 1/L, 1) J (eq. (7.3)) with L = |a_i| = 1: J itself for the catalog robot."""
    body = run_json("singularity", "ns2ups", "--pose", pose(Q_I))
    m = body["measures"]
    assert set(m) >= {"determinant", "inverse_condition", "min_singular_value", "characteristic_length", "type"}
    q = Q_I / np.linalg.norm(Q_I)
    J = example_design().jacobian(q)
    s = np.linalg.svd(J, compute_uv=False)
    assert m["determinant"] == pytest.approx(np.linalg.det(J), abs=1e-12)
    assert m["inverse_condition"] == pytest.approx(s[-1] / s[0], abs=1e-12)
    assert m["min_singular_value"] == pytest.approx(s[-1], abs=1e-12)
    assert m["characteristic_length"] == 1.0 and m["type"] == "regular"
    # identity: a_i || b_i, Type I (sec. 7.6.2); the length option rescales the first two rows
    ident = run_json("singularity", "ns2ups", "--pose", '{"quaternion": [1, 0, 0, 0]}', "--characteristic-length",
                     "2")["measures"]
    assert ident["type"] == "I" and ident["inverse_condition"] < 1e-12 and ident["characteristic_length"] == 2.0


def test_plan_sec_8_2_three_move_bilinear():
    """Seed 000 sec. 8.2: the printed q_I, q_F are bilinear states; the platform goes from p_I* to p_F*. The CLI
    then reports the printed gamma = (0.9900, 0.0000, -0.0998, 0.0993) and omega = (-1.1793, 0.1413, 1.1793) to
    the 4-digit rounding of the inputs (unrounded: omega = (-1.17957, 0.14118, 1.17957); tests/robots/
    test_ns2ups_bilinear.py bounds the rounding), the integrated leg rates reach the target, and the legs span
    0.570 to 1.175 (printed "about 0.6 to 1.18", read off Fig. 8.1)."""
    body = run_json("plan", "ns2ups-bilinear", "--from", pose(quat_conjugate(P_I)), "--to",
                    pose(quat_conjugate(P_F)), "--method", "three-move-bilinear")
    check_plan_payload(body, "three-move-bilinear", quat_conjugate(P_F))
    assert body["status"] == "ok" and body["orientation_error"] < 1e-9
    assert np.allclose(body["parameters"]["gamma"], [0.9900, 0.0000, -0.0998, 0.0993], atol=1.5e-4)
    assert np.allclose(body["parameters"]["omega"], [-1.1793, 0.1413, 1.1793], atol=7e-4)
    assert np.allclose(body["leg_lengths"]["min"], 0.570, atol=1e-3)
    assert np.allclose(body["leg_lengths"]["max"], 1.175, atol=1e-3)
    # without the conjugation the parameters are those of another maneuver
    result = runner.invoke(app, ["plan", "ns2ups-bilinear", "--from", pose(P_I), "--to", pose(P_F), "--method",
                                 "three-move-bilinear", "--json"])
    assert result.exit_code in (0, 1)
    other = json.loads(result.stdout)["parameters"]["omega"]
    assert not np.allclose(other, [-1.1793, 0.1413, 1.1793], atol=1e-2)


@pytest.mark.parametrize(
    "method, key, printed",
    [
        ("three-move", "theta", [0.8594, 0.7967, -0.3993]),
        ("two-move", None, None),
        ("one-move", "delta", 4.1578),
    ],
)
def test_plan_sec_8_6_crosses_a_singularity(method, key, printed):
    """Seed 000 sec. 8.6: every closed form reaches q_F (printed parameters to the inputs' rounding, 5e-4), but the
    maneuvers cross det J = 0 (leg 1 comes within 2e-4 of 1 - k, Type I), where the leg rates no longer determine
    the motion: the independent verification stops there, the plan is 'not-reached' and the CLI exits 1.
    (The two-move parameters are compared with the printed ones in tests/planning/test_orienting.py: the text
    swaps alpha_1 and alpha_2.)"""
    body = run_json("plan", "ns2ups", "--from", pose(Q_I), "--to", pose(Q_F), "--method", method, code=1)
    check_plan_payload(body, method, Q_F)
    assert body["status"] == "not-reached" and "near-singularity" in body["issues"]
    assert body["orientation_error"] > 0.1 and body["closed_form_error"] < 1e-12
    assert body["integrated_until"] < body["duration"]
    if key is not None:
        assert np.allclose(body["parameters"][key], printed, atol=5e-4)
    if method == "two-move":
        assert set(body["parameters"]) == {"alpha", "theta"}
    if method == "one-move":
        assert set(body["parameters"]) >= {"omega", "delta", "A", "omega0"}
        assert body["parameters"]["A"] == pytest.approx(1.7965, abs=5e-4)


def test_plan_default_method_via_and_files(tmp_path):
    """--via N chains N slerp intermediate poses (sec. 8.6.4); --plot writes a figure (format by extension) and
    --animate an HTML page. A small rotation about a well-conditioned pose is planned without issues."""
    robot = example_design()
    q1 = robot.reference_orientation
    q2 = quat_multiply(np.array([np.cos(0.1), np.sin(0.1), 0.0, 0.0]), q1)
    png, svg, html = tmp_path / "plan.png", tmp_path / "sub" / "plan.svg", tmp_path / "plan.html"
    body = run_json("plan", "ns2ups", "--from", pose(q1), "--to", pose(q2), "--via", "2", "--plot", str(png),
                    "--animate", str(html))
    check_plan_payload(body, "two-move", q2)
    assert body["status"] == "ok" and body["orientation_error"] < 1e-9 and body["via"] == 2
    assert len(body["parameters"]["alpha"]) == 3 and len(body["parameters"]["via"]) == 2
    assert body["files"] == {"plot": str(png), "animation": str(html)}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "plotly" in html.read_text()[:20000].lower() and (tmp_path / "plotly.min.js").exists()
    body = run_json("plan", "ns2ups", "--from", pose(q1), "--to", pose(q2), "--method", "one-move", "--plot", str(svg))
    assert "<svg" in svg.read_text()[:2000] and set(body["files"]) == {"plot"}
    # the library gives the same plan
    plan = o.plan_maneuver(robot, q1, q2, "one-move")
    assert np.allclose(body["samples"]["quaternion"], plan.quaternion, atol=1e-12)


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 2]}', "--to", '{"quaternion": [1, 0, 0, 0]}'], "from"),
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 0, 0, 0]}', "--to", "{nope"], "to"),
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 0, 0, 0]}', "--to", '{"position": [0, 0, 1]}'], "position"),
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 0, 0, 0]}', "--to", '{"quaternion": [0, 1, 0, 0]}',
          "--method", "three-move-bilinear"], "three-move-bilinear"),
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 0, 0, 0]}', "--to", '{"quaternion": [0, 1, 0, 0]}',
          "--method", "four-move"], "four-move"),
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 0, 0, 0]}', "--to", '{"quaternion": [0, 1, 0, 0]}',
          "--via", "-1"], "via"),
        (["plan", "ns2ups", "--from", '{"quaternion": [1, 0, 0, 0]}', "--to", '{"quaternion": [0, 1, 0, 0]}',
          "--plot", "out.nope"], "extension"),
        (["singularity", "ns2ups", "--pose", '{"quaternion": [2, 0, 0, 0]}'], "unit norm"),
        (["workspace", "ns2ups", "--resolution", "2"], "resolution"),
        (["workspace", "ns2ups", "--pose", '{"quaternion": [1, 0, 0, 0]}'], "pose"),
    ],
)
def test_bad_input_exits_2(args, fragment):
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert result.stdout == "" and fragment in result.stderr
    assert "Traceback" not in result.stderr


def test_workspace(tmp_path):
    """The (e_x, e_y, gamma) sweep of sec. 7.6 (Figs. 7.5-7.10) on a 9^3 grid: self-describing summary, counts
    per constraint, feasible = all of them (checked against the library), files with --output."""
    body = run_json("workspace", "ns2ups", "--resolution", "9")
    s = body["summary"]
    for key in ("robot", "sweep", "points", "satisfied", "feasible", "feasible_fraction", "parameters",
                "parakin_version"):
        assert key in s, key
    assert s["robot"] == "ns2ups" and s["sweep"] == "orientation-ex-ey-gamma" and "files" not in body
    assert set(s["satisfied"]) == {"singularity", "condition", "strokes", "joint_cones"}
    assert s["grid"]["gamma"]["count"] == 9 and 0 < s["points"] <= 9**3
    assert s["feasible"] <= min(s["satisfied"].values()) and s["feasible_fraction"] == s["feasible"] / s["points"]
    ws = parakin.analysis.orientation_workspace.orientation_workspace(example_design(), n=9, m=9)
    assert s["feasible"] == int(ws.masks["feasible"].sum()) and s["satisfied"]["strokes"] == int(ws.masks["strokes"].sum())
    body = run_json("workspace", "ns2ups-bilinear", "--resolution", "5", "--output", str(tmp_path))
    files = body["files"]
    assert {"npz", "png", "html", "strokes_png", "strokes_html", "cones_png", "cones_html"} == set(files)
    for path in files.values():
        assert (tmp_path / path.split("/")[-1]).stat().st_size > 1000
    with np.load(files["npz"]) as data:
        assert json.loads(str(data["summary_json"]))["feasible"] == body["summary"]["feasible"]
        assert data["mask_feasible"].shape == (5, 5, 5)
    # no stroke or cone limits on the bilinear design: only the conditioning bounds its workspace
    sat = body["summary"]["satisfied"]
    assert sat["strokes"] == sat["joint_cones"] == body["summary"]["points"]
    assert bilinear_design().cone_half_angle == np.pi
