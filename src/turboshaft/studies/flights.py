"""Flying any flight: a scenario flown by the host plant once per sensor seed, every method run on
the same frames (:func:`.cases.simulate`, :func:`.cases.evaluate`) and judged by
:mod:`turboshaft.evaluation.flights` (windows, and the onboard model frame by frame)."""

from __future__ import annotations

import numpy as np

from turboshaft.control.scenario import Scenario, flight_names, get
from turboshaft.evaluation.faults import judge_run
from turboshaft.evaluation.flights import judge, summarize
from turboshaft.studies.cases import PlantRun, evaluate, simulate


def fly(scenario: Scenario, method: str, model=None, seed: int = 0, record: bool = False,
        run: PlantRun | None = None, onboard: str | None = None) -> dict:
    """Fly ``scenario`` with sensor seed ``seed`` (or judge a given plant ``run``) and judge
    ``method`` on it (its onboard model solved as ``onboard`` says: None, the method's default);
    with ``record``, the time histories under ``history``."""
    run = run or simulate(scenario, seed)
    r = evaluate(run, method, model, record=True, onboard=onboard)
    h = r["history"]
    out = judge(run, np.array(h["D_est"]), np.array(h["HPP"], float), np.array(h["SMC"], float),
                np.array(h["valid"], bool))
    out.update(method=method, outside=r["outside"], compute_us_median=r["compute_us_median"],
               frames_outside_envelope=r["frames_outside_envelope"], refused_frames=r["refused_frames"])
    out["faults"] = judge_run(run, h)
    out["held_frames"] = int(sum(h["held"]))
    if record:
        out["history"] = {**h, "D_true": run.D_r.tolist(), "power_r": run.power_r.tolist()}
    return out


def fly_seeds(scenario: Scenario, method: str, seeds, model=None, record_first: bool = False) -> dict:
    """``scenario`` with every seed of ``seeds``: ``runs`` and their ``summary``."""
    from turboshaft.training.baselines import build

    seeds = list(seeds)
    model = model if model is not None else build(method)
    runs = [fly(scenario, method, model, s, record=record_first and i == 0) for i, s in enumerate(seeds)]
    return {"name": scenario.name, "method": method, "seeds": seeds, "runs": runs, "summary": summarize(runs)}


def fly_all(flown: list[Scenario], methods, seeds: range, model_file: str | None = None,
            onboard: str | None = None, record_first: bool = False, log=print) -> list[dict]:
    """Every flight of ``flown`` with every method and seed (each seed's plant run shared by the
    methods): one object per (flight, method) with its ``runs`` and ``summary``; with
    ``record_first`` the first seed's run keeps its time histories."""
    from turboshaft.evaluation.flights import windows
    from turboshaft.parallel.progress import Progress
    from turboshaft.studies.cases import outside_paper_ranges
    from turboshaft.training.baselines import build

    models = {m: build(m, model_file, log=log) for m in methods}
    grouped = []
    # progress with the time left, weighted by the flights' durations (a run costs its frames)
    bar = Progress(round(sum(sc.duration for sc in flown) * len(seeds) * len(methods)), "flights", log=log,
                   every=10.0, unit="s flown")
    for sc in flown:
        for w in outside_paper_ranges(sc.altitude, sc.speed, {}):
            log(f"note: {sc.name}: {w}")
        log(f"flying {sc.name} ({sc.duration:.0f} s; windows " + (", ".join(f"{a:g}-{b:g}" for a, b in windows(sc))
                                                                 or "none")
            + f") x {len(seeds)} seed(s), methods {', '.join(methods)} ...")
        runs = {m: [] for m in methods}
        for s in seeds:
            run = simulate(sc, s)
            for m in methods:
                runs[m].append(fly(sc, m, models[m], s, record=record_first and s == seeds[0], run=run,
                                   onboard=onboard))
                bar.advance(round(sc.duration))
        grouped += [{"name": sc.name, "method": m, "seeds": list(seeds), "runs": runs[m],
                     "summary": summarize(runs[m])} for m in methods]
    return grouped


def suite() -> list[Scenario]:
    """The built-in flight suite (``turboshaft/data/flights``)."""
    return [get(n) for n in flight_names()]
