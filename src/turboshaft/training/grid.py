"""Steady states of the engine over the paper's flight envelope and health grid.

H = 0..1000 m (step 100) x Vx = 0..50 m/s (step 5) x the paper's 64 health combinations
(D_com, D_gas in {0, -0.01, -0.02, -0.03}, D_pow in {0, 0.01, 0.02, 0.03}; section 3.4), each at
the power one engine delivers to the rotor there (``helicopter.required_power`` at the paper's
gross weight). Work is split by flight condition over worker processes (spawned, never
forked); within a condition the 64 trims warm-start from each other.
"""

from __future__ import annotations

import itertools
import os
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from turboshaft.parallel.workers import process_pool

ALTITUDES = tuple(float(h) for h in range(0, 1001, 100))
SPEEDS = tuple(float(v) for v in range(0, 51, 5))
D_COM = (0.0, -0.01, -0.02, -0.03)
D_GAS = (0.0, -0.01, -0.02, -0.03)
D_POW = (0.0, 0.01, 0.02, 0.03)
HEALTH_GRID = tuple(itertools.product(D_COM, D_GAS, D_POW))


@dataclass
class GridPoint:
    altitude: float
    speed: float
    health: tuple[float, float, float]
    power: float
    converged: bool
    iterations: int
    seconds: float
    state: dict | None
    error: str | None


def solve_condition(args: tuple[float, float, tuple]) -> list[GridPoint]:
    """All health combinations at one flight condition (runs in a worker process)."""
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.engine.health import Health
    from turboshaft.errors import TurboshaftError
    from turboshaft.helicopter.rotor import required_power

    H, V, healths = args
    cond = FlightCondition(H, V)
    power = required_power(H, V).per_engine
    out = []
    guess = None
    for dc, dg, dp in healths:
        eng = TurboshaftEngine(Health(D_com=dc, D_gas=dg, D_pow=dp))
        t0 = time.perf_counter()
        try:
            s = eng.trim(cond, power=power, guess=guess)
            guess = eng.solver.last_x
            out.append(GridPoint(H, V, (dc, dg, dp), power, True, s.iterations, time.perf_counter() - t0,
                                 s.as_dict(), None))
        except TurboshaftError as exc:
            out.append(GridPoint(H, V, (dc, dg, dp), power, False, -1, time.perf_counter() - t0, None, str(exc)))
    return out


def solve_grid(altitudes=ALTITUDES, speeds=SPEEDS, healths=HEALTH_GRID, workers: int | None = None,
               progress: Callable[[int, int], None] | None = None, executor=None) -> list[GridPoint]:
    """Trim every (altitude, speed, health) point, one flight condition per task: on
    ``executor`` (:mod:`.executor`: a Dask cluster, or serial) when given, else on ``workers``
    local processes (default: all cores). The points come in the same order either way."""
    jobs = [(H, V, tuple(healths)) for H in altitudes for V in speeds]
    if executor is not None:
        from turboshaft.parallel.executor import map_ordered

        return [p for part in map_ordered(executor, solve_condition, [(j,) for j in jobs], progress) for p in part]
    workers = workers or os.cpu_count() or 1
    results: list[GridPoint] = []
    if workers == 1:
        for i, job in enumerate(jobs):
            results.extend(solve_condition(job))
            if progress:
                progress(i + 1, len(jobs))
        return results
    with process_pool(workers, spawn=True) as pool:
        for i, part in enumerate(pool.map(solve_condition, jobs, chunksize=4)):
            results.extend(part)
            if progress:
                progress(i + 1, len(jobs))
    return results


def summary(points: list[GridPoint]) -> dict:
    ok = [p for p in points if p.converged]
    it = np.array([p.iterations for p in ok]) if ok else np.zeros(1)
    return {
        "points": len(points), "converged": len(ok), "failed": len(points) - len(ok),
        "iterations_mean": float(it.mean()), "iterations_max": int(it.max()),
        "with_map_warnings": sum(1 for p in ok if p.state["warnings"]),
        "failures": [f"H={p.altitude:.0f} Vx={p.speed:.0f} D={p.health}: {p.error}" for p in points if not p.converged][:10],
    }
