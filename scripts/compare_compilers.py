"""Which compiler for the engine core: one piece of the gas-path pass (the gas-generator
turbine, report gas: theta, the choked capacity, a PCHIP look-up of f7, the enthalpy drop and
the exit temperature) in Numba, JAX and CasADi: build time and the cost of one call from Python
(docs/design/compiled-core.md).

    .venv/bin/python scripts/compare_compilers.py numba --table build/f7.npy   # writes the table
    OTHER_VENV/bin/python scripts/compare_compilers.py jax --table build/f7.npy
    OTHER_VENV/bin/python scripts/compare_compilers.py casadi --table build/f7.npy

(JAX and CasADi are not the project's dependencies: install them in a venv of their own with
numpy; the table is f7's packed array, written by the Numba run.)
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

KTH1, KTH2 = 0.0018326 / (5 / 9), 0.0856           # 1/K, 1 (Table A.1)
KWGT = 0.0876 * 0.45359237 / 6894.757               # kg/(s Pa)
R, B = 5 / 9, 2326.0                                # K per degR, J/kg per Btu/lbm
POINT = (1300.0, 1.0e6, 3.0e5, 0.0, 0.0)            # T41 [K], p41, p44 [Pa], two health modifiers


def per_call_us(f, *args, n: int = 20000) -> float:
    f(*args)
    t0 = time.perf_counter()
    for _ in range(n):
        f(*args)
    return (time.perf_counter() - t0) / n * 1e6


def numba_figures(table: Path) -> str:
    t0 = time.perf_counter()
    import numba

    from turboshaft.engine.maps import M_F7, load_t700_maps
    from turboshaft.engine.turbines import gg_turbine_kernel

    maps = load_t700_maps()
    packed = maps.packed
    table.parent.mkdir(parents=True, exist_ok=True)
    np.save(table, packed[int(packed[M_F7]):int(packed[M_F7 + 1])])
    hl = (0.0,) * 6             # Health.values
    T41, p41, p44, _, _ = POINT
    gg_turbine_kernel(T41, p41, 0.0, p44, hl, packed, 0, 0.0)
    build = time.perf_counter() - t0
    us = per_call_us(gg_turbine_kernel, T41, p41, 0.0, p44, hl, packed, 0, 0.0)
    return f"numba {numba.__version__}: import and load from the cache {build:.2f} s, one call {us:.2f} us"


def jax_figures(xs: np.ndarray, c: np.ndarray) -> str:
    import jax
    import jax.numpy as jnp

    jax.config.update("jax_enable_x64", True)
    XS, C, n = jnp.asarray(xs), jnp.asarray(c), len(c)

    def gg(T41, p41, p44, d_flow, d_eff):
        th = KTH1 * T41 + KTH2
        cap = KWGT * (1 + d_flow) * p41 / jnp.sqrt(th)
        pr = p44 / p41
        i = jnp.clip(jnp.searchsorted(XS, pr, side="right") - 1, 0, n - 1)
        t = pr - XS[i]
        a, b, cc, d = C[i]
        dh = th * (((a * t + b) * t + cc) * t + d) * (1 + d_eff)
        h41 = (0.3010 * T41 / R - 86.905) * B
        return cap, dh, (3.322 * (h41 - dh) / B + 288.7) * R

    t0 = time.perf_counter()
    f = jax.jit(gg)
    jax.block_until_ready(f(*POINT))
    build = time.perf_counter() - t0
    us = per_call_us(lambda *a: jax.block_until_ready(f(*a)), *POINT)
    return f"jax {jax.__version__}: jit {build:.2f} s, one call {us:.1f} us"


def casadi_figures(xs: np.ndarray, c: np.ndarray) -> str:
    import casadi as ca

    T41, p41, p44, d_flow, d_eff = (ca.SX.sym(s) for s in ("T41", "p41", "p44", "d_flow", "d_eff"))
    th = KTH1 * T41 + KTH2
    cap = KWGT * (1 + d_flow) * p41 / ca.sqrt(th)
    pr = p44 / p41
    n = len(c)
    value = 0
    for i in range(n):        # CasADi has no table search: one if_else per segment
        t = pr - xs[i]
        seg = ((c[i, 0] * t + c[i, 1]) * t + c[i, 2]) * t + c[i, 3]
        inside = (pr < xs[1] if i == 0 else pr >= xs[i] if i == n - 1
                  else ca.logic_and(pr >= xs[i], pr < xs[i + 1]))
        value = value + ca.if_else(inside, seg, 0)
    dh = th * value * (1 + d_eff)
    h41 = (0.3010 * T41 / R - 86.905) * B
    t0 = time.perf_counter()
    F = ca.Function("gg", [T41, p41, p44, d_flow, d_eff], [cap, dh, (3.322 * (h41 - dh) / B + 288.7) * R])
    build = time.perf_counter() - t0
    us = per_call_us(F, *POINT)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        F.generate("gg_gen.c", {"with_header": False})
        Path("gg_gen.c").rename(Path(tmp) / "gg_gen.c")
        so = Path(tmp) / "gg_gen.so"
        subprocess.run(["gcc", "-O2", "-shared", "-fPIC", str(Path(tmp) / "gg_gen.c"), "-o", str(so)], check=True)
        G = ca.external("gg", str(so))
        built = time.perf_counter() - t0
        ug = per_call_us(G, *POINT)
    return (f"casadi {ca.__version__}: SX function {build * 1e3:.1f} ms, one call {us:.1f} us; C generated and "
            f"compiled {built:.2f} s, one call {ug:.1f} us")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("compiler", choices=("numba", "jax", "casadi"))
    ap.add_argument("--table", type=Path, default=Path("build/f7.npy"), help="f7's packed table (numba writes it)")
    a = ap.parse_args()
    if a.compiler == "numba":
        print(numba_figures(a.table))
        return
    p = np.load(a.table)
    n = int(p[0])
    xs, c = p[7:8 + n], p[8 + n:8 + 5 * n].reshape(n, 4)
    print(jax_figures(xs, c) if a.compiler == "jax" else casadi_figures(xs, c))


if __name__ == "__main__":
    main()
