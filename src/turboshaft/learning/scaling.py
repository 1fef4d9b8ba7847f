"""Affine scaling of inputs and outputs, kept inside every fitted model.

The paper normalizes the estimator's inputs (its section 3.4). ``minmax`` maps each column's
training range onto [0, 1]; ``standard`` gives zero mean and unit variance; ``none`` keeps the
data as they are. A column with no spread keeps scale 1, so it cannot divide by zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

METHODS = ("minmax", "standard", "none")


def fixed_ranges(ranges) -> "AffineScaler":
    """A min-max scaler with the ranges given instead of taken from the data: ``ranges`` is a
    sequence of (low, high) per column, in the column's units. Used where a column's spread in
    the training data is not its physical range (Np is 100 % in every steady state)."""
    lo = np.array([float(a) for a, _ in ranges])
    hi = np.array([float(b) for _, b in ranges])
    if np.any(~np.isfinite(lo)) or np.any(~np.isfinite(hi)) or np.any(hi <= lo):
        raise ValueError(f"input ranges must be finite (low, high) pairs with high > low, got {list(ranges)}")
    return AffineScaler(lo, hi - lo, "fixed")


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


def input_scaler(X, est) -> AffineScaler:
    """The estimator's input scaler: fixed ranges when given (``input_ranges``), else fitted."""
    if getattr(est, "input_ranges", None) is not None:
        if len(est.input_ranges) != X.shape[1]:
            raise ValueError(f"input_ranges has {len(est.input_ranges)} pairs for {X.shape[1]} inputs")
        return fixed_ranges(est.input_ranges)
    return AffineScaler.fit(X, est.input_scaling)
