"""One executor interface for batched work: serial or local threads (Dask later).

numpy's element-wise kernels and its LAPACK-backed batched linear algebra
release the GIL, so chunks of a batch run concurrently in threads without the
cost of pickling arrays to processes. Results come back in input order.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from typing import Callable, Iterable, Iterator, Protocol, TypeVar

T = TypeVar("T")
R = TypeVar("R")


class Executor(Protocol):
    """Maps a function over items, yielding results in order."""

    def map(self, func: Callable[[T], R], items: Iterable[T]) -> Iterator[R]: ...


class SerialExecutor:
    """Runs everything in the calling thread."""

    def map(self, func: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        return (func(item) for item in items)


class ThreadExecutor:
    """Runs items on ``workers`` threads (default: the number of cores)."""

    def __init__(self, workers: int | None = None):
        self.workers = workers or default_workers()

    def map(self, func: Callable[[T], R], items: Iterable[T]) -> Iterator[R]:
        pool = ThreadPoolExecutor(max_workers=self.workers)
        try:
            # list() would wait for everything; yielding lets callers report progress.
            yield from pool.map(func, items)
        finally:
            pool.shutdown(wait=True)


def default_workers() -> int:
    """Cores available to this process."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def executor_for(workers: int | None) -> Executor:
    """Serial for ``workers == 1``, threads otherwise (``None`` = all cores)."""
    return SerialExecutor() if workers == 1 else ThreadExecutor(workers)


def chunks(total: int, size: int) -> list[slice]:
    """Consecutive slices of at most ``size`` covering ``range(total)``."""
    if size < 1:
        raise ValueError(f"chunk size must be >= 1, got {size}")
    return [slice(start, min(start + size, total)) for start in range(0, total, size)]
