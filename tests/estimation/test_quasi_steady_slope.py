"""The trailing rate estimates (estimation/quasi_steady.TrailingSlope) against numpy's own
least-squares polynomial fit of the same window: a line's slope (the rate half a window back)
and a parabola's derivative at the newest sample."""

import math

import numpy as np
import pytest

from turboshaft.estimation.quasi_steady import TrailingSlope


@pytest.mark.parametrize("degree, window", [(1, 0.5), (2, 1.0), (2, 0.3)])
def test_the_rate_is_numpy_s_polynomial_fit_of_the_window(degree, window):
    dt = 0.05
    rng = np.random.default_rng(3)
    t = np.arange(200) * dt
    y = 85.0 + 0.4 * t - 0.05 * t ** 2 + 0.002 * t ** 3 + 0.02 * rng.standard_normal(t.size)
    sl = TrailingSlope(window, dt, degree)
    out = [sl(v) for v in y]
    assert all(math.isnan(v) for v in out[: sl.n - 1])
    for k in range(sl.n - 1, t.size, 7):          # every seventh frame: the ring buffer at every slot
        tw, yw = t[k - sl.n + 1: k + 1], y[k - sl.n + 1: k + 1]
        c = np.polyfit(tw - tw[-1], yw, degree)    # the newest sample at 0
        expected = c[-2] if degree == 2 else c[0]  # the parabola's derivative at 0; the line's slope
        assert out[k] == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_a_parabola_has_no_lag_behind_a_steadily_changing_rate_and_a_line_half_a_window():
    dt, a = 0.05, 0.3                               # a rate changing by 2a per second
    line, parabola = TrailingSlope(1.0, dt, 1), TrailingSlope(1.0, dt, 2)
    for k in range(40):
        tk = k * dt
        r1, r2 = line(a * tk * tk), parabola(a * tk * tk)
    assert r2 == pytest.approx(2 * a * tk, rel=1e-9)
    assert r1 == pytest.approx(2 * a * (tk - 0.5), rel=1e-9)


def test_state_is_taken_back_and_a_bad_degree_refused():
    sl = TrailingSlope(0.5, 0.05, 2)
    for v in range(20):
        sl(float(v))
    saved = sl.state()
    before = sl(100.0)
    sl.restore(saved)
    assert sl(100.0) == before
    with pytest.raises(ValueError, match="degree"):
        TrailingSlope(0.5, 0.05, 3)
