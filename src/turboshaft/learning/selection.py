"""Parameter selection (PS): the LSSVR wrapper criterion of the paper's Eqs. (6)-(10).

For the MIMO LSSVR dual of Eq. (4), the optimal value of the Wolfe dual is
L* = -1/2 sum_m Y_m^T alpha_m (Eq. 9). Removing candidate input i and solving again gives
alpha_m(i), and

    Delta(i) = sum_m | Y_m^T (alpha_m - alpha_m(i)) |                         (Eq. 10)

measures how much input i contributes to L*. Backward elimination drops the candidate with
the smallest Delta, recomputes Delta over the ones left, and repeats; the order in which
inputs leave is the ranking (the last one left is the most important).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from turboshaft.errors import DimensionError
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.lssvr import solve_lssvr_dual
from turboshaft.learning.scaling import AffineScaler


@dataclass
class SelectionResult:
    """Outcome of :func:`select_parameters`."""

    ranking: list[str]                 # all candidates, most important first
    kept: list[str]                    # the n_keep most important, in the input order
    delta_first_round: dict[str, float]  # Delta(i) of every candidate with all inputs present
    rounds: list[dict[str, float]] = field(default_factory=list)  # Delta of the inputs left, per round
    eliminated: list[str] = field(default_factory=list)           # in the order they were dropped
    n_samples: int = 0
    gamma: float = 0.0
    v: float = 0.0

    def as_dict(self) -> dict:
        return {
            "ranking": self.ranking, "kept": self.kept, "delta_first_round": self.delta_first_round,
            "rounds": self.rounds, "eliminated": self.eliminated, "n_samples": self.n_samples,
            "gamma": self.gamma, "v": self.v,
        }


def _dual_value(Z: np.ndarray, T: np.ndarray, cols: list[int], gamma: float, v: float) -> np.ndarray:
    """Y_m^T alpha_m for every output m, with the LSSVR solved on inputs ``cols`` (Eqs. 8-9)."""
    K = gaussian_kernel(Z[:, cols], Z[:, cols], v)
    alpha, _ = solve_lssvr_dual(K, T, gamma)
    return np.einsum("im,im->m", T, alpha)


def select_parameters(
    X, Y, names: Sequence[str], n_keep: int | None = None, *, gamma: float = 2.0**18, v: float = 1.2,
    input_scaling: str = "minmax", output_scaling: str = "standard", max_samples: int | None = None,
    seed: int = 0, progress: Callable[[int, int, str], None] | None = None,
) -> SelectionResult:
    """Rank the candidate inputs of ``X`` by Eq. (10) and keep the ``n_keep`` best.

    ``X`` is (N, d) with column names ``names``; ``Y`` is (N, M). The ranking always runs to
    the end (one input left) so that it orders every candidate; ``n_keep`` (default: all)
    says how many are kept. ``max_samples`` draws that many samples at random (``seed``) to
    bound the cost, O(d^2 N^3 / 6). ``progress(done, total, message)`` is called after each
    LSSVR solve.
    """
    X = np.asarray(X, dtype=float)
    Y = np.asarray(Y, dtype=float)
    if Y.ndim == 1:
        Y = Y[:, None]
    names = [str(n) for n in names]
    if X.ndim != 2 or X.shape[1] != len(names):
        raise DimensionError(f"X has shape {X.shape} but {len(names)} names were given")
    if len(Y) != len(X):
        raise DimensionError(f"Y has {len(Y)} rows for {len(X)} samples of X")
    if len(set(names)) != len(names):
        raise ValueError("candidate names must be unique")
    if not (np.isfinite(X).all() and np.isfinite(Y).all()):
        raise ValueError("X and Y must be finite")
    d = X.shape[1]
    n_keep = d if n_keep is None else int(n_keep)
    if not 1 <= n_keep <= d:
        raise ValueError(f"n_keep must be between 1 and {d}, got {n_keep}")
    if max_samples is not None and max_samples < len(X):
        idx = np.random.default_rng(seed).choice(len(X), size=max_samples, replace=False)
        X, Y = X[idx], Y[idx]
    Z = AffineScaler.fit(X, input_scaling).transform(X)
    T = AffineScaler.fit(Y, output_scaling).transform(Y)

    remaining = list(range(d))
    eliminated: list[int] = []
    rounds: list[dict[str, float]] = []
    total = sum(k + 1 for k in range(2, d + 1))  # solves: (k candidates + the full model) per round
    done = 0
    while len(remaining) > 1:
        full = _dual_value(Z, T, remaining, gamma, v)
        done += 1
        deltas = {}
        for i in remaining:
            without = _dual_value(Z, T, [j for j in remaining if j != i], gamma, v)
            deltas[i] = float(np.abs(full - without).sum())           # Eq. (10)
            done += 1
            if progress:
                progress(done, total, f"{len(remaining)} inputs left, without {names[i]}")
        rounds.append({names[i]: deltas[i] for i in remaining})
        worst = min(remaining, key=lambda i: deltas[i])
        remaining.remove(worst)
        eliminated.append(worst)
    order = [remaining[0]] + eliminated[::-1]
    ranking = [names[i] for i in order]
    kept_idx = sorted(order[:n_keep])
    return SelectionResult(
        ranking=ranking, kept=[names[i] for i in kept_idx], delta_first_round=rounds[0] if rounds else {},
        rounds=rounds, eliminated=[names[i] for i in eliminated], n_samples=len(X), gamma=gamma, v=v,
    )
