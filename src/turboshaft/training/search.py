"""Settings of the MRR-LSSVR estimator by k-fold cross-validation on the training grid only.

The searched settings: kernel width v, regularization gamma, training-noise level (white noise
on the training inputs at ``noise_scale`` x the sensor model's level) and the number of
support vectors Q. The case-study points are never looked at.

The score judges a fold's held-out samples as the adaptive model is judged: each held-out
steady state is measured ``draws`` times with the full sensor noise, the estimates are
averaged (the case studies average 5 s of frames), and the paper's E1 of that mean against the
true deteriorations (:func:`turboshaft.evaluation.metrics.e1_components`) is averaged over the
fold. One fit at the largest Q gives every smaller Q of the same path (the selection is
greedy: the first Q vectors of a longer run are the run with Q), so Q costs nothing extra.
Averaging the estimates over draws equals averaging the kernel rows first, which is what is
computed.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass

import numpy as np

from turboshaft.evaluation.metrics import e1_components
from turboshaft.learning import MRRLSSVR
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.parallel.progress import map_with_progress
from turboshaft.signals import FULL_SCALE, PAPER_INPUTS
from turboshaft.training.data import add_noise, grid_data, input_ranges, training_set

#: The search grid (the paper's values are on it)
V_GRID = (0.3, 0.45, 0.6, 0.8, 1.2)
GAMMA_GRID = (2.0**14, 2.0**18, 2.0**22)
NOISE_GRID = (0.0, 0.3, 1.0)
Q_GRID = (150, 300, 450, 600, 800)
FOLDS = 3
DRAWS = 100


@dataclass(frozen=True)
class Candidate:
    v: float
    gamma: float
    noise_scale: float


def _folds(n: int, k: int, seed: int) -> list[np.ndarray]:
    order = np.random.default_rng(seed).permutation(n)
    return [np.sort(order[i::k]) for i in range(k)]


def _score_candidate(args) -> list[dict]:
    """All folds of one (v, gamma, noise) candidate; one row per Q."""
    cand, q_grid, folds, draws, seed, ranges = args
    grid = grid_data()
    clean = training_set(grid=grid, noise=False, seed=0)
    X, Y = clean.X, clean.Y
    per_q = {q: [] for q in q_grid}
    per_q_fs = {q: [] for q in q_grid}
    fit_s = 0.0
    for f, val in enumerate(folds):
        train = np.setdiff1d(np.arange(len(X)), val)
        rng = np.random.default_rng(seed + 101 * f)
        Xtr = add_noise(X[train], PAPER_INPUTS, rng, cand.noise_scale) if cand.noise_scale > 0 else X[train]
        qmax = min(max(q_grid), len(train))
        t0 = time.perf_counter()
        m = MRRLSSVR(Q=qmax, gamma=cand.gamma, v=cand.v, input_ranges=ranges)
        thetas = m.fit(Xtr, Y[train], input_names=list(PAPER_INPUTS), keep_coef_at=q_grid).coef_at_
        fit_s += time.perf_counter() - t0
        # the held-out states measured `draws` times with the sensor noise; mean kernel rows
        Kbar = np.zeros((len(val), m.n_support_))
        for _ in range(draws):
            Xv = add_noise(X[val], PAPER_INPUTS, rng, 1.0)
            Kbar += gaussian_kernel(m.x_scaler_.transform(Xv), m.support_vectors_, m.v)
        Kbar /= draws
        for q in q_grid:
            if q not in thetas:
                continue
            theta = thetas[q]
            pred = m.y_scaler_.inverse(Kbar[:, :q] @ theta[1:] + theta[0])
            e1 = np.array([e1_components(p, t).max() for p, t in zip(pred, Y[val])])
            per_q[q].append(float(e1.mean()))
            per_q_fs[q].append(float((np.abs(pred - Y[val]) / FULL_SCALE).mean()))
    return [{"v": cand.v, "gamma": cand.gamma, "noise_scale": cand.noise_scale, "Q": q,
             "cv_e1_pct": 100 * float(np.mean(per_q[q])), "cv_e1_fold_std_pct": 100 * float(np.std(per_q[q])),
             "cv_full_scale_permille": 1000 * float(np.mean(per_q_fs[q])), "fit_s": fit_s / len(folds)}
            for q in q_grid if per_q[q]]


def search(v_grid=V_GRID, gamma_grid=GAMMA_GRID, noise_grid=NOISE_GRID, q_grid=Q_GRID, folds: int = FOLDS,
           draws: int = DRAWS, seed: int = 0, workers: int | None = None, log=print) -> list[dict]:
    """Score every candidate; rows sorted best first (lowest CV E1)."""
    grid = grid_data()
    n = training_set(grid=grid, noise=False).X.shape[0]
    fold_idx = _folds(n, folds, seed)
    ranges = input_ranges(grid)
    cands = [Candidate(v, g, s) for v, g, s in itertools.product(v_grid, gamma_grid, noise_grid)]
    jobs = [(c, tuple(q_grid), fold_idx, draws, seed, ranges) for c in cands]
    rows = [r for out in map_with_progress(_score_candidate, jobs, "cross-validation", log, workers) for r in out]
    return sorted(rows, key=lambda r: r["cv_e1_pct"])


def best(rows: list[dict], **fixed) -> dict:
    """The best row, optionally among rows with some settings fixed (e.g. the paper's v, gamma, Q)."""
    pick = [r for r in rows if all(math.isclose(r[k], v) for k, v in fixed.items())]
    if not pick:
        raise ValueError(f"no searched candidate has {fixed}")
    return min(pick, key=lambda r: r["cv_e1_pct"])


def format_table(rows: list[dict], top: int = 15) -> str:
    lines = [f"{'rank':>4} {'v':>5} {'gamma':>7} {'noise':>5} {'Q':>5} | {'CV E1 %':>8} {'± folds':>7} | "
             f"{'‰ of 0.03':>9}"]
    for i, r in enumerate(rows[:top], 1):
        lines.append(f"{i:4d} {r['v']:5.2f} {'2^%d' % round(math.log2(r['gamma'])):>7} {r['noise_scale']:5.2f} "
                     f"{r['Q']:5d} | {r['cv_e1_pct']:8.3f} {r['cv_e1_fold_std_pct']:7.3f} | "
                     f"{r['cv_full_scale_permille']:9.2f}")
    return "\n".join(lines)
