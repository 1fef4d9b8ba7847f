"""Where long batches of independent work run: in this process, or on Dask (``distributed``).

Every executor has ``map_unordered(fn, arg_tuples)`` — an iterator of ``fn(*args)`` results
in the order they finish — ``describe()`` and ``close()``. :class:`LocalDaskExecutor` starts a
``LocalCluster`` of one single-threaded worker process per core and closes it afterwards;
:class:`DaskExecutor` sends the work to an existing scheduler (``tcp://HOST:8786``: started with
``dask scheduler`` and ``dask worker tcp://HOST:8786`` on each machine). A worker lost mid-run
loses only its unfinished tasks: the scheduler runs them again elsewhere (up to Dask's
``distributed.scheduler.allowed-failures``, 3 by default). The functions sent must be importable
by the workers (module-level functions of this package: every worker needs turboshaft
installed, at the same version).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterable, Iterator


def _indexed(i: int, fn: Callable, args: tuple):
    return i, fn(*args)


def map_ordered(executor, fn: Callable, args: Iterable[tuple], progress: Callable[[int, int], None] | None = None
                ) -> list:
    """``[fn(*a) for a in args]`` on ``executor``, in the order of ``args``; ``progress(done,
    total)`` after each result (as they finish, in any order)."""
    args = list(args)
    out: list = [None] * len(args)
    for n, (i, r) in enumerate(executor.map_unordered(_indexed, [(i, fn, a) for i, a in enumerate(args)]), 1):
        out[i] = r
        if progress is not None:
            progress(n, len(args))
    return out


class SerialExecutor:
    """Everything in this process, in order (the reference a distributed run must equal)."""

    def map_unordered(self, fn: Callable, args: Iterable[tuple]) -> Iterator:
        for a in args:
            yield fn(*a)

    def describe(self) -> str:
        return "serial (this process)"

    def close(self) -> None:
        pass


class DaskExecutor:
    """The tasks on a Dask cluster: an existing one at ``address``, or ``cluster`` (owned)."""

    def __init__(self, address: str | None = None, cluster=None, log=print, connect_timeout: float = 10.0):
        try:
            from distributed import Client
        except ImportError as exc:   # the 'study' extra
            raise RuntimeError("Dask is not installed: pip install 'turboshaft[study]'") from exc
        if (address is None) == (cluster is None):
            raise ValueError("give a scheduler address or a cluster, not both or neither")
        self.cluster = cluster
        try:
            self.client = Client(address or cluster, timeout=connect_timeout)
        except (OSError, TimeoutError) as exc:
            raise ConnectionError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        self.log = log

    def workers(self) -> dict:
        return self.client.scheduler_info().get("workers", {})

    def worker_pids(self) -> dict[str, int]:
        return self.client.run(os.getpid)

    def map_unordered(self, fn: Callable, args: Iterable[tuple]) -> Iterator:
        from distributed import as_completed

        futures = [self.client.submit(fn, *a, pure=False) for a in args]
        try:
            for fut in as_completed(futures):
                result = fut.result()
                fut.release()
                yield result
        finally:
            self.client.cancel([f for f in futures if not f.done()])

    def describe(self) -> str:
        w = self.workers()
        threads = sum(int(v.get("nthreads", 1)) for v in w.values())
        where = "local cluster" if self.cluster is not None else f"scheduler {self.client.scheduler.address}"
        link = getattr(self.client, "dashboard_link", None)
        return f"Dask {where}, {len(w)} workers, {threads} threads" + (f" (dashboard {link})" if link else "")

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


class LocalDaskExecutor(DaskExecutor):
    """A ``LocalCluster`` of ``workers`` single-threaded worker processes (default: one per core)."""

    def __init__(self, workers: int | None = None, log=print):
        from distributed import LocalCluster

        n = max(1, workers or os.cpu_count() or 1)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=logging.ERROR)
        super().__init__(cluster=cluster, log=log)


def make_executor(scheduler: str | None = None, workers: int | None = None, serial: bool = False, log=print):
    """The executor a command line asks for: ``serial``, a scheduler address, or a local cluster."""
    if serial:
        return SerialExecutor()
    if scheduler:
        return DaskExecutor(address=scheduler, log=log)
    return LocalDaskExecutor(workers, log=log)


def executor_for(scheduler: str | None = None, workers: int | None = None, log=print):
    """A Dask executor when a scheduler or a worker count is given, else None (the caller's
    default: its own local processes)."""
    if scheduler or workers:
        return make_executor(scheduler, workers, log=log)
    return None
