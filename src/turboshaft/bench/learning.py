"""``turboshaft bench learning``: the learning core at the paper's size.

N = 2160 training samples, 8 inputs, 3 outputs, Q = 300, gamma = 2^18, v = 1.2, on the
synthetic problem of :mod:`turboshaft.learning.synthetic` (the engine data come later). It
measures training time of MRR-LSSVR and RR-LSSVR (and the full LSSVR and the BP-NN, for
scale), single-sample predict latency (median, p99), batch throughput, held-out errors,
and how many support vectors each reduced method needs to reach a given test error.
Ratios are against baselines measured in the same run.
"""

from __future__ import annotations

import numpy as np

from turboshaft.bench.timing import latency_us, wall_s
from turboshaft.learning import BPNN, LSSVR, MRRLSSVR, RRLSSVR
from turboshaft.learning.synthetic import smooth_problem

PAPER = dict(N=2160, d=8, M=3, Q=300, gamma=2.0**18, v=1.2)


def _rel_rmse(P, Y):
    return (np.sqrt(((P - Y) ** 2).mean(axis=0)) / Y.std(axis=0)).tolist()


def _first_reaching(errs, target):
    hit = np.nonzero(np.asarray(errs) <= target)[0]
    return int(hit[0]) + 1 if len(hit) else None


def run(N: int = PAPER["N"], Q: int = PAPER["Q"], repeats: int = 2000, seed: int = 0,
        target: float = 0.06, log=print) -> dict:
    """Run the benchmark and return its figures (and print progress through ``log``)."""
    d, gamma, v = PAPER["d"], PAPER["gamma"], PAPER["v"]
    X, Y = smooth_problem(n=N, d=d, seed=seed, noise=0.002)
    Xt, Yt = smooth_problem(n=1000, d=d, seed=seed + 1)
    out: dict = {"settings": dict(N=N, d=d, M=3, Q=Q, gamma=gamma, v=v, problem="synthetic smooth_problem",
                                  target_rel_rmse=target)}
    models = {}

    # training is timed without record_path (which solves for the coefficients at every step);
    # the recorded fits, identical otherwise, give the support-vector counts below
    log(f"training MRR-LSSVR (N={N}, Q={Q}) ...")
    t_mrr = wall_s(lambda: MRRLSSVR(Q=Q, gamma=gamma, v=v).fit(X, Y), repeats=3)
    models["mrr"] = MRRLSSVR(Q=Q, gamma=gamma, v=v, record_path=True).fit(X, Y)
    log(f"training RR-LSSVR (3 outputs x Q={Q}) ...")
    t_rr = wall_s(lambda: RRLSSVR(Q=Q, gamma=gamma, v=v).fit(X, Y), repeats=1)
    models["rr"] = RRLSSVR(Q=Q, gamma=gamma, v=v, record_path=True).fit(X, Y)
    log("training full LSSVR ...")
    models["lssvr"] = LSSVR(gamma=gamma, v=v)
    t_full = wall_s(lambda: models["lssvr"].fit(X, Y), repeats=1)
    log("training BP-NN (scikit-learn MLPRegressor) ...")
    try:
        models["bpnn"] = BPNN(hidden_layer_sizes=(20,))
        t_nn = wall_s(lambda: models["bpnn"].fit(X, Y), repeats=1)
    except ImportError as exc:
        models.pop("bpnn")
        t_nn = None
        log(f"  skipped: {exc}")
    out["train_s"] = {"mrr": t_mrr, "rr": t_rr, "lssvr": t_full, "bpnn": t_nn}
    out["train_ratio_rr_over_mrr"] = t_rr["best_s"] / t_mrr["best_s"]

    out["n_support"] = {"mrr": models["mrr"].n_support_, "rr": models["rr"].n_support_,
                        "rr_total": int(sum(models["rr"].n_support_)), "lssvr": N}
    out["test_rel_rmse"] = {k: _rel_rmse(m.predict(Xt), Yt) for k, m in models.items()}

    log(f"support vectors to reach a test RMSE of {target:.0%} of each output's spread ...")
    mrr_curve = [max(_rel_rmse(P, Yt)) for P in models["mrr"].staged_predict(Xt)]
    rr_need = []
    for m in range(3):
        curve = [float(np.sqrt(((P - Yt[:, m]) ** 2).mean()) / Yt[:, m].std())
                 for P in models["rr"].staged_predict_output(Xt, m)]
        rr_need.append(_first_reaching(curve, target))
    n_mrr = _first_reaching(mrr_curve, target)
    out["support_to_target"] = {
        "mrr": n_mrr, "rr_per_output": rr_need,
        "rr_total": int(sum(rr_need)) if None not in rr_need else None,
    }
    if n_mrr and None not in rr_need:
        out["support_to_target"]["rr_total_over_mrr"] = sum(rr_need) / n_mrr

    log(f"single-sample predict latency ({repeats} calls each) ...")
    x0 = Xt[0].copy()
    # same-run yardstick of this machine's speed at this moment: one small numpy call
    z = np.linspace(-1.0, 0.0, 300)
    out["numpy_call_us"] = latency_us(lambda: np.exp(z), repeats=repeats)
    out["predict_one_us"] = {k: latency_us(lambda m=m: m.predict(x0), repeats=repeats) for k, m in models.items()}
    out["predict_one_in_numpy_calls"] = {
        k: v["median_us"] / out["numpy_call_us"]["median_us"] for k, v in out["predict_one_us"].items()}
    out["predict_one_ratio_lssvr_over_mrr"] = (
        out["predict_one_us"]["lssvr"]["median_us"] / out["predict_one_us"]["mrr"]["median_us"])
    log("the shipped estimators, one frame each ...")
    out["shipped_frame_us"] = shipped_frame_us(repeats)
    log("batch throughput (1000 samples per call) ...")
    out["batch_samples_per_s"] = {
        k: len(Xt) / wall_s(lambda m=m: m.predict(Xt), repeats=5)["best_s"] for k, m in models.items()}
    return out


def shipped_frame_us(repeats: int = 2000) -> dict:
    """One frame's estimator cost of the shipped methods on a frame of the fig7 case: ``mrr-level`` and
    ``mrr-paper`` (``estimate``: the learned map), ``mrr`` (``correct``: its learned gain at
    the operating point and the step on the onboard model's residuals; the onboard solve it
    shares with every method is not counted) and ``mrr predict`` (the gain's predict alone)."""
    from turboshaft.estimation.registry import create
    from turboshaft.signals import CHANNELS

    x = np.array([300.0, 20.0, 91.6, 100.0, 1.10e6, 3.05e5, 1050.0, 1010.0, 289.0, 640.0])
    out = {name: latency_us(lambda e=create(name): e.estimate(x), repeats=repeats) for name in ("mrr-level", "mrr-paper")}
    track = create("mrr")
    model = x[[CHANNELS.index(c) for c in track.channels]] * 1.001
    D = np.zeros(len(track.unknowns))
    out["mrr"] = latency_us(lambda: track.correct(x, model, D), repeats=repeats)
    out["mrr predict"] = latency_us(lambda: track.predict(x), repeats=repeats)   # G and S alone, no step
    return out


def format_table(r: dict) -> str:
    s = r["settings"]
    lines = [f"learning benchmark: N={s['N']}, {s['d']} inputs, {s['M']} outputs, Q={s['Q']}, "
             f"gamma=2^18, v={s['v']} ({s['problem']})", ""]
    head = f"{'method':<10}{'train s':>10}{'SVs':>22}{'test rel. RMSE (3 outputs)':>34}{'1-sample µs (med/p99)':>26}{'batch /s':>12}"
    lines += [head, "-" * len(head)]
    for k in ("mrr", "rr", "lssvr", "bpnn"):
        if k not in r["test_rel_rmse"]:
            continue
        t = r["train_s"][k]["best_s"]
        nsv = r["n_support"].get(k, "-")
        nsv = f"{sum(nsv)} ({'+'.join(map(str, nsv))})" if isinstance(nsv, list) else str(nsv)
        err = " ".join(f"{e:7.4f}" for e in r["test_rel_rmse"][k])
        lat = r["predict_one_us"][k]
        lines.append(f"{k:<10}{t:>10.3f}{nsv:>22}{err:>34}{lat['median_us']:>14.1f} / {lat['p99_us']:<9.1f}"
                     f"{r['batch_samples_per_s'][k]:>12.0f}")
    st = r["support_to_target"]
    lines += ["", f"support vectors to reach test rel. RMSE <= {s['target_rel_rmse']:.0%} on every output: "
              f"MRR-LSSVR {st['mrr']}, RR-LSSVR {st['rr_total']} ({' + '.join(map(str, st['rr_per_output']))})"
              + (f", ratio RR/MRR = {st['rr_total_over_mrr']:.2f}" if "rr_total_over_mrr" in st else ""),
              f"training time ratio RR/MRR = {r['train_ratio_rr_over_mrr']:.2f}; "
              f"1-sample latency ratio LSSVR/MRR = {r['predict_one_ratio_lssvr_over_mrr']:.1f}; one MRR-LSSVR "
              f"prediction = {r['predict_one_in_numpy_calls']['mrr']:.1f} x one np.exp(300) call "
              f"({r['numpy_call_us']['median_us']:.2f} µs on this machine now)"]
    if "shipped_frame_us" in r:
        lines.append("shipped estimators, one frame (median / p99 µs): " + ", ".join(
            f"{k} {v['median_us']:.1f} / {v['p99_us']:.1f}" for k, v in r["shipped_frame_us"].items())
            + f"; the full LSSVR above {r['predict_one_us']['lssvr']['median_us']:.1f}")
    return "\n".join(lines)
