"""``turboshaft bench plant``: real-time factor of the host plant (simulated seconds per wall
second, one core), for both engine integrators, on the paper's Fig. 7 case and the
acceleration manoeuvre. Target: at least 2,000 (issue 37; the first plant's issue asked for
100). Also the share of a frame spent in the engine step, measured in the same run."""

from __future__ import annotations

import time

from turboshaft.bench.timing import target
from turboshaft.control.scenario import get
from turboshaft.plant import Plant
from turboshaft.sensors import SensorModel


def run(log=print) -> dict:
    out = {}
    for method in ("heun", "euler"):
        for name in ("fig7", "accel"):
            log(f"{name} with {method} ...")
            p = Plant(get(name), SensorModel(seed=0), method=method)
            spent = [0.0]

            def timed(*a, _step=p.transient.step, _spent=spent, **kw):
                t0 = time.perf_counter()
                r = _step(*a, **kw)
                _spent[0] += time.perf_counter() - t0
                return r

            p.transient.step = timed
            t0 = time.perf_counter()
            frames = sum(1 for _ in p.run())
            wall = time.perf_counter() - t0
            out[f"{name}_{method}"] = {"simulated_s": p.t, "wall_s": wall, "real_time_factor": p.t / wall,
                                       "frames": frames, "frame_ms": 1e3 * wall / frames,
                                       "engine_share": spent[0] / wall}
    return out


def format_table(r: dict) -> str:
    lines = ["plant benchmark (one core, 50 ms frames, sensors on)",
             f"  {'case':<14}{'RTF':>8}{'ms/frame':>10}{'engine share':>14}"]
    for k, v in r.items():
        lines.append(f"  {k:<14}{v['real_time_factor']:8.0f}{v['frame_ms']:10.3f}{100 * v['engine_share']:13.0f}%   "
                     f"{target(v['real_time_factor'], 2000, 'real-time factor', at_least=True)}")
    return "\n".join(lines)
