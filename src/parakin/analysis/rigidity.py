"""Bar-and-joint frameworks and their rigidity matrix (seed 003 sec. II).

A *framework* is a graph (vertices, edges) together with a realisation of the
vertices in R^d, d in {2, 3}.  Its rigidity matrix has one row per edge
(i, j): the entries ``p_i - p_j`` in the d columns of vertex i and
``p_j - p_i`` in those of vertex j (seed 003 sec. II, eq. (1)); its null space
holds the infinitesimal motions.  The framework is (infinitesimally) rigid
when the only infinitesimal motions are the trivial ones (rigid motions of
the whole space).

Pinned vertices
---------------
Pinned vertices are modelled by **removing their columns** from the rigidity
matrix (equivalent to adding d rows ``v_i = 0`` per pinned vertex, but the
matrix stays smaller and the singular values are those of the free
coordinates).  The trivial motions are then the rigid motions of the
realisation that keep every pinned vertex fixed (none once d affinely
independent vertices are pinned, a rotation about the pin otherwise).

Rank
----
The numerical rank counts the singular values larger than
``rtol * sigma_max``.  By default the rows are normalised to unit length
(each row divided by its edge length), which does not change the rank in
exact arithmetic but makes the singular values dimensionless and independent
of the edge lengths.  Frameworks with more than ``DENSE_LIMIT`` free
coordinates use a sparse path: the smallest eigenpairs of ``M^T M`` by
shift-invert Lanczos, then the singular values of ``M V`` on the Ritz
subspace (no squaring of the condition number in the reported values).

Examples
--------
>>> fw = Framework(2, [[0, 0], [2, 0], [1, 1]], [[0, 1], [0, 2], [1, 2]])
>>> rigidity_matrix(fw).astype(int).tolist()[0]
[-2, 0, 2, 0, 0, 0]
>>> r = analyze_rigidity(fw)
>>> (r.rank, r.expected_rank, r.rigid, r.flexes)
(3, 3, True, 0)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "DEFAULT_RTOL",
    "DENSE_LIMIT",
    "Framework",
    "RigidityResult",
    "analyze_rigidity",
    "infinitesimal_flexes",
    "motions_count",
    "rigidity_matrix",
    "rigidity_rank",
    "rigidity_report",
    "trivial_motions",
]

DEFAULT_RTOL = 1e-10
"""Default relative tolerance: singular values <= rtol * sigma_max count as zero."""

DENSE_LIMIT = 200
"""Free coordinates above which :func:`analyze_rigidity` uses the sparse path."""


def motions_count(n: int, d: int) -> int:
    """Number of non-trivial motions S(n, d) of n free points in R^d.

    Seed 003 eq. (2): ``S = n d - d (d + 1) / 2`` if ``n >= d``, else
    ``n (n - 1) / 2``.  A generic framework is rigid iff its rigidity matrix
    has rank S(n, d).

    >>> motions_count(3, 2), motions_count(4, 3), motions_count(2, 3)
    (3, 6, 1)
    """
    if n < 0 or d < 1:
        raise ValueError(f"motions_count: need n >= 0 and d >= 1, got n={n}, d={d}")
    if n >= d:
        return n * d - d * (d + 1) // 2
    return n * (n - 1) // 2


@dataclass(frozen=True, eq=False)
class Framework:
    """A bar-and-joint framework: a graph with a realisation in R^d.

    Parameters
    ----------
    dimension : int
        d, 2 or 3.
    vertices : array_like, shape (n, d)
        Vertex positions.
    edges : array_like of int, shape (m, 2)
        Vertex index pairs; no loops, no zero-length edges.
    pinned : sequence of int
        Indices of vertices fixed to the ground (their columns are removed
        from the rigidity matrix used for the analysis).
    """

    dimension: int
    vertices: NDArray[np.float64]
    edges: NDArray[np.int64]
    pinned: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        d = self.dimension
        if isinstance(d, bool) or not isinstance(d, (int, np.integer)) or d not in (2, 3):
            raise ValueError(f"dimension: expected 2 or 3, got {d!r}")
        d = int(d)
        v = np.array(self.vertices, dtype=float)
        if v.size == 0:
            v = v.reshape(0, d)
        if v.ndim != 2 or v.shape[1] != d:
            raise ValueError(f"vertices: expected shape (n, {d}), got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError("vertices: coordinates must be finite")
        e_raw = np.asarray(self.edges)
        if e_raw.size == 0:
            e_raw = e_raw.reshape(0, 2)
        if e_raw.ndim != 2 or e_raw.shape[1] != 2:
            raise ValueError(f"edges: expected shape (m, 2), got {e_raw.shape}")
        if not (np.issubdtype(e_raw.dtype, np.integer) or np.all(np.mod(e_raw, 1) == 0)):
            raise ValueError("edges: vertex indices must be integers")
        e = e_raw.astype(np.int64)
        n = v.shape[0]
        bad = np.flatnonzero((e < 0).any(axis=1) | (e >= n).any(axis=1))
        if bad.size:
            raise ValueError(f"edges[{bad[0]}]: index out of range 0..{n - 1}: {e[bad[0]].tolist()}")
        loops = np.flatnonzero(e[:, 0] == e[:, 1])
        if loops.size:
            raise ValueError(f"edges[{loops[0]}]: an edge joins a vertex to itself: {e[loops[0]].tolist()}")
        lengths = np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1)
        scale = max(float(np.ptp(v, axis=0).max()) if n else 0.0, 1e-300)
        zero = np.flatnonzero(lengths <= 1e-12 * scale)
        if zero.size:
            raise ValueError(
                f"edges[{zero[0]}]: edge {e[zero[0]].tolist()} has zero length (coincident vertices)"
            )
        pins = []
        for k in self.pinned:
            if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < n:
                raise ValueError(f"pinned: expected vertex indices in 0..{n - 1}, got {k!r}")
            pins.append(int(k))
        if len(set(pins)) != len(pins):
            raise ValueError(f"pinned: duplicate vertex indices in {pins}")
        v.setflags(write=False)
        e.setflags(write=False)
        object.__setattr__(self, "dimension", d)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "edges", e)
        object.__setattr__(self, "pinned", tuple(sorted(pins)))

    @property
    def n_vertices(self) -> int:
        """Number of vertices n."""
        return int(self.vertices.shape[0])

    @property
    def n_edges(self) -> int:
        """Number of edges m."""
        return int(self.edges.shape[0])

    @property
    def free_vertices(self) -> NDArray[np.int64]:
        """Indices of the vertices that are not pinned."""
        mask = np.ones(self.n_vertices, dtype=bool)
        mask[list(self.pinned)] = False
        return np.flatnonzero(mask)

    @property
    def expected_rank(self) -> int:
        """Rank of a generic rigid realisation: S(n, d) - S(k, d), k pinned.

        With no pins this is S(n, d) of seed 003 eq. (2); pinning k vertices
        removes their kd columns and the kd - S(k, d) rigid motions that move
        them, which leaves S(n, d) - S(k, d).
        """
        return motions_count(self.n_vertices, self.dimension) - motions_count(
            len(self.pinned), self.dimension
        )

    @classmethod
    def from_json(cls, obj: Any) -> Framework:
        """Build a framework from ``{"dimension", "vertices", "edges", "pinned"}``.

        Raises ValueError naming the offending field and value.

        >>> Framework.from_json({"dimension": 2, "vertices": [[0, 0], [1, 0]],
        ...                      "edges": [[0, 1]]}).n_edges
        1
        """
        if not isinstance(obj, Mapping):
            raise ValueError(f"framework: expected a JSON object, got {type(obj).__name__}")
        allowed = {"dimension", "vertices", "edges", "pinned"}
        extra = sorted(set(obj) - allowed)
        if extra:
            raise ValueError(f"framework: unknown field(s) {extra}; allowed: {sorted(allowed)}")
        for key in ("dimension", "vertices", "edges"):
            if key not in obj:
                raise ValueError(f"framework: missing field {key!r}")
        d = obj["dimension"]
        if isinstance(d, bool) or not isinstance(d, int) or d not in (2, 3):
            raise ValueError(f"dimension: expected 2 or 3, got {d!r}")
        verts = obj["vertices"]
        if not isinstance(verts, Sequence) or isinstance(verts, str):
            raise ValueError(f"vertices: expected a list of {d}-element lists, got {verts!r}")
        for k, p in enumerate(verts):
            if (
                not isinstance(p, Sequence)
                or isinstance(p, str)
                or len(p) != d
                or not all(_is_number(c) for c in p)
            ):
                raise ValueError(f"vertices[{k}]: expected {d} numbers, got {p!r}")
            if not all(np.isfinite(float(c)) for c in p):
                raise ValueError(f"vertices[{k}]: coordinates must be finite, got {p!r}")
        edges = obj["edges"]
        if not isinstance(edges, Sequence) or isinstance(edges, str):
            raise ValueError(f"edges: expected a list of [i, j] pairs, got {edges!r}")
        for k, ed in enumerate(edges):
            if (
                not isinstance(ed, Sequence)
                or isinstance(ed, str)
                or len(ed) != 2
                or not all(isinstance(i, int) and not isinstance(i, bool) for i in ed)
            ):
                raise ValueError(f"edges[{k}]: expected a pair of integer vertex indices, got {ed!r}")
        pinned = obj.get("pinned", [])
        if not isinstance(pinned, Sequence) or isinstance(pinned, str):
            raise ValueError(f"pinned: expected a list of vertex indices, got {pinned!r}")
        for k, i in enumerate(pinned):
            if isinstance(i, bool) or not isinstance(i, int):
                raise ValueError(f"pinned[{k}]: expected an integer vertex index, got {i!r}")
        v = np.array(verts, dtype=float).reshape(len(verts), d)
        e = np.array(edges, dtype=np.int64).reshape(len(edges), 2)
        return cls(d, v, e, tuple(pinned))

    def to_json(self) -> dict[str, Any]:
        """The JSON object accepted by :meth:`from_json`."""
        return {
            "dimension": self.dimension,
            "vertices": self.vertices.tolist(),
            "edges": self.edges.tolist(),
            "pinned": list(self.pinned),
        }


def _is_number(c: Any) -> bool:
    return isinstance(c, (int, float, np.integer, np.floating)) and not isinstance(c, bool)


def rigidity_matrix(
    framework: Framework,
    *,
    normalized: bool = False,
    remove_pinned: bool = False,
    sparse: bool = False,
) -> NDArray[np.float64] | sp.csr_matrix:
    """Rigidity matrix of a framework (seed 003 sec. II, eqs. (1), (3)).

    Row k for edge (i, j) holds ``p_i - p_j`` in columns ``d i .. d i + d - 1``
    and ``p_j - p_i`` in columns ``d j .. d j + d - 1``.

    Parameters
    ----------
    normalized : bool
        Divide each row by its edge length (unit edge directions).
    remove_pinned : bool
        Drop the columns of the pinned vertices.
    sparse : bool
        Return a ``scipy.sparse.csr_matrix`` instead of a dense array.

    Returns
    -------
    (m, n d) array (or (m, (n - k) d) with ``remove_pinned``).
    """
    d, n, m = framework.dimension, framework.n_vertices, framework.n_edges
    e = framework.edges
    diff = framework.vertices[e[:, 0]] - framework.vertices[e[:, 1]]
    if normalized:
        diff = diff / np.linalg.norm(diff, axis=1, keepdims=True)
    rows = np.repeat(np.arange(m), 2 * d)
    cols = np.concatenate([d * e[:, :1] + np.arange(d), d * e[:, 1:] + np.arange(d)], axis=1).ravel()
    vals = np.concatenate([diff, -diff], axis=1).ravel()
    mat = sp.csr_matrix((vals, (rows, cols)), shape=(m, n * d))
    if remove_pinned and framework.pinned:
        mat = mat[:, _free_columns(framework)]
    return mat if sparse else mat.toarray()


def _free_columns(framework: Framework) -> NDArray[np.int64]:
    d = framework.dimension
    return (d * framework.free_vertices[:, None] + np.arange(d)).ravel()


def trivial_motions(framework: Framework, *, rtol: float = DEFAULT_RTOL) -> NDArray[np.float64]:
    """Orthonormal basis of the trivial infinitesimal motions on the free coordinates.

    The trivial motions are the velocity fields of rigid motions of the space
    (seed 003 sec. II), ``v_i = t + omega x p_i`` (``t + omega E p_i`` in the
    plane), restricted to those that keep every pinned vertex at rest.  A
    degenerate realisation (e.g. collinear points in R^3) has fewer of them.

    Returns
    -------
    (n_free d, t) array with orthonormal columns.
    """
    d, p = framework.dimension, framework.vertices
    n = framework.n_vertices
    if n == 0:
        return np.zeros((0, 0))
    centre = p.mean(axis=0)
    q = p - centre
    # Scale the rotation generators to the size of the framework so that
    # translations and rotations enter the rank decision on an equal footing.
    radius = float(np.sqrt((q**2).sum(axis=1).mean())) or 1.0
    q = q / radius
    gens = []
    for k in range(d):
        t = np.zeros((n, d))
        t[:, k] = 1.0
        gens.append(t)
    if d == 2:
        gens.append(np.stack([-q[:, 1], q[:, 0]], axis=1))
    else:
        for k in range(3):
            w = np.zeros(3)
            w[k] = 1.0
            gens.append(np.cross(w, q))
    g = np.stack([x.ravel() for x in gens], axis=1)
    if framework.pinned:
        pin_cols = (d * np.asarray(framework.pinned)[:, None] + np.arange(d)).ravel()
        z = sla.null_space(g[pin_cols], rcond=rtol)
        g = g[_free_columns(framework)] @ z
    if g.size == 0:
        return np.zeros((g.shape[0], 0))
    u, s, _ = np.linalg.svd(g, full_matrices=False)
    r = int(np.sum(s > rtol * max(s.max(), 1.0)))
    return u[:, :r]


@dataclass(frozen=True)
class RigidityResult:
    """Outcome of :func:`analyze_rigidity`.

    Attributes
    ----------
    rank : int
        Numerical rank of the (row-normalised unless asked otherwise)
        rigidity matrix on the free coordinates.
    expected_rank : int
        ``S(n, d) - S(k, d)`` (seed 003 eq. (2), k pinned vertices).
    full_rank : bool
        ``rank == expected_rank`` (seed 003 sec. II criterion).
    trivial_dimension : int
        Dimension of the trivial motions of this realisation.
    flexes : int
        Number of independent non-trivial infinitesimal flexes,
        ``n_free d - rank - trivial_dimension``.
    rigid : bool
        ``flexes == 0``.  Equals ``full_rank`` except for degenerate
        realisations (e.g. all vertices collinear in R^3).
    singular_values : ndarray
        Singular values in decreasing order; all of them when
        ``spectrum_complete``, else only the smallest ones computed by the
        sparse path.
    spectrum_complete : bool
    min_nontrivial_singular_value : float
        Smallest singular value of the rigidity matrix restricted to the
        orthogonal complement of the trivial motions: zero iff the framework
        is flexible, and a smooth distance-like measure otherwise.
    flex_basis : ndarray, shape (flexes, n, d)
        Orthonormal non-trivial flexes (orthogonal to the trivial motions),
        zero on pinned vertices.
    tolerance : float
        Absolute threshold used for the rank, ``rtol * sigma_max``.
    """

    rank: int
    expected_rank: int
    full_rank: bool
    trivial_dimension: int
    flexes: int
    rigid: bool
    singular_values: NDArray[np.float64]
    spectrum_complete: bool
    min_nontrivial_singular_value: float
    flex_basis: NDArray[np.float64]
    tolerance: float


def analyze_rigidity(
    framework: Framework,
    *,
    rtol: float = DEFAULT_RTOL,
    normalized: bool = True,
    method: str = "auto",
    basis: bool = True,
) -> RigidityResult:
    """Rank, flexes and verdict of a framework (seed 003 sec. II).

    Parameters
    ----------
    rtol : float
        Relative tolerance of the rank: singular values ``<= rtol * sigma_max``
        count as zero.
    normalized : bool
        Use the row-normalised rigidity matrix (default; same rank).
    method : {"auto", "dense", "sparse"}
        "auto" is dense up to ``DENSE_LIMIT`` free coordinates.
    basis : bool
        Compute ``flex_basis`` (default).  Without it the dense path takes
        singular values only (several times faster) and ``flex_basis`` is
        empty, shape (0, n, d); every other field is the same.
    """
    if not rtol > 0 or not np.isfinite(rtol):
        raise ValueError(f"rtol: expected a positive finite number, got {rtol!r}")
    if method not in ("auto", "dense", "sparse"):
        raise ValueError(f"method: expected 'auto', 'dense' or 'sparse', got {method!r}")
    mat = rigidity_matrix(framework, normalized=normalized, remove_pinned=True, sparse=True)
    ncols = mat.shape[1]
    triv = trivial_motions(framework, rtol=rtol)
    t = triv.shape[1]
    use_sparse = method == "sparse" or (method == "auto" and ncols > DENSE_LIMIT)
    result = None
    if use_sparse and ncols > t + 2 and mat.shape[0] > 0:
        result = _sparse_analysis(mat, triv, rtol)
    if result is None:
        result = _dense_analysis(mat.toarray(), triv, rtol, basis)
    rank, svals, complete, sig_nt, flex_cols, tol = result
    flexes = max(ncols - rank - t, 0)
    flex_cols = flex_cols[:, :flexes] if basis else flex_cols[:, :0]
    full = np.zeros((flex_cols.shape[1], framework.n_vertices, framework.dimension))
    free = framework.free_vertices
    full[:, free, :] = flex_cols.T.reshape(-1, free.size, framework.dimension)
    expected = framework.expected_rank
    return RigidityResult(
        rank=rank,
        expected_rank=expected,
        full_rank=rank == expected,
        trivial_dimension=t,
        flexes=flexes,
        rigid=flexes == 0,
        singular_values=svals,
        spectrum_complete=complete,
        min_nontrivial_singular_value=sig_nt,
        flex_basis=full,
        tolerance=tol,
    )


def _complement(basis: NDArray[np.float64], vecs: NDArray[np.float64]) -> NDArray[np.float64]:
    """Orthonormal basis of the part of span(vecs) orthogonal to span(basis)."""
    if basis.shape[1]:
        vecs = vecs - basis @ (basis.T @ vecs)
    if vecs.shape[1] == 0:
        return vecs
    u, s, _ = np.linalg.svd(vecs, full_matrices=False)
    return u[:, s > 0.5]


def _dense_analysis(
    mat: NDArray[np.float64], triv: NDArray[np.float64], rtol: float, basis: bool = True
) -> tuple[int, NDArray[np.float64], bool, float, NDArray[np.float64], float]:
    m, ncols = mat.shape
    if m == 0 or ncols == 0:
        nullb = np.eye(ncols)
        return 0, np.zeros(0), True, 0.0, _complement(triv, nullb), 0.0
    if basis:
        # Full right basis only when it is not already square (m < ncols).
        _, s, vt = np.linalg.svd(mat, full_matrices=m < ncols)
    else:
        s = np.linalg.svd(mat, compute_uv=False)
    tol = rtol * s[0]
    rank = int(np.sum(s > tol))
    flex_cols = _complement(triv, vt[rank:].T) if basis else np.zeros((ncols, 0))
    # The trivial motions lie in the null space exactly, so the singular
    # values of M on their orthogonal complement are those of M less t zeros.
    t = triv.shape[1]
    padded = np.concatenate([s, np.zeros(max(ncols - s.size, 0))])
    sig_nt = float(padded[ncols - t - 1]) if ncols > t else 0.0
    return rank, s, True, sig_nt, flex_cols, tol


def _sparse_analysis(
    mat: sp.csr_matrix, triv: NDArray[np.float64], rtol: float
) -> tuple[int, NDArray[np.float64], bool, float, NDArray[np.float64], float] | None:
    """Smallest singular triplets by shift-invert Lanczos on M^T M; None -> use dense."""
    ncols = mat.shape[1]
    gram = (mat.T @ mat).tocsc()
    try:
        lam_max = spla.eigsh(gram, k=1, which="LA", return_eigenvectors=False, tol=1e-6)[0]
    except (spla.ArpackNoConvergence, spla.ArpackError):
        return None
    smax = float(np.sqrt(max(lam_max, 0.0)))
    if smax == 0.0:
        return None
    tol = rtol * smax
    t = triv.shape[1]
    k = min(t + 6, ncols - 2)
    shift = -1e-6 * smax**2
    while True:
        try:
            _, vecs = spla.eigsh(gram, k=k, sigma=shift, which="LM")
        except (spla.ArpackNoConvergence, spla.ArpackError, RuntimeError):
            return None
        # Rayleigh-Ritz for the singular values themselves: svd of M V.
        _, s_small, wt = np.linalg.svd(mat @ vecs, full_matrices=False)
        nzero = int(np.sum(s_small <= tol))
        if nzero < k or k >= ncols - 2:
            break
        if 2 * k > ncols // 2:
            return None
        k = min(2 * k, ncols - 2)
    if nzero >= k:
        return None
    rank = ncols - nzero
    ritz = vecs @ wt.T  # columns ordered like s_small (decreasing)
    flex_cols = _complement(triv, ritz[:, s_small <= tol])
    comp = _complement(triv, ritz)
    sig_nt = float(np.linalg.svd(mat @ comp, compute_uv=False)[-1]) if comp.shape[1] else 0.0
    # The Ritz estimates of exact zeros are round-off; report them as given.
    return rank, s_small, False, sig_nt, flex_cols, tol


def rigidity_rank(
    framework: Framework, *, rtol: float = DEFAULT_RTOL, normalized: bool = True
) -> int:
    """Numerical rank of the rigidity matrix (pinned columns removed)."""
    return analyze_rigidity(framework, rtol=rtol, normalized=normalized, basis=False).rank


def infinitesimal_flexes(framework: Framework, *, rtol: float = DEFAULT_RTOL) -> NDArray[np.float64]:
    """Orthonormal basis of the non-trivial infinitesimal flexes, shape (f, n, d)."""
    return analyze_rigidity(framework, rtol=rtol).flex_basis


def rigidity_report(framework: Framework, *, rtol: float = DEFAULT_RTOL) -> dict[str, Any]:
    """JSON-ready summary: ``rank``, ``full_rank``, ``rigid``, ``flexes``, ``singular_values``.

    This is the output of ``parakin rigidity FRAMEWORK.json``.  The singular
    values are those of the row-normalised rigidity matrix on the free
    coordinates, in decreasing order (only the smallest ones for frameworks
    above ``DENSE_LIMIT`` free coordinates).
    """
    r = analyze_rigidity(framework, rtol=rtol, basis=False)
    return {
        "rank": int(r.rank),
        "full_rank": bool(r.full_rank),
        "rigid": bool(r.rigid),
        "flexes": int(r.flexes),
        "singular_values": [float(x) for x in r.singular_values],
    }


def as_framework(obj: Framework | Mapping[str, Any] | ArrayLike) -> Framework:
    """Accept a Framework or its JSON object."""
    if isinstance(obj, Framework):
        return obj
    return Framework.from_json(obj)
