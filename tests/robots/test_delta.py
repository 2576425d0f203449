"""Clavel's Delta: closed-form IK / FK (sphere intersection) and Jacobian."""

import numpy as np
import pytest

from parakin.robots.delta import (
    Delta,
    arm_points,
    delta_default,
    forward_jacobian,
    forward_kinematics,
    inverse_jacobian,
    inverse_kinematics,
)


def _positions(robot, n, seed=0):
    rng = np.random.default_rng(seed)
    ws = robot.workspace
    return np.stack([rng.uniform(*ws[k], n) for k in "xyz"], -1)


def test_ik_fk_roundtrip_batched():
    r = delta_default()
    P = _positions(r, 2000).reshape(40, 50, 3)
    q, ok = inverse_kinematics(r, P)
    assert q.shape == (40, 50, 3) and ok.all()
    X, assembled = forward_kinematics(r, q)
    assert assembled.all()
    np.testing.assert_allclose(X, P, atol=1e-12)
    both, _ = forward_kinematics(r, q, both=True)
    assert both.shape == (40, 50, 2, 3) and np.all(both[..., 0, 2] <= both[..., 1, 2])


def test_forearm_lengths_and_unreachable():
    r = delta_default()
    q, ok = inverse_kinematics(r, np.array([0.0, 0.0, -0.7]))
    B = np.array([0.0, 0.0, -0.7]) + r.platform_radius * r.axes
    np.testing.assert_allclose(np.linalg.norm(B - arm_points(r, q), axis=-1), r.forearm_length, atol=1e-14)
    q, ok = inverse_kinematics(r, np.array([0.0, 0.0, -3.0]))
    assert not ok and np.isnan(q).all()
    short = Delta(forearm_length=0.1)  # sphere centres 0.5 m from the axis: no common point
    X, assembled = forward_kinematics(short, np.zeros(3))
    assert not assembled and np.isnan(X).all()
    with pytest.raises(ValueError, match="arm_length"):
        Delta(arm_length=-1.0)
    with pytest.raises(ValueError, match="position"):
        inverse_kinematics(r, np.zeros(4))


def test_jacobian_finite_differences():
    r = delta_default()
    P = _positions(r, 20, seed=1)
    J = inverse_jacobian(r, P)
    fd = np.empty_like(J)
    for k in range(3):
        d = np.zeros(3)
        d[k] = 1e-6
        fd[..., k] = (inverse_kinematics(r, P + d)[0] - inverse_kinematics(r, P - d)[0]) / 2e-6
    np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(forward_jacobian(r, P) @ J, np.broadcast_to(np.eye(3), J.shape), atol=1e-10)


def test_forward_jacobian_against_fk_differences():
    r = delta_default()
    q, _ = inverse_kinematics(r, _positions(r, 10, seed=2))
    X = forward_kinematics(r, q)[0]
    Jf = forward_jacobian(r, X)
    fd = np.empty_like(Jf)
    for k in range(3):
        d = np.zeros(3)
        d[k] = 1e-7
        fd[..., k] = (forward_kinematics(r, q + d)[0] - forward_kinematics(r, q - d)[0]) / 2e-7
    np.testing.assert_allclose(Jf, fd, rtol=1e-5, atol=1e-7)


def test_description():
    d = delta_default().to_json()
    assert d["architecture"] == "delta" and d["dof"] == 3
