"""Synthetic regression problems with known structure, for tests and benchmarks of the
learning core while no engine data are at hand."""

from __future__ import annotations

import numpy as np


def smooth_problem(n: int = 300, d: int = 4, seed: int = 0, noise: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` samples of ``d`` >= 3 inputs uniform on [0, 1] and three smooth outputs that
    depend on the first three inputs only (any further inputs are irrelevant), plus Gaussian
    ``noise`` of that standard deviation."""
    if d < 3:
        raise ValueError(f"smooth_problem needs d >= 3 inputs, got {d}")
    rng = np.random.default_rng(seed)
    X = rng.uniform(size=(n, d))
    Y = np.column_stack([
        np.sin(3.0 * X[:, 0]) + X[:, 1] ** 2,
        X[:, 1] * X[:, 2] - 0.5 * X[:, 0],
        np.cos(2.0 * X[:, 2] + X[:, 0]),
    ])
    Y += noise * rng.standard_normal(Y.shape)
    return X, Y
