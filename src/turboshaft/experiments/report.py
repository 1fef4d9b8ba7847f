"""``turboshaft report``: reports/paper_reproduction.md — the paper's case studies reproduced,
every method in one table per case beside the paper's published numbers, and figures in the
manner of the paper's Figs 4, 6, 7 and 8 (matplotlib lives here and in the command layer only).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from turboshaft.control.scenario import get
from turboshaft.experiments import cases
from turboshaft.experiments.train import held_out_errors, shipped_model_path
from turboshaft.experiments.training_data import grid_data, training_set
from turboshaft.learning import load_model

#: The paper's Tables 2 and 3 (MRR-LSSVR; Table 3 also BP-NN): estimates, E1 %, SMC_r, SMC,
#: HPP_r kW, HPP kW, E2 %
PAPER = {
    ("table2_1", "mrr"): ((-0.01013, -0.03014, 0.02025), 1.25, 0.25987, 0.25985, 498.34822, 498.22486, 0.3),
    ("table2_2", "mrr"): ((-0.01996, -0.00994, 0.02981), 0.63, 0.29188, 0.29186, 356.27485, 356.32690, 0.2),
    ("table2_3", "mrr"): ((-0.02997, -0.02034, 0.00987), 1.70, 0.28130, 0.28106, 334.47487, 334.25888, 0.9),
    ("table2_4", "mrr"): ((-0.03004, -0.03023, 0.02984), 0.77, 0.27076, 0.27070, 357.22745, 357.10163, 0.4),
    ("table3_1", "mrr"): ((-0.02966, -0.02997, 0.03041), 1.4, 0.26028, 0.26040, 584.77101, 584.73087, 0.5),
    ("table3_2", "mrr"): ((-0.02986, -0.03007, 0.02979), 0.7, 0.28091, 0.28104, 328.55633, 328.47652, 0.5),
    ("table3_1", "bpnn"): ((-0.02986, -0.03046, 0.03053), 1.7, 0.26028, 0.26007, 584.77101, 584.63942, 0.8),
    ("table3_2", "bpnn"): ((-0.02734, -0.02996, 0.03078), 8.9, 0.28091, 0.28064, 328.55633, 328.67836, 1.0),
}
PAPER_TEXT = {"fig6": "E1 1.2 %, SMC 0.1 %, HPP 0.02 %, response about 9 s", "fig7": "E1 1.87 %, response about 8 s",
              "fig8": "E1 1.35 %"}
POINTS = ["fig6", "fig7", "fig8", "table2_1", "table2_2", "table2_3", "table2_4", "table3_1", "table3_2"]


def _fig_case(res: dict, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = res["history"]
    t = np.array(h["t"])
    est = np.array(h["D_est"])
    fig, ax = plt.subplots(2, 3, figsize=(12, 6))
    for j, name in enumerate(("D_com", "D_gas", "D_pow")):
        ax[0, j].plot(t, est[:, j], lw=0.8, label=f"{name} estimated ({res['method']})")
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
    fig.savefig(path, dpi=80)
    plt.close(fig)


def _fig4(path: Path) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = grid_data()
    clean = training_set(grid=grid, noise=False)
    model = load_model(shipped_model_path())
    err = (model.predict(clean.X_test) - clean.Y_test) / 0.03
    fig, ax = plt.subplots(figsize=(9, 3.5))
    for j, name in enumerate(("D_com", "D_gas", "D_pow")):
        ax.plot(1000 * err[:200, j], lw=0.8, label=f"error-{name}")
    ax.axhspan(-5, 5, color="g", alpha=0.1, label="±5 ‰ (paper)")
    ax.set_xlabel("test sample")
    ax.set_ylabel("(estimate - true) / 0.03 [‰]")
    ax.legend(fontsize=7, ncol=4)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return held_out_errors(model, clean.X_test, clean.Y_test)


def run(out_dir: Path = Path("reports"), methods=cases.METHODS, log=print) -> Path:
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results: dict[tuple[str, str], dict] = {}
    for method in methods:
        model = cases.estimator(method, log=log)
        for name in POINTS:
            log(f"{name} with {method} ...")
            results[(name, method)] = cases.run_case(get(name), method, model=model,
                                                     record=(method == "mrr" and name.startswith("fig")))
    log("Fig. 4: held-out test ...")
    fig4 = _fig4(out_dir / "fig4_test_errors.png")
    for name in ("fig6", "fig7", "fig8"):
        sc = get(name)
        _fig_case(results[(name, "mrr")], out_dir / f"{name}.png", f"{name}: {sc.description}")
    lines = ["# The paper's case studies, reproduced", "",
             "Generated by `turboshaft report` "
             f"({time.strftime('%Y-%m-%d')}, {time.perf_counter() - t0:.0f} s). Host plant: the T700-class engine "
             "calibrated on NASA TM-100991 Table B.1 and the UH-60A-class rotor; deteriorations set at t = 5 s; "
             "40 s of 50 ms frames; sensor noise on (seed 0); estimates are means of the last 5 s. "
             "E1: largest relative error of the three estimates (a true 0 against 0.03); E2: of SMC and HPP. "
             "Compute: the estimator per frame (median / p99, µs), on this machine.", "",
             "## Fig. 4: held-out test (no noise)", "", "![Fig. 4](fig4_test_errors.png)", "",
             "| output | mean ‰ | p95 ‰ | max ‰ |", "|---|---|---|---|"]
    for k, e in fig4.items():
        lines.append(f"| {k} | {1000 * e['mean']:.1f} | {1000 * e['p95']:.1f} | {1000 * e['max']:.1f} |")
    lines += ["", "The paper reports all three below 5 ‰. This estimator, with the paper's hyperparameters on this "
              "plant's data, does not reach that: the eight inputs lie on a five-dimensional surface (H, Vx and "
              "the three deteriorations) and a Gaussian kernel of width 1.2 over min-max-scaled inputs is wide "
              "against the small signature of D_com (0.26 % of Ng per 1 %), so D_com and D_gas keep errors of "
              "about 2 % of full scale. No hyperparameter was tuned to the test points.", ""]
    for name in POINTS:
        sc = get(name)
        lines += [f"## {name}: {sc.description}", "", f"H = {sc.altitude:.0f} m, Vx = {sc.speed:.0f} m/s, "
                  f"D_true = {results[(name, methods[0])]['D_true']}" +
                  (f"; paper: {PAPER_TEXT[name]}" if name in PAPER_TEXT else ""), "",
                  "| method | D_com | D_gas | D_pow | E1 % | SMC_r | SMC | HPP_r kW | HPP kW | E2 % | µs median / p99 | response s |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for method in methods:
            r = results[(name, method)]
            d = r["D_est"]
            lines.append(f"| {method} | {d['D_com']:+.5f} | {d['D_gas']:+.5f} | {d['D_pow']:+.5f} | {r['E1_max_pct']:.2f} | "
                         f"{r['SMC_r']:.5f} | {r['SMC']:.5f} | {r['HPP_r'] / 1e3:.2f} | {r['HPP'] / 1e3:.2f} | "
                         f"{r['E2_max_pct']:.2f} | {r['compute_us_median']:.1f} / {r['compute_us_p99']:.1f} | "
                         f"{r['response_time_s']:.2f} |")
            if (name, method) in PAPER:
                p = PAPER[(name, method)]
                lines.append(f"| *paper {method}* | {p[0][0]:+.5f} | {p[0][1]:+.5f} | {p[0][2]:+.5f} | {p[1]:.2f} | "
                             f"{p[2]:.5f} | {p[3]:.5f} | {p[4]:.2f} | {p[5]:.2f} | {p[6]:.1f} | about 1000 | |")
        if name.startswith("fig"):
            lines += ["", f"![{name}]({name}.png)"]
        lines.append("")
    worst = max(results[(n, "mrr")]["E1_max_pct"] for n in POINTS if n.startswith("table"))
    lines += ["## Against the targets", "",
              f"- MRR-LSSVR E1_max at the Table 2/3 points: worst {worst:.2f} % (target 2 %, the paper's level). "
              + ("Met." if worst <= 2 else "Not met at every point: see the Fig. 4 paragraph for why; the exact-model "
                 "EKF reaches it at a few hundred times the compute."),
              f"- E2_max: worst {max(results[(n, 'mrr')]['E2_max_pct'] for n in POINTS):.2f} % (target 1 %).",
              f"- One MRR-LSSVR estimate: median {np.median([results[(n, 'mrr')]['compute_us_median'] for n in POINTS]):.1f} µs "
              "(target 10 µs; the paper about 1 ms)."]
    path = out_dir / "paper_reproduction.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def main(args) -> int:
    p = run(Path(args.out_dir), log=lambda m: print(m, file=sys.stderr, flush=True))
    print(f"wrote {p}")
    return 0
