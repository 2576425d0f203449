"""Rigidity matrix (seed 003 sec. II): rank of large frameworks, and the per-step cost of the
three singularity tests (eliminated Jacobian, unreduced system, rigidity matrix) along the
101-step trajectory of seed 003 sec. V-B."""

from __future__ import annotations

import time

import numpy as np

from parakin.analysis.rigidity import Framework, analyze_rigidity, rigidity_matrix
from parakin.robots import redundant as R


def lattice_framework(n_side: tuple[int, int, int], seed: int = 0) -> Framework:
    """A jittered 3-D grid braced on every cube (rigid): prod(n_side) vertices."""
    nx, ny, nz = n_side
    rng = np.random.default_rng(seed)
    idx = np.arange(nx * ny * nz).reshape(nx, ny, nz)
    p = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), -1).reshape(-1, 3)
    p = p + 0.05 * rng.normal(size=p.shape)
    edges = []
    for off in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (1, 0, 1), (0, 1, 1), (1, 1, 1)]:
        a = idx[: nx - off[0], : ny - off[1], : nz - off[2]]
        b = idx[off[0]:, off[1]:, off[2]:]
        edges.append(np.stack([a.ravel(), b.ravel()], 1))
    return Framework(3, p, np.vstack(edges))


def _best(func, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - t0)
    return best


def run(quick: bool = False) -> list[dict[str, str]]:
    rows = []
    # The dense baseline is run on the smaller framework only (minutes for 1,000 vertices).
    for shape, target_ms, with_baseline in (((6, 7, 8), 100.0, True), ((10, 10, 10), 1000.0, False)):
        fw = lattice_framework(shape)
        result = analyze_rigidity(fw, basis=False)
        assert result.rigid, "benchmark lattice must be rigid"
        t_parakin = _best(lambda: analyze_rigidity(fw, basis=False), 2 if quick else 5)
        baseline, ratio = "-", "-"
        if with_baseline:
            dense = rigidity_matrix(fw, normalized=True)
            t_dense = _best(lambda: np.linalg.matrix_rank(dense), 1)
            assert np.linalg.matrix_rank(dense) == result.rank
            baseline = f"{t_dense * 1e3:.1f} ms (numpy.linalg.matrix_rank, dense SVD)"
            ratio = f"{t_dense / t_parakin:.1f}x"
        rows.append({
            "benchmark": f"rigidity rank, {fw.n_vertices}-vertex 3-D framework ({fw.n_edges} bars, sparse Lanczos path)",
            "parakin": f"{t_parakin * 1e3:.1f} ms",
            "baseline": baseline,
            "ratio": ratio,
            "target": f"< {target_ms:.0f} ms",
            "met": "yes" if t_parakin * 1e3 < target_ms else "no",
        })
    path = R.example_b_path(21 if quick else 101)
    t0 = time.perf_counter()
    for pts in path:
        R.singularity_report("redundant-spatial", pts)
    per_step = (time.perf_counter() - t0) / len(path)
    t0 = time.perf_counter()
    for pts in path:
        R.jacobian_measures(R.jacobian("redundant-spatial", pts))
    jac_only = (time.perf_counter() - t0) / len(path)
    rows.append({
        "benchmark": f"seed 003 Ex. B: Jacobian + unreduced + rigidity per step ({len(path)} steps, 43-vertex framework)",
        "parakin": f"{per_step * 1e3:.1f} ms/step",
        "baseline": f"{jac_only * 1e3:.2f} ms/step (eliminated Jacobian alone, eq. (32))",
        "ratio": f"{per_step / jac_only:.0f}x slower",
        "target": "< 50 ms/step",
        "met": "yes" if per_step * 1e3 < 50 else "no",
    })
    return rows


if __name__ == "__main__":
    for row in run(quick=True):
        print(row)
