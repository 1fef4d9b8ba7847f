"""A channel read by two sensors (:data:`turboshaft.signals.SECOND`): the two against each other,
and which of them moved (issue 35).

Why a second Ng pickup: a biased Ng and a deteriorated engine are one thing to the gas path. The
onboard model runs at the measured speed, so a biased Ng moves every residual along the model's
speed sensitivity, -J_op, which lies almost in the span of the health's and the day's columns: a
5-sigma bias of Ng leaves 0.006-0.08 sigma a frame in the parity space (level, climb, hot and
heavy; :mod:`turboshaft.studies.detectability`), and every estimator takes it for deterioration
(E1 25 %). Against a second sensor of the same speed the same bias is 5 / sqrt(2) = 3.5 sigma a
frame of their difference: found within half a second.

Which of the two moved is then one question with two answers, each a prediction (one fault at a
time): the gas path's residuals, referred to the health held from before the change (through
J, as :class:`turboshaft.sensor_validation.SensorValidation` refers them), changed by nothing
(the second sensor moved: the model never ran on it) or by the model's speed sensitivity times
the difference seen (the first moved: the model ran at its biased reading). The difference is
measured, so neither answer has a free parameter: where the parity space sees 0.006 sigma, this
test sees the whole sensitivity, 0.85 sigma a frame per sigma of Ng at the fault suite's level
point — a 5-sigma bias told apart by a chi-square of some 240 after one second of frames.

:class:`SensorPair` is the difference's test (windows of it against its noise, and where the
change began); :func:`which_moved` scores the two answers.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import chdtri

#: the windows of the difference [frames] and the chi-square (one degree of freedom) one raises at:
#: the value a clean window passes once in 5e8, as the gas path's test
PAIR_WINDOWS = (10, 40)
PAIR_DETECT = float(chdtri(1, math.exp(-20.0)))
#: a suspected disagreement is let go once every window stays below this share of PAIR_DETECT
PAIR_CALM = 0.25


class SensorPair:
    """The difference of a channel's two sensors, ``first - second`` [their unit], frame by frame,
    against ``sd`` [same unit], the standard deviation of its noise; ``history`` frames kept."""

    def __init__(self, first: str, second: str, sd: float, history: int):
        if not sd > 0:
            raise ValueError(f"the noise of {first} - {second} must be positive, got {sd!r}")
        self.first, self.second, self.sd, self.history = first, second, float(sd), int(history)
        self.reset()

    def reset(self) -> None:
        # plain lists and floats: a frame's push is a few additions (numpy's scalar indexing cost
        # 6 us a frame here, more than the rest of the pair's test)
        self._d = [0.0] * self.history        # the differences, a ring (slot n % history)
        self._frame = [-1] * self.history
        self._n = 0                           # differences pushed
        self._sums = [0.0] * len(PAIR_WINDOWS)
        self._scale = [1.0 / (w * self.sd ** 2) for w in PAIR_WINDOWS]

    def push(self, d: float, frame: int) -> float:
        """One frame's difference ``d`` [unit] (``frame`` its number); returns the largest
        window's chi-square, w mean^2 / sd^2 (0 until a window is full)."""
        n, h, ring, sums = self._n, self.history, self._d, self._sums
        stat = 0.0
        for i, w in enumerate(PAIR_WINDOWS):
            s = sums[i]
            if n >= w:
                s -= ring[(n - w) % h]
            s += d
            sums[i] = s
            if n + 1 >= w and s * s * self._scale[i] > stat:
                stat = s * s * self._scale[i]
        ring[n % h], self._frame[n % h] = d, frame
        self._n = n + 1
        return stat

    def _ordered(self) -> tuple[np.ndarray, np.ndarray]:
        n = min(self._n, self.history)
        idx = (self._n - n + np.arange(n)) % self.history
        return np.asarray(self._d)[idx], np.asarray(self._frame)[idx]

    def onset(self) -> int:
        """The frame the change began: where the cumulative difference, signed as the last short
        window's mean and less half of it a frame (Page's CUSUM), is lowest."""
        d, frames = self._ordered()
        w = min(PAIR_WINDOWS[0], len(d))
        shift = float(d[-w:].mean())
        s = np.cumsum(np.sign(shift) * d - abs(shift) / 2)
        k = int(np.argmin(np.concatenate([[0.0], s[:-1]])))
        return int(frames[k])

    def mean_since(self, frame: int) -> float:
        """The mean difference [unit] over the frames from ``frame`` on (NaN: none kept)."""
        d, frames = self._ordered()
        since = d[frames >= frame]
        return float(since.mean()) if len(since) else math.nan


def which_moved(post_ref: np.ndarray, pre_ref: np.ndarray, post_d: np.ndarray, pre_d: np.ndarray,
                column: np.ndarray) -> tuple[float, float, float]:
    """The two answers to a pair's disagreement, scored on the gas path's whitened residuals
    referred to the health held from before it (``pre_ref``, ``post_ref``: one row a frame, before
    and since the onset) and the pair's difference in the same frames (``pre_d``, ``post_d``
    [unit]); ``column``: how a unit bias of the first sensor moves the whitened residuals (the
    model runs at its reading). Returns (chi-square the first sensor moved leaves unexplained,
    that the second moved leaves, the change of the difference [unit])."""
    scale = 1.0 / len(post_ref) + 1.0 / len(pre_ref)
    dv = post_ref.mean(axis=0) - pre_ref.mean(axis=0)
    moved = float(post_d.mean() - pre_d.mean())
    first = dv - column * moved
    return float(first @ first) / scale, float(dv @ dv) / scale, moved
