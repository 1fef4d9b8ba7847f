"""``turboshaft bench adaptive``: the slave's whole frame — :meth:`AdaptiveModel.update
<turboshaft.adaptive.AdaptiveModel.update>`, the checks, the sensor validation, the onboard
model, the estimation and the result — for every method that starts without a trained file,
on the frames of the paper's Fig. 7 case (the plant's, sensor seed 0; the first
:data:`SKIP` frames, the start-up, not timed), in this process.

Passes per method: :data:`ROUNDS` untimed inside, the methods taking turns (the frame's median,
p99, mean and frames per second of the round with the lowest median: a shared machine's slow
spells fall on one round, not on one method), then one with a timer around each stage's call
(the stage medians: what to make faster first; "the rest" is that pass's frame less its stages,
the loop's own work, the timers' cost with it). The same-run
baseline is ``mrr-level`` (the paper's direct map, the earlier default: about the cheapest frame the loop has); the
targets are issue 37's (mrr <= 80 us, ekf <= 250 us). ``bench ros``'s "slave estimator per
frame" is the estimator's own share of this frame (``compute_time``), not the frame.
"""

from __future__ import annotations

import time

import numpy as np

from turboshaft.bench.timing import target

#: the frames at the start not timed (the loop's first half second and its warm starts)
SKIP = 100
#: untimed-inside passes per method, the methods taking turns
ROUNDS = 3
#: the methods benchmarked (those that need no trained file; the baselines need theirs)
METHODS = ("mrr", "ekf", "mrr-level", "mrr-paper")
#: issue 37's per-frame targets [us]
TARGETS = {"mrr": 80.0, "ekf": 250.0}
#: the stages timed: (attribute of the AdaptiveModel, method), in the order a frame calls them
STAGES = (("sensors", "accommodate"), ("checks", "envelope"), ("estimation", "before"),
          ("onboard_model", "solve"), ("checks", "consistent"), ("estimation", "correct"),
          ("sensors", "observe"), ("onboard_model", "output"), ("estimation", "after"), ("sensors", "report"))


def _frames(scenario: str) -> list:
    from turboshaft.control.scenario import get
    from turboshaft.plant import Plant
    from turboshaft.sensors import SensorModel

    return [f.measurements for f in Plant(get(scenario), SensorModel(seed=0)).run()]


def _timed_pass(method: str, frames: list) -> np.ndarray:
    """Each frame's update time [us] of a fresh, warmed-up model of ``method``."""
    from turboshaft.adaptive import AdaptiveModel

    am = AdaptiveModel(method=method)
    am.warm_up()
    t = np.empty(len(frames))
    clock = time.perf_counter_ns
    for i, m in enumerate(frames):
        t0 = clock()
        am.update(m)
        t[i] = clock() - t0
    return t[SKIP:] / 1e3


def _stage_pass(method: str, frames: list) -> dict[str, float]:
    """The median time [us] of each of :data:`STAGES`' calls (and of the frame check), with a
    timer around each (instance attributes shadowing the stage's methods, this model's only)."""
    import turboshaft.adaptive as adaptive

    am = adaptive.AdaptiveModel(method=method)
    am.warm_up()
    spent: dict[str, list] = {}
    counting = [False]

    def wrap(fn, label):
        def timed(*a, **k):
            t0 = time.perf_counter_ns()
            r = fn(*a, **k)
            if counting[0]:
                spent.setdefault(label, []).append(time.perf_counter_ns() - t0)
            return r
        return timed

    for owner, name in STAGES:
        obj = getattr(am, owner)
        if obj is not None:
            setattr(obj, name, wrap(getattr(obj, name), f"{owner}.{name}"))
    check = adaptive.check_frame
    adaptive.check_frame = wrap(check, "check_frame")
    whole = []
    try:
        for i, m in enumerate(frames):
            counting[0] = i >= SKIP
            t0 = time.perf_counter_ns()
            am.update(m)
            whole.append(time.perf_counter_ns() - t0)
    finally:
        adaptive.check_frame = check
    n = len(frames) - SKIP
    # a stage called on some frames only (the correction of a tracking method): its median call
    # times the share of frames it ran on
    stages = {k: float(np.median(v)) / 1e3 * len(v) / n for k, v in spent.items()}
    return stages, float(np.median(whole[SKIP:])) / 1e3


def run(log=print, scenario: str = "fig7") -> dict:
    from turboshaft.errors import EstimatorError
    from turboshaft.estimation.registry import create

    log(f"computing the {scenario} case's frames ...")
    frames = _frames(scenario)
    out = {"scenario": scenario, "frames_timed": len(frames) - SKIP, "rounds": ROUNDS, "methods": {}, "skipped": {}}
    methods = []
    for method in METHODS:
        try:
            create(method)
            methods.append(method)
        except EstimatorError as exc:
            out["skipped"][method] = str(exc)
    best: dict[str, np.ndarray] = {}
    for k in range(ROUNDS):
        log(f"round {k + 1} of {ROUNDS}: {', '.join(methods)}, untimed inside ...")
        for method in methods:
            t = _timed_pass(method, frames)
            if method not in best or np.median(t) < np.median(best[method]):
                best[method] = t
    for method in methods:
        log(f"{method}: with a timer around each stage ...")
        stages, whole = _stage_pass(method, frames)
        t = best[method]
        out["methods"][method] = {"median_us": float(np.median(t)), "p99_us": float(np.percentile(t, 99)),
                                  "mean_us": float(t.mean()), "frames_per_s": float(1e6 / t.mean()),
                                  "stages_us": stages, "timed_frame_us": whole}
    base = out["methods"].get("mrr-level")
    if base:
        for r in out["methods"].values():
            r["ratio_to_mrr_level"] = r["median_us"] / base["median_us"]
    return out


def format_table(r: dict) -> str:
    ms = r["methods"]
    lines = [f"adaptive-model benchmark: the whole frame (AdaptiveModel.update), {r['frames_timed']} frames of "
             f"{r['scenario']} (us; one core)",
             f"  {'method':<11}{'median':>8}{'p99':>8}{'mean':>8}{'frames/s':>10}{'x mrr-level':>13}"]
    for name, v in ms.items():
        goal = f"   {target(v['median_us'], TARGETS[name], 'us')}" if name in TARGETS else ""
        lines.append(f"  {name:<11}{v['median_us']:8.0f}{v['p99_us']:8.0f}{v['mean_us']:8.0f}{v['frames_per_s']:10.0f}"
                     f"{v.get('ratio_to_mrr_level', float('nan')):13.2f}{goal}")
    labels = list(dict.fromkeys(k for v in ms.values() for k in v["stages_us"]))
    lines += ["", "  the stages (median call x its share of frames, us; a pass with their timers)",
              "  " + f"{'stage':<26}" + "".join(f"{n:>11}" for n in ms)]
    for k in labels:
        lines.append("  " + f"{k:<26}" + "".join(f"{v['stages_us'].get(k, 0.0):11.1f}" for v in ms.values()))
    lines.append("  " + f"{'the rest (frame - stages)':<26}"
                 + "".join(f"{v['timed_frame_us'] - sum(v['stages_us'].values()):11.1f}" for v in ms.values()))
    lines.append("  " + f"{'the frame, with the timers':<26}" + "".join(f"{v['timed_frame_us']:11.1f}" for v in ms.values()))
    for name, why in r["skipped"].items():
        lines.append(f"  {name}: not run ({why.split(':')[0]})")
    return "\n".join(lines)
