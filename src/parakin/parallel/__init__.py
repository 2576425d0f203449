"""One executor interface for batched work: serial, local processes, or a Dask cluster.

Measured on 2 cores (the hexapod IK + Jacobian + 1/cond sweep): threads gave
1.0-1.1x over serial, because the batched 6x6 LAPACK calls and the many small
numpy calls keep the GIL, while processes gave 1.6-1.9x; so parallel work runs
on processes (:class:`ProcessExecutor`) or on the workers of a Dask cluster
(:class:`~parakin.parallel.cluster.DaskExecutor`, optional dependency
``parakin[dask]``, imported only when used). Functions and items must pickle.
Every executor yields results in input order, one at a time, so callers can
report progress. Executors are passed explicitly (no global backend): e.g.
``parakin roadmap --scheduler`` hands a :class:`DaskExecutor` to
:func:`parakin.planning.brrps_cli.roadmap_payload`.
"""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable, Iterable, Iterator, Protocol, TypeVar

from parakin.parallel.cluster import LOCAL, DaskExecutor, dask_executor

T = TypeVar("T")
R = TypeVar("R")

__all__ = [
    "LOCAL", "DaskExecutor", "Executor", "ProcessExecutor", "SerialExecutor", "chunks",
    "dask_executor", "default_workers", "executor_for",
]


class Executor(Protocol):
    """Maps a function over items, yielding results in order."""

    def map(self, func: Callable[[T], R], items: Iterable[T]) -> Iterator[R]: ...


class SerialExecutor:
    """Runs everything in the calling thread."""

    def map(self, func: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        return (func(item) for item in items)


class ProcessExecutor:
    """Runs items on ``workers`` local processes; results in input order.

    ``func`` and the items must pickle (``func`` defined at module level).
    """

    def __init__(self, workers: int):
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers

    def map(self, func: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        with ProcessPoolExecutor(max_workers=self.workers) as pool:
            yield from pool.map(func, items)


def default_workers() -> int:
    """Cores available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def executor_for(workers: int | None) -> Executor:
    """Serial for ``workers == 1``, processes otherwise (``None`` = all cores).

    Processes, not threads (module docstring). The function and the items must pickle.
    """
    if workers == 1:
        return SerialExecutor()
    return ProcessExecutor(default_workers() if workers is None else workers)


def chunks(total: int, size: int) -> list[slice]:
    """Consecutive slices of at most ``size`` covering ``range(total)``."""
    if size < 1:
        raise ValueError(f"chunk size must be >= 1, got {size}")
    return [slice(start, min(start + size, total)) for start in range(0, total, size)]
