"""Tests of the homotopy continuation engine (issue #9, deliverable 1) on small systems with known roots."""

from __future__ import annotations

import numpy as np
import pytest

from parakin.solvers.homotopy import (
    AT_INFINITY,
    REGULAR,
    QuadraticParameterHomotopy,
    TrackerOptions,
    distinct_points,
    gamma_arc,
    newton,
    total_degree_homotopy,
    total_degree_start,
    track_paths,
)

GAMMA = np.exp(2j * np.pi * 0.3141)


def _circle_hyperbola(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x^2 + y^2 = 5, x y = 2: roots (1, 2), (2, 1), (-1, -2), (-2, -1)."""
    u, v = x[:, 0], x[:, 1]
    F = np.stack([u**2 + v**2 - 5.0, u * v - 2.0], axis=1)
    J = np.stack([np.stack([2 * u, 2 * v], axis=1), np.stack([v, u], axis=1)], axis=1)
    return F, J


def _sorted_real(x: np.ndarray) -> np.ndarray:
    return x[np.lexsort(x.real.T[::-1])].real


def test_total_degree_start_solves_start_system() -> None:
    x = total_degree_start([2, 3])
    assert x.shape == (6, 2)
    np.testing.assert_allclose(x[:, 0] ** 2, 1.0, atol=1e-14)
    np.testing.assert_allclose(x[:, 1] ** 3, 1.0, atol=1e-14)
    assert len(distinct_points(x, 1e-8)) == 6


def test_total_degree_finds_all_four_roots() -> None:
    """Bezout count 4 = number of roots: every path ends at a distinct regular root."""
    hom = total_degree_homotopy(_circle_hyperbola, [2, 2], GAMMA)
    res = track_paths(hom, total_degree_start([2, 2]))
    assert np.all(res.status == REGULAR)
    expected = np.array([[-2.0, -1.0], [-1.0, -2.0], [1.0, 2.0], [2.0, 1.0]])
    np.testing.assert_allclose(_sorted_real(res.x), expected, atol=1e-12)
    assert np.max(np.abs(res.x.imag)) < 1e-12
    assert np.all(res.residual < 1e-12)


def test_paths_to_infinity_are_detected() -> None:
    """x^2 = 1, x y = 1 has 2 finite roots; the other 2 of the 4 Bezout paths diverge."""

    def system(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u, v = x[:, 0], x[:, 1]
        F = np.stack([u**2 - 1.0, u * v - 1.0], axis=1)
        J = np.stack([np.stack([2 * u, 0 * u], axis=1), np.stack([v, u], axis=1)], axis=1)
        return F, J

    res = track_paths(total_degree_homotopy(system, [2, 2], GAMMA), total_degree_start([2, 2]))
    assert np.count_nonzero(res.status == REGULAR) == 2
    assert np.count_nonzero(res.status == AT_INFINITY) == 2
    np.testing.assert_allclose(_sorted_real(res.x[res.regular]), [[-1.0, -1.0], [1.0, 1.0]], atol=1e-12)


def test_singular_endpoint_is_not_reported_regular() -> None:
    """(x - 1)^2 = 0, y = 2: both paths end at the double root, which is singular."""

    def system(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u, v = x[:, 0], x[:, 1]
        F = np.stack([(u - 1.0) ** 2, v - 2.0], axis=1)
        J = np.stack([np.stack([2 * (u - 1.0), 0 * u], axis=1), np.stack([0 * u, 1 + 0 * u], axis=1)], axis=1)
        return F, J

    res = track_paths(total_degree_homotopy(system, [2, 1], GAMMA), total_degree_start([2, 1]))
    assert not np.any(res.status == REGULAR)
    reached = res.t >= 1.0
    if np.any(reached):
        np.testing.assert_allclose(res.x[reached], [[1.0, 2.0]] * int(reached.sum()), atol=1e-5)


def _univariate_Q(r0: complex, r1: complex) -> np.ndarray:
    """F(x; s) = x^2 - ((1 - s) r0^2 + s r1^2) as z^T Q(s) z, z = (x, 1)."""
    Q = np.zeros((2, 1, 2, 2), dtype=complex)
    Q[0, 0, 0, 0] = 1.0
    Q[0, 0, 1, 1] = -(r0**2)
    Q[1, 0, 1, 1] = -(r1**2 - r0**2)
    return Q


def test_parameter_homotopy_univariate() -> None:
    """Roots +-(1 + 2i) of the start instance move to +-3 of the target instance."""
    hom = QuadraticParameterHomotopy(_univariate_Q(1 + 2j, 3.0), GAMMA)
    res = track_paths(hom.evaluate, np.array([[1 + 2j], [-1 - 2j]]))
    assert np.all(res.status == REGULAR)
    np.testing.assert_allclose(np.sort(res.x[:, 0].real), [-3.0, 3.0], atol=1e-13)
    np.testing.assert_allclose(res.x[:, 0].imag, 0.0, atol=1e-13)


def test_quadratic_homotopy_derivatives_match_finite_differences() -> None:
    rng = np.random.default_rng(4)
    Q = rng.normal(size=(3, 3, 4, 4)) + 1j * rng.normal(size=(3, 3, 4, 4))
    hom = QuadraticParameterHomotopy(Q, GAMMA)
    x = rng.normal(size=(5, 3)) + 1j * rng.normal(size=(5, 3))
    t = rng.uniform(0.1, 0.9, size=5)
    H, Hx, Ht = hom.evaluate(x, t)
    h = 1e-6
    for j in range(3):
        dx = np.zeros(3, dtype=complex)
        dx[j] = h
        fd = (hom.evaluate(x + dx, t)[0] - hom.evaluate(x - dx, t)[0]) / (2 * h)
        np.testing.assert_allclose(Hx[:, :, j], fd, atol=1e-7)
    fd_t = (hom.evaluate(x, t + h)[0] - hom.evaluate(x, t - h)[0]) / (2 * h)
    np.testing.assert_allclose(Ht, fd_t, atol=1e-6)
    # Independent value: z^T Q(s) z with the symmetrised matrices.
    s, _ = gamma_arc(t, GAMMA)
    z = np.concatenate([x, np.ones((5, 1))], axis=1)
    Qs = Q[0] + s[:, None, None, None] * Q[1] + s[:, None, None, None] ** 2 * Q[2]
    np.testing.assert_allclose(H, np.einsum("mi,mkij,mj->mk", z, Qs, z), atol=1e-12)


def test_gamma_arc_endpoints_and_derivative() -> None:
    t = np.array([0.0, 0.25, 0.5, 1.0])
    s, ds = gamma_arc(t, GAMMA)
    assert abs(s[0]) == 0.0 and abs(s[-1] - 1.0) < 1e-15
    assert np.all(np.abs(s[1:3].imag) > 0)  # off the real segment
    h = 1e-7
    fd = (gamma_arc(t + h, GAMMA)[0] - gamma_arc(t - h, GAMMA)[0]) / (2 * h)
    np.testing.assert_allclose(ds, fd, rtol=1e-7)


def test_newton_converges_quadratically() -> None:
    hom = total_degree_homotopy(_circle_hyperbola, [2, 2], GAMMA)
    x, last, _ = newton(hom, np.array([[1.1, 1.9], [2.05, 0.97]], dtype=complex), np.ones(2), 6)
    np.testing.assert_allclose(x.real, [[1.0, 2.0], [2.0, 1.0]], atol=1e-14)
    assert np.all(last < 1e-14)


def test_distinct_points_clusters() -> None:
    x = np.array([[1.0, 0.0], [1.0 + 1e-12, 0.0], [0.0, 1.0], [0.0, 1.0 - 1e-12]], dtype=complex)
    np.testing.assert_array_equal(distinct_points(x, 1e-8), [0, 2])


def test_bad_start_shape_is_an_error() -> None:
    hom = total_degree_homotopy(_circle_hyperbola, [2, 2], GAMMA)
    with pytest.raises(ValueError, match="x0"):
        track_paths(hom, np.zeros(2, dtype=complex))
    with pytest.raises(ValueError, match="Q"):
        QuadraticParameterHomotopy(np.zeros((2, 3, 3, 3)))


def test_step_underflow_is_a_failure_not_a_wrong_answer() -> None:
    """With almost no steps allowed the tracker must report failure, not an endpoint."""
    hom = total_degree_homotopy(_circle_hyperbola, [2, 2], GAMMA)
    res = track_paths(hom, total_degree_start([2, 2]), TrackerOptions(max_steps=2))
    assert not np.any(res.status == REGULAR)


# --------------------------------------------------------------------------- series predictor (issue #9, speed)


def _study_homotopy(batch: bool = False):
    """Parameter homotopy from the shipped 6-6 start system to a random real robot, and its start solutions."""
    from parakin.solvers.start_systems import load_start_system
    from parakin.solvers.study import StudyHomotopy

    rng = np.random.default_rng(12)
    a, b = rng.uniform(-1, 1, (6, 3)), rng.uniform(-0.6, 0.6, (6, 3))
    target = (a + 0j, b + 0j, rng.uniform(0.5, 2.0, 6) + 0j)
    st = load_start_system("6-6")
    n = st.solutions.shape[0]
    if batch:  # the many-instance code path, two copies of the instance
        target = tuple(np.stack([v, v]) for v in target)
        return StudyHomotopy(st.parameters, target, st.patch, GAMMA, instance=np.zeros(n, dtype=int)), st.solutions
    return StudyHomotopy(st.parameters, target, st.patch, GAMMA), st.solutions


@pytest.mark.parametrize("batch", [False, True])
def test_study_system_and_values_match_evaluate(batch: bool) -> None:
    hom, x0 = _study_homotopy(batch)
    rng = np.random.default_rng(3)
    x = x0 + 0.1 * (rng.normal(size=x0.shape) + 1j * rng.normal(size=x0.shape))
    t = rng.uniform(0, 1, x.shape[0])
    paths = np.arange(x.shape[0])
    H, Hx, _ = hom.evaluate(x, t, paths)
    Hs, Hxs = hom.system(x, t, paths)
    np.testing.assert_allclose(Hs, H, atol=1e-11)
    np.testing.assert_allclose(Hxs, Hx, atol=1e-11)
    np.testing.assert_allclose(hom.values(x, t, paths), H, atol=1e-11)


@pytest.mark.parametrize("batch", [False, True])
def test_study_series_predictor_has_its_order(batch: bool) -> None:
    """Error of the Pade predictor against the path (Newton from the prediction) ~ h^(p + 1).

    Also: its first-order term is the tangent ``-H_x^{-1} H_t`` of the Davidenko equation.
    """
    from parakin.solvers.homotopy import batched_inv

    hom, x0 = _study_homotopy(batch)
    m = x0.shape[0]
    paths, t0 = np.arange(m), np.full(m, 0.0)
    _, Hx, Ht = hom.evaluate(x0, t0, paths)
    Ji = batched_inv(Hx)
    tangent = -np.linalg.solve(Hx, Ht[..., None])[..., 0]
    for p in (2, 3, 4):
        hom.order = p
        radius, extrapolate = hom.predict(x0, t0, paths, Ji)
        assert np.all(radius > 0)
        errors = []
        for h in (0.02, 0.01):
            xp = extrapolate(t0 + h)
            x_true, last, _ = newton(hom.evaluate, xp, t0 + h, 8, paths)
            assert np.all(last < 1e-12)
            errors.append(np.median(np.linalg.norm(xp - x_true, axis=1)))
        ratio = errors[0] / errors[1]
        assert 0.6 * 2 ** (p + 1) < ratio < 1.6 * 2 ** (p + 1), (p, errors)
    h = 1e-6
    np.testing.assert_allclose((extrapolate(t0 + h) - x0) / h, tangent, atol=1e-4 * np.max(np.abs(tangent)))


def test_series_tracker_finds_the_same_endpoints_as_rk4() -> None:
    """All 40 paths to a random real robot, with the Pade predictor and with RK4: same 40 regular endpoints."""
    hom, x0 = _study_homotopy()
    calls = {"rk4": 0, "series": 0}

    def counted(fn, key):
        def wrapper(*args):
            calls[key] += 1
            return fn(*args)

        return wrapper

    rk4 = track_paths(counted(hom.evaluate, "rk4"), x0)

    class Counted:
        order = hom.order
        predict = hom.predict
        system = staticmethod(counted(hom.system, "series"))
        values = staticmethod(counted(hom.values, "series"))

    series = track_paths(counted(hom.evaluate, "series"), x0, predictor=Counted())
    assert np.all(series.status == REGULAR) and np.all(rk4.status == REGULAR)
    assert len(distinct_points(series.x, 1e-8)) == 40
    # Endpoint of path i is the same solution for both trackers (no path jumped in either).
    scale = 1.0 + np.linalg.norm(rk4.x, axis=1)
    np.testing.assert_array_less(np.linalg.norm(series.x - rk4.x, axis=1) / scale, 1e-10)
    assert np.all(series.residual < 1e-11)
    # Two evaluations per step instead of seven: less than half the evaluations in all (the
    # series takes more, smaller steps than RK4, each of them far cheaper).
    assert calls["series"] < 0.5 * calls["rk4"], calls


def test_series_tracker_step_underflow_is_a_failure() -> None:
    hom, x0 = _study_homotopy()
    res = track_paths(hom.evaluate, x0, TrackerOptions(max_steps=2), predictor=hom)
    assert not np.any(res.status == REGULAR)


def test_batched_inv_marks_singular_matrices() -> None:
    from parakin.solvers.homotopy import batched_inv

    rng = np.random.default_rng(0)
    A = rng.normal(size=(3, 4, 4)) + 1j * rng.normal(size=(3, 4, 4))
    A[1, :, 2] = 0.0  # exactly singular: a zero pivot
    inv = batched_inv(A)
    assert np.all(np.isnan(inv[1]))
    for i in (0, 2):
        np.testing.assert_allclose(inv[i] @ A[i], np.eye(4), atol=1e-12)


def test_newton_early_stop_keeps_the_root() -> None:
    hom = total_degree_homotopy(_circle_hyperbola, [2, 2], GAMMA)
    x0 = np.array([[1.1, 1.9], [2.05, 0.97]], dtype=complex)
    full, last_full, _ = newton(hom, x0, np.ones(2), 12)
    early, last_early, _ = newton(hom, x0, np.ones(2), 12, stop=1e-10)
    np.testing.assert_allclose(early, full, atol=1e-14)
    assert np.all(last_early < 1e-10)
