"""The 3-nSPU behind the CLI contract of issue #5, deliverable 7 (thesis seed 000, ch. 5-6).

``show``, ``singularity`` (det M, det S, normalised), ``controllability`` (det L, det L~,
rank at depths 1 and 2) and ``plan --method endogenous`` on the example of thesis
sec. 6.3, with the open-loop replay of (6.3) deciding the exit code.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import simpson
from scipy.optimize import brentq
from typer.testing import CliRunner

import parakin.cli.controllability  # noqa: F401  (registers `controllability` until main.py imports it)
import parakin.planning.endogenous_cli  # noqa: F401  (registers the 3-nSPU planner)
from parakin import __version__
from parakin.analysis.controllability import controllability_report
from parakin.cli.main import app
from parakin.geometry import quat_to_matrix, rot_z, rpy_to_matrix, so3_log
from parakin.planning.endogenous import thesis_example
from parakin.planning.endogenous_cli import initial_coefficients
from parakin.robots.nspu import example_design

runner = CliRunner()
ROBOT = example_design()
START = '{"position": [0, 0, 25], "rpy": [0, 0, -0.5235987755982988]}'
GOAL = '{"position": [-0.4, -0.2, 35], "rpy": [0, 0, -1.5707963267948966]}'
PLAN = ("plan", "3nspu", "--from", START, "--to", GOAL, "--method", "endogenous")
PLAN_KEYS = {"status", "iterations", "error", "reached", "replay", "singularity_crossings",
             "min_singularity_measure", "coefficients", "samples"}
SAMPLE_KEYS = {"t", "position", "quaternion", "leg_lengths", "leg_rates"}


def run_json(*args: str, code: int = 0) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == code, (result.stdout, result.stderr)
    body = json.loads(result.stdout)
    assert body["parakin_version"] == __version__
    return body


def pose_error(pose: dict, p: np.ndarray, R: np.ndarray) -> float:
    """E of thesis sec. 6.3 between a JSON pose and (p, R)."""
    e_p = np.asarray(pose["position"]) - p
    e_r = so3_log(quat_to_matrix(np.asarray(pose["quaternion"])) @ R.T)
    return float(np.linalg.norm(np.r_[e_p, e_r]))


def check_samples(body: dict) -> dict:
    s = body["samples"]
    assert set(s) >= SAMPLE_KEYS
    n = len(s["t"])
    assert n >= 200
    for key in SAMPLE_KEYS - {"t"}:
        assert np.shape(s[key]) == (n, 4 if key == "quaternion" else 3), key
    t = np.asarray(s["t"])
    assert t[0] == 0.0 and t[-1] == pytest.approx(body["horizon"]) and np.all(np.diff(t) > 0)
    # The leg lengths are l_i = |b_i - a_i| (5.1) of the sampled poses, and the leg rates
    # u = -Q v (6.6) integrate to their change (Simpson's rule, an independent check of both).
    P, Q = np.asarray(s["position"]), np.asarray(s["quaternion"])
    np.testing.assert_allclose(s["leg_lengths"], ROBOT.actuator_coordinates(P, quat_to_matrix(Q)), rtol=1e-12)
    l = np.asarray(s["leg_lengths"])
    np.testing.assert_allclose(simpson(np.asarray(s["leg_rates"]), x=t, axis=0), l[-1] - l[0], atol=1e-3)
    return s


@pytest.fixture(scope="module")
def thesis_plan(tmp_path_factory):
    """The thesis example with the thesis's controls (h = 2, T = 1), plus --plot."""
    png = tmp_path_factory.mktemp("plan") / "thesis.png"
    body = run_json(*PLAN, "--plot", str(png), code=1)
    return body, png


@pytest.fixture(scope="module")
def avoiding_plan():
    return run_json(*PLAN, "--avoid-singularities", "--horizon", "2")


def test_show_3nspu():
    """`show` prints the validated sec. 5.3 geometry (triangle radii 39.7 and 11.76)."""
    body = run_json("show", "3nspu")
    assert body["architecture"] == "3-nspu" and body["kind"] == "non-holonomic"
    assert body["dof"] == 6 and body["actuators"] == 3
    np.testing.assert_allclose(np.linalg.norm(body["base_points"], axis=-1), 39.7)
    np.testing.assert_allclose(np.linalg.norm(body["platform_points"], axis=-1), 11.76)
    np.testing.assert_allclose(np.linalg.norm(body["roller_normals"], axis=-1), 1.0)


def test_singularity_measures_keys_and_values():
    """`singularity` (issue #5 item 7): det M of (5.26) equals det of the matrix M of (5.11),
    and det M = -det S det Q (5.27)-(5.28)."""
    body = run_json("singularity", "3nspu", "--pose", START)
    m = body["measures"]
    assert set(m) >= {"det_M", "det_S", "normalised"}
    p, R = np.array([0.0, 0.0, 25.0]), rot_z(-np.pi / 6)
    assert m["det_M"] == pytest.approx(np.linalg.det(ROBOT.kinematic_matrix(p, R)), rel=1e-10)
    assert m["det_M"] == pytest.approx(-m["det_S"] * m["det_Q"], rel=1e-9)
    assert 0 < abs(m["normalised"]) < 1


def test_controllability_keys_and_values():
    """`controllability` at the sec. 6.3 start pose: rank 6 at depth 1, locally controllable,
    det L = det L~ / det M^9 (fields v_i = v~_i / det M, sec. 5.2.4)."""
    body = run_json("controllability", "3nspu", "--pose", START)
    assert set(body) >= {"pose", "det_L", "det_L_smooth", "rank", "rank_depth2", "locally_controllable"}
    lib = controllability_report(ROBOT, np.array([0.0, 0.0, 25.0]), rot_z(-np.pi / 6))
    for key in ("det_L_smooth", "det_M", "rank", "rank_depth2", "locally_controllable"):
        assert body[key] == pytest.approx(lib[key], rel=1e-12), key
    assert body["rank"] == 6 and body["rank_depth2"] == 6 and body["locally_controllable"] is True
    assert body["det_L"] == pytest.approx(body["det_L_smooth"] / body["det_M"] ** 9, rel=1e-9)


def test_controllability_at_type_II_singularity():
    """On det M = 0 (found by root finding along z at the start orientation) the fields v_i are
    undefined: the pose is reported type-II singular, not locally controllable."""
    R = rot_z(-np.pi / 6)

    def m(z: float) -> float:
        return float(ROBOT.singularity_measures(np.array([0.0, 0.0, z]), R)["normalised"])

    z = brentq(m, 40.0, 60.0, xtol=1e-13)
    pose = json.dumps({"position": [0.0, 0.0, z], "rpy": [0.0, 0.0, -np.pi / 6]})
    assert abs(run_json("singularity", "3nspu", "--pose", pose)["measures"]["normalised"]) < 1e-9
    body = run_json("controllability", "3nspu", "--pose", pose)
    assert body["type_II_singular"] is True and body["locally_controllable"] is False
    assert "type-II" in body["reason"]


def test_controllability_of_holonomic_robot_is_input_error():
    result = runner.invoke(app, ["controllability", "hexapod", "--pose", '{"position": [0, 0, 0.75]}', "--json"])
    assert result.exit_code == 2 and result.stdout == ""
    assert "no controllability analysis" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize("args", [
    ("controllability", "3nspu", "--pose", '{"position": [0, 0]}'),
    ("controllability", "3nspu", "--pose", "not json"),
    ("singularity", "3nspu", "--pose", '{"position": [0, 0, 25], "rpy": [0, 0]}'),
    ("plan", "3nspu", "--from", '{"position": [0, 0, 25], "theta": 1}', "--to", GOAL, "--method", "endogenous"),
    ("plan", "3nspu", "--from", START, "--to", '{"rpy": [0, 0, 0]}'),
    (*PLAN, "--gamma", "1.5"),
    (*PLAN, "--horizon", "-1"),
    (*PLAN, "--via", "2"),
    (*PLAN, "--plot", "plan.gif"),
])
def test_bad_input_exits_2(args):
    """Bad poses and options are input errors (exit 2, a message, no JSON, no traceback)."""
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert result.stdout == "" and "error" in result.stderr and "Traceback" not in result.stderr


def test_initial_coefficients_follow_thesis_pattern():
    """Sec. 6.3: at h = 2, T = 1 the guess is the thesis's (lambda_11 = lambda_21 = lambda_32 = 0.5,
    lambda_30 = 1); lambda_30 = 1/T keeps the constant turn lambda_30 T = 1 rad for any horizon."""
    np.testing.assert_array_equal(initial_coefficients(2, 1.0), thesis_example()["initial"])
    lam = initial_coefficients(3, 2.0)
    assert lam.shape == (21,) and lam[14] == 0.5 and np.count_nonzero(lam) == 4
    np.testing.assert_array_equal(initial_coefficients(0, 4.0), [0.0, 0.0, 0.25])


def test_thesis_plan_converges_but_replay_fails(thesis_plan):
    """Seed 000 sec. 6.3 example through the CLI: the planner converges (E < 1e-3 in its own model,
    the feedback system (6.7)), but the path crosses det M = 0, so driving (6.3) open loop with
    the plan's leg rates does not reach the goal: exit 1, crossings listed. The thesis prints no
    numbers for this example (only Figs. 6.1-6.2)."""
    body, _ = thesis_plan
    assert set(body) >= PLAN_KEYS
    assert body["planner_status"] == "converged" and body["error"] < 1e-3
    assert body["status"].startswith("not verified") and body["verified"] is False
    p_d, R_d = np.array([-0.4, -0.2, 35.0]), rpy_to_matrix(np.array([0.0, 0.0, -np.pi / 2]))
    assert pose_error(body["reached"], p_d, R_d) == pytest.approx(body["error"], rel=1e-6, abs=1e-9)
    crossings = body["singularity_crossings"]
    assert len(crossings) >= 1 and all(0 < t < 1 for t in crossings)
    assert body["min_singularity_measure"] < 1e-3
    rep = body["replay"]
    assert rep["verified"] is False and rep["error"] > 0.1
    assert pose_error(rep["pose"], p_d, R_d) == pytest.approx(rep["error"], rel=1e-9)
    s = check_samples(body)
    m = np.asarray(s["singularity_measure"])
    assert np.any(m > 0) and np.any(m < 0)  # the sign change that the crossings report
    assert len(body["coefficients"]) == 15


def test_plot_writes_png(thesis_plan):
    """--plot writes the Figs. 6.1/6.2 analog (a PNG by its extension) and lists it under "files"."""
    body, png = thesis_plan
    assert body["files"]["plot"] == str(png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    assert not list(png.parent.glob(".*"))  # no temporary file left behind


@pytest.mark.slow
def test_singularity_avoiding_plan_verifies(avoiding_plan):
    """Beyond the thesis: --avoid-singularities --horizon 2 keeps det M away from 0 and the
    open-loop replay of (6.3) reaches the goal of sec. 6.3 (exit 0)."""
    body = avoiding_plan
    assert set(body) >= PLAN_KEYS
    assert body["status"] == "ok" and body["planner_status"] == "converged" and body["verified"] is True
    assert body["singularity_crossings"] == [] and body["min_singularity_measure"] > 0.5 * body["options"]["avoid_floor"]
    rep = body["replay"]
    p_d, R_d = np.array([-0.4, -0.2, 35.0]), rpy_to_matrix(np.array([0.0, 0.0, -np.pi / 2]))
    assert rep["verified"] is True and rep["t_end"] == 2.0 and rep["error"] < 2e-3
    assert pose_error(rep["pose"], p_d, R_d) == pytest.approx(rep["error"], rel=1e-9)
    assert rep["deviation"]["position"] < 1e-4
    s = check_samples(body)
    assert np.all(np.asarray(s["singularity_measure"]) < 0)  # one sign: det M never crosses 0
    assert "files" not in body
