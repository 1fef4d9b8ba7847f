"""``turboshaft train``: the paper's estimator from the plant's steady states.

1. Training data (:mod:`.training_data`): the 121 x 64 grid, N = 2160 samples drawn from it
   with white noise on the inputs, 1000 others held out. The paper gives no noise level. At
   gamma = 2^18 the LSSVR all but interpolates, so input noise at the full sensor level biases
   it (errors in variables); the level, 0.3 x the sensor model's, is the one with the lowest
   held-out error on the noise-free grid test (0, 0.1, 0.3, 1 tried: mean |error|/0.03 of
   D_com/D_gas/D_pow 20.4/18.6/5.9, 20.0/18.7/5.1, 19.7/18.0/5.5, 20.6/27.8/12.2 ‰), chosen
   without looking at the case studies.
2. PS (:func:`turboshaft.learning.select_parameters`) on the 17 candidates of the paper's
   section 3.2 (Table 1 less T4, p4, T41, p41, T2, p2, T8), on 1000 of the training samples.
3. MRR-LSSVR with the paper's settings (Q = 300, epsilon = 0, gamma = 2^18, v = 1.2) on the
   paper's eight inputs H, Vx, Ng, Np, p3, p44, T44, T45. Inputs are min-max scaled over the
   grid's noiseless range; Np, which is 100 % in every steady state, over 98-102 % so that its
   sensor noise is not blown up to the full unit range.
4. Held-out errors of D_com, D_gas, D_pow relative to full scale (0.03), and the model file.
"""

from __future__ import annotations

import json
import sys
import time
from importlib import resources
from pathlib import Path

import numpy as np

from turboshaft.experiments.training_data import CANDIDATES, OUTPUTS, add_noise, grid_data, training_set, unit
from turboshaft.learning import MRRLSSVR, select_parameters
from turboshaft.sensors import CHANNELS

PAPER_SETTINGS = dict(Q=300, epsilon=0.0, gamma=2.0**18, v=1.2)
TRAINING_NOISE_SCALE = 0.3
FULL_SCALE = 0.03
NP_RANGE = (98.0, 102.0)


def shipped_model_path() -> Path:
    return Path(str(resources.files("turboshaft.data").joinpath("estimator_mrr.npz")))


def input_ranges(grid, names=CHANNELS) -> list[tuple[float, float]]:
    return [NP_RANGE if n == "Np" else (float(grid.variables[n].min()), float(grid.variables[n].max())) for n in names]


def held_out_errors(model, X, Y) -> dict:
    err = np.abs(model.predict(X) - Y) / FULL_SCALE
    return {name: {"mean": float(err[:, i].mean()), "p95": float(np.percentile(err[:, i], 95)),
                   "max": float(err[:, i].max())} for i, name in enumerate(OUTPUTS)}


def run(out: Path | None = None, ps: bool = True, log=print) -> dict:
    t0 = time.perf_counter()
    log("training data: 121 x 64 steady states (cached after the first run) ...")
    grid = grid_data(progress=lambda i, n: log(f"  {i}/{n} flight conditions") if i % 20 == 0 or i == n else None)
    ts = training_set(grid=grid, noise_scale=TRAINING_NOISE_SCALE)
    report: dict = {"data": ts.settings, "grid_seconds": time.perf_counter() - t0}
    if ps:
        log("PS over the 17 candidates (1000 samples) ...")
        rng = np.random.default_rng(1)
        Xc = np.column_stack([grid.variables[n] for n in CANDIDATES])
        idx = rng.choice(len(Xc), size=1000, replace=False)
        res = select_parameters(add_noise(Xc[idx], CANDIDATES, rng), grid.health[idx], CANDIDATES, n_keep=8,
                                gamma=PAPER_SETTINGS["gamma"], v=PAPER_SETTINGS["v"])
        paper = {"H", "Vx", "Ng", "Np", "p3", "p44", "T44", "T45"}
        report["ps"] = {"ranking": res.ranking, "kept": res.kept, "delta_first_round": res.delta_first_round,
                        "keeps_paper_eight": set(res.kept) == paper,
                        "paper_eight_in_ranking": {n: res.ranking.index(n) + 1 for n in sorted(paper)}}
        log(f"  ranking: {', '.join(res.ranking)}")
    log("MRR-LSSVR (Q=300, gamma=2^18, v=1.2) on H, Vx, Ng, Np, p3, p44, T44, T45 ...")
    t1 = time.perf_counter()
    model = MRRLSSVR(**PAPER_SETTINGS, input_ranges=input_ranges(grid)).fit(
        ts.X, ts.Y, input_names=list(CHANNELS), output_names=list(OUTPUTS),
        input_units=[unit(n) for n in CHANNELS], output_units=["1"] * 3)
    report["fit_seconds"] = time.perf_counter() - t1
    report["n_support"] = int(model.n_support_)
    report["held_out"] = held_out_errors(model, ts.X_test, ts.Y_test)
    clean = training_set(grid=grid, noise=False)   # same draw, no noise: the paper's Fig. 4 test
    report["held_out_noise_free"] = held_out_errors(model, clean.X_test, clean.Y_test)
    if out is not None:
        path = model.save(out, extra={"training": ts.settings, "held_out_relative_to_0.03": report["held_out"],
                                      "envelope": {"H_m": [0, 1000], "Vx_mps": [0, 50]}})
        report["model_file"] = str(path)
        log(f"wrote {path} ({path.stat().st_size / 1024:.0f} KiB)")
    return report


def format_report(r: dict) -> str:
    lines = [f"training: {r['data']['n_train']} samples, {r['data']['n_test']} held out "
             f"({r['data']['drawn']}, noise {'on' if r['data']['noise'] else 'off'})"]
    if "ps" in r:
        lines.append(f"PS ranking: {', '.join(r['ps']['ranking'])}")
        lines.append(f"  kept 8: {', '.join(r['ps']['kept'])}; the paper's eight kept: {r['ps']['keeps_paper_eight']}; "
                     f"their ranks: {r['ps']['paper_eight_in_ranking']}")
    lines.append(f"MRR-LSSVR: {r['n_support']} support vectors, fitted in {r['fit_seconds']:.2f} s")
    lines.append("held-out error |D_est - D_true| / 0.03 (one frame with full sensor noise):")
    for name, e in r["held_out"].items():
        lines.append(f"  {name:6} mean {1000 * e['mean']:6.1f} ‰   p95 {1000 * e['p95']:6.1f} ‰   max {1000 * e['max']:6.1f} ‰")
    lines.append("held-out error without noise (the paper's Fig. 4 test; the paper reports below 5 ‰):")
    for name, e in r["held_out_noise_free"].items():
        lines.append(f"  {name:6} mean {1000 * e['mean']:6.1f} ‰   p95 {1000 * e['p95']:6.1f} ‰   max {1000 * e['max']:6.1f} ‰")
    return "\n".join(lines)


def main(args) -> int:
    r = run(Path(args.out) if args.out else shipped_model_path(), ps=not args.no_ps,
            log=lambda m: print(m, file=sys.stderr, flush=True))
    print(json.dumps(r, indent=2) if args.json else format_report(r))
    return 0
