"""``turboshaft bench engine``: trim and transient timing, and the envelope x health grid.

Figures: median and p99 of a warm-started trim (from the solution at a 1 % different load),
a cold trim (fresh engine, default start), one 50 ms transient step (with the heat sink, and
without it as the same run's baseline), and the wall time of the
121 x 64 grid on all cores with the serial time its points took (their ratio is the speed-up
measured in the same run). Targets (issue): warm trim <= 2 ms, transient step <= 0.5 ms,
grid <= 60 s. Nothing is asserted.
"""

from __future__ import annotations

import os
import time

import numpy as np

from turboshaft.bench.timing import target
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.training import grid as engine_grid


def _stats(samples_s: list[float]) -> dict:
    a = np.asarray(samples_s) * 1e3
    return {"median_ms": float(np.median(a)), "p99_ms": float(np.percentile(a, 99)), "n": len(a)}


def run(repeats: int = 300, grid: bool = True, log=print) -> dict:
    cond = FlightCondition(300.0, 25.0)
    eng = TurboshaftEngine()
    base = eng.trim(cond, power=400e3)
    rng = np.random.default_rng(0)

    log(f"single gas-path passes ({repeats * 3}), the unit the other figures are compared with ...")
    x0 = eng.solver.last_x.copy()
    passes = []
    for i in range(repeats * 3):
        t0 = time.perf_counter()
        eng.gas_path(cond, x0[0] * (1 + 1e-9 * i), x0[1], x0[2], x0[3], 100.0, 400e3, full=False)
        passes.append(time.perf_counter() - t0)

    log(f"warm trims ({repeats}) ...")
    warm = []
    for _ in range(repeats):
        x = eng.solver.last_x.copy()
        p = 400e3 * (1.0 + 0.01 * rng.choice([-1.0, 1.0]))
        t0 = time.perf_counter()
        eng.trim(cond, power=p, guess=x)
        warm.append(time.perf_counter() - t0)
        eng.solver.last_x = x

    log(f"cold trims ({repeats // 3}) ...")
    cold = []
    for _ in range(max(repeats // 3, 10)):
        H, V = rng.choice(engine_grid.ALTITUDES), rng.choice(engine_grid.SPEEDS)
        c = FlightCondition(float(H), float(V))
        t0 = time.perf_counter()
        TurboshaftEngine().trim(c, power=float(rng.uniform(330e3, 600e3)))
        cold.append(time.perf_counter() - t0)

    unit = float(np.median(passes))
    out = {"gas_path_pass": _stats(passes), "warm_trim": _stats(warm), "cold_trim": _stats(cold),
           "ratio_cold_over_warm": float(np.median(cold) / np.median(warm)),
           "warm_trim_in_passes": float(np.median(warm)) / unit, "cold_trim_in_passes": float(np.median(cold)) / unit}
    for method, hs, key in (("heun", True, "transient_step_50ms"), ("euler", True, "transient_step_50ms_euler"),
                            ("heun", False, "transient_step_50ms_no_heat_sink")):
        log(f"transient steps of 50 ms, {method}{'' if hs else ', no heat sink'} ({repeats * 2}) ...")
        tr = EngineTransient(eng, base, cond, J_load=0.8, method=method, heat_sink=hs)
        steps = []
        for i in range(repeats * 2):
            wf = base.Wf * (1.0 + 0.03 * np.sin(2 * np.pi * i * 0.05 / 4.0))
            t0 = time.perf_counter()
            tr.step(0.05, wf, base.torque)
            steps.append(time.perf_counter() - t0)
        out[key] = {**_stats(steps), "gas_path_passes_per_step": tr.n_eval / len(steps),
                    "time_in_passes": float(np.median(steps)) / unit}
    if grid:
        workers = os.cpu_count() or 1
        log(f"grid: {len(engine_grid.ALTITUDES) * len(engine_grid.SPEEDS)} conditions x "
            f"{len(engine_grid.HEALTH_GRID)} health on {workers} processes ...")
        t0 = time.perf_counter()
        pts = engine_grid.solve_grid(workers=workers,
                                     progress=lambda i, n: log(f"  {i}/{n} conditions") if i % 20 == 0 or i == n else None)
        wall = time.perf_counter() - t0
        serial = sum(p.seconds for p in pts)
        out["grid"] = {"wall_s": wall, "workers": workers, "serial_solve_s": serial,
                       "speedup": serial / wall, **engine_grid.summary(pts)}
    return out


def format_table(r: dict) -> str:
    lines = ["engine benchmark (median / p99; 'passes' = multiples of one gas-path pass timed in the same run)",
             f"  one gas-path pass    {r['gas_path_pass']['median_ms'] * 1e3:8.1f} / {r['gas_path_pass']['p99_ms'] * 1e3:8.1f} us",
             f"  warm trim            {r['warm_trim']['median_ms']:8.3f} / {r['warm_trim']['p99_ms']:8.3f} ms   "
             f"{target(r['warm_trim']['median_ms'], 2.0, 'ms')}",
             f"  cold trim            {r['cold_trim']['median_ms']:8.3f} / {r['cold_trim']['p99_ms']:8.3f} ms",
             f"  50 ms transient step {r['transient_step_50ms']['median_ms']:8.3f} / {r['transient_step_50ms']['p99_ms']:8.3f} ms"
             f"   {target(r['transient_step_50ms']['median_ms'], 0.5, 'ms')} "
             f"(Heun, {r['transient_step_50ms']['gas_path_passes_per_step']:.1f} gas-path passes)",
             f"  ... Euler variant    {r['transient_step_50ms_euler']['median_ms']:8.3f} / "
             f"{r['transient_step_50ms_euler']['p99_ms']:8.3f} ms   "
             f"({r['transient_step_50ms_euler']['gas_path_passes_per_step']:.1f} gas-path passes)",
             f"  ... Heun, no heat sink {r['transient_step_50ms_no_heat_sink']['median_ms']:6.3f} / "
             f"{r['transient_step_50ms_no_heat_sink']['p99_ms']:8.3f} ms   (the heat sink costs "
             f"{r['transient_step_50ms']['median_ms'] / r['transient_step_50ms_no_heat_sink']['median_ms']:.2f} x)",
             f"  cold / warm          {r['ratio_cold_over_warm']:.2f}; warm trim = {r['warm_trim_in_passes']:.1f} passes, "
             f"Heun step = {r['transient_step_50ms']['time_in_passes']:.1f} passes, "
             f"Euler step = {r['transient_step_50ms_euler']['time_in_passes']:.1f} passes"]
    if "grid" in r:
        g = r["grid"]
        lines.append(f"  grid {g['points']} points: {g['wall_s']:.1f} s on {g['workers']} processes {target(g['wall_s'], 60.0, 's')}, "
                     f"serial solve time {g['serial_solve_s']:.1f} s, speed-up {g['speedup']:.2f}; "
                     f"converged {g['converged']}, failed {g['failed']}, mean {g['iterations_mean']:.2f} / max "
                     f"{g['iterations_max']} Newton iterations")
    return "\n".join(lines)
