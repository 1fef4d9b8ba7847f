"""Progress of long runs: done / total, rate and time left, at most once a second."""

from __future__ import annotations

import time


def hms(seconds: float) -> str:
    """``m:ss`` (or ``h:mm:ss``) of a duration [s]."""
    seconds = max(0, int(round(seconds)))
    m, s = divmod(seconds, 60)
    h, m = divmod(m, 60)
    return f"{h:d}:{m:02d}:{s:02d}" if h else f"{m:d}:{s:02d}"


class Progress:
    """``advance()`` after each unit of work; lines go to ``log`` (None: silent)."""

    def __init__(self, total: int, label: str, log=print, every: float = 1.0, unit: str = "jobs"):
        self.total, self.label, self.log, self.every, self.unit = int(total), label, log, every, unit
        self.done_n = 0
        self.t0 = time.monotonic()
        self._last = -1e9

    def line(self) -> str:
        el = time.monotonic() - self.t0
        rate = self.done_n / el if el > 0 else 0.0
        left = (self.total - self.done_n) / rate if rate > 0 else float("nan")
        pct = 100.0 * self.done_n / self.total if self.total else 100.0
        eta = hms(left) if left == left else "?"
        return (f"{self.label}: {self.done_n}/{self.total} {self.unit} ({pct:3.0f} %), {rate:.2f}/s, "
                f"elapsed {hms(el)}, left {eta}")

    def advance(self, n: int = 1) -> None:
        self.done_n += n
        now = time.monotonic()
        if self.log is not None and (now - self._last >= self.every or self.done_n >= self.total):
            self._last = now
            self.log(self.line())

    def done(self) -> None:
        if self.log is not None and self.done_n < self.total:
            self.log(self.line())


def map_with_progress(fn, jobs, label: str, log=print, workers: int | None = None, every: float = 1.0,
                      unit: str = "jobs", chunksize: int = 1) -> list:
    """``fn`` over ``jobs``, results in order, on ``workers`` local processes (None: every core;
    1, or a single job: in this process), with a :class:`Progress` line at most every ``every``
    seconds (``log`` None: silent). ``fn`` must be picklable (a module-level function) when
    more than one process runs it."""
    import os

    from turboshaft.parallel.workers import process_pool

    jobs = list(jobs)
    workers = max(1, min(workers or os.cpu_count() or 1, len(jobs) or 1))
    progress = Progress(len(jobs), label, log=log, every=every, unit=unit)
    out = []
    if workers == 1:
        for j in jobs:
            out.append(fn(j))
            progress.advance()
    else:
        with process_pool(workers) as pool:
            for r in pool.map(fn, jobs, chunksize=chunksize):
                out.append(r)
                progress.advance()
    progress.done()
    return out
