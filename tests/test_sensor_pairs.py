"""A channel's two sensors (turboshaft.sensor_pairs): the difference's windows against numpy's
sums, the onset of a step found, and the two answers to a disagreement told apart on synthetic
residuals whose truth is known."""

import math

import numpy as np
import pytest
from scipy import stats

from turboshaft.sensor_pairs import PAIR_DETECT, PAIR_WINDOWS, SensorPair, which_moved


def test_the_windows_are_the_chi_square_of_the_last_frames_mean():
    rng = np.random.default_rng(4)
    d = rng.normal(0.0, 0.03, 900)
    pair = SensorPair("Ng", "Ng2", 0.03, history=800)
    for n, v in enumerate(d):
        got = pair.push(v, n)
    want = max(w * d[-w:].mean() ** 2 / 0.03**2 for w in PAIR_WINDOWS)
    assert got == pytest.approx(want, rel=1e-9)
    # the threshold: what a clean window passes once in 5e8 (scipy.stats' chi-square, one degree of freedom)
    assert stats.chi2.sf(PAIR_DETECT, 1) == pytest.approx(math.exp(-20.0), rel=1e-6)


def test_a_step_is_found_where_it_began_and_its_size_read():
    rng = np.random.default_rng(5)
    sd, step_at = 0.028, 500
    pair = SensorPair("Ng", "Ng2", sd, history=800)
    fired = None
    for n in range(700):
        stat = pair.push(rng.normal(0.0, sd) + (0.1 if n >= step_at else 0.0), n)
        if fired is None and stat > PAIR_DETECT:
            fired = n
    assert fired is not None and step_at <= fired <= step_at + 10          # 3.5 sigma a frame: within half a second
    assert abs(pair.onset() - step_at) <= 3
    assert pair.mean_since(step_at) == pytest.approx(0.1, abs=3 * sd / math.sqrt(200))
    with pytest.raises(ValueError, match="positive"):
        SensorPair("Ng", "Ng2", 0.0, history=10)


@pytest.mark.parametrize("moved", ["first", "second"])
def test_the_sensor_that_moved_is_the_answer_that_explains_the_residuals(moved):
    """Residuals (seven whitened channels, unit noise) that moved by ``column`` x the step when
    the first sensor is biased, not at all when the second is: the right answer leaves a
    chi-square of its noise (seven degrees of freedom), the wrong one the step's whole size."""
    rng = np.random.default_rng(6)
    column = np.array([-0.74, -0.39, -0.13, -0.05, -0.06, 0.0, -0.09]) / 0.02    # per % of Ng (level, 300 m)
    step, n_pre, n_post = 0.1, 40, 20
    pre = rng.normal(size=(n_pre, 7))
    post = rng.normal(size=(n_post, 7)) + (column * step if moved == "first" else 0.0)
    d_pre = rng.normal(0.0, 0.028, n_pre)
    d_post = rng.normal(0.0, 0.028, n_post) + step
    first, second, seen = which_moved(post, pre, d_post, d_pre, column)
    right, wrong = (first, second) if moved == "first" else (second, first)
    assert right < stats.chi2.ppf(0.9999, 7) and wrong > 100.0
    assert seen == pytest.approx(step, abs=0.03)
