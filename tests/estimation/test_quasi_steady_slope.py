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


@pytest.mark.parametrize("ramp_s, settle_s", [(0.8, 2.0), (1.5, 2.0), (3.0, 4.0), (20.0, 4.0)])
def test_the_estimate_learns_again_after_the_settle_its_manoeuvre_s_length_asks(ramp_s, settle_s):
    """Ng ramps at 2 %/s for ``ramp_s`` (a governor's answer to a deterioration step is shorter
    than LONG_BUSY; a level-off is longer) between two steady stretches: the frames are steady
    again SETTLE (2 s), or after a manoeuvre whose rates were above the limit LONG_BUSY or more,
    SETTLE_LONG (4 s), after the rates came back below the limit — counted on the rates
    themselves, numpy's fit of the trailing window."""
    from turboshaft.estimation.quasi_steady import LONG_BUSY, RATE_LIMIT, SETTLE, SETTLE_LONG, WINDOW, QuasiSteady

    assert (SETTLE, SETTLE_LONG, LONG_BUSY) == (2.0, 4.0, 2.0)
    dt = 0.05
    t = np.arange(int(round((10.0 + ramp_s + 12.0) / dt))) * dt
    ng = 90.0 + 2.0 * np.clip(t - 10.0, 0.0, ramp_s)
    q = QuasiSteady(dt)
    steady = np.array([q(v, 100.0) for v in ng])
    n = int(round(WINDOW / dt)) + 1
    rate = np.array([np.polyfit(t[k - n + 1:k + 1], ng[k - n + 1:k + 1], 1)[0] if k >= n - 1 else 0.0
                     for k in range(len(t))])
    busy = np.abs(rate) > RATE_LIMIT
    first_busy, last_busy = np.argmax(busy), len(busy) - 1 - np.argmax(busy[::-1])
    assert (last_busy - first_busy + 1) * dt >= LONG_BUSY if settle_s == SETTLE_LONG else (last_busy - first_busy + 1) * dt < LONG_BUSY
    assert not steady[first_busy:last_busy + 1].any() and steady[n - 1:first_busy].all()   # (held until a rate)
    back = last_busy + 1 + np.argmax(steady[last_busy + 1:])       # the first steady frame after it
    assert (back - last_busy - 1) * dt == pytest.approx(settle_s)     # held through settle_s of calm frames
    assert steady[back:].all()
