"""``turboshaft report``: reports/paper_reproduction.md — the paper's case studies reproduced
with every method over several sensor-noise seeds, beside the paper's published numbers, and
figures in the manner of the paper's Figs 4, 6, 7 and 8 (matplotlib lives here and in the
command layer only).

Sections: the paper's own numbers re-checked with :mod:`.metrics`; the summary per method
(mean over points and seeds, worst point, worst run); every point with every method; the
held-out test of Fig. 4; the adaptive loop's filter (E1, E2, response time against its time
constant); the sensitivity to the training draw; the figures; the targets.

Why one file of some 370 lines: one report, its sections in order; the figures and the
tables read the same per-point results.
"""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import numpy as np

from turboshaft import signals
from turboshaft.control.scenario import get
from turboshaft.estimation.registry import METHODS, shipped_model_path
from turboshaft.evaluation import metrics, paper
from turboshaft.fileio import cache_dir
from turboshaft.learning import FORMAT_VERSION, load_model
from turboshaft.reports import save_figure
from turboshaft.studies import cases
from turboshaft.training.baselines import build, cached_model_file
from turboshaft.training.data import grid_data, training_set
from turboshaft.training.fit import fit_mrr, held_out_errors, settings_of

#: sensor seeds per point and method: the 5-seed mean of E1 at a -0.01 point still moves by
#: about 0.4 points from one set of seeds to another (the estimates are at the sensors'
#: information limit, see the report), so ten
SEEDS = 10
FILTER_GRID = ("none", "lowpass:1", "lowpass:4", "cusum")
FILTER_SEEDS = 5
TRAINING_DRAWS = 5


def _fig_case(res: dict, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = res["history"]
    t = np.array(h["t"])
    est = np.array(h["D_est"])
    raw = np.array(h["D_raw"])
    fig, ax = plt.subplots(2, 3, figsize=(12, 6))
    for j, name in enumerate(("D_com", "D_gas", "D_pow")):
        ax[0, j].plot(t, raw[:, j], lw=0.5, color="0.7", label=f"{name} per frame")
        ax[0, j].plot(t, est[:, j], lw=1.0, label=f"{name} to the onboard model ({res['method']})")
        ax[0, j].step([0, 5, t[-1]], [0, res["D_true"][name], res["D_true"][name]], where="post", color="k",
                      lw=1.2, label=f"{name} real")
        ax[0, j].set_title(name)
        ax[0, j].legend(fontsize=7)
    ax[1, 0].plot(t, h["Ng_r"], "k", lw=1.2, label="Ng real")
    ax[1, 0].plot(t, h["Ng"], "--", lw=1, label="Ng adaptive")
    ax[1, 0].plot(t, h["Np_r"], "k:", lw=1.2, label="Np real")
    ax[1, 0].plot(t, h["Np"], "-.", lw=1, label="Np adaptive")
    ax[1, 0].set_ylabel("%")
    ax[1, 1].plot(t, h["SMC_r"], "k", lw=1.2, label="SMC real")
    ax[1, 1].plot(t, h["SMC"], "--", lw=1, label="SMC adaptive")
    ax[1, 2].plot(t, np.array(h["HPP_r"]) / 1e3, "k", lw=1.2, label="HPP real")
    ax[1, 2].plot(t, np.array(h["HPP"]) / 1e3, "--", lw=1, label="HPP adaptive")
    ax[1, 2].set_ylabel("kW")
    for a in ax.flat:
        a.grid(alpha=0.3)
        a.set_xlabel("t [s]")
    for a in ax[1]:
        a.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=80)


def _fig4(path: Path) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    clean = training_set(grid=grid_data(), noise=False)
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    out = {}
    for ax, method in zip(axes, ("mrr-level", "mrr-paper")):
        model = load_model(shipped_model_path(method))
        err = (model.predict(clean.X_test) - clean.Y_test) / signals.FULL_SCALE
        for j, name in enumerate(("D_com", "D_gas", "D_pow")):
            ax.plot(1000 * err[:200, j], lw=0.8, label=f"error-{name}")
        ax.axhspan(-5, 5, color="g", alpha=0.1, label="±5 ‰ (paper)")
        ax.set_ylabel("(est. - true) / 0.03 [‰]")
        ax.set_title(f"{method} ({METHODS[method].label})", fontsize=9)
        ax.legend(fontsize=7, ncol=4)
        ax.grid(alpha=0.3)
        out[method] = held_out_errors(model, clean.X_test, clean.Y_test)
    axes[-1].set_xlabel("held-out sample (noise-free)")
    fig.tight_layout()
    save_figure(fig, path, dpi=80)
    return out


def _fig_summary(table: dict, methods, path: Path) -> None:
    """E1 per point and method: mean over seeds with the seeds' range."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(11, 4))
    w = 0.8 / len(methods)
    for k, m in enumerate(methods):
        xs = np.arange(len(paper.POINTS)) + (k - (len(methods) - 1) / 2) * w
        mean = [table[(p, m)]["E1_max_pct"]["mean"] for p in paper.POINTS]
        lo = [table[(p, m)]["E1_max_pct"]["best"] for p in paper.POINTS]
        hi = [table[(p, m)]["E1_max_pct"]["worst"] for p in paper.POINTS]
        ax.bar(xs, mean, w, label=METHODS[m].label,
               yerr=[np.subtract(mean, lo), np.subtract(hi, mean)], capsize=2, error_kw={"lw": 0.7})
    pub = [paper.published_e1(p) for p in paper.POINTS]
    ax.plot(np.arange(len(paper.POINTS)), pub, "k*", ms=9, label="paper (MRR-LSSVR)")
    ax.axhline(paper.E1_CLAIM_PCT, color="r", lw=0.8, ls="--", label="paper's claim: below 2 %")
    ax.set_xticks(np.arange(len(paper.POINTS)), paper.POINTS)
    ax.set_ylabel("E1 (paper's definition) %")
    ax.set_title(f"E1 per point: mean over {SEEDS} sensor seeds, bars from best to worst seed", fontsize=9)
    ax.legend(fontsize=7, ncol=4)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    save_figure(fig, path, dpi=80)


def _paper_check_lines() -> list[str]:
    lines = ["## The paper's own numbers, re-checked", "",
             "E1 recomputed from each printed column with this project's definition (relative to the true value), "
             "and E2 from the printed SMC and HPP columns. The E2 column is printed in per mille although labelled %; "
             "in this report the paper's E2 is quoted in % as recomputed.", "",
             "| point | method | E1 printed % | E1 recomputed % | E2 printed | E2 from the table's columns % |",
             "|---|---|---|---|---|---|"]
    for (pt, m), p in paper.TABLES.items():
        lines.append(f"| {pt} | {m} | {p.e1_pct:.2f} | {p.e1_recomputed_pct():.2f} | {p.e2_printed:.1f} | "
                     f"{p.e2_from_table_pct():.3f} |")
    return lines + [""]


def _information_lines(table: dict, methods) -> list[str]:
    from turboshaft.studies import information as inf

    learned = [m for m in ("mrr-level", "mrr-paper", "rr", "lssvr", "bpnn") if m in methods]
    ests = {m: build(m, log=lambda *a: None) for m in learned}
    lines = ["", "## The sensors' information limit", "",
             "Per-frame standard deviation (x 1e-4) of D_com / D_gas / D_pow: the Cramér-Rao bound of one frame (the "
             "engine model linearized at the point, p3, p44, T44, T45, Ng, Np, H, Vx measured with the sensor model's "
             "noise; `turboshaft.studies.information`) against each learned estimator's own (its Jacobian times the "
             "same noise). An estimate averaged over n frames cannot beat the bound / sqrt(n); 'E1 floor' is the E1 an "
             "unbiased estimator at the bound would show on average for a 25 s mean (500 frames, about what the cusum "
             "filter averages by the end of a case).", "",
             "| point | bound | " + " | ".join(learned) + " | E1 floor, 25 s % | mrr E1 % (mean over seeds) |",
             "|---|---|" + "---|" * len(learned) + "---|---|"]
    for p in paper.POINTS:
        sc = get(p)
        h = sc.health_events[0][1]
        b = inf.information_bound(sc.altitude, sc.speed, h)
        _, x0 = inf.operating_point(sc.altitude, sc.speed, h)
        own = [" / ".join(f"{1e4 * v:.1f}" for v in inf.estimator_noise(ests[m], x0)) for m in learned]
        truth = [h.get(k, 0.0) for k in ("D_com", "D_gas", "D_pow")]
        e1 = table[(p, "mrr")]["E1_max_pct"]["mean"] if (p, "mrr") in table else float("nan")
        lines.append(f"| {p} | {' / '.join(f'{1e4 * v:.1f}' for v in b)} | " + " | ".join(own) +
                     f" | {inf.e1_floor(b, truth, 500):.2f} | {e1:.2f} |")
    return lines


def _training_draws(log, draws: int = TRAINING_DRAWS) -> list[dict]:
    """mrr-level's settings retrained on ``draws`` training draws (samples and noise), each judged on
    the nine points with one sensor seed; model files kept in the cache."""
    s = settings_of("mrr-level")
    rows = []
    for draw in range(draws):
        key = hashlib.sha256(json.dumps({**s, "grid": grid_data().key, "model_format": FORMAT_VERSION},
                                        sort_keys=True).encode()).hexdigest()[:12]
        path = cache_dir() / f"report-mrr-level-draw{draw}-{key}.npz"
        if not cached_model_file(path, "MRRLSSVR", f"training draw {draw}", log):
            model, _ = fit_mrr(s, seed=draw)
            model.save(path)
        runs = cases.run_many([(p, "mrr-level", 0, None, str(path), False) for p in paper.POINTS], log=log,
                              label=f"training draw {draw}")
        e1 = [r["E1_max_pct"] for r in runs]
        rows.append({"draw": draw, "mean": float(np.mean(e1)), "worst": float(np.max(e1)),
                     "worst_point": paper.POINTS[int(np.argmax(e1))]})
    return rows


def run(out_dir: Path = Path("reports"), methods=tuple(METHODS), seeds: int = SEEDS, log=print) -> Path:
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    seeds_l = list(range(seeds))
    # the filter and training-draw studies take as many seeds and draws as asked for, up to theirs
    filter_seeds, n_draws = min(seeds, FILTER_SEEDS), min(seeds, TRAINING_DRAWS)
    jobs = [(p, m, s, None, None, s == 0 and m == "mrr" and p.startswith("fig"))
            for m in methods for p in paper.POINTS for s in seeds_l]
    runs = cases.run_many(jobs, log=log, label=f"{len(methods)} methods x {len(paper.POINTS)} points x {seeds} seeds")
    by = {}
    for j, r in zip(jobs, runs):
        by.setdefault((j[0], j[1]), []).append(r)
    table = {k: cases.summarize(v) for k, v in by.items()}
    log("the adaptive loop's filter ...")
    sjobs = [(p, "mrr-level", s, spec, None, False) for spec in FILTER_GRID for p in paper.POINTS
             for s in range(filter_seeds)]
    sruns = cases.run_many(sjobs, log=log, label="filter time constants")
    smooth = {}
    for j, r in zip(sjobs, sruns):
        smooth.setdefault(j[3], []).append(r)
    log("training-draw sensitivity ...")
    draws = _training_draws(log, n_draws)
    log("Fig. 4: held-out test ...")
    fig4 = _fig4(out_dir / "fig4_test_errors.png")
    _fig_summary(table, methods, out_dir / "e1_by_point.png")
    for name in ("fig6", "fig7", "fig8"):
        rec = next(r for j, r in zip(jobs, runs) if j[0] == name and j[1] == "mrr" and j[2] == 0)
        _fig_case(rec, out_dir / f"{name}.png", f"{name}: {get(name).description} (mrr, sensor seed 0)")

    def cell(s: dict, fmt: str = ".2f") -> str:
        return f"{s['mean']:{fmt}} ± {s['std']:{fmt}}"

    lines = ["# The paper's case studies, reproduced", "",
             f"Generated by `turboshaft report` ({time.strftime('%Y-%m-%d')}, {time.perf_counter() - t0:.0f} s on this "
             "machine). Host plant: the T700-class engine calibrated on NASA TM-100991 Table B.1 and the UH-60A-class "
             "rotor; deteriorations set at t = 5 s; 40 s of 50 ms frames with sensor noise; every point run with "
             f"{seeds} sensor-noise seeds (0-{seeds - 1}); estimates, SMC and HPP are means of the last 5 s.", "",
             "**E1** is the paper's: the largest of |D_est - D_true| / |D_true| over the three deteriorations (a true 0 "
             "measured against full scale 0.03). **fs** is the same error against full scale 0.03 — not the paper's "
             "quantity, up to three times more lenient at a true -0.01. **E2**: the larger relative error of SMC and "
             "HPP. Response: s after the event until the 1 s mean of every estimate stays within 0.002 of its final "
             "value. Figures are mean ± standard deviation over seeds; 'worst' is the worst seed.", "",
             "Methods: " + "; ".join(f"`{m}` {METHODS[m].label}" for m in methods) + ". Settings of `mrr-level` and "
             "`mrr-paper`: [selection.md](selection.md); of `mrr`'s gain: `turboshaft train --tracking --select`. The "
             "baselines are trained on the same samples with the same training noise and kernel as `mrr-level`.", ""]
    lines += _paper_check_lines()
    lines += ["## Summary per method", "", "![E1 by point](e1_by_point.png)", "",
              f"Mean over the nine points and {seeds} seeds; worst point = the point with the largest mean over seeds.",
              "", "| method | E1 % mean | E1 % worst point (mean over seeds) | E1 % worst run | fs % mean | E2 % mean | "
              "E2 % worst run | response s mean (fig6 / fig7) | µs per estimate (median) |",
              "|---|---|---|---|---|---|---|---|---|"]
    summary = {}
    for m in methods:
        pts = {p: table[(p, m)] for p in paper.POINTS}
        e1_means = {p: s["E1_max_pct"]["mean"] for p, s in pts.items()}
        worst_p = max(e1_means, key=e1_means.get)
        allruns = [r for p in paper.POINTS for r in by[(p, m)]]
        summary[m] = {"e1_mean": float(np.mean([r["E1_max_pct"] for r in allruns])),
                      "e1_worst_point": e1_means[worst_p], "worst_point": worst_p,
                      "e1_worst_run": max(r["E1_max_pct"] for r in allruns),
                      "e2_mean": float(np.mean([r["E2_max_pct"] for r in allruns])),
                      "e2_worst": max(r["E2_max_pct"] for r in allruns),
                      "resp": (pts["fig6"]["response_time_s"]["mean"], pts["fig7"]["response_time_s"]["mean"]),
                      "us": float(np.median([r["compute_us_median"] for r in allruns]))}
        s = summary[m]
        lines.append(f"| {m} | {s['e1_mean']:.2f} | {s['e1_worst_point']:.2f} ({worst_p}) | {s['e1_worst_run']:.2f} | "
                     f"{np.mean([r['full_scale_err_pct'] for r in allruns]):.2f} | {s['e2_mean']:.3f} | "
                     f"{s['e2_worst']:.3f} | {s['resp'][0]:.1f} / {s['resp'][1]:.1f} | {s['us']:.1f} |")
    pub = [paper.published_e1(p) for p in paper.POINTS]
    lines += [f"| *paper, MRR-LSSVR* | {np.mean(pub):.2f} (one run per point) | {max(pub):.2f} ({paper.POINTS[int(np.argmax(pub))]}) | | | "
              f"{np.mean([p.e2_from_table_pct() for (pt, m), p in paper.TABLES.items() if m == 'mrr']):.3f} | | "
              "9 / 8 | about 1000 |", ""]
    lines += ["## Every point", ""]
    for name in paper.POINTS:
        sc = get(name)
        d_true = by[(name, methods[0])][0]["D_true"]
        note = paper.FIGURES[name].text if name in paper.FIGURES else ""
        lines += [f"### {name}: {sc.description}", "",
                  f"H = {sc.altitude:.0f} m, Vx = {sc.speed:.0f} m/s, D_true = ({', '.join(f'{v:+.2f}' for v in d_true.values())})"
                  + (f"; paper: {note}" if note else ""), "",
                  "| method | D_com | D_gas | D_pow | E1 % | E1 worst % | fs % | E2 % | response s | µs |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for m in methods:
            s = table[(name, m)]
            d = s["D_est"]
            lines.append(f"| {m} | {d['D_com']['mean']:+.5f} | {d['D_gas']['mean']:+.5f} | {d['D_pow']['mean']:+.5f} | "
                         f"{cell(s['E1_max_pct'])} | {s['E1_max_pct']['worst']:.2f} | {s['full_scale_err_pct']['mean']:.2f} | "
                         f"{cell(s['E2_max_pct'], '.3f')} | {cell(s['response_time_s'], '.1f')} | "
                         f"{s['compute_us_median']['mean']:.1f} |")
            if (name, m) in paper.TABLES or (m == "mrr-paper" and (name, "mrr") in paper.TABLES):
                p = paper.TABLES[(name, "bpnn" if m == "bpnn" else "mrr")]
                lines.append(f"| *paper {p.method}* | {p.estimate[0]:+.5f} | {p.estimate[1]:+.5f} | {p.estimate[2]:+.5f} | "
                             f"{p.e1_pct:.2f} (one run) | | | {p.e2_from_table_pct():.3f} | | about 1000 |")
        if name.startswith("fig"):
            lines += ["", f"![{name}]({name}.png)"]
        lines.append("")
    lines += ["## Fig. 4: held-out test (no noise)", "", "![Fig. 4](fig4_test_errors.png)", "",
              "Mean |error| / 0.03 of the 1000 held-out grid states, noise-free (the paper: every error below 5 ‰).", "",
              "| estimator | D_com mean / p95 ‰ | D_gas mean / p95 ‰ | D_pow mean / p95 ‰ |", "|---|---|---|---|"]
    for m, e in fig4.items():
        lines.append(f"| {m} | " + " | ".join(f"{1000 * e[k]['mean']:.1f} / {1000 * e[k]['p95']:.1f}"
                                                 for k in ("D_com", "D_gas", "D_pow")) + " |")
    lines += ["", "## The adaptive loop's filter", "",
              "`mrr-level` with each filter on its estimates before they correct the onboard model (the loop of the paper's "
              f"Fig. 5); nine points x {filter_seeds} seeds each. `none`: every frame's estimate as it is; `lowpass:TAU`: "
              "a first-order lag of TAU s; `cusum`: the mean of the estimates since the last change detected by a "
              "two-sided CUSUM (k = 0.5, h = 8 standard deviations of the per-frame scatter it learns; up to 30 s of "
              f"memory). The default of the level-line methods is `{METHODS['mrr-level'].filter}` (`mrr`'s: `{METHODS['mrr'].filter}`).", "",
              "| filter | E1 % mean | E1 % worst run | E2 % mean | E2 % worst run | response s, fig6 / fig7 (mean) |",
              "|---|---|---|---|---|---|"]
    for tau, rs in smooth.items():
        f6 = [r["response_time_s"] for r in rs if r["name"] == "fig6"]
        f7 = [r["response_time_s"] for r in rs if r["name"] == "fig7"]
        lines.append(f"| {tau} | {np.mean([r['E1_max_pct'] for r in rs]):.2f} | {max(r['E1_max_pct'] for r in rs):.2f} | "
                     f"{np.mean([r['E2_max_pct'] for r in rs]):.3f} | {max(r['E2_max_pct'] for r in rs):.3f} | "
                     f"{np.nanmean(f6):.1f} / {np.nanmean(f7):.1f} |")
    lines += _information_lines(table, methods)
    lines += ["", "## Sensitivity to the training draw", "",
              f"`mrr-level`'s settings retrained on {n_draws} draws of the training samples and their noise (draw 0 is "
              "the shipped one), each judged on the nine points with sensor seed 0.", "",
              "| draw | E1 % mean over points | E1 % worst point |", "|---|---|---|"]
    for d in draws:
        lines.append(f"| {d['draw']} | {d['mean']:.2f} | {d['worst']:.2f} ({d['worst_point']}) |")
    spread_mean = metrics.spread(d["mean"] for d in draws)
    lines += ["", f"Across draws the mean E1 is {spread_mean['mean']:.2f} ± {spread_mean['std']:.2f} % "
              f"(from {spread_mean['best']:.2f} to {spread_mean['worst']:.2f} %).", ""]
    lines += _targets(summary, fig4, methods, by)
    from turboshaft.fileio import atomic_output

    path = out_dir / "paper_reproduction.md"
    with atomic_output(path, "w") as f:              # whole or not at all (an interrupt leaves the old one)
        f.write("\n".join(lines) + "\n")
    with atomic_output(out_dir / "paper_reproduction.json", "w") as f:
        f.write(json.dumps({"summary": summary, "table": {f"{p}|{m}": v for (p, m), v in table.items()}}, indent=0))
    return path


def paired_difference(by: dict, a: str, b: str) -> dict:
    """E1 of ``a`` minus E1 of ``b`` over the same points and seeds (the same sensor noise):
    mean, standard error and the count."""
    d = np.array([ra["E1_max_pct"] - rb["E1_max_pct"] for p in paper.POINTS
                  for ra, rb in zip(by[(p, a)], by[(p, b)])])
    return {"mean": float(d.mean()), "se": float(d.std(ddof=1) / np.sqrt(len(d))), "n": int(len(d))}


def _targets(summary: dict, fig4: dict, methods, by: dict) -> list[str]:
    s, sp = summary.get("mrr"), summary.get("mrr-paper")
    lines = ["## Against the targets", ""]
    if s:
        lines.append(f"- `mrr`: worst point {s['e1_worst_point']:.2f} % (target ≤ 1.5 %, goal ≤ 1.0 %), mean over points "
                     f"{s['e1_mean']:.2f} % (target ≤ 1.0 %), E2 worst run {s['e2_worst']:.3f} % (target ≤ 0.3 %); "
                     f"response at fig6 / fig7 {s['resp'][0]:.1f} / {s['resp'][1]:.1f} s (target ≤ 9 s; paper 9 / 8 s).")
    if sp:
        lines.append(f"- `mrr-paper`: worst point {sp['e1_worst_point']:.2f} % (the paper's claim: below "
                     f"{paper.E1_CLAIM_PCT:g} %), mean {sp['e1_mean']:.2f} %.")
    if "mrr-level" in fig4:
        worst = max(fig4["mrr-level"][k]["mean"] for k in fig4["mrr-level"]) * 1000
        lines.append(f"- Held-out noise-free grid error of `mrr-level`, largest mean over outputs: {worst:.1f} ‰ "
                     "(target ≤ 10 ‰, goal ≤ 5 ‰, the paper's Fig. 4).")
    if s:
        lines.append("- `mrr` against each other method, paired over the same points and sensor seeds (mean difference "
                     "of E1 ± its standard error; 'beats' where it is more than two standard errors below 0):")
        for other in ("mrr-level", "bpnn", "rr", "mrr-paper", "lssvr", "ekf"):
            if other in summary:
                o = summary[other]
                d = paired_difference(by, "mrr", other)
                if d["mean"] < -2 * d["se"]:
                    verdict = "beats"
                elif d["mean"] > 2 * d["se"]:
                    verdict = "is **beaten by**"
                else:
                    verdict = "**ties** with (the difference is within the seeds' spread)"
                lines.append(f"  - `mrr` {verdict} `{other}`: {d['mean']:+.3f} ± {d['se']:.3f} points over {d['n']} runs "
                             f"(means {s['e1_mean']:.2f} against {o['e1_mean']:.2f} %; worst point "
                             f"{s['e1_worst_point']:.2f} against {o['e1_worst_point']:.2f} %).")
    return lines + [""]
