"""The fault suite (issue 35): every gas-path channel, T2, the torque, the metered fuel flow, Ng, its second pickup Ng2 and Np with
every kind of fault and magnitude, on three flights, with sensor-noise seeds; component faults (a deterioration step at the
same moment) and the same flights without a fault beside them; and the no-fault flight suite for
false alarms. Each run is judged by :mod:`turboshaft.evaluation.faults`.

A fault flight is one of :data:`FLIGHTS` (the deterioration of the paper's Fig. 7-like case at 5 s,
so the engine the fault meets is already deteriorated) with the fault from :data:`ONSET` to the end
(:data:`DURATION`): 40 s before it, time for the estimate to settle; 80 s after, for the slowest
isolation and a judged window 20 s after it.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import NamedTuple

from turboshaft.control.scenario import Scenario, flight_names, get
from turboshaft.evaluation import faults as judge
from turboshaft.sensor_faults import SensorFault
from turboshaft.signals import FRAME_DT
from turboshaft.studies.cases import custom_scenario, evaluate, simulate

#: the fault's onset and the flight's length [s]
ONSET, DURATION = 40.0, 120.0
#: the engine's deterioration from 5 s in every fault flight (within the trained range)
HEALTH = {"D_com": -0.015, "D_gas": -0.02, "D_pow": 0.015}
#: the channels faulted: the gas path, the inlet's temperature, the torque, the metered fuel and the spool speeds (Ng's
#: two pickups)
CHANNELS = ("p3", "p44", "T44", "T45", "T3", "T2", "torque", "Wf", "Ng", "Ng2", "Np")
#: the biases, in standard deviations of the channel's noise
SIGMAS = (-10.0, -5.0, -3.0, 3.0, 5.0, 10.0)
#: a drift's rate: 10 sigma in 120 s [sigma/s]
DRIFT_RATE = 10.0 / 120.0
#: a noisy sensor: its noise times this
NOISE_FACTOR = 5.0
#: component faults at the onset: a step of one deterioration on top of HEALTH (the totals stay
#: within the trained range)
COMPONENT = {"D_com": -0.01, "D_gas": -0.01, "D_pow": 0.01}


def _flights() -> dict[str, Scenario]:
    mk = lambda name, H, V, **kw: custom_scenario(name, H, V, HEALTH, DURATION, **kw)  # noqa: E731
    return {"level": mk("level", 300.0, 25.0, description="level at 300 m, 25 m/s, the paper's mass, standard day"),
            "climb": mk("climb", 100.0, 30.0, climb_rate=3.0,
                        description="a climb at 3 m/s from 100 m at 30 m/s, the paper's mass, standard day"),
            "hot_heavy": mk("hot_heavy", 300.0, 20.0, mass=7600.0, delta_T=25.0,
                            description="ISA +25 K at 7,600 kg: level at 300 m, 20 m/s")}


#: the three fault flights, by name
FLIGHTS = _flights()


class Fault(NamedTuple):
    """One entry of the suite: a sensor fault or a component step (``health``), or none."""

    label: str                           # e.g. "T45 bias +5 sigma", "D_gas step -0.01", "none"
    truth: str                           # the channel, "component" or "none"
    kind: str                            # the fault's kind, the deterioration's name, or ""
    sensor: SensorFault | None = None
    health: dict | None = None           # the deteriorations in force from the onset (totals)


def suite(channels=CHANNELS, sigmas=SIGMAS) -> list[Fault]:
    """Every fault of the suite: per channel the biases of ``sigmas``, a drift, stuck, noise,
    dropout; the component steps; none."""
    out = []
    for ch in channels:
        faults = [SensorFault(ch, "bias", sigma=s) for s in sigmas] + [
            SensorFault(ch, "drift", sigma=DRIFT_RATE), SensorFault(ch, "stuck"),
            SensorFault(ch, "noise", value=NOISE_FACTOR), SensorFault(ch, "dropout")]
        out += [Fault(f.describe(), ch, f.kind, sensor=f) for f in faults]
    for k, dv in COMPONENT.items():
        out.append(Fault(f"{k} step {dv:+g}", "component", k, health={**HEALTH, k: HEALTH[k] + dv}))
    out.append(Fault("none", "none", ""))
    return out


def scenario_of(flight: Scenario, fault: Fault) -> Scenario:
    """``flight`` with ``fault`` from :data:`ONSET`."""
    if fault.sensor is not None:
        return replace(flight, sensor_events=[(ONSET, fault.sensor)], health_events=list(flight.health_events))
    if fault.health is not None:
        return replace(flight, health_events=[*flight.health_events, (ONSET, dict(fault.health))])
    return replace(flight, health_events=list(flight.health_events))


def recorded(scenario: Scenario, seed: int, method: str = "mrr", model=None) -> dict:
    """``scenario`` flown with seed ``seed`` and judged (:func:`judge_run`), with its ``history``
    and plant ``run`` (what :func:`turboshaft.reports.fault_report.plot_fault` draws)."""
    run = simulate(scenario, seed)
    h = evaluate(run, method, model, record=True)["history"]
    return {**judge.judge_run(run, h), "flight": scenario.name, "seed": seed, "method": method, "history": h, "run": run}


def run_one(flight: Scenario, fault: Fault, seed: int, method: str = "mrr", model=None, record: bool = False) -> dict:
    """Fly ``flight`` with ``fault`` and sensor seed ``seed``; the run judged (the module's keys of
    :mod:`turboshaft.evaluation.faults`, and ``flight``, ``fault``, ``truth``, ``kind``, ``seed``,
    ``method``; ``sigma_at_isolation`` for a drift; with ``record``, ``history`` and ``run``)."""
    run = simulate(scenario_of(flight, fault), seed)
    h = evaluate(run, method, model, record=True)["history"]
    truth = None if fault.truth == "none" else (fault.truth, fault.kind)
    out = judge.judge_run(run, h, ONSET, truth)
    out.update(flight=flight.name, fault=fault.label, truth=fault.truth, kind=fault.kind, seed=seed, method=method)
    if fault.sensor is not None and fault.sensor.kind == "drift" and fault.sensor.sigma is not None:
        out["sigma_at_isolation"] = fault.sensor.sigma * out["isolated_s"] if not math.isnan(out["isolated_s"]) \
            else math.nan
    if record:
        out["history"], out["run"] = h, run
    return out


def _job(args) -> dict:
    from turboshaft.training.baselines import built

    flight, fault, seed, method = args
    return run_one(FLIGHTS[flight], fault, seed, method, built(method))


def run_suite(seeds, method: str = "mrr", flights=tuple(FLIGHTS), faults: list[Fault] | None = None,
              workers: int | None = None, log=print) -> list[dict]:
    """Every fault of ``faults`` (default :func:`suite`) on every flight and seed, in worker
    processes, with progress shown: the judged runs (no histories)."""
    from turboshaft.parallel.progress import map_with_progress
    from turboshaft.training.baselines import build

    build(method, log=log or (lambda *_: None))
    faults = suite() if faults is None else faults
    jobs = [(fl, f, s, method) for fl in flights for f in faults for s in seeds]
    return map_with_progress(_job, jobs, f"fault suite ({method})", log, workers, every=10.0, unit="runs")


def _clean_job(args) -> dict:
    from turboshaft.studies.flights import fly
    from turboshaft.training.baselines import built

    name, seed, method = args
    r = fly(get(name), method, built(method), seed)
    h = r["faults"]                              # no fault in the flight: every alarm is a false one
    return {"flight": name, "seed": seed, "method": method, "hours": r["frames"] * FRAME_DT / 3600.0,
            "alarms": h["alarms"], "first_alarm": h["false_alarm"], "held_frames": r["held_frames"],
            "E1_max_pct": r["E1_max_pct"]}


def false_alarms(seeds, method: str = "mrr", flights=None, workers: int | None = None, log=print) -> list[dict]:
    """The no-fault flight suite (and the paper's three figures) with every seed: per run the flight
    hours, the alarms raised (none should be), frames held, the worst window's E1."""
    from turboshaft.parallel.progress import map_with_progress
    from turboshaft.training.baselines import build

    build(method, log=log or (lambda *_: None))
    flights = flights if flights is not None else (*flight_names(), "fig6", "fig7", "fig8")
    jobs = [(n, s, method) for n in flights for s in seeds]
    return map_with_progress(_clean_job, jobs, f"no-fault flights ({method})", log, workers, every=10.0, unit="runs")
