"""Singularity measures with an explicit characteristic length."""

from __future__ import annotations

import numpy as np
import pytest

from parakin.analysis.singularity import homogenise, jacobian_measures, singularity_measures
from parakin.geometry.pose import Pose
from parakin.robots import load_robot


def test_measures_against_numpy():
    rng = np.random.default_rng(0)
    jac = rng.normal(size=(10, 6, 6))
    mask = np.array([False] * 3 + [True] * 3)
    m = jacobian_measures(jac, mask, 0.5)
    scaled = jac.copy()
    scaled[..., 3:] /= 0.5
    assert np.allclose(m.determinant, np.linalg.det(scaled))
    assert np.allclose(m.inverse_condition, 1 / np.linalg.cond(scaled))
    assert np.allclose(m.min_singular_value, np.linalg.svd(scaled, compute_uv=False)[..., -1])


def test_measure_is_unit_invariant_with_the_default_length():
    """The same robot in mm and in m has the same inverse condition (L scales with the robot)."""
    robot = load_robot("hexapod")
    pose = Pose(robot.home.position + [0.05, 0, 0], robot.home.rotation)
    m = singularity_measures(robot, pose)
    from parakin.model.loading import build, validate

    data = robot.describe()
    file = {
        "name": "hexapod-m",
        "architecture": "gough-stewart",
        "units": {"length": "mm"},
        "base_points": (np.array(data["base_points"]) * 1000).tolist(),
        "platform_points": (np.array(data["platform_points"]) * 1000).tolist(),
        "home": {"position": [0, 0, 750]},
    }
    in_mm = build(validate(file, "mm"))
    assert singularity_measures(in_mm, pose).inverse_condition == pytest.approx(m.inverse_condition, rel=1e-9)
    # ...whereas a fixed length makes the measure depend on it.
    other = singularity_measures(robot, pose, characteristic_length=5.0)
    assert abs(other.inverse_condition - m.inverse_condition) > 1e-3


def test_bad_length():
    with pytest.raises(ValueError, match="characteristic_length"):
        homogenise(np.eye(6), np.ones(6, bool), -1.0)


def test_non_square_has_no_determinant():
    m = jacobian_measures(np.ones((4, 6)) + np.eye(4, 6), np.zeros(6, bool), 1.0)
    assert np.isnan(m.determinant)
    assert m.to_json()["determinant"] is None


def test_extreme_singular_values_match_the_svd_everywhere():
    """The Gram-matrix fast path and its SVD fallback agree with a full SVD, from well
    conditioned to exactly singular matrices, square and rectangular."""
    from parakin.analysis.singularity import GRAM_SWITCH, extreme_singular_values

    rng = np.random.default_rng(5)
    for shape in ((6, 6), (4, 6), (6, 4), (3, 3)):
        a = rng.normal(size=(400,) + shape)
        # Scale singular values to span inverse condition numbers from 1 down to 1e-14 (and 0).
        u, s, vt = np.linalg.svd(a, full_matrices=False)
        s[:, -1] = s[:, 0] * np.logspace(0, -14, 400)
        s[::50, -1] = 0.0
        a = (u * s[:, None, :]) @ vt
        ref = np.linalg.svd(a, compute_uv=False)
        smax, smin = extreme_singular_values(a)
        np.testing.assert_allclose(smax, ref[:, 0], rtol=1e-12)
        scale = ref[:, 0]
        well = ref[:, -1] > 2 * GRAM_SWITCH * ref[:, 0]
        np.testing.assert_allclose(smin[well], ref[well, -1], rtol=1e-9)
        np.testing.assert_allclose(smin[~well], ref[~well, -1], rtol=1e-9, atol=1e-15 * scale[~well].max())
