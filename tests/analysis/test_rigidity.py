"""Frameworks and rigidity matrices (seed 003 sec. II, /work/shared/seeds/003_80e174555dacf005.txt)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from parakin.analysis.rigidity import (
    Framework,
    analyze_rigidity,
    infinitesimal_flexes,
    motions_count,
    rigidity_matrix,
    rigidity_rank,
    rigidity_report,
    trivial_motions,
)

TRIANGLE = Framework(2, [[0, 0], [2, 0], [1, 1]], [[0, 1], [0, 2], [1, 2]])


def test_fig1_triangle_rows():
    """Seed 003 Fig. 1 / eq. (3): P1=(0,0), P2=(2,0), P3=(1,1).

    The extracted eq. (3) is garbled; the rows follow from sec. II's rule
    (p_i - p_j in vertex i's columns, p_j - p_i in vertex j's) and are the
    ones given in the issue.
    """
    m = rigidity_matrix(TRIANGLE)
    np.testing.assert_array_equal(
        m, [[-2, 0, 2, 0, 0, 0], [-1, -1, 0, 0, 1, 1], [0, 0, 1, -1, -1, 1]]
    )
    r = analyze_rigidity(TRIANGLE)
    assert r.rank == 3 == motions_count(3, 2) and r.rigid and r.full_rank and r.flexes == 0


def test_rows_against_finite_differences():
    """Row k is the gradient of |p_i - p_j|^2 / 2 (eq. (1)), checked by central differences."""
    rng = np.random.default_rng(1)
    p = rng.normal(size=(5, 3))
    e = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [0, 4], [1, 3]])
    m = rigidity_matrix(Framework(3, p, e))
    h = 1e-6
    for k, (i, j) in enumerate(e):
        grad = np.zeros(p.size)
        for c in range(p.size):
            dp = np.zeros(p.size)
            dp[c] = h
            f = lambda x: 0.5 * np.sum((x.reshape(5, 3)[i] - x.reshape(5, 3)[j]) ** 2)  # noqa: E731
            grad[c] = (f(p.ravel() + dp) - f(p.ravel() - dp)) / (2 * h)
        np.testing.assert_allclose(m[k], grad, atol=1e-8)


def test_motions_count_eq2():
    """Seed 003 eq. (2) for both branches."""
    assert [motions_count(n, 2) for n in (1, 2, 3, 4)] == [0, 1, 3, 5]
    assert [motions_count(n, 3) for n in (1, 2, 3, 4, 5)] == [0, 1, 3, 6, 9]


def test_square_flexible_and_braced():
    sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    ring = [[0, 1], [1, 2], [2, 3], [3, 0]]
    r = analyze_rigidity(Framework(2, sq, ring))
    assert (r.rank, r.expected_rank, r.flexes, r.rigid) == (4, 5, 1, False)
    assert r.min_nontrivial_singular_value == 0.0
    # The flex is a shear: orthogonal to the trivial motions and in the kernel.
    flex = r.flex_basis[0].ravel()
    m = rigidity_matrix(Framework(2, sq, ring), normalized=True)
    assert np.linalg.norm(m @ flex) < 1e-12
    assert np.linalg.norm(trivial_motions(Framework(2, sq, ring)).T @ flex) < 1e-12
    braced = analyze_rigidity(Framework(2, sq, ring + [[0, 2]]))
    assert braced.rigid and braced.rank == 5 and braced.min_nontrivial_singular_value > 0.1


def test_collinear_triangle_is_infinitesimally_flexible():
    """Three collinear vertices with three bars: rank 2 < S(3, 2) = 3."""
    r = analyze_rigidity(Framework(2, [[0, 0], [1, 0], [2, 0]], [[0, 1], [1, 2], [0, 2]]))
    assert r.rank == 2 and r.flexes == 1 and not r.rigid


def test_3d_rigid_and_flexible():
    """Tetrahedron and triangular prism with diagonals are rigid; the octahedron minus an edge flexes."""
    tet = Framework(3, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
    r = analyze_rigidity(tet)
    assert r.rank == 6 == motions_count(4, 3) and r.rigid
    octa = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.2], [0, 0, -0.8]], float)
    octa[:, 0] += 0.1 * octa[:, 1]  # break symmetry, keep convex
    edges = [[i, j] for i in range(6) for j in range(i + 1, 6) if not ({i, j} in ({0, 1}, {2, 3}, {4, 5}))]
    r = analyze_rigidity(Framework(3, octa, edges))
    assert len(edges) == 12 and r.rank == 12 and r.rigid  # convex octahedron (Cauchy)
    r = analyze_rigidity(Framework(3, octa, edges[1:]))
    assert r.rank == 11 and r.flexes == 1 and r.flex_basis.shape == (1, 6, 3)
    # Two tetrahedra sharing one vertex: rotation of one about... three flexes (hinge axes).
    two = Framework(
        3,
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0.2], [0.1, 0, -1]],
        [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3], [0, 4], [0, 5], [0, 6], [4, 5], [4, 6], [5, 6]],
    )
    assert analyze_rigidity(two).flexes == 3


def test_pinned_vertices():
    """Pinning removes columns; trivial motions are those that fix the pins."""
    sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    ring = [[0, 1], [1, 2], [2, 3], [3, 0]]
    r = analyze_rigidity(Framework(2, sq, ring, pinned=(0, 1)))
    assert (r.rank, r.expected_rank, r.trivial_dimension, r.flexes) == (3, 4, 0, 1)
    assert np.all(r.flex_basis[:, [0, 1]] == 0)
    r = analyze_rigidity(Framework(2, sq, ring + [[0, 2]], pinned=(0, 1)))
    assert r.rigid and r.rank == 4 and r.expected_rank == 4
    # One pin in the plane leaves the rotation about it (trivial).
    r = analyze_rigidity(Framework(2, [[0, 0], [2, 0], [1, 1]], [[0, 1], [0, 2], [1, 2]], pinned=(0,)))
    assert (r.trivial_dimension, r.flexes, r.rigid) == (1, 0, True)
    # A pendulum pinned at one end in 3-D: the free end sweeps a sphere, trivial.
    r = analyze_rigidity(Framework(3, [[0, 0, 0], [0, 0, 1]], [[0, 1]], pinned=(0,)))
    assert (r.rank, r.trivial_dimension, r.flexes) == (1, 2, 0)
    # A bar pinned at both ends plus a free vertex hanging on two bars: 1 flex
    # (rotation about the pinned axis is not trivial once both ends are pinned... in 3-D it is).
    r = analyze_rigidity(Framework(3, [[0, 0, 0], [1, 0, 0], [0.5, 1, 0]], [[0, 2], [1, 2]], pinned=(0, 1)))
    assert (r.trivial_dimension, r.flexes) == (1, 0)


def _random_framework(seed, n, d, extra):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, d))
    edges = {(i, i + 1) for i in range(n - 1)}
    # A path plus ``extra`` chords, capped at the complete graph.
    while len(edges) < min(n - 1 + extra, n * (n - 1) // 2):
        i, j = sorted(rng.choice(n, 2, replace=False))
        edges.add((int(i), int(j)))
    return p, np.array(sorted(edges))


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(3, 12),
    d=st.sampled_from([2, 3]),
    extra=st.integers(0, 20),
)
def test_rank_invariant_under_rigid_motion_and_relabelling(seed, n, d, extra):
    p, e = _random_framework(seed, n, d, extra)
    base = analyze_rigidity(Framework(d, p, e))
    rng = np.random.default_rng(seed + 1)
    if d == 3:
        rot = Rotation.random(random_state=seed).as_matrix()
    else:
        a = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    moved = p @ rot.T + rng.normal(size=d) * 5
    perm = rng.permutation(n)
    inv = np.argsort(perm)
    relabelled = Framework(d, moved[perm], inv[e])
    r = analyze_rigidity(relabelled)
    assert r.rank == base.rank and r.flexes == base.flexes
    np.testing.assert_allclose(r.min_nontrivial_singular_value, base.min_nontrivial_singular_value, atol=1e-9)


def test_sparse_and_dense_agree():
    """The sparse path (shift-invert Lanczos) gives the dense rank and sigma on a 3-D lattice."""
    rng = np.random.default_rng(3)
    nx, ny, nz = 4, 4, 6
    idx = np.arange(nx * ny * nz).reshape(nx, ny, nz)
    p = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), -1).reshape(-1, 3)
    p = p + 0.05 * rng.normal(size=p.shape)
    edges = []
    for off in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, 0, 1), (0, 1, 1), (1, 1, 1)]:
        a = idx[: nx - off[0], : ny - off[1], : nz - off[2]]
        b = idx[off[0] :, off[1] :, off[2] :]
        edges.append(np.stack([a.ravel(), b.ravel()], 1))
    e = np.vstack(edges)
    for fw in (Framework(3, p, e), Framework(3, p, e[e[:, 0] != 0])):
        dense = analyze_rigidity(fw, method="dense")
        sparse = analyze_rigidity(fw, method="sparse")
        assert dense.rank == sparse.rank and dense.flexes == sparse.flexes
        assert not sparse.spectrum_complete
        if dense.rigid:
            np.testing.assert_allclose(
                sparse.min_nontrivial_singular_value, dense.min_nontrivial_singular_value, rtol=1e-7
            )
        else:  # a flex: both smallest non-trivial singular values are round-off zeros
            assert max(sparse.min_nontrivial_singular_value, dense.min_nontrivial_singular_value) <= dense.tolerance


def test_tolerance_is_explicit():
    """A nearly collinear triangle is rigid or not depending on rtol."""
    fw = Framework(2, [[0, 0], [1, 1e-7], [2, 0]], [[0, 1], [1, 2], [0, 2]])
    assert analyze_rigidity(fw, rtol=1e-12).rigid
    assert not analyze_rigidity(fw, rtol=1e-5).rigid
    assert rigidity_rank(fw, rtol=1e-5) == 2
    with pytest.raises(ValueError, match="rtol"):
        analyze_rigidity(fw, rtol=0)


def test_report_and_flexes():
    rep = rigidity_report(TRIANGLE)
    assert set(rep) == {"rank", "full_rank", "rigid", "flexes", "singular_values"}
    assert rep["rank"] == 3 and rep["rigid"] and rep["flexes"] == 0
    np.testing.assert_allclose(sorted(rep["singular_values"]), sorted(np.linalg.svd(
        rigidity_matrix(TRIANGLE, normalized=True), compute_uv=False)))
    assert infinitesimal_flexes(TRIANGLE).shape == (0, 3, 2)


def test_from_json_round_trip_and_errors():
    obj = {"dimension": 3, "vertices": [[0, 0, 0], [1, 0, 0]], "edges": [[0, 1]], "pinned": [0]}
    fw = Framework.from_json(obj)
    assert fw.to_json() == {"dimension": 3, "vertices": [[0, 0, 0], [1, 0, 0]], "edges": [[0, 1]], "pinned": [0]}
    bad = [
        ({**obj, "dimension": 4}, "dimension"),
        ({**obj, "vertices": [[0, 0], [1, 0, 0]]}, r"vertices\[0\]"),
        ({**obj, "vertices": [[0, 0, "x"], [1, 0, 0]]}, r"vertices\[0\]"),
        ({**obj, "edges": [[0, 5]]}, r"edges\[0\]"),
        ({**obj, "edges": [[0, 0]]}, r"edges\[0\]"),
        ({**obj, "edges": [[0, 1.5]]}, r"edges\[0\]"),
        ({**obj, "pinned": [7]}, "pinned"),
        ({**obj, "colour": 1}, "colour"),
        ({"dimension": 2, "vertices": []}, "edges"),
        ([1, 2], "framework"),
        ({"dimension": 2, "vertices": [[0, 0], [0, 0]], "edges": [[0, 1]]}, "zero length"),
    ]
    for o, msg in bad:
        with pytest.raises(ValueError, match=msg):
            Framework.from_json(o)
