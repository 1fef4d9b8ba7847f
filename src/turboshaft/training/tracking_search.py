"""Settings of the tracking gain (:mod:`turboshaft.training.tracking`) by k-fold cross-validation
on its own operating points.

The gain sets how fast and how quietly the adaptive loop reaches its fixed point, not where it
is (the true health, whatever the learned G's errors). The score of a setting is therefore how
well it predicts G at operating points it did not see: the mean over held-out points and the
twelve entries of |G_learned - G| / mean |G| of that entry — the relative error of the step the
loop takes — with the worst contraction of the loop there (the spectral radius of I - G J, which
must stay below :data:`CONTRACTION_LIMIT`) as a constraint. Searched: kernel width v,
regularization gamma and Q; one fit at the largest Q gives every smaller Q of the same greedy
path (``keep_coef_at``), so Q costs nothing extra. The choice (:func:`choose`) is the smallest
Q within :data:`TOLERANCE` (or one fold standard deviation, if wider) of the best error. The
flight suite and the case studies are never looked at.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from turboshaft.estimation.tracking import DAY_SENSITIVITY, GAIN_INPUTS, gain_names
from turboshaft.evaluation.paper import SETTINGS as PAPER_SETTINGS
from turboshaft.learning import MRRLSSVR
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.parallel.progress import map_with_progress
from turboshaft.signals import UNITS
from turboshaft.training.tracking import SETTINGS, GainData, training_targets

#: the searched values (the paper's v = 1.2, gamma = 2^18, Q = 300 inside each range, not on an edge)
V_GRID = (0.3, 0.45, 0.6, 0.9, 1.2)
GAMMA_GRID = (2.0**2, 2.0**4, 2.0**6, 2.0**8, 2.0**10, 2.0**18)
Q_GRID = (100, 200, 300, 450, 600)
FOLDS = 3
#: a setting whose loop contracts slower than this anywhere held out is not chosen
CONTRACTION_LIMIT = 0.5
#: how much worse (relative) than the best a smaller Q may be and still be chosen: the gain's
#: error sets the loop's step, not its fixed point, and 2 % of a 9 % error is 0.2 % of the step
#: (the folds of 1,365 points put one standard deviation at 0.5 % of the error: a Q a third
#: larger, a predict a third dearer, for what no flight can tell)
TOLERANCE = 0.02


def _folds(n: int, k: int, seed: int) -> list[np.ndarray]:
    order = np.random.default_rng(seed).permutation(n)
    return [np.sort(order[i::k]) for i in range(k)]


def _score(args) -> list[dict]:
    """All folds of one (v, gamma); one row per Q. The fit is the shipped one's (G and S, the
    same outputs, so the same greedy support set); the score is G's."""
    v, gamma, q_grid, folds, data, targets = args
    n_g = len(gain_names())
    G_all = targets[:, :n_g]
    lo, hi = data.X.min(axis=0), data.X.max(axis=0)
    err = {q: [] for q in q_grid}
    rho = {q: [] for q in q_grid}
    for val in folds:
        train = np.setdiff1d(np.arange(len(data.X)), val)
        m = MRRLSSVR(Q=max(q_grid), gamma=gamma, v=v, input_ranges=list(zip(lo, hi)))
        thetas = m.fit(data.X[train], targets[train], input_names=[*GAIN_INPUTS],
                       output_names=[*gain_names(), *DAY_SENSITIVITY], input_units=[UNITS[c] for c in GAIN_INPUTS],
                       output_units=["1"] * n_g + ["1/K"] * len(DAY_SENSITIVITY), keep_coef_at=q_grid).coef_at_
        K = gaussian_kernel(m.x_scaler_.transform(data.X[val]), m.support_vectors_, m.v)
        scale = np.abs(G_all[val]).mean(axis=0)
        for q in q_grid:
            if q not in thetas:
                continue
            pred = m.y_scaler_.inverse(K[:, :q] @ thetas[q][1:] + thetas[q][0])[:, :n_g]
            err[q].append(float((np.abs(pred - G_all[val]) / scale).mean()))
            n_unknowns, n_residuals = data.J.shape[2], data.J.shape[1]
            M = np.eye(n_unknowns) - pred.reshape(len(val), n_unknowns, n_residuals) @ data.J[val]
            rho[q].append(float(np.abs(np.linalg.eigvals(M)).max()))
    return [{"v": v, "gamma": gamma, "Q": q, "cv_G_rel_pct": 100 * float(np.mean(err[q])),
             "cv_G_rel_fold_std_pct": 100 * float(np.std(err[q])), "contraction_max": float(max(rho[q]))}
            for q in q_grid if err[q]]


def search(data: GainData, v_grid=V_GRID, gamma_grid=GAMMA_GRID, q_grid=Q_GRID, folds: int = FOLDS, seed: int = 0,
           workers: int | None = None, log=print) -> list[dict]:
    """Score every setting on ``data``; rows sorted best first (lowest held-out G error among
    those within :data:`CONTRACTION_LIMIT`, then the rest)."""
    fold_idx = _folds(len(data.X), folds, seed)
    targets = training_targets(data)                    # once, not once per setting
    jobs = [(v, g, tuple(q_grid), fold_idx, data, targets) for v, g in itertools.product(v_grid, gamma_grid)]
    rows = [r for out in map_with_progress(_score, jobs, "tracking-gain cross-validation", log, workers,
                                           unit="settings") for r in out]
    return sorted(rows, key=lambda r: (r["contraction_max"] >= CONTRACTION_LIMIT, r["cv_G_rel_pct"]))


def choose(rows: list[dict], tolerance: float = TOLERANCE) -> dict:
    """The chosen setting: the smallest Q whose held-out error is within one fold standard
    deviation of the best or within ``tolerance`` of it (relative), whichever is wider — the
    held-out error flattens with Q while the predict cost grows with it — the best of that Q;
    only settings within :data:`CONTRACTION_LIMIT`."""
    ok = [r for r in rows if r["contraction_max"] < CONTRACTION_LIMIT]
    if not ok:
        raise RuntimeError(f"no searched setting keeps the loop's contraction below {CONTRACTION_LIMIT}")
    top = min(ok, key=lambda r: r["cv_G_rel_pct"])
    margin = max(top["cv_G_rel_fold_std_pct"], tolerance * top["cv_G_rel_pct"])
    near = [r for r in ok if r["cv_G_rel_pct"] <= top["cv_G_rel_pct"] + margin]
    q = min(r["Q"] for r in near)
    return min((r for r in near if r["Q"] == q), key=lambda r: r["cv_G_rel_pct"])


def on_edge(row: dict, v_grid=V_GRID, gamma_grid=GAMMA_GRID, q_grid=Q_GRID) -> list[str]:
    """Which of a row's settings sit on the edge of their searched range (a reason to widen it)."""
    out = []
    for name, grid in (("v", v_grid), ("gamma", gamma_grid), ("Q", q_grid)):
        if len(grid) > 1 and any(math.isclose(row[name], g) for g in (min(grid), max(grid))):
            out.append(f"{name} = {row[name]:g} (searched {min(grid):g}..{max(grid):g})")
    return out


def format_table(rows: list[dict], top: int = 12) -> str:
    def at(r, s):
        return math.isclose(r["v"], s["v"]) and math.isclose(r["gamma"], s["gamma"]) and r["Q"] == s["Q"]

    paper = next((r for r in rows if at(r, PAPER_SETTINGS)), None)
    shipped = next((r for r in rows if at(r, SETTINGS)), None)
    lines = [f"{'v':>5} {'gamma':>8} {'Q':>5} | {'held-out G error %':>18} {'fold sd':>8} | {'worst contraction':>17}"]
    shown = rows[:top]
    for r in (paper, shipped):
        if r is not None and all(r is not x for x in shown):
            shown = [*shown, r]
    for r in shown:
        note = [n for n, x in (("the paper's settings", paper), ("the shipped settings", shipped)) if r is x]
        lines.append(f"{r['v']:5.2f} 2^{math.log2(r['gamma']):<6.0f} {r['Q']:5d} | {r['cv_G_rel_pct']:18.3f} "
                     f"{r['cv_G_rel_fold_std_pct']:8.3f} | {r['contraction_max']:17.3f}"
                     + (f"   ({', '.join(note)})" if note else ""))
    return "\n".join(lines)


def select(data: GainData, log=print) -> tuple[dict, dict]:
    """The cross-validated search over the gain's settings, the choice (:func:`choose`) and its
    table logged: (the chosen v, gamma, Q; the selection record a gain's model file keeps)."""
    rows = search(data, log=log)
    chosen = choose(rows)
    log(format_table(rows))
    edge = on_edge(chosen)
    log(f"chosen (the smallest Q within {100 * TOLERANCE:g} % or one fold sd of the best): v = {chosen['v']:g}, "
        f"gamma = 2^{math.log2(chosen['gamma']):.0f}, Q = {chosen['Q']}"
        + (f"; on the edge of the searched range: {', '.join(edge)}" if edge else ""))
    return {"v": chosen["v"], "gamma": chosen["gamma"], "Q": chosen["Q"]}, {"chosen": chosen, "rows": rows,
                                                                            "on_edge": edge}
