"""Start systems of the Gough-Stewart parameter homotopies, shipped as package data.

A start system is a random complex instance of a family (base points,
platform points, squared leg lengths, patch) with all its generic solutions.
It is generated once by monodromy (Duff, Hill, Jensen, Lee, Leykin and
Sommars, "Solving polynomial systems via homotopy continuation and
monodromy", IMA J. Numer. Anal. 39, 2019): a random point ``x0`` of the Study
quadric is a solution of the instance whose squared leg lengths are
``l_i^2(x0)``; loops in the parameter space of the family (random complex
points and squared leg lengths) permute the solutions, and since the
incidence variety ``{(x, a, b, l^2) : F(x; a, b, l^2) = 0}`` is the graph of
``(x, a, b) -> l^2(x, a, b)`` (irreducible), the monodromy action is
transitive and the loops reach every solution. Loops stop when the generic count of the family
(:data:`~parakin.solvers.study.GENERIC_COUNT`) is reached and a few more loops
bring nothing new; a different count is an error.

The files are ``parakin/data/<family>_start.npz``; :func:`regenerate` rewrites
one, :func:`load_start_system` reads one (cached). From a shell::

    python -m parakin.solvers.start_systems --family 6-6 --output 6-6_start.npz
    python -m parakin.solvers.start_systems            # all families, into parakin/data

The command also regenerates the start system of the 2RS-2US structure
(family ``2rs-2us``, :mod:`parakin.solvers.two_rs_two_us`, file
``parakin/data/2rs2us_start.npz``).
"""

from __future__ import annotations

import argparse
import functools
import sys
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from parakin.fileio import atomic_path
from parakin.solvers.homotopy import REGULAR, TrackerOptions, distinct_points, newton
from parakin.solvers.study import (
    GENERIC_COUNT,
    StudyHomotopy,
    leg_lengths_squared,
    random_family_points,
    random_study_point,
    track_between,
)

ComplexArray = NDArray[np.complex128]
DATA_DIR = Path(__file__).resolve().parents[1] / "data"
#: Seeds used for the shipped files (any seed gives an equally valid start system).
DEFAULT_SEEDS: dict[str, int] = {"6-6": 20240609, "6-3": 20240610, "3-3": 20240611}


@dataclass(frozen=True)
class StartSystem:
    """A random complex instance of a family and all its generic solutions.

    Attributes
    ----------
    family : str
    base_points, platform_points : ndarray, shape (6, 3), complex
    leg_lengths_sq : ndarray, shape (6,), complex
    patch : ndarray, shape (4,), complex
        The affine chart ``patch . E = 1``.
    solutions : ndarray, shape (N, 8), complex
        Study parameters of the ``N = GENERIC_COUNT[family]`` solutions.
    """

    family: str
    base_points: ComplexArray
    platform_points: ComplexArray
    leg_lengths_sq: ComplexArray
    patch: ComplexArray
    solutions: ComplexArray

    @property
    def parameters(self) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
        """``(base_points, platform_points, leg_lengths_sq)``."""
        return self.base_points, self.platform_points, self.leg_lengths_sq


def _refine(params: tuple[ComplexArray, ComplexArray, ComplexArray], patch: ComplexArray, x: ComplexArray) -> ComplexArray:
    """Newton-refine solutions of a fixed instance (the homotopy from it to itself at ``t = 1``)."""
    hom = StudyHomotopy(params, params, patch)
    xr, _, _ = newton(hom.evaluate, x, np.ones(x.shape[0]), 4)
    return xr


def generate_start_system(
    family: str,
    seed: int | None = None,
    max_loops: int = 200,
    extra_loops: int = 5,
    options: TrackerOptions | None = None,
) -> StartSystem:
    """Generate a start system of ``family`` by monodromy loops (module docstring).

    Parameters
    ----------
    family : {"6-6", "6-3", "3-3"}
    seed : int, optional
        Seed of the random instance and loops; default :data:`DEFAULT_SEEDS`.
    max_loops : int
        Upper bound on the number of loops.
    extra_loops : int
        Loops run after the generic count is reached, which must find nothing new.

    Raises
    ------
    RuntimeError
        If the loops do not end with exactly the generic number of solutions.
    """
    if family not in GENERIC_COUNT:
        raise ValueError(f"family must be one of {sorted(GENERIC_COUNT)}, got {family!r}")
    rng = np.random.default_rng(DEFAULT_SEEDS[family] if seed is None else seed)
    expected = GENERIC_COUNT[family]
    a, b = random_family_points(family, rng)
    patch = rng.normal(size=4) + 1j * rng.normal(size=4)
    x0 = random_study_point(patch, rng)
    l2 = leg_lengths_squared(x0, a, b)
    base = (a, b, l2)
    sols = x0[None, :]
    quiet = 0
    for _ in range(max_loops):
        # A triangle base -> p1 -> p2 -> base in the parameter space of the family.
        p1 = (*random_family_points(family, rng), rng.normal(size=6) + 1j * rng.normal(size=6))
        p2 = (*random_family_points(family, rng), rng.normal(size=6) + 1j * rng.normal(size=6))
        x = sols
        for src, dst in ((base, p1), (p1, p2), (p2, base)):
            res = track_between(src, dst, patch, x, 1.0, options)
            x = res.x[res.status == REGULAR]
        both = np.concatenate([sols, x])
        new = distinct_points(both, 1e-8)
        found = both[new].shape[0] > sols.shape[0]
        sols = both[new]
        if sols.shape[0] > expected:
            raise RuntimeError(f"monodromy found {sols.shape[0]} > {expected} solutions for family {family}")
        quiet = 0 if found or sols.shape[0] < expected else quiet + 1
        if sols.shape[0] == expected and quiet >= extra_loops:
            break
    if sols.shape[0] != expected:
        raise RuntimeError(f"monodromy found {sols.shape[0]} of {expected} solutions for family {family}")
    sols = _refine(base, patch, sols)
    return StartSystem(family, a, b, l2, patch, sols)


def start_system_path(family: str) -> Path:
    """Path of the package-data file of a family in the source tree."""
    if family not in GENERIC_COUNT:
        raise ValueError(f"family must be one of {sorted(GENERIC_COUNT)}, got {family!r}")
    return DATA_DIR / f"{family}_start.npz"


def save_start_system(start: StartSystem, path: Path | str) -> Path:
    """Write a start system to an ``.npz`` file, atomically (temporary file, then rename).

    The file is written at ``path`` exactly (no ``.npz`` is appended). Returns the path.
    """
    out = Path(path)
    with atomic_path(out) as tmp, open(tmp, "wb") as fh:
        # A file object: numpy then appends no extension to the temporary name.
        np.savez(
            fh,
            family=np.array(start.family),
            base_points=start.base_points,
            platform_points=start.platform_points,
            leg_lengths_sq=start.leg_lengths_sq,
            patch=start.patch,
            solutions=start.solutions,
        )
    return out


def read_start_system(path: Path | str) -> StartSystem:
    """Read a start system written by :func:`save_start_system`."""
    with np.load(path) as data:
        return StartSystem(
            family=str(data["family"]),
            base_points=data["base_points"],
            platform_points=data["platform_points"],
            leg_lengths_sq=data["leg_lengths_sq"],
            patch=data["patch"],
            solutions=data["solutions"],
        )


@functools.lru_cache(maxsize=None)
def load_start_system(family: str) -> StartSystem:
    """The shipped start system of ``family`` (``parakin/data/<family>_start.npz``)."""
    if family not in GENERIC_COUNT:
        raise ValueError(f"family must be one of {sorted(GENERIC_COUNT)}, got {family!r}")
    ref = resources.files("parakin").joinpath("data", f"{family}_start.npz")
    with resources.as_file(ref) as path:
        start = read_start_system(path)
    if start.family != family or start.solutions.shape != (GENERIC_COUNT[family], 8):
        raise ValueError(f"corrupt start system file for family {family}: run regenerate({family!r})")
    # Cached and shared: freeze the arrays so that no caller can alter the start system.
    for arr in (start.base_points, start.platform_points, start.leg_lengths_sq, start.patch, start.solutions):
        arr.flags.writeable = False
    return start


def regenerate(family: str, seed: int | None = None, path: Path | str | None = None, extra_loops: int = 5) -> Path:
    """Generate the start system of ``family`` and write it to package data (or ``path``).

    ``extra_loops``: monodromy loops run after the generic count is reached
    (:func:`generate_start_system`).

    Returns the path written. The file is replaced atomically, so a reader never
    sees a half-written start system.
    """
    start = generate_start_system(family, seed, extra_loops=extra_loops)
    out = save_start_system(start, Path(path) if path is not None else start_system_path(family))
    load_start_system.cache_clear()
    return out


def main(argv: list[str] | None = None) -> int:
    """Command line: ``python -m parakin.solvers.start_systems [--family F ...] [--output PATH] [--seed S]``.

    Regenerates the start systems of the given families (all by default) by
    monodromy and writes them atomically, to the package data directory or, for
    a single family, to ``--output``. Prints one line per file written (the
    only module of the library that prints: this is its command-line entry point).
    """
    from parakin.solvers import two_rs_two_us

    # The Gough-Stewart families, plus the 2RS-2US structure of the 4-bRRPS (its own module).
    families = [*sorted(GENERIC_COUNT), two_rs_two_us.FAMILY]
    parser = argparse.ArgumentParser(
        prog="python -m parakin.solvers.start_systems",
        description="Regenerate the homotopy start systems (Gough-Stewart, 2RS-2US) by monodromy (issue #9).",
    )
    parser.add_argument("families", nargs="*", metavar="FAMILY",
                        help=f"families to regenerate (same as --family), among {families}")
    parser.add_argument("--family", "-f", action="append", choices=families, dest="family_opt", default=[],
                        help="family to regenerate (repeatable; default: all)")
    parser.add_argument("--output", "-o", type=Path, default=None,
                        help="file to write (one family only; default: parakin/data/<family>_start.npz)")
    parser.add_argument("--seed", type=int, default=None,
                        help="random seed (default: the seed of the shipped file of each family)")
    parser.add_argument("--extra-loops", type=int, default=5,
                        help="loops after the generic count is reached, which must find nothing new (default 5)")
    args = parser.parse_args(argv)
    if args.extra_loops < 0:
        parser.error(f"--extra-loops must be >= 0, got {args.extra_loops}")
    bad = [f for f in args.families if f not in families]
    if bad:
        parser.error(f"unknown family {bad[0]!r}: choose from {families}")
    chosen = list(dict.fromkeys([*args.families, *args.family_opt])) or families
    if args.output is not None and len(chosen) != 1:
        parser.error(f"--output needs exactly one family, got {chosen}")
    for family in chosen:
        try:
            if family == two_rs_two_us.FAMILY:
                out = two_rs_two_us.regenerate(args.seed, args.output, args.extra_loops)
                count = two_rs_two_us.GENERIC_COUNT
            else:
                out = regenerate(family, args.seed, args.output, args.extra_loops)
                count = GENERIC_COUNT[family]
        except RuntimeError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        print(f"{family}: {count} solutions -> {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
