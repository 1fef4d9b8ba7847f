"""The paper's case studies (section 4): the host plant with a deterioration at t = 5 s, the
adaptive model following it frame by frame, and the paper's figures of merit.

Per point (JSON keys): ``H``, ``Vx``, ``method``, ``D_true``, ``D_est`` (mean of the last 5 s),
``E1_max_pct`` (largest relative error of the three estimates; a true value of 0 is measured
against full scale 0.03), ``SMC_r``, ``SMC``, ``HPP_r``, ``HPP`` (truth and adaptive model, means
of the last 5 s), ``E2_max_pct`` (largest relative error of SMC and HPP), ``compute_us_median``,
``compute_us_p99`` (estimator time per frame), ``response_time_s`` (time after the event from
which every estimate's 1 s moving mean stays within 0.002, 7 % of full scale, of its final
value), plus ``model_us_median`` (onboard-model solve time per frame) and ``frames``.

Estimators: ``mrr`` is the shipped model file; ``rr``, ``lssvr`` and ``bpnn`` are trained on the
same training set with the same scaling (cached as model files in the cache folder); ``ekf`` is
the extended Kalman filter on the onboard model (:mod:`turboshaft.estimation.ekf`).
"""

from __future__ import annotations

import numpy as np

from turboshaft.adaptive import ESTIMATED, AdaptiveModel
from turboshaft.control.scenario import GROUPS, Scenario, get
from turboshaft.experiments.train import PAPER_SETTINGS, TRAINING_NOISE_SCALE, input_ranges, shipped_model_path
from turboshaft.experiments.training_data import cache_dir, grid_data, training_set
from turboshaft.learning import BPNN, LSSVR, RRLSSVR, load_model
from turboshaft.plant import Plant
from turboshaft.sensors import CHANNELS, SensorModel

METHODS = ("mrr", "rr", "lssvr", "bpnn", "ekf")
FULL_SCALE = 0.03
EVENT_TIME = 5.0
SETTLE_BAND = 0.002


def estimator(method: str, log=print):
    """The estimator for ``method`` (trained and cached on first use, except the shipped MRR)."""
    if method == "mrr":
        return load_model(shipped_model_path())
    if method == "ekf":
        from turboshaft.estimation import ExtendedKalmanFilter

        return ExtendedKalmanFilter()
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    grid = grid_data()
    # keyed by the grid and by every training setting, so a changed setting retrains
    path = cache_dir() / f"estimator-{method}-{grid.key}-n2160-seed0-noise{TRAINING_NOISE_SCALE:g}.npz"
    if path.is_file():
        return load_model(path)
    log(f"training the {method} baseline on the same data (cached in {path.parent}) ...")
    ts = training_set(grid=grid, noise_scale=TRAINING_NOISE_SCALE)
    kw = dict(input_ranges=input_ranges(grid))
    model = {"rr": lambda: RRLSSVR(**PAPER_SETTINGS, **kw),
             "lssvr": lambda: LSSVR(gamma=PAPER_SETTINGS["gamma"], v=PAPER_SETTINGS["v"], **kw),
             "bpnn": lambda: BPNN(hidden_layer_sizes=(20,), **kw)}[method]()
    model.fit(ts.X, ts.Y, input_names=list(CHANNELS), output_names=list(ESTIMATED))
    model.save(path, extra={"training": ts.settings})
    return model


def scenarios(name: str) -> list[Scenario]:
    return [get(n) for n in GROUPS[name]] if name in GROUPS else [get(name)]


def run_case(scenario: Scenario, method: str = "mrr", model=None, seed: int = 0, record: bool = False) -> dict:
    """Run one point; returns the JSON object (and the time histories when ``record``)."""
    plant = Plant(scenario, SensorModel(seed=seed))
    if method == "ekf":  # the filter has state: a fresh one per point
        model = estimator("ekf")
    am = AdaptiveModel(model if model is not None else estimator(method), method=method)
    t, est, smc, hpp, smc_r, hpp_r, comp, mod = [], [], [], [], [], [], [], []
    hist = {k: [] for k in ("Ng_r", "Np_r", "Ng", "Np")}
    for f in plant.run():
        r = am.update(f.measurements)
        t.append(f.t)
        est.append([r.health[k] for k in ESTIMATED])
        smc.append(r.SMC), hpp.append(r.HPP), smc_r.append(f.state.SMC), hpp_r.append(f.HPP)
        comp.append(r.compute_time), mod.append(r.model_time)
        if record:
            hist["Ng_r"].append(f.state.Ng), hist["Np_r"].append(f.state.Np)
            hist["Ng"].append(r.Ng), hist["Np"].append(r.Np)
    t, est = np.array(t), np.array(est)
    last = t > t[-1] - 5.0 + 1e-9
    truth = np.array([plant.engine.health.as_dict()[k] for k in ESTIMATED])
    d_est = est[last].mean(axis=0)
    e1 = np.abs(d_est - truth) / np.maximum(np.abs(truth), FULL_SCALE)
    SMC, SMC_r = float(np.mean(np.array(smc)[last])), float(np.mean(np.array(smc_r)[last]))
    HPP, HPP_r = float(np.mean(np.array(hpp)[last])), float(np.mean(np.array(hpp_r)[last]))
    e2 = max(abs(SMC / SMC_r - 1), abs(HPP / HPP_r - 1))
    # response time: from the event until the 1 s moving mean of every estimate stays in the band
    n1 = max(1, int(round(1.0 / plant.dt)))
    kernel = np.ones(n1) / n1
    ok = np.ones(len(t) - n1 + 1, dtype=bool)
    for j in range(3):
        mv = np.convolve(est[:, j], kernel, mode="valid")
        ok &= np.abs(mv - d_est[j]) <= SETTLE_BAND
    t_mv = t[n1 - 1:]
    bad = np.nonzero(~ok & (t_mv >= EVENT_TIME))[0]
    settle = float(t_mv[bad[-1] + 1] - EVENT_TIME) if len(bad) and bad[-1] + 1 < len(t_mv) else (
        0.0 if not len(bad) else float("nan"))
    comp_us = np.array(comp) * 1e6
    out = {
        "name": scenario.name, "H": scenario.altitude, "Vx": scenario.speed, "method": method,
        "D_true": dict(zip(ESTIMATED, map(float, truth))), "D_est": dict(zip(ESTIMATED, map(float, d_est))),
        "E1_max_pct": float(100 * e1.max()), "SMC_r": SMC_r, "SMC": SMC, "HPP_r": HPP_r, "HPP": HPP,
        "E2_max_pct": float(100 * e2), "compute_us_median": float(np.median(comp_us)),
        "compute_us_p99": float(np.percentile(comp_us, 99)), "response_time_s": settle,
        "model_us_median": float(np.median(mod) * 1e6), "frames": len(t),
    }
    if record:
        out["history"] = {"t": t.tolist(), "D_est": est.tolist(), "SMC": smc, "SMC_r": smc_r, "HPP": hpp,
                          "HPP_r": hpp_r, **hist}
    return out
