"""``turboshaft train``: the shipped level-line MRR-LSSVR estimators (``mrr-level``, ``mrr-paper``)
from the plant's steady states (the default ``mrr``'s tracking gain: :mod:`.tracking`).

1. Training data (:mod:`.training_data`): the 121 x 64 grid, N = 2160 samples drawn from it
   with white noise on the inputs at ``noise_scale`` x the sensor model's level, 1000 others
   held out. The paper gives no noise level; it is one of the settings chosen below.
2. PS (:func:`turboshaft.learning.select_parameters`) on the 17 candidates of the paper's
   section 3.2 (Table 1 less T4, p4, T41, p41, T2, p2, T8), on 1000 of the training samples.
3. Two MRR-LSSVR estimators on the paper's eight inputs H, Vx, Ng, Np, p3, p44, T44, T45:

   * ``mrr-paper``: the paper's Q = 300, epsilon = 0, gamma = 2^18, v = 1.2; the training-noise
     level (which the paper does not give) the cross-validation's best for those settings;
   * ``mrr-level``: v, gamma, Q and the training-noise level all chosen by 3-fold
     cross-validation on the training grid (:mod:`.selection`, ``turboshaft train
     --select``), never on the case-study points.

   The settings in force are those recorded in the shipped model files (``--select`` searches
   anew and records its choice there; the search table goes to ``reports/selection.md``).
   Inputs are min-max scaled over the grid's noiseless range; Np, which is 100 % in every
   steady state, over 98-102 % so that its sensor noise is not blown up to the full unit range.
4. Held-out errors relative to full scale (0.03), with the full sensor noise on one frame and
   without noise (the paper's Fig. 4 test), and the model files.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from turboshaft.engine.stations import unit
from turboshaft.estimation.registry import shipped_model_path
from turboshaft.evaluation import paper
from turboshaft.learning import MRRLSSVR, load_model, select_parameters
from turboshaft.signals import ESTIMATED, FULL_SCALE, PAPER_INPUTS
from turboshaft.training.data import (
    CANDIDATES,
    add_noise,
    grid_data,
    input_ranges,
    training_set,
)

#: Fallback settings when no shipped file records any: the paper's, with the training noise
#: at 0.3 x the sensor level
DEFAULT_SETTINGS = {**paper.SETTINGS, "noise_scale": 0.3}
SHIPPED = ("mrr-level", "mrr-paper")


def settings_of(method: str = "mrr-level") -> dict:
    """The training settings recorded in a shipped model file (Q, epsilon, gamma, v, noise_scale)."""
    path = shipped_model_path(method)
    if path.is_file():
        meta = load_model(path).metadata_
        rec = meta.get("extra", {}).get("settings")
        if rec:
            return {k: rec[k] for k in ("Q", "epsilon", "gamma", "v", "noise_scale")}
    return dict(DEFAULT_SETTINGS)


def held_out_errors(model, X, Y) -> dict:
    err = np.abs(model.predict(X) - Y) / FULL_SCALE
    return {name: {"mean": float(err[:, i].mean()), "p95": float(np.percentile(err[:, i], 95)),
                   "max": float(err[:, i].max())} for i, name in enumerate(ESTIMATED)}


def fit_mrr(settings: dict, grid=None, seed: int = 0) -> tuple[MRRLSSVR, object]:
    """MRR-LSSVR with ``settings`` on the training set drawn with ``seed``; (model, training set)."""
    grid = grid or grid_data()
    ts = training_set(grid=grid, noise_scale=settings["noise_scale"], seed=seed)
    model = MRRLSSVR(Q=int(settings["Q"]), epsilon=settings["epsilon"], gamma=settings["gamma"], v=settings["v"],
                     input_ranges=input_ranges(grid)).fit(
        ts.X, ts.Y, input_names=list(PAPER_INPUTS), output_names=list(ESTIMATED),
        input_units=[unit(n) for n in PAPER_INPUTS], output_units=["1"] * 3)
    return model, ts


def selected_settings(rows: list[dict]) -> dict[str, dict]:
    """From the search table: the best settings overall (``mrr-level``) and the best noise level at
    the paper's v, gamma and Q (``mrr-paper``)."""
    from turboshaft.training.search import best

    keys = ("Q", "gamma", "v", "noise_scale")
    top = best(rows)
    pap = best(rows, v=paper.SETTINGS["v"], gamma=paper.SETTINGS["gamma"], Q=paper.SETTINGS["Q"])
    return {"mrr-level": {"epsilon": 0.0, **{k: top[k] for k in keys}},
            "mrr-paper": {"epsilon": 0.0, **{k: pap[k] for k in keys}}}


def rank_candidates(variables: dict, health: np.ndarray, n_samples: int = 1000, n_keep: int = 8, seed: int = 1,
                    log=print) -> dict:
    """The paper's PS (Eqs. 6-10, :func:`turboshaft.learning.select_parameters`, its gamma and v)
    over the candidate variables ``variables`` (name -> truth per state, in their units), each
    with its sensor noise (:func:`~turboshaft.training.data.add_noise`), against the states'
    ``health`` (n x 3) on ``n_samples`` of them drawn at random (``seed``); the ranking, what it
    keeps (``n_keep``), each candidate's first-round Delta, and where the paper's eight rank."""
    from turboshaft.parallel.progress import Progress

    names = tuple(variables)
    rng = np.random.default_rng(seed)
    Xc = np.column_stack([variables[n] for n in names])
    idx = rng.choice(len(Xc), size=min(n_samples, len(Xc)), replace=False)
    bar: dict = {}

    def ps_progress(done: int, total: int, _message: str) -> None:
        if log is not None:
            bar.setdefault("p", Progress(total, "PS", log=log, every=10.0, unit="LSSVR solves")).advance()

    res = select_parameters(add_noise(Xc[idx], names, rng), health[idx], names, n_keep=n_keep,
                            gamma=paper.SETTINGS["gamma"], v=paper.SETTINGS["v"], progress=ps_progress)
    if "p" in bar:
        bar["p"].done()
    pap = set(PAPER_INPUTS)
    return {"ranking": res.ranking, "kept": res.kept, "delta_first_round": res.delta_first_round,
            "keeps_paper_eight": set(res.kept) == pap,
            "paper_eight_in_ranking": {n: res.ranking.index(n) + 1 for n in sorted(pap) if n in res.ranking}}


def run(out_dir: Path | None = None, ps: bool = True, select: bool = False, log=print, executor=None) -> dict:
    """Train the shipped estimators (into ``out_dir``; None: don't write) and return the report
    (with ``select``, the whole search table under ``selection.rows``: the command writes its
    report). ``executor``: where the training grid is computed when it is not cached
    (:mod:`turboshaft.parallel.executor`)."""
    t0 = time.perf_counter()
    log("training data: 121 x 64 steady states (cached after the first run) ...")
    grid = grid_data(executor=executor, log=log)
    report: dict = {"grid_seconds": time.perf_counter() - t0}
    if ps:
        log(f"PS over the {len(CANDIDATES)} candidates (1000 samples) ...")
        report["ps"] = rank_candidates({n: grid.variables[n] for n in CANDIDATES}, grid.health, log=log)
    if select:
        from turboshaft.training.search import format_table, search

        log("cross-validation of v, gamma, Q and the training-noise level (training grid only) ...")
        rows = search(log=log)
        chosen = selected_settings(rows)
        report["selection"] = {"table": rows[:25], "chosen": chosen, "rows": rows}
        log(format_table(rows))
    else:
        chosen = {m: settings_of(m) for m in SHIPPED}
    report["estimators"] = {}
    clean = training_set(grid=grid, noise=False)   # same draw, no noise: the paper's Fig. 4 test
    for method in SHIPPED:
        s = chosen[method]
        log(f"{method}: MRR-LSSVR (Q={s['Q']}, gamma=2^{round(math.log2(s['gamma']))}, v={s['v']:g}, "
            f"training noise {s['noise_scale']:g} x sensor) ...")
        t1 = time.perf_counter()
        model, ts = fit_mrr(s, grid)
        r = {"settings": s, "data": ts.settings, "fit_seconds": time.perf_counter() - t1,
             "n_support": int(model.n_support_), "held_out": held_out_errors(model, ts.X_test, ts.Y_test),
             "held_out_noise_free": held_out_errors(model, clean.X_test, clean.Y_test)}
        if out_dir is not None:
            path = model.save(Path(out_dir) / shipped_model_path(method).name, extra={
                "method": method, "settings": s, "training": ts.settings,
                "held_out_relative_to_0.03": r["held_out"], "envelope": {"H_m": [0, 1000], "Vx_mps": [0, 50]}})
            r["model_file"] = str(path)
            log(f"wrote {path} ({path.stat().st_size / 1024:.0f} KiB)")
        report["estimators"][method] = r
    return report


def format_ps(ps: dict) -> str:
    """A PS result of :func:`rank_candidates` as lines of text."""
    missed = sorted(set(PAPER_INPUTS) - set(ps["kept"]))
    return "\n".join([
        f"PS ranking (best first): {', '.join(ps['ranking'])}",
        f"  kept {len(ps['kept'])}: {', '.join(ps['kept'])}"
        + ("; the paper's eight exactly" if ps["keeps_paper_eight"] else
           f"; the paper's eight less {', '.join(missed)}" if missed else "; the paper's eight and more"),
        "  the paper's eight rank " + ", ".join(f"{n} {k}" for n, k in
                                                 sorted(ps["paper_eight_in_ranking"].items(), key=lambda nk: nk[1]))])


def format_report(r: dict) -> str:
    lines = []
    if "ps" in r:
        lines.append(format_ps(r["ps"]))
    for method, e in r["estimators"].items():
        s, d = e["settings"], e["data"]
        lines.append(f"{method}: {e['n_support']} support vectors (Q={s['Q']}, gamma=2^{round(math.log2(s['gamma']))}, "
                     f"v={s['v']:g}, noise {s['noise_scale']:g} x sensor), {d['n_train']} samples, fitted in "
                     f"{e['fit_seconds']:.2f} s")
        lines.append("  held-out error |D_est - D_true| / 0.03, one frame with full sensor noise:")
        for name, x in e["held_out"].items():
            lines.append(f"    {name:6} mean {1000 * x['mean']:6.1f} ‰   p95 {1000 * x['p95']:6.1f} ‰   max {1000 * x['max']:6.1f} ‰")
        lines.append("  held-out error without noise (the paper's Fig. 4 test; the paper reports below 5 ‰):")
        for name, x in e["held_out_noise_free"].items():
            lines.append(f"    {name:6} mean {1000 * x['mean']:6.1f} ‰   p95 {1000 * x['p95']:6.1f} ‰   max {1000 * x['max']:6.1f} ‰")
    if "selection" in r:
        lines.append(f"search table: {r['selection']['report']}")
    return "\n".join(lines)
