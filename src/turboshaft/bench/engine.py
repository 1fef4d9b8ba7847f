"""``turboshaft bench engine``: the engine's figures compiled and interpreted, side by side.

Figures (median and p99): one gas-path pass as a solve iterates it (the compiled kernel,
``pass_kernels.gas_path_kernel``) and as a Python caller gets it (``gas_path(full=False)``),
a warm-started trim (from the solution at a 1 % different load), a cold trim (fresh engine,
default start), one 50 ms transient step (Heun with the heat sink; Euler; Heun without the
heat sink); and the wall time of the 121 x 64 grid on all cores with the serial time its
points took (their ratio is the speed-up measured in the same run). Each figure is measured
twice in the same run: here with the compiled core, and in a child process that runs the same
source as Python (``NUMBA_DISABLE_JIT=1``); the table gives both and their ratio. Targets
(issue #37): a pass <= 3 us, a warm trim <= 60 us, a step <= 20 us. Nothing is asserted.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np

from turboshaft.bench.timing import target
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.pass_kernels import NB, NF, gas_path_kernel
from turboshaft.jit import COMPILED
from turboshaft.training import grid as engine_grid

#: the figures of one measurement, in the table's order: (key, label)
FIGURES = (("pass_kernel", "one gas-path pass (kernel)"), ("gas_path_pass", "one gas-path pass (Python call)"),
           ("warm_trim", "warm trim"), ("cold_trim", "cold trim"), ("transient_step_50ms", "50 ms step, Heun"),
           ("transient_step_50ms_euler", "50 ms step, Euler"),
           ("transient_step_50ms_no_heat_sink", "50 ms step, Heun, no heat sink"))
#: issue #37's targets [us]
TARGETS_US = {"pass_kernel": 3.0, "warm_trim": 60.0, "transient_step_50ms": 20.0}


def _stats(samples_s: list[float]) -> dict:
    a = np.asarray(samples_s) * 1e6
    return {"median_us": float(np.median(a)), "p99_us": float(np.percentile(a, 99)), "n": len(a)}


def measure(repeats: int = 300, log=print) -> dict:
    """The engine's figures with the core as this process runs it (compiled, or interpreted
    under ``NUMBA_DISABLE_JIT=1``)."""
    cond = FlightCondition(300.0, 25.0)
    eng = TurboshaftEngine()
    base = eng.trim(cond, power=400e3)
    rng = np.random.default_rng(0)
    x0 = eng.solver.last_x.copy()

    log(f"single gas-path passes ({repeats * 3}), kernel and Python call ...")
    f, b, r = np.empty(NF), np.empty(NB), np.empty(4)
    maps, code, hl = eng.maps.packed, eng.gas.code, eng.health.values
    kernel, passes = [], []
    for i in range(repeats * 3):
        t0 = time.perf_counter()
        gas_path_kernel(maps, code, hl, cond.T2, cond.p2, cond.p0, x0[0] * (1 + 1e-9 * i), x0[1], x0[2], x0[3],
                        100.0, 400e3, 0.0, 0.0, eng.solver.warm, f, b, r)
        kernel.append(time.perf_counter() - t0)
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

    log(f"cold trims ({max(repeats // 3, 10)}) ...")
    cold = []
    for _ in range(max(repeats // 3, 10)):
        H, V = rng.choice(engine_grid.ALTITUDES), rng.choice(engine_grid.SPEEDS)
        c = FlightCondition(float(H), float(V))
        t0 = time.perf_counter()
        TurboshaftEngine().trim(c, power=float(rng.uniform(330e3, 600e3)))
        cold.append(time.perf_counter() - t0)

    unit = float(np.median(kernel))
    out = {"compiled": COMPILED, "pass_kernel": _stats(kernel), "gas_path_pass": _stats(passes),
           "warm_trim": _stats(warm), "cold_trim": _stats(cold)}
    out["warm_trim"]["in_passes"] = float(np.median(warm)) / unit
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
                    "in_passes": float(np.median(steps)) / unit}
    return out


def _interpreted(repeats: int, log) -> dict:
    """:func:`measure` in a child process running the same source as Python."""
    log("the same, interpreted (NUMBA_DISABLE_JIT=1, a child process) ...")
    code = ("import json, sys; from turboshaft.bench.engine import measure; "
            f"print(json.dumps(measure({repeats}, log=lambda m: print(m, file=sys.stderr))))")
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=3600)
    if done.returncode != 0:
        raise RuntimeError(f"the interpreted measurement failed: {done.stderr[-1000:]}")
    return json.loads(done.stdout)


def run(repeats: int = 300, grid: bool = True, interpreted: bool = True, log=print) -> dict:
    out = {"compiled": measure(repeats, log)}
    if interpreted:
        out["interpreted"] = _interpreted(repeats, log)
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
    c, i = r["compiled"], r.get("interpreted")
    head = f"  {'':34s} {'compiled':>20s}" + (f" {'interpreted':>22s} {'ratio':>7s}" if i else "")
    lines = ["engine benchmark (median / p99 in us; the same run: compiled, and the same source interpreted)", head]
    for key, label in FIGURES:
        a = c[key]
        row = f"  {label:34s} {a['median_us']:9.1f} / {a['p99_us']:8.1f}"
        if i:
            z = i[key]
            row += f"   {z['median_us']:9.1f} / {z['p99_us']:8.1f}   {z['median_us'] / a['median_us']:6.1f}x"
        if key in TARGETS_US:
            row += f"   {target(a['median_us'], TARGETS_US[key], 'us')}"
        lines.append(row)
    h = c["transient_step_50ms"]
    lines.append(f"  in passes (compiled): warm trim {c['warm_trim']['in_passes']:.1f}, Heun step {h['in_passes']:.1f} "
                 f"({h['gas_path_passes_per_step']:.1f} gas-path passes a step); the heat sink costs "
                 f"{h['median_us'] / c['transient_step_50ms_no_heat_sink']['median_us']:.2f} x")
    if "grid" in r:
        g = r["grid"]
        lines.append(f"  grid {g['points']} points: {g['wall_s']:.1f} s on {g['workers']} processes {target(g['wall_s'], 60.0, 's')}, "
                     f"serial solve time {g['serial_solve_s']:.1f} s, speed-up {g['speedup']:.2f}; "
                     f"converged {g['converged']}, failed {g['failed']}, mean {g['iterations_mean']:.2f} / max "
                     f"{g['iterations_max']} Newton iterations")
    return "\n".join(lines)
