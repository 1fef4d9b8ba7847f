"""The paper's case studies (section 4): the host plant with a deterioration at t = 5 s, the
adaptive model following it frame by frame, and the paper's figures of merit
(:mod:`.metrics`).

Per point and sensor seed (JSON keys): ``name``, ``H``, ``Vx``, ``method``, ``seed``,
``D_true``, ``D_est`` (mean of the last 5 s of the estimates that correct the onboard model),
``E1_max_pct`` (the paper's E1: relative to the true value, a true 0 against full scale 0.03),
``E1_pct`` (per deterioration), ``full_scale_err_pct`` (largest error against 0.03, not the
paper's E1), ``SMC_r``, ``SMC``, ``HPP_r``, ``HPP`` (truth and adaptive model, means of the last
5 s), ``E2_max_pct``, ``compute_us_median``, ``compute_us_p99`` (estimator time per frame),
``response_time_s`` (:func:`.metrics.response_time`), ``model_us_median`` (onboard-model solve
per frame), ``frames`` and ``filter`` (the adaptive loop's filter). The time histories (``record``) carry the
sensors' validation too: ``held`` (each frame: the estimate held, a fault suspected) and
``sensor_changes`` (each change of a channel's status: ``[t, channel, level, kind, bias]``,
:mod:`turboshaft.sensor_validation`), ``sensor_final`` (each channel's ``[level, kind, bias]`` in
the last frame), what :mod:`turboshaft.evaluation.faults` judges.

:func:`run_seeds` runs one point with K sensor-noise seeds and summarizes each figure by its
mean, spread and worst over the seeds: one seed cannot rank two methods.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from turboshaft.adaptive import AdaptiveModel, AdaptiveResult
from turboshaft.control.scenario import GROUPS, Scenario, get
from turboshaft.errors import MeasurementError
from turboshaft.estimation.interface import ESTIMATED
from turboshaft.evaluation import metrics
from turboshaft.plant import Plant
from turboshaft.sensors import SensorModel
from turboshaft.signals import DEFAULT_NOISE
from turboshaft.training.baselines import build, built

EVENT_TIME = 5.0
#: the deteriorations of the training grid (section 3.4): D_com, D_gas in [-0.03, 0], D_pow in [0, 0.03]
TRAINED_HEALTH = {"D_com": (-0.03, 0.0), "D_gas": (-0.03, 0.0), "D_pow": (0.0, 0.03)}


def outside_paper_ranges(H: float, Vx: float, health: dict) -> list[str]:
    """What of a case lies outside the estimators' training (flight envelope, the three
    trained deteriorations, any other deterioration): the estimates there are extrapolations."""
    from turboshaft.evaluation.paper import ENVELOPE

    out = []
    if not ENVELOPE["H"][0] <= H <= ENVELOPE["H"][1]:
        out.append(f"H = {H:g} m (trained {ENVELOPE['H'][0]:g}..{ENVELOPE['H'][1]:g} m)")
    if not ENVELOPE["Vx"][0] <= Vx <= ENVELOPE["Vx"][1]:
        out.append(f"Vx = {Vx:g} m/s (trained {ENVELOPE['Vx'][0]:g}..{ENVELOPE['Vx'][1]:g} m/s)")
    for k, v in health.items():
        lo, hi = TRAINED_HEALTH.get(k, (0.0, 0.0))
        if not lo - 1e-12 <= v <= hi + 1e-12:
            out.append(f"{k} = {v:g} (trained {lo:g}..{hi:g}" + (")" if k in TRAINED_HEALTH else
                                                                     "; not estimated at all)"))
    return out
#: the figures summarized over seeds
SUMMARIZED = ("E1_max_pct", "full_scale_err_pct", "E2_max_pct", "response_time_s", "compute_us_median")


def custom_scenario(name: str, H: float, Vx: float, health: dict, duration: float = 40.0, mass: float | None = None,
                    delta_T: float = 0.0, climb_rate: float = 0.0, event_time: float = EVENT_TIME,
                    description: str = "custom case") -> Scenario:
    """A case as the paper's: flight at ``H`` [m], ``Vx`` [m/s] with gross ``mass`` [kg] (None:
    the paper's) on a day ``delta_T`` [K] off ISA, climbing at ``climb_rate`` [m/s] from t = 0
    (negative: a descent), the deterioration ``health`` set at ``event_time`` [s]."""
    from turboshaft.control.scenario import Ramp
    from turboshaft.helicopter.rotor import PAPER_MASS

    if not duration >= event_time + metrics.STEADY_WINDOW - 1e-9:
        raise ValueError(f"a case of {duration:g} s: the deterioration is set at {event_time:g} s and the last "
                         f"{metrics.STEADY_WINDOW:g} s are judged, so it needs at least "
                         f"{event_time + metrics.STEADY_WINDOW:g} s")
    ramps = [Ramp(0.0, duration, "altitude", H + climb_rate * duration)] if climb_rate else []
    return Scenario(name=name, duration=duration, altitude=H, speed=Vx, description=description,
                    mass=PAPER_MASS if mass is None else mass, delta_T=delta_T, ramps=ramps,
                    health_events=[(event_time, dict(health))])


def scenarios(name: str) -> list[Scenario]:
    return [get(n) for n in GROUPS[name]] if name in GROUPS else [get(name)]


@dataclass
class PlantRun:
    """One closed-loop run of the host plant with one sensor seed: what every estimator is
    judged on (the estimators do not act on the plant, so one run serves them all)."""

    scenario: Scenario
    seed: int
    dt: float                         # frame period [s]
    t: np.ndarray                     # frame times [s]
    measurements: list                # the sensors' frames (signals.Measurements)
    SMC_r: np.ndarray                 # true stall margin [1]
    HPP_r: np.ndarray                 # power the rotor demands of one engine [W]
    Ng_r: np.ndarray                  # true spool speeds [%]
    Np_r: np.ndarray
    truth: np.ndarray                 # the deteriorations in force at the end, ESTIMATED order
    D_r: np.ndarray | None = None     # the deteriorations in force in each frame (frames x 3)
    power_r: np.ndarray | None = None  # the real engine's shaft power [W]
    H_r: np.ndarray | None = None     # flight condition of each frame: altitude [m]
    Vx_r: np.ndarray | None = None    # forward speed [m/s]


def simulate(scenario: Scenario, seed: int = 0, noise: dict | None = None) -> PlantRun:
    """Run the host plant of ``scenario`` with sensor seed ``seed``; ``noise``: sensors' standard
    deviations that differ from the contract's (:data:`turboshaft.signals.DEFAULT_NOISE`, each
    in its channel's unit), e.g. ``{"T2": 0.25}`` to ask what a better sensor buys."""
    plant = Plant(scenario, SensorModel(noise={**DEFAULT_NOISE, **(noise or {})}, seed=seed))
    frames = list(plant.run())
    col = lambda f: np.array([f(x) for x in frames])  # noqa: E731
    return PlantRun(scenario, seed, plant.dt, col(lambda x: x.t), [x.measurements for x in frames],
                    col(lambda x: x.state.SMC), col(lambda x: x.HPP), col(lambda x: x.state.Ng),
                    col(lambda x: x.state.Np), np.array([plant.health.as_dict()[k] for k in ESTIMATED]),
                    D_r=np.array([[x.state.health[k] for k in ESTIMATED] for x in frames]),
                    power_r=col(lambda x: x.state.power), H_r=col(lambda x: x.state.H), Vx_r=col(lambda x: x.state.Vx))


def evaluate(run: PlantRun, method: str = "mrr", model=None, record: bool = False,
             estimate_filter: str | None = None, onboard: str | None = None) -> dict:
    """The adaptive model of ``method`` over a plant run; returns the JSON object of the
    module's docstring (and the time histories when ``record``). ``onboard``: how its onboard
    model is solved (:data:`turboshaft.estimation.fuel.ONBOARD`; None: the method's default)."""
    scenario = run.scenario
    am = AdaptiveModel(model if model is not None else build(method), method=method,
                       estimate_filter=estimate_filter, onboard=onboard)
    est, raw, smc, hpp, comp, mod, ng, np_, valid, inside = [], [], [], [], [], [], [], [], [], []
    held, changes, status = [], [], {}
    refused = 0
    for ti, m in zip(run.t, run.measurements):
        try:
            r = am.update(m)
        except MeasurementError as exc:      # as the slave does: counted, the last estimate held
            refused += 1
            r = am.held(f"frame refused: {exc}") or _NOTHING_YET
        valid.append(r.valid)
        inside.append(r.in_envelope)
        est.append([r.health[k] for k in ESTIMATED])
        raw.append([r.raw[k] for k in ESTIMATED])
        smc.append(r.SMC), hpp.append(r.HPP), comp.append(r.compute_time), mod.append(r.model_time)
        ng.append(r.Ng), np_.append(r.Np)
        held.append(r.held)
        for c, st in r.sensors.items():          # the sensors' validation: each change of a channel's status
            if status.get(c, (0, "")) != (st.level, st.kind):
                status[c] = (st.level, st.kind)
                changes.append([float(ti), c, st.level, st.kind, float(st.bias)])
    t, est, truth = run.t, np.array(est), run.truth
    last = t > t[-1] - metrics.STEADY_WINDOW + 1e-9
    d_est = est[last].mean(axis=0)
    SMC, SMC_r = float(np.mean(np.array(smc)[last])), float(np.mean(run.SMC_r[last]))
    HPP, HPP_r = float(np.mean(np.array(hpp)[last])), float(np.mean(run.HPP_r[last]))
    comp_us = np.array(comp) * 1e6
    out = {
        "name": scenario.name, "H": scenario.altitude, "Vx": scenario.speed, "method": method, "seed": run.seed,
        "D_true": dict(zip(ESTIMATED, map(float, truth))), "D_est": dict(zip(ESTIMATED, map(float, d_est))),
        "E1_max_pct": metrics.e1_max_pct(d_est, truth),
        "E1_pct": dict(zip(ESTIMATED, map(float, 100 * metrics.e1_components(d_est, truth)))),
        "full_scale_err_pct": metrics.full_scale_error_pct(d_est, truth),
        "SMC_r": SMC_r, "SMC": SMC, "HPP_r": HPP_r, "HPP": HPP,
        "E2_max_pct": metrics.e2_max_pct(SMC, SMC_r, HPP, HPP_r),
        "compute_us_median": float(np.median(comp_us)), "compute_us_p99": float(np.percentile(comp_us, 99)),
        "response_time_s": metrics.response_time(t, est, d_est, EVENT_TIME, run.dt),
        "model_us_median": float(np.median(mod) * 1e6), "frames": len(t), "filter": am.filter_spec,
        "frames_outside_envelope": int(len(inside) - sum(inside)), "refused_frames": refused,
        "outside": outside_paper_ranges(scenario.altitude, scenario.speed,
                                        {k: v for _, h in scenario.health_events for k, v in h.items()}),
    }
    if record:
        out["history"] = {"t": t.tolist(), "D_est": est.tolist(), "D_raw": raw, "SMC": smc,
                          "SMC_r": run.SMC_r.tolist(), "HPP": hpp, "HPP_r": run.HPP_r.tolist(),
                          "Ng_r": run.Ng_r.tolist(), "Np_r": run.Np_r.tolist(), "Ng": ng, "Np": np_, "valid": valid,
                          "in_envelope": inside, "held": held, "sensor_changes": changes,
                          "sensor_final": {c: [st.level, st.kind, float(st.bias)] for c, st in r.sensors.items()},
                          "H": None if run.H_r is None else run.H_r.tolist(),
                          "Vx": None if run.Vx_r is None else run.Vx_r.tolist()}
    return out


#: what a frame refused before any good one holds (nothing is known yet)
_NOTHING_YET = AdaptiveResult(dict.fromkeys(ESTIMATED, math.nan), math.nan, math.nan, math.nan, math.nan, 0.0, 0.0,
                              False, valid=False, raw=dict.fromkeys(ESTIMATED, math.nan))


def run_case(scenario: Scenario, method: str = "mrr", model=None, seed: int = 0, record: bool = False,
             estimate_filter: str | None = None, onboard: str | None = None) -> dict:
    """Run one point with sensor seed ``seed``; returns the JSON object (and the time
    histories when ``record``). ``model``: an estimator to reuse (it is reset first);
    ``estimate_filter``: the adaptive loop's filter spec, ``onboard`` how its onboard model is
    solved (None: the method's defaults)."""
    return evaluate(simulate(scenario, seed), method, model, record, estimate_filter, onboard)


def run_seeds(scenario: Scenario, method: str = "mrr", seeds=range(5), model=None, estimate_filter: str | None = None,
              record_first: bool = False, onboard: str | None = None) -> dict:
    """One point with every sensor seed of ``seeds``: ``runs`` (one object per seed) and
    ``summary`` (mean, std, worst, best of each figure of :data:`SUMMARIZED` and of each
    estimate)."""
    seeds = list(seeds)
    if not seeds:
        raise ValueError("at least one seed is needed")
    model = model if model is not None else build(method)
    runs = [run_case(scenario, method, model=model, seed=s, estimate_filter=estimate_filter,
                     record=record_first and i == 0, onboard=onboard)
            for i, s in enumerate(seeds)]
    return seeds_result(scenario, method, seeds, runs)


def seeds_result(scenario: Scenario, method: str, seeds, runs: list[dict]) -> dict:
    """The object of :func:`run_seeds` from its runs (one per seed, in the order of ``seeds``)."""
    return {"name": scenario.name, "H": scenario.altitude, "Vx": scenario.speed, "method": method,
            "seeds": list(seeds), "D_true": runs[0]["D_true"], "runs": runs, "summary": summarize(runs)}




class CaseJob(NamedTuple):
    """One run of :func:`run_many` (a plain tuple in this order works too; the last fields may be
    left out)."""

    point: str | Scenario              # a point name, or a Scenario (a custom point)
    method: str
    seed: int
    filter: str | None = None          # the adaptive loop's filter spec (None: the method's)
    model_file: str | None = None      # a learned model file (None: shipped or cached)
    record: bool = False
    onboard: str | None = None         # how the onboard model is solved (None: the method's)


def _job(args) -> dict:
    """One :class:`CaseJob` run in a worker process; estimators are built once per process (the
    EKF is reset by run_case)."""
    j = CaseJob(*args)
    scenario = j.point if isinstance(j.point, Scenario) else get(j.point)
    return run_case(scenario, j.method, model=built(j.method, j.model_file), seed=j.seed, estimate_filter=j.filter,
                    record=j.record, onboard=j.onboard)


def run_many(jobs: list[tuple], workers: int | None = None, log=print, label: str = "case studies",
             executor=None) -> list[dict]:
    """Run ``jobs`` (:class:`CaseJob`, or tuples in its order) on ``executor`` (:mod:`.executor`)
    when given, else on ``workers`` processes (default: every core), in order, with progress shown. Baselines are trained (or found in the cache) first,
    once. A point name may also be a Scenario (a custom point)."""
    from turboshaft.parallel.progress import Progress, map_with_progress

    for method, model_file in sorted({(CaseJob(*j).method, CaseJob(*j).model_file) for j in jobs}, key=str):
        if model_file is None:
            build(method, log=log or (lambda *_: None))
    if executor is None:
        return map_with_progress(_job, jobs, label, log, workers, every=5.0, unit="runs")
    from turboshaft.parallel.executor import map_ordered

    progress = Progress(len(jobs), label, log=log, every=5.0, unit="runs")
    out = map_ordered(executor, _job, [(j,) for j in jobs], lambda i, n: progress.advance())
    progress.done()
    return out


def run_points(points: list[Scenario], methods, seeds: range, estimate_filter: str | None = None,
               model_file: str | None = None, onboard: str | None = None, scheduler: str | None = None,
               workers: int | None = None, scheduler_timeout: float | None = None, log=print) -> list[dict]:
    """Every point with every method: one object per (method, point), :func:`run_case`'s for one
    seed and :func:`run_seeds`' for several. Several seeds on a Dask cluster when ``scheduler``
    or ``workers`` is given (:func:`turboshaft.parallel.executor.executor_for`, closed after)."""
    from turboshaft.parallel.executor import CONNECT_TIMEOUT, executor_for

    executor = executor_for(scheduler, workers, log=log, timeout=scheduler_timeout or CONNECT_TIMEOUT) \
        if len(seeds) > 1 else None
    if executor is not None:
        combos = [(m, sc) for m in methods for sc in points]
        try:
            log(f"running {len(combos)} point(s) x {len(seeds)} seeds on {executor.describe()} ...")
            runs = run_many([CaseJob(sc, m, s, estimate_filter, model_file, False, onboard)
                             for m, sc in combos for s in seeds], log=log, executor=executor)
        finally:
            executor.close()
        k = len(seeds)
        return [seeds_result(sc, m, seeds, runs[i * k:(i + 1) * k]) for i, (m, sc) in enumerate(combos)]
    results = []
    for method in methods:
        model = build(method, model_file, log=log)
        for sc in points:
            log(f"running {sc.name} ({sc.altitude:.0f} m, {sc.speed:.0f} m/s) with {method}, {len(seeds)} seed(s) ...")
            if len(seeds) == 1:
                results.append(run_case(sc, method, model=model, seed=seeds[0], estimate_filter=estimate_filter,
                                        onboard=onboard))
            else:
                results.append(run_seeds(sc, method, seeds, model=model, estimate_filter=estimate_filter,
                                         onboard=onboard))
    return results


def summarize(runs: list[dict]) -> dict:
    """Mean, spread and worst over the runs given (one point and method, several seeds)."""
    summary = {k: metrics.spread(r[k] for r in runs) for k in SUMMARIZED}
    summary["D_est"] = {n: metrics.spread(r["D_est"][n] for r in runs) for n in ESTIMATED}
    return summary
