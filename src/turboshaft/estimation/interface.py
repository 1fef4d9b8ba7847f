"""One interface for every health estimator, learned or model-based.

A health estimator turns one measurement frame — the eight signals of
:data:`turboshaft.sensors.CHANNELS` (H [m], Vx [m/s], Ng [%], Np [%], p3 [Pa], p44 [Pa],
T44 [K], T45 [K]) as an array in that order — into the three deteriorations of
:data:`ESTIMATED` [1]. It may have state (the Kalman filter does); :meth:`reset` forgets it.

- :class:`LearnedEstimator` adapts a fitted model of :mod:`turboshaft.learning`
  (MRR-LSSVR, RR-LSSVR, LSSVR, BP-NN): inputs and outputs are matched by *name*, so a model
  file whose columns are in another order is used correctly, and one that lacks a channel or
  an output is refused.
- :class:`~turboshaft.estimation.ekf.ExtendedKalmanFilter` is the model-based baseline.
- :class:`LowPassFilter` smooths estimates frame by frame before they correct the onboard
  model (the loop of the paper's Fig. 5).
"""

from __future__ import annotations

import math

import numpy as np

from turboshaft.engine.health import PAPER_NAMES
from turboshaft.errors import DimensionError, TurboshaftError
from turboshaft.sensors import CHANNELS

#: The estimated deteriorations, in this order everywhere (the paper's y = [D_com D_gas D_pow])
ESTIMATED = PAPER_NAMES


class EstimatorError(TurboshaftError, ValueError):
    """An estimator that cannot serve: unknown method, wrong inputs or outputs, no model file."""


class HealthEstimator:
    """Base class: ``estimate(x)`` for one frame, ``reset()``, ``in_envelope(x)``.

    ``x`` is a (8,) float array in CHANNELS order; ``estimate`` returns a (3,) array in
    ESTIMATED order. Subclasses set ``name`` (the registry's method name).
    """

    name = "estimator"
    inputs: tuple[str, ...] = CHANNELS
    outputs: tuple[str, ...] = ESTIMATED

    def reset(self) -> None:
        """Forget any state (a new engine, a new run)."""

    def estimate(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def in_envelope(self, x: np.ndarray, margin: float = 0.0) -> bool:
        """True where the estimator is not extrapolating at ``x`` (training ranges widened by
        ``margin`` x range for learned models)."""
        return True


class LearnedEstimator(HealthEstimator):
    """A fitted learning model as a health estimator (stateless)."""

    def __init__(self, model, name: str = "learned"):
        self.model = model
        self.name = name
        in_names = list(getattr(model, "input_names_", CHANNELS))
        out_names = list(getattr(model, "output_names_", ESTIMATED))
        missing_in = [c for c in CHANNELS if c not in in_names]
        missing_out = [c for c in ESTIMATED if c not in out_names]
        if missing_in or len(in_names) != len(CHANNELS):
            raise EstimatorError(f"{name}: the model's inputs {in_names} are not the eight channels "
                                 f"{', '.join(CHANNELS)} (missing {missing_in})")
        if missing_out:
            raise EstimatorError(f"{name}: the model's outputs {out_names} lack {missing_out}")
        # x_model = x[in_idx] puts our channels in the model's order; y[out_idx] gives ESTIMATED
        in_idx = np.array([CHANNELS.index(c) for c in in_names])
        out_idx = np.array([out_names.index(c) for c in ESTIMATED])
        self._in_idx = None if np.array_equal(in_idx, np.arange(len(CHANNELS))) else in_idx
        self._out_idx = None if np.array_equal(out_idx, np.arange(len(out_names))) and len(out_names) == 3 else out_idx

    def estimate(self, x: np.ndarray) -> np.ndarray:
        if self._in_idx is not None:
            x = x[self._in_idx]
        y = self.model.predict(x)
        return y if self._out_idx is None else y[self._out_idx]

    def in_envelope(self, x: np.ndarray, margin: float = 0.0) -> bool:
        if self._in_idx is not None:
            x = x[self._in_idx]
        return bool(self.model.in_envelope(x, margin=margin))


class LowPassFilter:
    """First-order low-pass on the estimates, y_k = y_k-1 + a (x_k - y_k-1),
    a = dt / (tau + dt): time constant ``tau`` [s] at frames ``dt`` [s] apart; ``tau`` = 0
    passes estimates through. The first frame after a reset starts the filter at its value."""

    def __init__(self, tau: float, dt: float = 0.05):
        if not (math.isfinite(tau) and tau >= 0):
            raise ValueError(f"smoothing time constant must be >= 0 s, got {tau!r}")
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"frame period must be > 0 s, got {dt!r}")
        self.tau, self.dt = float(tau), float(dt)
        self.a = dt / (tau + dt)
        self.y: np.ndarray | None = None

    def reset(self) -> None:
        self.y = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self.y is None or self.a == 1.0:
            self.y = np.array(x, dtype=float)
        else:
            self.y = self.y + self.a * (x - self.y)
        return self.y


def check_vector(x, n: int = len(CHANNELS)) -> np.ndarray:
    """A (n,) float array or a DimensionError."""
    x = np.asarray(x, dtype=float)
    if x.shape != (n,):
        raise DimensionError(f"a frame is {n} values in the order {', '.join(CHANNELS)}, got shape {x.shape}")
    return x
