"""Small timing helpers for benchmarks: they measure and report, they never pass or fail."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np


def latency_us(fn: Callable[[], object], repeats: int = 2000, warmup: int = 500) -> dict[str, float]:
    """Call ``fn`` ``repeats`` times; return median, p99 and min of one call in microseconds."""
    for _ in range(warmup):
        fn()
    t = np.empty(repeats)
    clock = time.perf_counter_ns
    for i in range(repeats):
        t0 = clock()
        fn()
        t[i] = clock() - t0
    t /= 1e3
    return {"median_us": float(np.median(t)), "p99_us": float(np.percentile(t, 99)), "min_us": float(t.min()),
            "repeats": repeats}


def wall_s(fn: Callable[[], object], repeats: int = 1) -> dict[str, float]:
    """Best and median wall time of ``repeats`` calls, in seconds."""
    t = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return {"best_s": float(min(t)), "median_s": float(np.median(t)), "repeats": repeats}


def target(value: float, limit: float, unit: str = "", at_least: bool = False) -> str:
    """``(target <= 2 ms: met)`` or ``(target <= 2 ms: MISSED)``, for a figure against its goal
    (``at_least``: the goal is a floor, e.g. a rate)."""
    met = value >= limit if at_least else value <= limit
    return f"(target {'>=' if at_least else '<='} {limit:g}{' ' + unit if unit else ''}: {'met' if met else 'MISSED'})"
