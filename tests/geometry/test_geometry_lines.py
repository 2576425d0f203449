"""Tests of parakin.geometry.lines: Plucker lines and segment distances."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.optimize import minimize

from parakin.geometry import (
    line_closest_points,
    line_distance,
    plucker_from_point_direction,
    plucker_from_points,
    plucker_to_point_direction,
    reciprocal_product,
    segment_segment_closest_points,
    segment_segment_distance,
)


def brute_force_segment_distance(p0, p1, q0, q1, n=401):
    """Dense sampling of both segments: an upper bound within h*(|d1|+|d2|)/2.

    Loops over the batch (one n x n grid at a time) to keep memory small.
    """
    p0, p1, q0, q1 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (p0, p1, q0, q1)))
    s = np.linspace(0.0, 1.0, n)[:, None]
    dmin = np.empty(p0.shape[:-1])
    for idx in np.ndindex(dmin.shape):
        P = p0[idx] + s * (p1[idx] - p0[idx])
        Q = q0[idx] + s * (q1[idx] - q0[idx])
        dmin[idx] = np.sqrt(np.min(np.sum((P[:, None, :] - Q[None, :, :]) ** 2, axis=-1)))
    bound = (np.linalg.norm(p1 - p0, axis=-1) + np.linalg.norm(q1 - q0, axis=-1)) / (2 * (n - 1))
    return dmin, bound


def qp_segment_distance(p0, p1, q0, q1):
    """Independent reference: bounded minimisation of |P(s) - Q(t)|^2 (L-BFGS-B)."""

    def f(x):
        r = p0 + x[0] * (p1 - p0) - q0 - x[1] * (q1 - q0)
        return r @ r, np.array([2 * r @ (p1 - p0), -2 * r @ (q1 - q0)])

    best = np.inf
    for x0 in ([0.5, 0.5], [0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]):
        res = minimize(f, x0, jac=True, bounds=[(0, 1), (0, 1)], method="L-BFGS-B",
                       options={"ftol": 1e-15, "gtol": 1e-12})  # fmt: skip
        best = min(best, res.fun)
    return np.sqrt(max(best, 0.0))


# ---------------------------------------------------------------- Plucker


def test_plucker_coordinates_properties():
    rng = np.random.default_rng(0)
    p, q = rng.normal(size=(2, 20, 3))
    L = plucker_from_points(p, q)
    d, m = L[:, :3], L[:, 3:]
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 1.0, atol=1e-15)
    np.testing.assert_allclose(np.sum(d * m, axis=-1), 0.0, atol=1e-15)
    # the moment does not depend on the point chosen on the line
    r = p + rng.uniform(-3, 3, size=(20, 1)) * (q - p)
    np.testing.assert_allclose(plucker_from_point_direction(r, q - p), L, atol=1e-14)
    # |m| is the distance of the line from the origin (normalised coordinates)
    t = -np.sum(p * d, axis=-1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(m, axis=-1), np.linalg.norm(p + t * d, axis=-1), atol=1e-14)
    p0, u = plucker_to_point_direction(L)
    np.testing.assert_allclose(p0, p + t * d, atol=1e-14)
    np.testing.assert_allclose(u, d, atol=0)


def test_plucker_unnormalised():
    L = plucker_from_points([1.0, 0.0, 0.0], [1.0, 2.0, 0.0], normalize=False)
    np.testing.assert_allclose(L, [0.0, 2.0, 0.0, 0.0, 0.0, 2.0])
    p0, u = plucker_to_point_direction(L)
    np.testing.assert_allclose(p0, [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(u, [0.0, 1.0, 0.0])


def test_reciprocal_product_coplanarity_and_value():
    rng = np.random.default_rng(1)
    c, u, v = rng.normal(size=(3, 30, 3))
    # intersecting lines (common point c) and parallel lines: zero
    meet = reciprocal_product(plucker_from_point_direction(c, u), plucker_from_point_direction(c, v))
    np.testing.assert_allclose(meet, 0.0, atol=1e-14)
    par = reciprocal_product(plucker_from_point_direction(c, u), plucker_from_point_direction(c + v, -2 * u))
    np.testing.assert_allclose(par, 0.0, atol=1e-14)
    # skew lines: |L1 * L2| = distance * sin(angle)
    p, q = rng.normal(size=(2, 30, 3))
    L1, L2 = plucker_from_point_direction(p, u), plucker_from_point_direction(q, v)
    un, vn = (x / np.linalg.norm(x, axis=-1, keepdims=True) for x in (u, v))
    sin = np.linalg.norm(np.cross(un, vn), axis=-1)
    np.testing.assert_allclose(np.abs(reciprocal_product(L1, L2)), line_distance(L1, L2) * sin, atol=1e-13)


def test_line_closest_points_against_least_squares():
    rng = np.random.default_rng(2)
    p, q, u, v = rng.normal(size=(4, 50, 3))
    res = line_closest_points(plucker_from_point_direction(p, u), plucker_from_point_direction(q, v))
    assert not res.parallel.any()
    for n in range(50):
        # min |p + s u - q - t v| as a linear least-squares problem
        A = np.stack([u[n], -v[n]], axis=1)
        (s, t), *_ = np.linalg.lstsq(A, q[n] - p[n], rcond=None)
        np.testing.assert_allclose(res.point1[n], p[n] + s * u[n], atol=1e-12)
        np.testing.assert_allclose(res.point2[n], q[n] + t * v[n], atol=1e-12)
        np.testing.assert_allclose(res.distance[n], np.linalg.norm(A @ [s, t] - (q[n] - p[n])), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(res.point1 - res.point2, axis=-1), res.distance, atol=1e-13)


def test_parallel_and_intersecting_lines():
    x_axis = plucker_from_point_direction([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    shifted = plucker_from_point_direction([7.0, 3.0, 4.0], [-2.0, 0.0, 0.0])
    res = line_closest_points(x_axis, shifted)
    assert bool(res.parallel)
    np.testing.assert_allclose(res.distance, 5.0)
    np.testing.assert_allclose(res.point1, [0.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(res.point2, [0.0, 3.0, 4.0], atol=1e-15)
    same = line_closest_points(x_axis, plucker_from_points([5.0, 0, 0], [6.0, 0, 0]))
    np.testing.assert_allclose(same.distance, 0.0, atol=1e-15)
    cross = line_closest_points(x_axis, plucker_from_points([2.0, -1.0, 0.0], [2.0, 1.0, 0.0]))
    np.testing.assert_allclose(cross.distance, 0.0, atol=1e-15)
    np.testing.assert_allclose(cross.point1, [2.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(cross.point2, [2.0, 0.0, 0.0], atol=1e-15)


# ---------------------------------------------------------- segment distance


def check_against_brute_force(p0, p1, q0, q1):
    res = segment_segment_closest_points(p0, p1, q0, q1)
    brute, bound = brute_force_segment_distance(p0, p1, q0, q1)
    # ours is the exact minimum: never above the sampled minimum, and the
    # sampled minimum is within the sampling bound of it
    assert np.all(res.distance <= brute + 1e-12)
    assert np.all(brute - res.distance <= bound + 1e-12)
    # the returned points are on the segments and realise the distance
    assert np.all((res.s >= 0) & (res.s <= 1) & (res.t >= 0) & (res.t <= 1))
    np.testing.assert_allclose(res.point_p, p0 + res.s[..., None] * (p1 - p0), atol=1e-14)
    np.testing.assert_allclose(res.point_q, q0 + res.t[..., None] * (q1 - q0), atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(res.point_p - res.point_q, axis=-1), res.distance, atol=1e-14)
    return res


def test_random_segments_against_brute_force_and_qp():
    rng = np.random.default_rng(3)
    p0, p1, q0, q1 = rng.normal(size=(4, 60, 3))
    res = check_against_brute_force(p0, p1, q0, q1)
    for n in range(0, 60, 3):
        np.testing.assert_allclose(res.distance[n], qp_segment_distance(p0[n], p1[n], q0[n], q1[n]), atol=1e-7)


def test_parallel_collinear_and_degenerate_segments_against_brute_force():
    rng = np.random.default_rng(4)
    p0, d, q0, e = rng.normal(size=(4, 80, 3))
    p1 = p0 + d
    # parallel: same direction up to a factor of either sign
    q1 = q0 + d * rng.uniform(-2, 2, size=(80, 1))
    check_against_brute_force(p0[:20], p1[:20], q0[:20], q1[:20])
    # collinear, overlapping or not
    a, b = rng.uniform(-1.5, 2.5, size=(2, 20, 1))
    check_against_brute_force(p0[20:40], p1[20:40], p0[20:40] + a * d[20:40], p0[20:40] + b * d[20:40])
    # zero-length first, second, both
    check_against_brute_force(p0[40:50], p0[40:50], q0[40:50], q0[40:50] + e[40:50])
    check_against_brute_force(p0[50:60], p1[50:60], q0[50:60], q0[50:60])
    check_against_brute_force(p0[60:70], p0[60:70], q0[60:70], q0[60:70])
    # nearly parallel (1e-9 .. 1e-5 rad)
    tilt = np.cross(d[70:], e[70:]) * 10.0 ** rng.uniform(-9, -5, size=(10, 1))
    check_against_brute_force(p0[70:], p1[70:], q0[70:], q0[70:] + d[70:] + tilt)


def test_segment_distance_exact_cases():
    cases = [
        # crossing at right angles with a gap of 1
        (([0, 0, 0], [2, 0, 0], [1, -1, 1], [1, 1, 1]), 1.0),
        # parallel side by side, overlapping in x
        (([0, 0, 0], [1, 0, 0], [0.5, 2, 0], [4, 2, 0]), 2.0),
        # parallel, not overlapping: end point to end point
        (([0, 0, 0], [1, 0, 0], [4, 4, 0], [7, 4, 0]), 5.0),
        # collinear with a gap
        (([0, 0, 0], [1, 0, 0], [3, 0, 0], [5, 0, 0]), 2.0),
        # collinear overlapping
        (([0, 0, 0], [2, 0, 0], [5, 0, 0], [1, 0, 0]), 0.0),
        # point to point
        (([1, 1, 1], [1, 1, 1], [1, 1, 3], [1, 1, 3]), 2.0),
        # point to the inside of a segment
        (([0, 3, 0], [0, 3, 0], [-1, 0, 0], [1, 0, 0]), 3.0),
        # intersecting
        (([-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0]), 0.0),
        # skew, closest points at end points (the lines' closest points are outside)
        (([0, 0, 0], [1, 0, 0], [3, -1, 1], [3, 1, 1]), np.sqrt(5.0)),
    ]
    args = [np.array([c[0][k] for c in cases], dtype=float) for k in range(4)]
    expected = np.array([c[1] for c in cases])
    np.testing.assert_allclose(segment_segment_distance(*args), expected, atol=1e-15)


def test_segment_distance_symmetries_and_broadcasting():
    rng = np.random.default_rng(5)
    p0, p1, q0, q1 = rng.normal(size=(4, 30, 3))
    d = segment_segment_distance(p0, p1, q0, q1)
    np.testing.assert_allclose(segment_segment_distance(q0, q1, p0, p1), d, atol=1e-15)
    np.testing.assert_allclose(segment_segment_distance(p1, p0, q1, q0), d, atol=1e-15)
    # rigid motion invariance
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    shift = rng.normal(size=3)
    moved = [x @ R.T + shift for x in (p0, p1, q0, q1)]
    np.testing.assert_allclose(segment_segment_distance(*moved), d, atol=1e-14)
    # all pairs among 5 legs by broadcasting (leg-leg clearance use case)
    a, b = p0[:5], p1[:5]
    D = segment_segment_distance(a[:, None], b[:, None], a[None, :], b[None, :])
    assert D.shape == (5, 5)
    np.testing.assert_allclose(np.diag(D), 0.0, atol=0)
    np.testing.assert_allclose(D[1, 3], segment_segment_distance(a[1], b[1], a[3], b[3]), atol=0)
    assert segment_segment_distance(a[0], b[0], a[1], b[1]).shape == ()


point = arrays(np.float64, (3,), elements=st.floats(-10, 10, allow_nan=False))


@settings(max_examples=50, deadline=None)
@given(p0=point, p1=point, q0=point, q1=point)
def test_segment_distance_hypothesis(p0, p1, q0, q1):
    res = segment_segment_closest_points(p0, p1, q0, q1)
    brute, bound = brute_force_segment_distance(p0, p1, q0, q1, n=201)
    scale = 1.0 + max(np.abs(x).max() for x in (p0, p1, q0, q1))
    assert res.distance <= brute + 1e-12 * scale
    assert brute - res.distance <= bound + 1e-12 * scale
    # lower bound from the infinite lines when both segments are proper
    if np.linalg.norm(p1 - p0) > 1e-6 and np.linalg.norm(q1 - q0) > 1e-6:
        lines = line_distance(plucker_from_points(p0, p1), plucker_from_points(q0, q1))
        assert lines <= res.distance + 1e-9 * scale


# ---------------------------------------------------------------- errors


def test_errors_name_the_argument():
    with pytest.raises(ValueError, match=r"q0 must have shape \(\.\.\., 3\), got shape \(2,\)"):
        segment_segment_distance(np.zeros(3), np.ones(3), np.zeros(2), np.ones(3))
    with pytest.raises(ValueError, match="p and q coincide"):
        plucker_from_points([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="d contains a zero vector"):
        plucker_from_point_direction([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"line2 must have shape \(\.\.\., 6\), got shape \(3,\)"):
        line_distance(np.r_[1.0, 0, 0, 0, 0, 0], np.zeros(3))
    with pytest.raises(ValueError, match="line1 contains a line with zero direction"):
        line_distance(np.zeros(6), np.r_[1.0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="parallel_tol"):
        line_distance(np.r_[1.0, 0, 0, 0, 0, 0], np.r_[1.0, 0, 0, 0, 0, 0], parallel_tol=-1.0)
