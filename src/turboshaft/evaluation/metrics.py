"""The figures of merit of the paper's case studies, defined once.

Every table of the project (``turboshaft case``, ``report``, ``demo``, the node graph's result
table read from a bag) computes its errors here.

E1 (the paper's E_1,max, section 4)
    the largest relative steady-state error of the three estimated deteriorations, relative
    to the *true* value: max_j |D_est,j - D_true,j| / |D_true,j|. A true value of 0 has no
    relative error; it is measured against the full scale of the training grid, 0.03 (said
    in every table). Checked on the paper's own numbers: Table 2, point 1, true (-0.01, -0.03,
    0.02), estimated (-0.01013, -0.03014, 0.02025) gives 1.3 % (D_com) and 1.25 % (D_pow), the
    paper prints 1.25; Table 3, BP-NN at 550 m / 33 m/s, -0.02734 against -0.03 gives 8.9 %, as
    printed (test: ``tests/evaluation/test_metrics.py`` on every published point).
Full-scale error
    max_j |D_est,j - D_true,j| / 0.03: the same errors against the grid's full scale, up to
    three times more lenient at a true -0.01. A separate, labelled column, never beside the
    paper's E1.
E2 (the paper's E_2,max)
    the largest relative steady-state error of SMC and HPP against the host's truth. The paper
    labels its E2 column "%", but its own SMC and HPP columns give per mille (Table 2, point 3:
    SMC 0.28106 against 0.28130 is 0.085 %, printed "0.9"); :mod:`.paper` keeps the printed
    numbers and says so.
Response time
    the time after the deterioration event from which the 1 s moving mean of every estimate
    stays within :data:`SETTLE_BAND` of its final value (the paper's "dynamic response time",
    about 8-9 s at Figs 6-7).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from turboshaft.signals import FULL_SCALE

#: band of the response time: 0.002, 7 % of full scale
SETTLE_BAND = 0.002
#: length of the moving mean the response time is judged on [s]
SETTLE_WINDOW = 1.0
#: the steady-state window at the end of a case over which estimates, SMC and HPP are averaged [s]
STEADY_WINDOW = 5.0


def e1_components(d_est: Sequence[float], d_true: Sequence[float]) -> np.ndarray:
    """Per-deterioration relative error [1]: against |true|, or against FULL_SCALE where the
    true value is 0."""
    d_est = np.asarray(d_est, dtype=float)
    d_true = np.asarray(d_true, dtype=float)
    if d_est.shape != d_true.shape:
        raise ValueError(f"estimates {d_est.shape} and true values {d_true.shape} differ in shape")
    ref = np.where(d_true == 0.0, FULL_SCALE, np.abs(d_true))
    return np.abs(d_est - d_true) / ref


def e1_max_pct(d_est: Sequence[float], d_true: Sequence[float]) -> float:
    """The paper's E1,max [%]."""
    return float(100.0 * e1_components(d_est, d_true).max())


def full_scale_error_pct(d_est: Sequence[float], d_true: Sequence[float]) -> float:
    """Largest error against the full scale 0.03 [%] (not the paper's E1)."""
    return float(100.0 * (np.abs(np.asarray(d_est, float) - np.asarray(d_true, float)) / FULL_SCALE).max())


def e2_max_pct(smc: float, smc_r: float, hpp: float, hpp_r: float) -> float:
    """The paper's E2,max [%]: the larger relative error of SMC [1] and HPP [W]."""
    return float(100.0 * max(abs(smc / smc_r - 1.0), abs(hpp / hpp_r - 1.0)))


def response_time(t: np.ndarray, est: np.ndarray, final: Sequence[float], event_time: float, dt: float,
                  band: float = SETTLE_BAND, window: float = SETTLE_WINDOW) -> float:
    """Time after ``event_time`` [s] from which the ``window`` moving mean of every column of
    ``est`` (frames x outputs, frames ``dt`` [s] apart at times ``t`` [s]) stays within
    ``band`` of ``final``; NaN if it never settles, 0 if it never leaves the band."""
    t = np.asarray(t, dtype=float)
    est = np.asarray(est, dtype=float)
    n1 = max(1, int(round(window / dt)))
    if len(t) < n1:
        return math.nan
    kernel = np.ones(n1) / n1
    ok = np.ones(len(t) - n1 + 1, dtype=bool)
    for j in range(est.shape[1]):
        ok &= np.abs(np.convolve(est[:, j], kernel, mode="valid") - final[j]) <= band
    t_mv = t[n1 - 1:]
    bad = np.nonzero(~ok & (t_mv >= event_time))[0]
    if not len(bad):
        return 0.0
    if bad[-1] + 1 >= len(t_mv):
        return math.nan
    return float(t_mv[bad[-1] + 1] - event_time)


def spread(values: Iterable[float]) -> dict:
    """Mean, standard deviation (ddof 1), worst (largest) and count of a figure over seeds."""
    v = np.asarray(list(values), dtype=float)
    if not len(v):
        raise ValueError("no values to summarize")
    return {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if len(v) > 1 else 0.0,
            "worst": float(v.max()), "best": float(v.min()), "n": int(len(v))}
