"""The health estimate's uncertainty (issue 39, item 5): the standard deviation the adaptive model
publishes beside each estimate tells a confident estimate from a guess. Checked against the
spread of the same estimate over independent noise — Monte Carlo runs of the filter alone, and
seeds of the whole loop (plant, sensors, estimator) — not against a formula of its own."""

from __future__ import annotations

import numpy as np
import pytest

from turboshaft.estimation.filters import ChangeDetectingMean, make_filter


def _final(filt, frames):
    for x in frames:
        out = filt(x)
    return np.array(out, float), filt.sd()


@pytest.mark.parametrize("frames", [200, 1500])      # the plain mean (10 s), the exponential memory (75 s)
def test_the_change_detector_s_sd_is_the_spread_of_its_mean_over_runs(frames):
    rng = np.random.default_rng(1)
    sigma = np.array([1e-3, 2e-3, 5e-4])
    level = np.array([-0.01, -0.02, 0.03])
    finals, sds = [], []
    for _ in range(200):
        y, sd = _final(ChangeDetectingMean(h=12.0, clip=3.0), level + sigma * rng.standard_normal((frames, 3)))
        finals.append(y), sds.append(sd)
    spread = np.std(finals, axis=0, ddof=1)
    assert np.mean(sds, axis=0) == pytest.approx(spread, rel=0.15)
    # and it says how much the memory has averaged: the longer run is the more certain
    if frames == 1500:
        assert np.all(np.mean(sds, axis=0) < sigma / np.sqrt(200))


def test_a_followed_trend_reports_the_line_s_uncertainty_of_the_level_now():
    rng = np.random.default_rng(2)
    sigma, rate, n = 1e-3, -3e-6, 1200          # a drift of 0.0036 over 60 s under 1e-3 of noise a frame
    ramp = rate * np.arange(n)
    errs, sds, trending = [], [], []
    for _ in range(100):
        f = make_filter("cusum:12:30:3:onset,trend")
        y, sd = _final(f, (ramp + sigma * rng.standard_normal(n))[:, None])
        errs.append(y[0] - ramp[-1]), sds.append(sd[0]), trending.append(bool(f.trending[0]))
    assert np.mean(trending) > 0.95
    assert np.mean(sds) == pytest.approx(np.std(errs, ddof=1), rel=0.2)


def test_a_filter_that_does_not_know_the_scatter_says_so():
    f = make_filter("lowpass:2")
    f(np.zeros(3))
    assert f.sd() is None
    g = make_filter("cusum")
    g(np.zeros(3))
    assert g.sd() is None           # the scatter is learned from the first frames (warmup)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mrr", "ekf"])
def test_the_published_sd_is_the_spread_of_the_estimate_over_sensor_seeds(method):
    """The paper's first case (D_com -0.03 at 5 s, level flight), ten seeds: each estimate's mean
    published sd at the end against its spread over the seeds. Measured (issue 39's note): mrr
    0.85 / 0.97 / 1.01 of the spread, ekf (its covariance) 1.08 / 1.43 / 1.33; ten seeds give
    a spread to +-23 % (one sd), so the band is wide."""
    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.estimation.interface import ESTIMATED
    from turboshaft.studies.cases import scenarios, simulate
    from turboshaft.training.baselines import build

    sc = scenarios("fig6")[0]
    model = build(method)
    ends, sds = [], []
    for seed in range(10):
        run = simulate(sc, seed)
        am = AdaptiveModel(model, method=method)
        for m in run.measurements:
            r = am.update(m)
        ends.append([r.health[k] for k in ESTIMATED]), sds.append([r.sd[k] for k in ESTIMATED])
    ratio = np.mean(sds, axis=0) / np.std(ends, axis=0, ddof=1)
    assert np.all((ratio > 0.5) & (ratio < 2.0)), ratio
    # and the truth lies within a few of them of every seed's estimate
    assert np.all(np.abs(np.array(ends) - run.truth) < 5 * np.array(sds))
