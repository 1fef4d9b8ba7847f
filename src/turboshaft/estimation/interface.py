"""One interface for every health estimator, learned or model-based.

A health estimator turns one measurement frame — the signals of
:data:`turboshaft.signals.CHANNELS` (H [m], Vx [m/s], Ng [%], Np [%], p3 [Pa], p44 [Pa],
T44 [K], T45 [K], T2 [K], T3 [K]) as an array in that order — into the three deteriorations of
:data:`ESTIMATED` [1]. It may have state (the Kalman filter does); :meth:`reset` forgets it.

- :class:`LearnedEstimator` adapts a fitted model of :mod:`turboshaft.learning`
  (MRR-LSSVR, RR-LSSVR, LSSVR, BP-NN): inputs and outputs are matched by *name*, so a model
  file whose columns are in another order is used correctly, and one that lacks a channel or
  an output is refused.
- :class:`~turboshaft.estimation.ekf.ExtendedKalmanFilter` is the model-based baseline.
- The filters on the estimates before they correct the onboard model (the loop of the
  paper's Fig. 5) are in :mod:`turboshaft.estimation.filters`.
"""

from __future__ import annotations

import numpy as np

from turboshaft.errors import EstimatorError
from turboshaft.estimation.strategy import DirectEstimation
from turboshaft.signals import CHANNELS, ESTIMATED, RELATIVE, UNITS, noise_sd


class HealthEstimator:
    """Base class: ``estimate(x)`` for one frame, ``reset()``, ``in_envelope(x)``.

    ``x`` is a (len(CHANNELS),) float array in CHANNELS order; ``estimate`` returns a (3,) array in
    ESTIMATED order. Subclasses set ``name`` (the registry's method name) and, if they do not
    estimate from the frame alone, ``strategy``.
    """

    name = "estimator"
    inputs: tuple[str, ...] = CHANNELS
    outputs: tuple[str, ...] = ESTIMATED
    #: how it takes part in the adaptive loop (:mod:`turboshaft.estimation.strategy`)
    strategy = DirectEstimation
    #: channels not to read this frame (set by the adaptive loop: sensors its validation left out,
    #: which carry the onboard model's value); an estimator that can drop a channel does
    left_out: frozenset[str] = frozenset()

    @classmethod
    def for_method(cls, method, model_file=None) -> HealthEstimator:
        """The estimator of a model-based registry row ``method`` (:class:`~turboshaft.
        estimation.registry.Method`): built with its defaults, named by the row; it reads no
        model file."""
        if model_file is not None:
            raise EstimatorError(f"method {method.name!r} is {method.kind}: it reads no model file "
                                 f"(got {str(model_file)!r})")
        est = cls()
        est.name = method.name
        return est

    def reset(self) -> None:
        """Forget any state (a new engine, a new run)."""

    def state(self) -> dict:
        """What :meth:`restore` takes back: the adaptive model keeps it over a frame it may
        refuse. A shallow copy of the attributes: an estimator with state (the Kalman filter)
        binds new arrays for it each frame, never updates one in place (a cache, such as the
        onboard engine's warm start, may be)."""
        return dict(self.__dict__)

    def restore(self, state: dict) -> None:
        self.__dict__.update(state)

    def estimate(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def sd(self) -> np.ndarray | None:
        """One standard deviation of each estimate of the last frame (ESTIMATED order) [1], where
        the estimator has its own (a Kalman filter's covariance); None where it has none."""
        return None

    def in_envelope(self, x: np.ndarray, margin: float = 0.0) -> bool:
        """True where the estimator is not extrapolating at ``x`` (training ranges widened by
        ``margin`` x range for learned models)."""
        return True

    def outside(self, x: np.ndarray, margin: float = 0.0) -> list[str]:
        """What of ``x`` lies outside where the estimator was built: each channel out of range
        with its value and range (empty where :meth:`in_envelope` holds)."""
        return []

    #: the ISA deviations [K] the estimator was built for (lo, hi), or None: any day (it reads
    #: the day itself, as the EKF does from T2)
    day_range: tuple[float, float] | None = None


class TrainedRanges:
    """The envelope test of an estimator built on a fitted model: each of the model's input
    channels against its training range (``model.input_min_`` .. ``input_max_``). Needs
    ``self.model`` and ``self._in_idx`` (the model's channels in a frame, None: all, in order)."""

    def _init_ranges(self, model, in_names) -> None:
        # the envelope test runs every frame: its constants once, a row per channel in the model's input
        # order (its training range, span and noise: absolute, relative)
        lo, hi = np.asarray(model.input_min_, float).tolist(), np.asarray(model.input_max_, float).tolist()
        self._envelope_rows = tuple(
            (a, b, b - a, noise_sd(n, 0.0) if n not in RELATIVE else 0.0, noise_sd(n, 1.0) if n in RELATIVE else 0.0)
            for n, a, b in zip(in_names, lo, hi))

    def in_envelope(self, x: np.ndarray, margin: float = 0.0, noise_margin: float = 4.0) -> bool:
        """Every channel within its training range widened by the larger of ``margin`` x its
        span and ``noise_margin`` standard deviations of its sensor noise (so that ordinary
        noise on a channel the training held constant, Np at 100 %, is not 'outside')."""
        return next(self._beyond(x, margin, noise_margin), None) is None

    def _beyond(self, x: np.ndarray, margin: float, noise_margin: float):
        """(name, reading, training low, high, allowance) of each of the model's channels of ``x``
        outside its allowed range (a NaN reading is outside), in plain floats: a frame's test on
        five numbers, where numpy's calls cost more than the arithmetic."""
        xm = x if self._in_idx is None else x[self._in_idx]
        names = getattr(self.model, "input_names_", CHANNELS)
        for n, v, (a, b, span, sd_abs, sd_rel) in zip(names, xm.tolist(), self._envelope_rows):
            w = max(margin * span, noise_margin * (sd_abs + sd_rel * abs(v)))
            if not (v >= a - w and v <= b + w):
                yield n, v, a, b, w

    def outside(self, x: np.ndarray, margin: float = 0.0, noise_margin: float = 4.0) -> list[str]:
        return [f"{n} = {v:.6g} {UNITS.get(n, '')} (trained {a:.6g}..{b:.6g}, allowed {a - w:.6g}..{b + w:.6g})".replace(
                "  ", " ") for n, v, a, b, w in self._beyond(x, margin, noise_margin)]


class LearnedEstimator(TrainedRanges, HealthEstimator):
    """A fitted learning model as a health estimator (stateless)."""

    def __init__(self, model, name: str = "learned"):
        self.model = model
        self.name = name
        in_names = list(getattr(model, "input_names_", CHANNELS))
        out_names = list(getattr(model, "output_names_", ESTIMATED))
        unknown_in = [c for c in in_names if c not in CHANNELS]
        missing_out = [c for c in ESTIMATED if c not in out_names]
        if unknown_in or len(set(in_names)) != len(in_names) or not in_names:
            raise EstimatorError(f"{name}: the model's inputs {in_names} are not distinct channels of the signal "
                                 f"contract ({', '.join(CHANNELS)}; unknown: {unknown_in})")
        if missing_out:
            raise EstimatorError(f"{name}: the model's outputs {out_names} lack {missing_out}")
        # x_model = x[in_idx] takes the model's channels, in its order, from a frame of the
        # contract's (a model trained before a channel was added uses the ones it knows);
        # y[out_idx] gives ESTIMATED
        in_idx = np.array([CHANNELS.index(c) for c in in_names])
        out_idx = np.array([out_names.index(c) for c in ESTIMATED])
        self._in_idx = None if np.array_equal(in_idx, np.arange(len(CHANNELS))) else in_idx
        self._out_idx = None if np.array_equal(out_idx, np.arange(len(out_names))) and len(out_names) == 3 else out_idx
        # the days it was trained on: recorded in its file (extra.envelope.delta_T_K), else a
        # model that does not read T2 knows only the standard day its training grid was solved on
        env = (getattr(model, "metadata_", None) or {}).get("extra", {}).get("envelope", {})
        if "delta_T_K" in env:
            self.day_range = tuple(float(v) for v in env["delta_T_K"])
        elif "T2" not in in_names:
            self.day_range = (0.0, 0.0)
        self._init_ranges(model, in_names)

    def estimate(self, x: np.ndarray) -> np.ndarray:
        if self._in_idx is not None:
            x = x[self._in_idx]
        y = self.model.predict(x)
        return y if self._out_idx is None else y[self._out_idx]
