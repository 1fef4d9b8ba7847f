"""Health estimation that tracks the onboard model: a learned gain on its residuals.

Each frame the adaptive loop solves its onboard engine at the measured flight condition and
spool speeds with the health (and day) it holds; the residuals
r = ln(y_measured) - ln(y_model) of :data:`GAIN_RESIDUALS` give the estimate by one weighted
least-squares step, D_raw = D_model + G(op) r. The gain G (the :data:`UNKNOWNS` x
:data:`GAIN_RESIDUALS`) is a function of the operating point :data:`GAIN_INPUTS` alone, learned
once by a multi-output MRR-LSSVR (:mod:`turboshaft.training.tracking`); a gain with the
:data:`DAY_SENSITIVITY` outputs also gives S = dD/d delta_T, with which the loop refers each
frame's health to the best day known (:class:`~turboshaft.estimation.strategy.TrackingEstimation`).
At the loop's fixed point r = 0, so G sets how fast and how quietly it converges, not where.

Why, and what it bought: ``docs/design/tracking-gain.md``. The model file is an MRR-LSSVR model
file whose outputs are named ``G:D_com/p3`` ... and whose ``extra`` says ``"kind":
"tracking-gain"`` (:func:`is_gain`), its residual channels, unknowns and days; files from before
T3 and the day (the paper's four channels, the health alone) still load.
"""

from __future__ import annotations

import numpy as np

from turboshaft.errors import EstimatorError
from turboshaft.estimation.interface import HealthEstimator, TrainedRanges
from turboshaft.estimation.strategy import TrackingEstimation
from turboshaft.signals import CHANNELS, ESTIMATED, GAS_CHANNELS, RESIDUAL_CHANNELS

#: the model-file marker of a tracking gain
KIND = "tracking-gain"
#: the operating point the gain is a function of (the channels the onboard model is solved at)
GAIN_INPUTS = ("H", "Vx", "Ng", "Np", "T2")
#: what the shipped gain corrects: the health and the onboard model's day (ISA deviation [K])
UNKNOWNS = (*ESTIMATED, "delta_T")
#: the residuals it reads: the gas path, T3 and T2 (T2 against the model's inlet on its day)
GAIN_RESIDUALS = (*RESIDUAL_CHANNELS, "T2")


def is_gain(model) -> bool:
    """Whether a fitted model (from its model file) is a tracking gain."""
    return (getattr(model, "metadata_", None) or {}).get("extra", {}).get("kind") == KIND


def gain_names(channels=GAIN_RESIDUALS, unknowns=UNKNOWNS) -> tuple[str, ...]:
    """Output names of a gain model: row-major G[i, j] = d u_i / d ln y_j (u the unknowns)."""
    return tuple(f"G:{d}/{c}" for d in unknowns for c in channels)


#: the further outputs of a gain that refers the health to the day: S_i = d D_i / d delta_T [1/K],
#: how the health the gas path says moves with the day it is read on, the day held (below)
DAY_SENSITIVITY = tuple(f"S:{d}/delta_T" for d in ESTIMATED)


class TrackingEstimator(TrainedRanges, HealthEstimator):
    """The gain model as an estimator of the adaptive loop: :meth:`correct` needs the onboard
    model's gas path at the health it was solved with (its strategy: tracking)."""

    strategy = TrackingEstimation

    def __init__(self, model, name: str = "mrr"):
        self.model = model
        self.name = name
        extra = (getattr(model, "metadata_", None) or {}).get("extra", {})
        if not is_gain(model):
            raise EstimatorError(f"{name}: the model file is not a tracking gain (its extra.kind is "
                                 f"{extra.get('kind')!r}, not {KIND!r})")
        self.channels = tuple(extra.get("residual_channels", GAS_CHANNELS))   # a file from before T3: the paper's four
        self.unknowns = tuple(extra.get("unknowns", ESTIMATED))              # a file from before the day: the health
        if tuple(self.unknowns[:3]) != tuple(ESTIMATED) or not set(self.unknowns[3:]) <= {"delta_T"}:
            raise EstimatorError(f"{name}: the gain's unknowns {list(self.unknowns)} are not {list(ESTIMATED)} "
                                 "(and optionally delta_T)")
        #: the gain corrects the onboard model's day too (its last row): the adaptive model then
        #: solves its onboard model on that day, not on the one T2 alone says
        self.tracks_day = "delta_T" in self.unknowns
        in_names = list(getattr(model, "input_names_", ()))
        out_names = list(getattr(model, "output_names_", ()))
        unknown = [c for c in in_names + list(self.channels) if c not in CHANNELS]
        if unknown or not in_names:
            raise EstimatorError(f"{name}: the gain's inputs {in_names} and residual channels {list(self.channels)} "
                                 f"must be channels of the signal contract ({', '.join(CHANNELS)}; unknown: {unknown})")
        names = list(gain_names(self.channels, self.unknowns))
        #: the gain also gives the health's sensitivity to the day (:data:`DAY_SENSITIVITY`)
        self.refers_day = self.tracks_day and out_names == names + list(DAY_SENSITIVITY)
        if out_names != names and not self.refers_day:
            raise EstimatorError(f"{name}: the gain's outputs {out_names[:4]}... are not "
                                 f"{list(gain_names(self.channels, self.unknowns))[:4]}... "
                                 f"({len(self.unknowns)} x {len(self.channels)}, row-major)")
        self._in_idx = np.array([CHANNELS.index(c) for c in in_names])
        self._ch_idx = np.array([CHANNELS.index(c) for c in self.channels])
        env = extra.get("envelope", {})
        if "delta_T_K" in env:
            self.day_range = tuple(float(v) for v in env["delta_T_K"])
        self._init_ranges(model, in_names)
        self.shape = (len(self.unknowns), len(self.channels))

    def gain(self, x: np.ndarray) -> np.ndarray:
        """G at the operating point of frame ``x`` (CHANNELS order): (len(unknowns), len(channels))."""
        return self.predict(x)[0]

    def predict(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """G and, for a gain that refers the health to the day, S [1/K] (None otherwise) at the
        operating point of frame ``x``: one predict."""
        out = self.model.predict(x[self._in_idx])
        k = self.shape[0] * self.shape[1]
        return out[:k].reshape(self.shape), (out[k:] if self.refers_day else None)

    def residual(self, x: np.ndarray, model_values: np.ndarray) -> np.ndarray:
        """ln(measured / model) of the residual channels; ``model_values`` in their order
        (their units: Pa, K)."""
        return np.log(x[self._ch_idx] / model_values)

    def correct(self, x: np.ndarray, model_values: np.ndarray, D_model: np.ndarray) -> np.ndarray:
        """The estimate of frame ``x``: one weighted least-squares step from ``D_model`` (the
        unknowns' order: D_com, D_gas, D_pow [1], and the day [K] when the gain tracks it), what
        the onboard model was solved with to give ``model_values`` (the residual channels at the
        frame's flight condition and speeds, their units)."""
        return self.correct_all(x, model_values, D_model)[0]

    def correct_all(self, x: np.ndarray, model_values: np.ndarray, D_model: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray | None]:
        """:meth:`correct`'s estimate and S (:meth:`predict`) from the same predict."""
        G, S = self.predict(x)
        return D_model + G @ self.residual(x, model_values), S

    def estimate(self, x: np.ndarray) -> np.ndarray:
        raise EstimatorError(f"{self.name} estimates from the onboard model's residuals: run it in the adaptive "
                             "model (turboshaft.adaptive.AdaptiveModel), which solves that model every frame")
