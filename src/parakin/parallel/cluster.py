"""Run executor work on a Dask cluster (``dask.distributed``, optional dependency ``parakin[dask]``).

``dask`` and ``distributed`` are imported only when a :class:`DaskExecutor` is
created, so parakin works without them. Work items are sent to the cluster's
workers by pickle: the mapped function must be importable on the workers (defined
at module level in a module of the same parakin version) and the items must
pickle. Results come back in input order, each as soon as it and all earlier ones
are done, so a caller's progress report advances while the cluster works.
"""

from __future__ import annotations

import asyncio
import threading
from typing import Any, Callable, Iterable, Iterator

from parakin.model.errors import InputError

#: The scheduler "address" that starts a local cluster in this process (:func:`dask_executor`).
LOCAL = "local"

#: Seconds to wait for a scheduler to answer and to have at least one worker.
DEFAULT_TIMEOUT = 10.0


def _distributed() -> Any:
    try:
        import distributed
    except ImportError as exc:
        raise InputError("running on a Dask cluster needs dask and distributed, which are not installed: "
                         "install parakin[dask] (pip install 'parakin[dask]')") from exc
    return distributed


class DaskExecutor:
    """Maps a function over items as tasks of a Dask cluster; results in input order.

    Create it with :meth:`connect` (an existing scheduler) or :meth:`local` (a
    cluster started in this process), or wrap a ``distributed.Client`` you own.
    :meth:`close` (or leaving a ``with`` block) closes the client, and the local
    cluster when this executor started it.
    """

    def __init__(self, client: Any, cluster: Any = None):
        self.client = client
        self._cluster = cluster

    @classmethod
    def connect(cls, address: str, timeout: float = DEFAULT_TIMEOUT) -> "DaskExecutor":
        """Connect to the scheduler at ``address`` (e.g. ``"tcp://10.0.0.5:8786"``).

        ``InputError`` when dask is not installed, the address is malformed, the
        scheduler does not answer within ``timeout`` seconds, or it has no worker
        after another ``timeout`` seconds.
        """
        if not isinstance(address, str) or not address.strip():
            raise InputError(f"scheduler address must be a non-empty string, got {address!r}")
        if not timeout > 0:
            raise InputError(f"scheduler timeout must be > 0 seconds, got {timeout!r}")
        distributed = _distributed()
        address = address.strip()
        if not address.startswith("tls://"):
            # A Client that fails to connect leaves a half-built object whose finaliser prints a
            # traceback at exit; a bare comm probe fails cleanly. (TLS needs the security settings
            # only the Client reads, so it is not probed.)
            _probe(distributed, address, timeout)
        try:
            client = distributed.Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the Dask scheduler at {address!r} within {timeout:g} s ({exc})") from exc
        try:
            client.wait_for_workers(1, timeout=timeout)
        except (OSError, TimeoutError) as exc:
            client.close()
            raise InputError(f"the Dask scheduler at {address!r} has no worker after {timeout:g} s") from exc
        return cls(client)

    @classmethod
    def local(cls, workers: int | None = None, *, processes: bool = True) -> "DaskExecutor":
        """Start a ``distributed.LocalCluster`` of ``workers`` single-threaded workers (default: all cores).

        ``processes=True`` (default) gives each worker its own process, which work made
        of many small numpy calls (that keep the GIL) needs to run in parallel. The
        workers' statistical profiler is off; the scheduler's HTTP server (dashboard)
        takes a free port, not 8787, so that runs side by side do not collide. As with
        any process pool, a script using it must guard its entry point with
        ``if __name__ == "__main__":``.
        """
        from parakin.parallel import default_workers

        workers = default_workers() if workers is None else workers
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise InputError(f"workers must be a positive integer, got {workers!r}")
        distributed = _distributed()
        import dask

        # Dask's statistical profiler samples the task thread every 10 ms, taking the GIL from it:
        # measured ~10% of the CPU of a worker evaluating maneuvers. The nannies copy this config.
        with dask.config.set({"distributed.worker.profile.enabled": False}):
            cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes,
                                               dashboard_address=":0")
        try:
            client = distributed.Client(cluster, set_as_default=False)
        except BaseException:
            cluster.close()
            raise
        return cls(client, cluster)

    @property
    def address(self) -> str:
        """The scheduler's address."""
        return str(self.client.scheduler.address)

    @property
    def workers(self) -> int:
        """Threads over all workers of the cluster now (what chunk sizes are balanced for)."""
        return max(1, sum(self.client.nthreads().values()))

    def map(self, func: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        """Submit one task per item at once, then yield the results in input order.

        A task's exception is raised here, at its place in the order. Closing the
        generator early cancels the tasks not yet collected.
        """
        # Each item goes through a wrapper so dask passes it to ``func`` as it is: dask looks
        # inside tuples and lists for futures, and before 2025 took a tuple led by a callable
        # for a task.
        futures = self.client.map(_call, _repeat(func, items), pure=False)
        collected = 0
        try:
            for future in futures:
                result = future.result()
                future.release()
                collected += 1
                yield result
        finally:
            if collected < len(futures):
                self.client.cancel(futures[collected:])

    def close(self) -> None:
        """Close the client (and the local cluster this executor started)."""
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()

    def __enter__(self) -> "DaskExecutor":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        kind = "local" if self._cluster is not None else "remote"
        return f"DaskExecutor({kind} scheduler {self.address})"


def dask_executor(scheduler: str, workers: int | None = None, timeout: float = DEFAULT_TIMEOUT) -> DaskExecutor:
    """A :class:`DaskExecutor` for a scheduler address, or a local cluster when it is :data:`LOCAL`.

    ``workers`` sizes the local cluster (default: all cores); with an address the
    cluster's own workers are used and giving ``workers`` is an ``InputError``.
    """
    if scheduler == LOCAL:
        return DaskExecutor.local(workers)
    if workers is not None:
        raise InputError(f"workers={workers} applies to a local cluster only; the scheduler at {scheduler!r} "
                         "uses the workers started for it")
    return DaskExecutor.connect(scheduler, timeout)


class _Wrapped:
    """One work item, opaque to dask's search for tasks inside arguments."""

    __slots__ = ("func", "item")

    def __init__(self, func: Callable[[Any], Any], item: Any):
        self.func = func
        self.item = item


def _repeat(func: Callable[[Any], Any], items: Iterable[Any]) -> list[_Wrapped]:
    return [_Wrapped(func, item) for item in items]


def _call(wrapped: _Wrapped) -> Any:
    return wrapped.func(wrapped.item)


def _probe(distributed: Any, address: str, timeout: float) -> None:
    """Open and close one connection to ``address``; ``InputError`` when that fails within ``timeout``."""
    failure: list[BaseException] = []

    async def probe() -> None:
        comm = await distributed.comm.connect(address, timeout=timeout)
        await comm.close()

    def run() -> None:
        try:
            asyncio.run(probe())
        except BaseException as exc:  # noqa: BLE001  (reported in the calling thread)
            failure.append(exc)

    # A thread of its own: the caller may already run an event loop (a notebook).
    thread = threading.Thread(target=run, name="parakin-dask-probe", daemon=True)
    thread.start()
    thread.join(timeout + 5.0)
    if thread.is_alive():
        raise InputError(f"cannot reach the Dask scheduler at {address!r} within {timeout:g} s")
    if failure:
        exc = failure[0]
        if isinstance(exc, (OSError, TimeoutError, ValueError)):
            raise InputError(f"cannot reach the Dask scheduler at {address!r} within {timeout:g} s ({exc})") from exc
        raise exc
