"""Judging any flight: the figures of merit of the adaptive model over a whole scenario.

A flight (:class:`~turboshaft.control.scenario.Scenario`: climbs, descents, light and heavy, hot
and cold days, slow drift) is flown by ``turboshaft.studies.flights`` and judged here two ways:

**Windows** — the paper's E1 (:mod:`turboshaft.evaluation.metrics`: relative to the true value, a true 0 against
full scale 0.03) of the *mean* estimate over each judged window against the mean true health
over it (the truth is constant in a window unless the flight drifts on purpose). The windows
are those the file declares (``[[judge]]`` with ``from`` and ``to`` [s]), or else every
quasi-steady stretch: from :data:`SETTLE` after the last change (the start of the flight, the
end of a ramp of altitude, speed, ISA deviation or health, a health event) to the next change,
kept when at least :data:`MIN_WINDOW` long. A fuel burn (a mass ramp) is quasi-steady flight.

**The onboard model, frame by frame** — its HPP (the power the corrected model delivers)
against the real engine's shaft power, and its SMC against the real engine's, as relative
errors [%]: max and 95th percentile over the flight, leaving out the :data:`AFTER_STEP` after
each step of health (the estimators need time to see a sudden deterioration; a slow drift is
judged throughout) and after the flight's start, where the estimator knows nothing yet of the
health it must learn — a step of unknown size, as the windows take it too. What the start-up
leaves (its own max, ``HPP_err_start_max_pct`` and ``SMC_err_start_max_pct``) is reported beside,
not hidden: measured on the suite with ``mrr`` (5 seeds), its SMC error peaked at 3.0-3.5 %
on four flights in the first 0.6 s, the first frames the estimate learns from (each frame's
health 3e-3 noisy); a prior at the nominal health would hide that on these flights, which all
start undeteriorated, and cost a flight that starts deteriorated more (SMC 3.4-3.6 -> 3.7-3.9 %
with one second's weight on it, measured).

Per run (JSON keys): ``name``, ``method``, ``seed``, ``windows`` (each ``from``, ``to``,
``D_true``, ``D_est``, ``E1_max_pct``), ``E1_max_pct`` (worst window; NaN with none),
``HPP_err_max_pct``, ``HPP_err_p95_pct``, ``SMC_err_max_pct``, ``SMC_err_p95_pct``,
``HPP_err_start_max_pct``, ``SMC_err_start_max_pct`` (the same max over the start-up left out),
``judged_frames`` (frames in the per-frame figures), ``invalid_frames`` (onboard model not
solved), ``frames_outside_envelope`` (frames the estimator flagged as extrapolated: a channel
out of its training range, or a day it was not built for), ``outside`` (what of the flight lies
outside the paper's training), ``refused_frames`` (frames the adaptive model refused as no
engine's readings: none in a clean flight).
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.control.scenario import Scenario
from turboshaft.estimation.interface import ESTIMATED
from turboshaft.evaluation import metrics

#: a window starts this long after the last change [s]
SETTLE = 10.0
#: a quiet stretch shorter than this (after SETTLE) is not judged [s]
MIN_WINDOW = 5.0
#: frames this long after a step of health are left out of the per-frame errors [s]
AFTER_STEP = 15.0
#: the per-run figures summarized over seeds
SUMMARIZED = ("E1_max_pct", "HPP_err_max_pct", "HPP_err_p95_pct", "SMC_err_max_pct", "SMC_err_p95_pct",
              "HPP_err_start_max_pct", "SMC_err_start_max_pct")


def windows(scenario: Scenario) -> list[tuple[float, float]]:
    """The judged windows of ``scenario`` [s]: declared, or its quasi-steady stretches."""
    if scenario.judge:
        return list(scenario.judge)
    busy: list[list[float]] = [[0.0, 0.0]]          # the flight's start is a change: the estimator starts
    for a, b in scenario.changes():
        if a <= busy[-1][1]:
            busy[-1][1] = max(busy[-1][1], b)
        else:
            busy.append([a, b])
    out = []
    for i, (_, end) in enumerate(busy):
        nxt = busy[i + 1][0] if i + 1 < len(busy) else scenario.duration
        lo, hi = end + SETTLE, min(nxt, scenario.duration)
        if hi - lo >= MIN_WINDOW - 1e-9:
            out.append((lo, hi))
    return out


def judge(run, est: np.ndarray, hpp: np.ndarray, smc: np.ndarray, valid: np.ndarray | None = None) -> dict:
    """The figures of the module's docstring for one plant ``run`` (``studies.cases.PlantRun``:
    its ``scenario``, ``seed``, frame times ``t`` [s], true health ``D_r``, shaft power
    ``power_r`` [W] and ``SMC_r``): ``est`` (frames x 3, ESTIMATED order) the estimates that correct the onboard model, ``hpp`` [W] and ``smc`` [1] its
    outputs, ``valid`` whether it was solved in each frame."""
    t = run.t
    est, hpp, smc = np.asarray(est, float), np.asarray(hpp, float), np.asarray(smc, float)
    valid = np.ones(len(t), bool) if valid is None else np.asarray(valid, bool)
    wins = []
    for a, b in windows(run.scenario):
        m = (t >= a - 1e-9) & (t <= b + 1e-9)
        if not m.any():
            continue
        d_true, d_est = run.D_r[m].mean(axis=0), est[m].mean(axis=0)
        wins.append({"from": float(a), "to": float(b), "D_true": dict(zip(ESTIMATED, map(float, d_true))),
                     "D_est": dict(zip(ESTIMATED, map(float, d_est))),
                     "E1_max_pct": metrics.e1_max_pct(d_est, d_true)})
    keep = valid.copy()
    start = t < t[0] + AFTER_STEP
    for te in step_times(run.scenario):
        keep &= ~((t > te - 1e-9) & (t < te + AFTER_STEP))
    start_only = keep & start
    keep &= ~start
    hpp_err = 100.0 * np.abs(hpp / run.power_r - 1.0)
    smc_err = 100.0 * np.abs(smc / run.SMC_r - 1.0)

    def stat(e, f, rows=keep):
        return float(f(e[rows])) if rows.any() else math.nan

    return {"name": run.scenario.name, "method": "", "seed": run.seed, "windows": wins,
            "E1_max_pct": max((w["E1_max_pct"] for w in wins), default=math.nan),
            "HPP_err_max_pct": stat(hpp_err, np.max), "HPP_err_p95_pct": stat(hpp_err, lambda e: np.percentile(e, 95)),
            "SMC_err_max_pct": stat(smc_err, np.max), "SMC_err_p95_pct": stat(smc_err, lambda e: np.percentile(e, 95)),
            "HPP_err_start_max_pct": stat(hpp_err, np.max, start_only),
            "SMC_err_start_max_pct": stat(smc_err, np.max, start_only),
            "judged_frames": int(keep.sum()), "invalid_frames": int((~valid).sum()), "frames": len(t)}


def step_times(scenario: Scenario) -> list[float]:
    """When the health steps [s] (events; ramps are not steps)."""
    return [te for te, _ in scenario.health_events]


def summarize(runs: list[dict]) -> dict:
    """Mean, spread and worst of each figure over seeds (NaN runs, a flight without windows,
    left out of E1)."""
    out = {}
    for k in SUMMARIZED:
        vals = [r[k] for r in runs if not math.isnan(r[k])]
        out[k] = metrics.spread(vals) if vals else {"mean": math.nan, "std": math.nan, "worst": math.nan,
                                                      "best": math.nan, "n": 0}
    n_win = len(runs[0]["windows"])
    out["windows"] = [metrics.spread(r["windows"][i]["E1_max_pct"] for r in runs) for i in range(n_win)
                      if all(len(r["windows"]) == n_win for r in runs)]
    return out
