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


def _probe(address: str, timeout: float) -> None:
    """Refuse in ``timeout`` [s] an address where no Dask scheduler listens. A scheduler speaks
    first (its handshake, the moment a connection opens); an HTTP server, the dashboard's port
    or anything else waits for a request, and Dask's own connect then hung for minutes whatever
    its timeout. Only plain ``tcp://`` addresses are probed (TLS and in-process ones are not)."""
    import socket
    from urllib.parse import urlsplit

    if not address.startswith("tcp://"):
        return
    u = urlsplit(address)
    if u.hostname is None or u.port is None:
        raise ValueError(f"a scheduler address is tcp://HOST:PORT, got {address!r}")
    try:
        with socket.create_connection((u.hostname, u.port), timeout=timeout) as sock:
            sock.settimeout(timeout)
            first = sock.recv(16)
    except TimeoutError:
        raise ConnectionError(f"{address} accepted the connection but said nothing for {timeout:g} s: not a Dask "
                              "scheduler (an HTTP server? the dashboard listens on 8787, the scheduler on "
                              "8786)") from None
    except OSError as exc:
        raise ConnectionError(f"cannot reach the Dask scheduler at {address}: {exc.strerror or exc}") from None
    if not first:
        raise ConnectionError(f"{address} closed the connection without a word: not a Dask scheduler")
    if first.startswith((b"HTTP", b"SSH-", b"<")):
        raise ConnectionError(f"{address} is not a Dask scheduler (it answered {first[:12]!r} to a new connection)")


CONNECT_TIMEOUT = 10.0   # [s] for a scheduler to answer a new connection (--scheduler-timeout)
WORKER_TIMEOUT = 30.0    # [s] for a scheduler without workers to get one


class DaskExecutor:
    """The tasks on a Dask cluster: an existing one at ``address``, or ``cluster`` (owned)."""

    def __init__(self, address: str | None = None, cluster=None, log=print, connect_timeout: float = CONNECT_TIMEOUT,
                 worker_timeout: float = WORKER_TIMEOUT):
        try:
            from distributed import Client
        except ImportError as exc:   # the 'study' extra
            raise RuntimeError("Dask is not installed: pip install 'turboshaft[study]'") from exc
        if (address is None) == (cluster is None):
            raise ValueError("give a scheduler address or a cluster, not both or neither")
        self.cluster = cluster
        if address is not None:
            _probe(address, connect_timeout)
        try:
            self.client = Client(address or cluster, timeout=connect_timeout)
        except (OSError, TimeoutError) as exc:
            raise ConnectionError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        self.log = log
        if address is not None:
            self._wait_for_workers(address, worker_timeout)

    def _wait_for_workers(self, address: str, timeout: float) -> None:
        """A scheduler with no worker would take the tasks and never run them: wait up to
        ``timeout`` [s] for one, saying so, then refuse."""
        if self.workers():
            return
        self.log(f"the Dask scheduler at {address} has no worker yet: waiting up to {timeout:g} s for one "
                 f"(dask worker {address})")
        try:
            self.client.wait_for_workers(1, timeout=timeout)
        except (TimeoutError, OSError):
            self.client.close()
            raise ConnectionError(f"the Dask scheduler at {address} has no worker after {timeout:g} s: start one "
                                  f"with 'dask worker {address}' (nothing was run)") from None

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


def make_executor(scheduler: str | None = None, workers: int | None = None, serial: bool = False, log=print,
                  timeout: float = CONNECT_TIMEOUT):
    """The executor a command line asks for: ``serial``, a scheduler address (``timeout`` [s] for
    it to answer), or a local cluster."""
    if serial:
        return SerialExecutor()
    if scheduler:
        return DaskExecutor(address=scheduler, log=log, connect_timeout=timeout)
    return LocalDaskExecutor(workers, log=log)


def executor_for(scheduler: str | None = None, workers: int | None = None, log=print,
                 timeout: float = CONNECT_TIMEOUT):
    """A Dask executor when a scheduler or a worker count is given, else None (the caller's
    default: its own local processes)."""
    if scheduler or workers:
        return make_executor(scheduler, workers, log=log, timeout=timeout)
    return None
