"""``turboshaft bench study``: cases per second serially and on a local Dask cluster, the
scheduling overhead per case and the peak memory of each worker.

The same study units (one plant run, every method judged on it) run first in this process,
then on a ``LocalCluster`` of ``--workers`` single-threaded worker processes started for the
purpose (its start-up is timed apart). Overhead per case = (cluster wall time x workers - the
sum of the units' own compute times, measured inside them) / units: what scheduling,
serialization and idle workers cost. The baseline, measured in the same run: the same units on
as many plain worker processes (``concurrent.futures``), i.e. what the machine's cores allow
with no scheduler at all. Figures only; nothing is asserted.
"""

from __future__ import annotations

import time


def _peak_rss_mib() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _unit(args):
    from turboshaft.studies.study import run_unit

    return run_unit(*args)


def run(n_cases: int = 16, methods=("mrr", "ekf"), workers: int = 2, duration: float = 20.0, log=print) -> dict:
    from turboshaft.parallel.executor import LocalDaskExecutor
    from turboshaft.studies.study import StudySpec, design, run_unit
    from turboshaft.training.baselines import build

    spec = StudySpec(n_cases=n_cases, methods=tuple(methods), seeds=1, duration=duration)
    units = [(c, 0, spec.methods, spec.duration) for c in design(spec)]
    for m in spec.methods:
        build(m, log=log)
    run_unit(*units[0])                                  # warm-up: estimators built, imports done
    log(f"serial: {len(units)} cases x {len(spec.methods)} methods in this process ...")
    t0 = time.perf_counter()
    serial = [run_unit(*u) for u in units]
    t_serial = time.perf_counter() - t0
    log(f"baseline: the same cases on {workers} plain worker processes (concurrent.futures, no Dask) ...")
    from turboshaft.parallel.workers import process_pool

    with process_pool(workers, spawn=True) as pool:
        list(pool.map(_unit, units[:workers]))                 # warm-up of each process, not timed
        t0 = time.perf_counter()
        list(pool.map(_unit, units))
        t_pool = time.perf_counter() - t0
    log(f"local Dask cluster of {workers} workers ...")
    t0 = time.perf_counter()
    ex = LocalDaskExecutor(workers, log=log)
    t_start = time.perf_counter() - t0
    try:
        list(ex.map_unordered(run_unit, units[:workers]))   # warm-up of each worker, not timed
        t0 = time.perf_counter()
        rows = list(ex.map_unordered(run_unit, units))
        t_cluster = time.perf_counter() - t0
        rss = ex.client.run(_peak_rss_mib)
    finally:
        ex.close()
    compute = sum(r[0]["unit_wall_s"] for r in rows)
    overhead = (t_cluster * workers - compute) / len(units)
    return {
        "cases": len(units), "methods": list(spec.methods), "duration_s": duration, "workers": workers,
        "serial_cases_per_s": len(units) / t_serial, "cluster_cases_per_s": len(units) / t_cluster,
        "speedup": t_serial / t_cluster, "cluster_start_s": t_start,
        "pool_cases_per_s": len(units) / t_pool, "pool_speedup": t_serial / t_pool,
        "cluster_vs_pool": t_pool / t_cluster,
        "mean_case_compute_s": compute / len(units), "serial_mean_case_s": t_serial / len(units),
        "overhead_per_case_ms": overhead * 1e3, "overhead_pct": 100.0 * overhead / (compute / len(units)),
        "worker_peak_rss_mib": sorted(rss.values()), "client_peak_rss_mib": _peak_rss_mib(),
        "same_results": all(a[0]["E1_max_pct"] == b[0]["E1_max_pct"] for a, b in
                            zip(serial, sorted(rows, key=lambda r: r[0]["case_id"]))),
    }


def format_table(r: dict) -> str:
    return "\n".join([
        f"study benchmark: {r['cases']} cases x {', '.join(r['methods'])}, {r['duration_s']:g} s each",
        f"  serial (this process):    {r['serial_cases_per_s']:.2f} cases/s ({r['serial_mean_case_s']:.2f} s a case)",
        f"  local cluster, {r['workers']} workers: {r['cluster_cases_per_s']:.2f} cases/s — speed-up "
        f"{r['speedup']:.2f}x (target >= 1.7x on 2 workers); start-up {r['cluster_start_s']:.1f} s, not counted",
        f"  baseline, {r['workers']} plain processes (no Dask): {r['pool_cases_per_s']:.2f} cases/s — speed-up "
        f"{r['pool_speedup']:.2f}x: what this machine's cores give; Dask / plain processes {r['cluster_vs_pool']:.2f}",
        f"  scheduling overhead: {r['overhead_per_case_ms']:.0f} ms a case = {r['overhead_pct']:.1f} % of its "
        f"{r['mean_case_compute_s']:.2f} s of computing (target < 5 %)",
        "  peak resident memory: workers " + ", ".join(f"{v:.0f}" for v in r["worker_peak_rss_mib"])
        + f" MiB, client {r['client_peak_rss_mib']:.0f} MiB; results equal to serial: {r['same_results']}",
    ])
