"""``turboshaft bench plant``: real-time factor of the host plant (simulated seconds per wall
second, one core), for both engine integrators, on the paper's Fig. 7 case and the
acceleration manoeuvre. Target: at least 2,000 (issue 37; the first plant's issue asked for
100). The cases take turns for :data:`ROUNDS` rounds and each one's best round is its figure (a
shared machine's spells move one run by up to 1.5x; the spread of the rounds is printed
beside); then a pass with a timer around the engine step gives the share of a frame spent in it
(the timer's own cost kept out of the figure)."""

from __future__ import annotations

import time

from turboshaft.bench.timing import target
from turboshaft.control.scenario import get
from turboshaft.plant import Plant
from turboshaft.sensors import SensorModel

#: the cases: (scenario, integrator)
CASES = tuple((name, method) for method in ("heun", "euler") for name in ("fig7", "accel"))
#: rounds of every case, taking turns (the best of each kept)
ROUNDS = 3


def _plant(name: str, method: str) -> Plant:
    return Plant(get(name), SensorModel(seed=0), method=method)


def _engine_share(name: str, method: str) -> float:
    """The share of a run's wall time spent in the engine's step, with a timer around it."""
    p = _plant(name, method)
    spent = [0.0]

    def timed(*a, _step=p.transient.step, **kw):
        t0 = time.perf_counter()
        r = _step(*a, **kw)
        spent[0] += time.perf_counter() - t0
        return r

    p.transient.step = timed
    t0 = time.perf_counter()
    for _ in p.run():
        pass
    return spent[0] / (time.perf_counter() - t0)


def run(log=print, rounds: int = ROUNDS) -> dict:
    if rounds < 1:
        raise ValueError(f"rounds must be at least 1, got {rounds!r}")
    walls: dict[str, list[float]] = {f"{n}_{m}": [] for n, m in CASES}
    runs: dict[str, tuple[int, float]] = {}
    for r in range(rounds):
        log(f"round {r + 1} of {rounds}: " + ", ".join(f"{n} with {m}" for n, m in CASES) + " ...")
        for name, method in CASES:
            p = _plant(name, method)
            t0 = time.perf_counter()
            frames = sum(1 for _ in p.run())
            walls[f"{name}_{method}"].append(time.perf_counter() - t0)
            runs[f"{name}_{method}"] = (frames, p.t)
    log("the engine step's share, a pass with a timer around it ...")
    out = {}
    for name, method in CASES:
        key = f"{name}_{method}"
        (frames, simulated), wall = runs[key], min(walls[key])
        out[key] = {"simulated_s": simulated, "wall_s": wall, "real_time_factor": simulated / wall,
                    "real_time_factor_rounds": [simulated / w for w in walls[key]], "frames": frames,
                    "frame_ms": 1e3 * wall / frames, "engine_share": _engine_share(name, method)}
    return out


def format_table(r: dict) -> str:
    n = len(next(iter(r.values()))["real_time_factor_rounds"])
    lines = [f"plant benchmark (one core, 50 ms frames, sensors on; the best of {n} rounds, the cases taking turns)",
             f"  {'case':<14}{'RTF':>8}{'rounds':>14}{'ms/frame':>10}{'engine share':>14}"]
    for k, v in r.items():
        spread = v["real_time_factor_rounds"]
        lines.append(f"  {k:<14}{v['real_time_factor']:8.0f}{f'{min(spread):.0f}-{max(spread):.0f}':>14}"
                     f"{v['frame_ms']:10.3f}{100 * v['engine_share']:13.0f}%   "
                     f"{target(v['real_time_factor'], 2000, 'real-time factor', at_least=True)}")
    return "\n".join(lines)
