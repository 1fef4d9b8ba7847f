"""Affine scaling of inputs and outputs, kept inside every fitted model.

The paper normalizes the estimator's inputs (its section 3.4). ``minmax`` maps each column's
training range onto [0, 1]; ``standard`` gives zero mean and unit variance; ``none`` keeps the
data as they are. A column with no spread keeps scale 1, so it cannot divide by zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

METHODS = ("minmax", "standard", "none")


@dataclass(frozen=True)
class AffineScaler:
    """z = (x - offset) / scale, column by column."""

    offset: np.ndarray
    scale: np.ndarray
    method: str

    @classmethod
    def fit(cls, X: np.ndarray, method: str) -> "AffineScaler":
        if method not in METHODS:
            raise ValueError(f"scaling must be one of {METHODS}, got {method!r}")
        X = np.asarray(X, dtype=float)
        n = X.shape[1]
        if method == "none":
            return cls(np.zeros(n), np.ones(n), method)
        if method == "minmax":
            lo, hi = X.min(axis=0), X.max(axis=0)
            offset, scale = lo, hi - lo
        else:
            offset, scale = X.mean(axis=0), X.std(axis=0)
        scale = np.where(scale > 0.0, scale, 1.0)
        return cls(offset.astype(float), scale.astype(float), method)

    def transform(self, X: np.ndarray) -> np.ndarray:
        return (X - self.offset) / self.scale

    def inverse(self, Z: np.ndarray) -> np.ndarray:
        return Z * self.scale + self.offset
