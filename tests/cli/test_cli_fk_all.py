"""`parakin fk ROBOT --joints Q --all --json` for the Gough-Stewart family (issue #9, deliverable 4).

The JSON keys are those of docs/fk_all.md: ``count``, ``real_count``,
``solutions`` (each ``pose``, ``real``, ``residual``, ``condition``),
``complete``, ``paths_failed``. Leg lengths of the real poses are checked by an
inverse kinematics independent of parakin (scipy rotations).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation
from typer.testing import CliRunner

from parakin import __version__
from parakin.cli.main import app
from parakin.robots import load_robot

runner = CliRunner()
SHARED_DIETMEIER = Path(__file__).resolve().parents[3] / "shared" / "benchmarks" / "dietmeier.yaml"
SOLUTION_KEYS = {"pose", "real", "residual", "condition"}


def _dietmeier_lengths() -> list[float]:
    """Leg lengths of Dietmeier's instance: the shared benchmark file, else the catalog's copy."""
    if SHARED_DIETMEIER.exists():
        data = yaml.safe_load(SHARED_DIETMEIER.read_text())
        assert data["real_solutions"] == 40
        return [float(v) for v in data["leg_lengths"]]
    return list(load_robot("dietmeier").source["reference_leg_lengths"])


def _fk_all(robot: str, joints: list[float], code: int = 0) -> dict:
    result = runner.invoke(app, ["fk", robot, "--joints", json.dumps(joints), "--all", "--json"])
    assert result.exit_code == code, (result.stdout, result.stderr)
    body = json.loads(result.stdout)
    assert body["robot"] == robot and body["parakin_version"] == __version__
    return body


def _independent_lengths(robot_name: str, pose: dict) -> np.ndarray:
    robot = load_robot(robot_name)
    q = np.asarray(pose["quaternion"])
    R = Rotation.from_quat(q[[1, 2, 3, 0]]).as_matrix()
    legs = np.asarray(pose["position"]) + robot.platform_points @ R.T - robot.base_points
    return np.linalg.norm(legs, axis=1)


def _pose_vectors(body: dict) -> np.ndarray:
    """(n, 7) real parts of all solutions, quaternion sign fixed by w >= 0 (already canonical)."""
    return np.array([s["pose"]["position"] + s["pose"]["quaternion"] for s in body["solutions"]])


def _check_contract(body: dict) -> None:
    assert {"count", "real_count", "solutions", "complete", "paths_failed"} <= set(body)
    assert body["count"] == len(body["solutions"])
    assert body["real_count"] == sum(s["real"] for s in body["solutions"])
    reals = [s["real"] for s in body["solutions"]]
    assert reals == sorted(reals, reverse=True)  # real solutions first
    for s in body["solutions"]:
        assert SOLUTION_KEYS <= set(s)
        assert len(s["pose"]["position"]) == 3 and len(s["pose"]["quaternion"]) == 4
        if s["real"]:
            assert abs(np.linalg.norm(s["pose"]["quaternion"]) - 1.0) < 1e-12
            assert s["pose"]["quaternion"][0] >= 0
            assert set(s["limits"]) == {"stroke", "joint_cones", "leg_clearance"}
        else:
            assert s["imag_norm"] > 0 and set(s["pose_imag"]) == {"position", "quaternion"}


def test_dietmeier_40_real_assembly_modes() -> None:
    """Issue #9: Dietmeier's 6-6 instance has 40 distinct real solutions, leg residuals below 1e-12."""
    lengths = _dietmeier_lengths()
    body = _fk_all("dietmeier", lengths)
    _check_contract(body)
    assert body["status"] == "ok" and body["complete"] is True
    assert body["count"] == 40 and body["real_count"] == 40 and body["paths_failed"] == 0
    assert body["family"] == "6-6" and body["generic_count"] == 40
    for s in body["solutions"]:
        assert s["residual"] < 1e-12 and s["certified"] is True
        assert s["condition"] is not None and s["condition"] >= 1.0
        err = np.abs(_independent_lengths("dietmeier", s["pose"]) - lengths)
        assert np.max(err) < 1e-12
    x = _pose_vectors(body)
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    np.fill_diagonal(d, np.inf)
    assert np.min(d) > 1e-6  # 40 distinct poses


@pytest.mark.parametrize("robot", ["stewart-6-3", "octahedral-3-3"])
def test_degenerate_platforms_have_16_solutions_including_the_generating_pose(robot: str) -> None:
    """Seed 000 (thesis) sec. 5.2: at most sixteen poses for given limb lengths of a 6-3 platform.

    The octahedral 3-3 platform has the same count. Joints from `parakin ik` of a
    tilted pose; the pose must be among the real solutions, which all satisfy
    the leg lengths by an independent inverse kinematics.
    """
    pose = {"position": [0.02, -0.03, 0.74], "rpy": [0.05, -0.04, 0.1]}
    ik = runner.invoke(app, ["ik", robot, "--pose", json.dumps(pose), "--json"])
    assert ik.exit_code == 0, ik.stdout
    ik_body = json.loads(ik.stdout)
    joints, target = ik_body["joints"], ik_body["pose"]
    body = _fk_all(robot, joints)
    _check_contract(body)
    assert body["complete"] is True and body["status"] == "ok"
    assert body["count"] == 16 and body["generic_count"] == 16 and body["paths_failed"] == 0
    assert body["family"] == ("6-3" if robot == "stewart-6-3" else "3-3")
    real = [s for s in body["solutions"] if s["real"]]
    assert body["real_count"] % 2 == 0 and len(real) >= 2  # complex solutions come in conjugate pairs
    for s in real:
        assert np.max(np.abs(_independent_lengths(robot, s["pose"]) - joints)) < 1e-12
        assert s["residual"] < 1e-12
    want = np.array(target["position"] + target["quaternion"])
    assert np.min(np.linalg.norm(_pose_vectors(body)[: len(real)] - want, axis=1)) < 1e-9


def test_semi_regular_hexapod_is_reported_incomplete_but_correct() -> None:
    """The catalog hexapod (planar, 3-fold symmetric base and platform) is not a generic 6-6 platform.

    Of the 40 paths, 12 diverge towards E = 0 for every leg lengths tried (its
    other 12 solutions are at infinity), so the generic count cannot be
    verified: ``complete`` is false and the exit code 1, honestly, while the 28
    finite solutions (the home pose among them) are all correct. The 16 real ones
    are all that Newton's method from 20000 random starts finds (checked when
    writing this test; quaternions w = 0 deduplicated up to sign).
    """
    robot = load_robot("hexapod")
    home = robot.home
    joints = robot.inverse_kinematics(home).joints.tolist()
    body = _fk_all("hexapod", joints, code=1)
    _check_contract(body)
    assert body["complete"] is False and body["status"].startswith("incomplete")
    assert body["family"] == "6-6" and body["generic_count"] == 40
    assert body["paths_failed"] == body["paths_at_infinity"] > 0 and body["passes"] == 1
    assert body["count"] == 40 - body["paths_failed"]
    for s in body["solutions"]:
        assert s["residual"] < 1e-12
        if s["real"]:
            assert np.max(np.abs(_independent_lengths("hexapod", s["pose"]) - joints)) < 1e-12
    want = np.concatenate([home.position, home.quaternion])
    assert np.min(np.linalg.norm(_pose_vectors(body)[: body["real_count"]] - want, axis=1)) < 1e-9


def test_non_positive_leg_length_is_input_error() -> None:
    result = runner.invoke(app, ["fk", "dietmeier", "--joints", "[1, 1, 1, 1, 1, -1]", "--all", "--json"])
    assert result.exit_code == 2
    assert result.stdout == ""
    assert "positive" in result.stderr
