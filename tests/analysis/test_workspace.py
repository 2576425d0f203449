"""Workspace sweeps on a case with a known answer."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from parakin.analysis.workspace import constant_orientation_workspace, orientation_workspace
from parakin.model.loading import build, validate
from parakin.robots import load_robot

RING = [[0.3 * math.cos(a), 0.3 * math.sin(a), 0.0] for a in np.radians([0, 60, 120, 180, 240, 300])]


def parallel_leg_robot(cone_deg=None):
    """Platform points equal to base points: every leg vector is p at identity orientation.

    Then the stroke-feasible positions form the spherical shell lo <= |p| <= hi and
    with joint cones of half-angle alpha about the vertical the spherical sector
    of volume (2 pi / 3)(1 - cos alpha)(hi^3 - lo^3).
    """
    data = {
        "name": "parallel-legs",
        "architecture": "gough-stewart",
        "base_points": RING,
        "platform_points": RING,
        "stroke": {"min": 0.5, "max": 1.0},
        "home": {"position": [0, 0, 0.75]},
    }
    if cone_deg is not None:
        data["units"] = {"angle": "deg"}
        data["joint_limits"] = {"base_cone": cone_deg, "platform_cone": cone_deg}
    return build(validate(data, "parallel-legs"))


def test_shell_and_sector_volumes():
    robot = parallel_leg_robot(cone_deg=40)
    axis = np.linspace(-1.05, 1.05, 85)
    result = constant_orientation_workspace(robot, axis, axis, axis, np.eye(3))
    cell = result.cell_measure
    shell = 4 / 3 * math.pi * (1.0**3 - 0.5**3)
    sector = 2 * math.pi / 3 * (1 - math.cos(math.radians(40))) * (1.0**3 - 0.5**3)
    assert result.masks["stroke"].sum() * cell == pytest.approx(shell, rel=0.02)
    both = (result.masks["stroke"] & result.masks["joint_cones"]).sum() * cell
    assert both == pytest.approx(sector, rel=0.04)
    # Parallel legs: the Jacobian has rank 3 everywhere, the singularity constraint fails everywhere.
    assert result.masks["singularity"].sum() == 0
    assert result.summary()["feasible"] == 0
    assert result.summary()["satisfied"]["reachable"] == axis.size**3


def test_summary_and_npz_round_trip(tmp_path):
    robot = load_robot("hexapod")
    axis = np.linspace(-0.2, 0.2, 9)
    result = constant_orientation_workspace(robot, axis, axis, np.linspace(0.6, 0.9, 7), chunk=100)
    summary = result.summary()
    assert summary["points"] == 9 * 9 * 7
    assert summary["feasible"] == int(result.feasible.sum()) > 0
    for name in ("reachable", "stroke", "joint_cones", "leg_clearance", "singularity"):
        assert name in summary["satisfied"]
    path = result.save_npz(tmp_path / "w.npz")
    with np.load(path) as data:
        assert np.array_equal(data["feasible"], result.feasible)
        assert json.loads(str(data["summary_json"]))["feasible"] == summary["feasible"]
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_chunking_does_not_change_the_answer():
    robot = load_robot("hexapod")
    axis = np.linspace(-0.3, 0.3, 7)
    a = constant_orientation_workspace(robot, axis, axis, axis + 0.75, chunk=13)
    b = constant_orientation_workspace(robot, axis, axis, axis + 0.75, chunk=10_000)
    assert np.array_equal(a.feasible, b.feasible)
    assert np.allclose(a.inverse_condition, b.inverse_condition)


def test_progress_callback_reaches_the_total():
    robot = load_robot("s-3sps")
    calls = []
    axis = np.linspace(-0.5, 0.5, 6)
    orientation_workspace(robot, axis, axis, axis, chunk=50, progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (216, 216)
    assert len(calls) == 5


def test_orientation_sweep_rejects_position_for_so3():
    robot = load_robot("s-3sps")
    with pytest.raises(ValueError, match="orientation-only"):
        orientation_workspace(robot, [0.0], [0.0], [0.0], position=np.zeros(3))
    with pytest.raises(ValueError, match="translates"):
        constant_orientation_workspace(robot, [0.0], [0.0], [0.0])
