"""Judging a fault: what the sensor validation found of it, how soon, and what the estimates and
the onboard model were worth after it — as the engine-diagnostics field judges (NASA's ProDiMES:
true positives, false alarms, classification, latency).

One run (a flight with one fault from ``onset``, or none) is judged from its time histories
(:func:`turboshaft.studies.cases.evaluate` with ``record``: the channels' status changes and the
frames held) by :func:`score`; the JSON keys:

``false_alarm`` — a channel raised (WARN or ERROR) before the onset, or in a flight without a
fault: ``[t, channel, kind]`` of the first, else None. ``alarms`` — how many times a channel
went from OK to raised before the onset (each a false alarm).
``detected_s`` — from the onset to the first raised channel or held frame [s] (NaN: never).
``isolated_s`` — from the onset to the first ERROR [s]; ``found`` — its channel, or
``suspected`` (raised, held, never isolated), or ``none``; ``found_kind`` — its kind.
``channel_right`` / ``kind_right`` — against the truth (a sensor fault: the channel and its
kind, ``bias`` and ``drift`` one family, as a drift is a bias that grows; a component fault or
none: right when no sensor is named). ``bias_final`` — the bias the named channel has taken off
in the last frame [its unit]. ``window`` — ``[from, to]`` [s] judged after it:
from :data:`AFTER` past the isolation (past the onset when nothing was isolated) to the end;
``E1_pct`` (the paper's E1 of the mean estimate over it against the mean truth), ``HPP_err_max_pct``
and ``SMC_err_max_pct`` (the onboard model against the real engine, per frame), ``held_share``
(of its frames held).

A fault is **harmless** when, found or not, the window's figures meet :data:`TARGETS` — the
accommodation targets of issue 35, also the flights' (``reports/flights.md``).
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.evaluation import metrics
from turboshaft.sensor_faults import SensorFault

#: the window judged after a fault starts this long after its isolation (or its onset) [s]
AFTER = 20.0
#: what the estimates and the onboard model must meet after a fault [%]: the health E1, and the
#: per-frame HPP and SMC errors
TARGETS = {"E1_pct": 2.0, "HPP_err_max_pct": 2.0, "SMC_err_max_pct": 3.0}
#: kinds that are one family for the confusion matrix (a drift is read as a bias first)
FAMILY = {"drift": "bias"}
#: ``found`` when nothing was named
SUSPECTED, NONE = "suspected", "none"


def _family(kind: str) -> str:
    return FAMILY.get(kind, kind)


def score(t, changes, held, onset: float, truth: tuple[str, str] | None, est, d_true, hpp, power, smc, smc_true,
          final: dict | None = None) -> dict:
    """One run's figures (the module's keys). ``t`` frame times [s]; ``changes`` the status changes
    ``[t, channel, level, kind, bias]``; ``held`` each frame's flag; ``onset`` [s] (of the fault,
    or the flight's end when none); ``truth`` ``(channel, kind)`` of a sensor fault, ``("component",
    name)`` of a component fault, None for none; ``est``, ``d_true`` frames x 3 (the health the
    onboard model is corrected with, the true one); ``hpp``, ``power`` [W]; ``smc``, ``smc_true`` [1];
    ``final`` each channel's ``[level, kind, bias]`` in the last frame (for ``bias_final``)."""
    t = np.asarray(t, float)
    held = np.asarray(held, bool)
    limit = onset if truth is not None else math.inf      # no fault: every alarm is false
    before = [c for c in changes if c[0] < limit - 1e-9 and c[2] > 0]
    raised_before = _raisings([c for c in changes if c[0] < limit - 1e-9])
    after = [c for c in changes if c[0] >= onset - 1e-9 and c[2] > 0]
    first_held = t[held & (t >= onset - 1e-9)]
    detect = min([c[0] for c in after] + ([float(first_held[0])] if first_held.size else []), default=math.nan)
    errors = [c for c in after if c[2] >= 2]
    iso = errors[0] if errors else None
    found = iso[1] if iso else (SUSPECTED if not math.isnan(detect) else NONE)
    sensor_truth = truth is not None and truth[0] != "component"
    if sensor_truth:
        channel_right = found == truth[0]
        kind_right = channel_right and _family(iso[3]) == _family(truth[1])
    else:
        channel_right = kind_right = found == NONE
    start = (iso[0] if iso else onset) + AFTER
    win = (t >= start - 1e-9) & (t >= onset - 1e-9)
    out = {"false_alarm": [before[0][0], before[0][1], before[0][3]] if before else None,
           "alarms": raised_before,
           "detected_s": detect - onset if not math.isnan(detect) else math.nan,
           "isolated_s": iso[0] - onset if iso else math.nan,
           "found": found, "found_kind": iso[3] if iso else "", "channel_right": bool(channel_right),
           "kind_right": bool(kind_right),
           "bias_final": float(final[iso[1]][2]) if iso and final and iso[1] in final else math.nan,
           "window": [float(start), float(t[-1])] if win.any() else None}
    out.update(window_figures(win, est, d_true, hpp, power, smc, smc_true, held))
    return out


def judge_run(run, h: dict, onset: float | None = None, truth: tuple[str, str] | None = None) -> dict:
    """A plant ``run`` (:class:`turboshaft.studies.cases.PlantRun`) judged for its fault (:func:`score`) from the
    histories ``h`` of :func:`turboshaft.studies.cases.evaluate`: the fault at ``onset`` [s] is ``truth``; by
    default the scenario's first sensor fault, or none (then every alarm is a false one). Keys
    beside the score's: ``onset``, ``fault`` (its description), ``truth`` (the channel,
    ``component`` or ``none``), ``kind``."""
    if onset is None:
        first = next(((t, f) for t, f in run.scenario.sensor_events if isinstance(f, SensorFault)), None)
        onset, truth = (first[0], (first[1].channel, first[1].kind)) if first else (run.scenario.duration, None)
    out = score(run.t, h["sensor_changes"], h["held"], onset, truth, h["D_est"], run.D_r, h["HPP"],
                      run.power_r, h["SMC"], run.SMC_r, h["sensor_final"])
    described = next((f.describe() for t, f in run.scenario.sensor_events if isinstance(f, SensorFault)), "none")
    out.update(onset=onset, fault=described, truth=truth[0] if truth else "none", kind=truth[1] if truth else "")
    return out


def _raisings(changes) -> int:
    """How many times a channel went from OK to raised in ``changes``."""
    level, n = {}, 0
    for c in changes:
        if c[2] > 0 and level.get(c[1], 0) == 0:
            n += 1
        level[c[1]] = c[2]
    return n


def window_figures(win, est, d_true, hpp, power, smc, smc_true, held) -> dict:
    """The figures of the frames ``win`` (a mask): E1 of the mean estimate, per-frame HPP and SMC
    errors [%], the share held (NaN when the window is empty)."""
    if not np.any(win):
        return dict.fromkeys((*TARGETS, "held_share"), math.nan)
    est, d_true = np.asarray(est, float)[win], np.asarray(d_true, float)[win]
    hpp_err = 100.0 * np.abs(np.asarray(hpp, float)[win] / np.asarray(power, float)[win] - 1.0)
    smc_err = 100.0 * np.abs(np.asarray(smc, float)[win] / np.asarray(smc_true, float)[win] - 1.0)
    return {"E1_pct": metrics.e1_max_pct(est.mean(axis=0), d_true.mean(axis=0)),
            "HPP_err_max_pct": float(np.nanmax(hpp_err)) if np.isfinite(hpp_err).any() else math.nan,
            "SMC_err_max_pct": float(np.nanmax(smc_err)) if np.isfinite(smc_err).any() else math.nan,
            "held_share": float(np.mean(np.asarray(held, bool)[win]))}


def harmless(r: dict) -> bool:
    """Whether the run's window meets every target of :data:`TARGETS`."""
    return all(r[k] <= v for k, v in TARGETS.items() if not math.isnan(r[k]))


def summarize(runs: list[dict]) -> dict:
    """Rates and latencies over runs of one fault: ``n``, ``detected`` (share), ``isolated``
    (share named right), ``kind_right`` (share), ``false_alarms`` (runs with one), median and
    worst latencies [s] (of the runs that detected / isolated), and the window figures' mean and
    worst; ``harmless`` (share of runs meeting :data:`TARGETS`)."""
    n = len(runs)

    def lat(key):
        v = [r[key] for r in runs if not math.isnan(r[key])]
        return {"median": float(np.median(v)) if v else math.nan, "worst": float(max(v)) if v else math.nan}

    def fig(key):
        v = [r[key] for r in runs if not math.isnan(r[key])]
        return {"mean": float(np.mean(v)) if v else math.nan, "worst": float(max(v)) if v else math.nan}

    return {"n": n, "detected": sum(not math.isnan(r["detected_s"]) for r in runs) / n,
            "isolated": sum(r["channel_right"] for r in runs) / n, "kind_right": sum(r["kind_right"] for r in runs) / n,
            "false_alarms": sum(r["false_alarm"] is not None for r in runs),
            "detected_s": lat("detected_s"), "isolated_s": lat("isolated_s"),
            **{k: fig(k) for k in (*TARGETS, "held_share")},
            "harmless": sum(harmless(r) for r in runs) / n}


def confusion(runs: list[dict]) -> dict[str, dict[str, int]]:
    """The confusion matrix: for each truth (a channel, ``component``, ``none``) how many runs found
    each channel, ``suspected`` or ``none``. Each run carries ``truth`` (its label's first part)."""
    out: dict[str, dict[str, int]] = {}
    for r in runs:
        row = out.setdefault(r["truth"], {})
        row[r["found"]] = row.get(r["found"], 0) + 1
    return out
