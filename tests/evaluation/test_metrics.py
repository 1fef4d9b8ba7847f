"""The figures of merit against the paper's own published numbers (its Tables 2 and 3)."""

import math

import numpy as np
import pytest

from turboshaft.evaluation import metrics, paper


@pytest.mark.parametrize("key", sorted(paper.TABLES))
def test_e1_recomputed_from_each_published_column_matches_the_printed_e1(key):
    """Relative to the true value: the printed E1 follows from the printed estimates within
    the rounding of the printed estimates (5 decimals: up to 0.05 points) and of the printed E1
    (Table 3 gives one decimal, and cuts rather than rounds once: 1.77 printed 1.7)."""
    p = paper.TABLES[key]
    tol = 0.06 if p.point.startswith("table2") else 0.1
    assert p.e1_recomputed_pct() == pytest.approx(p.e1_pct, abs=tol)


def test_full_scale_is_not_the_papers_e1():
    """Against full scale 0.03 the Table 2, point 1 column would read 0.83 %, not its 1.25 %."""
    p = paper.TABLES[("table2_1", "mrr")]
    assert metrics.full_scale_error_pct(p.estimate, p.truth) == pytest.approx(0.833, abs=0.01)
    assert p.e1_recomputed_pct() == pytest.approx(1.3, abs=0.01)
    assert paper.TABLES[("table3_2", "bpnn")].e1_recomputed_pct() == pytest.approx(8.87, abs=0.01)


def test_a_true_zero_is_measured_against_full_scale():
    assert metrics.e1_components([-0.0297, 0.0006, -0.0003], [-0.03, 0.0, 0.0]) == pytest.approx([0.01, 0.02, 0.01])


@pytest.mark.parametrize("key", sorted(paper.TABLES))
def test_the_papers_e2_column_is_per_mille(key):
    """E2 from the printed SMC and HPP columns, in per mille, is the printed E2 within its rounding."""
    p = paper.TABLES[key]
    assert 10 * p.e2_from_table_pct() == pytest.approx(p.e2_printed, abs=0.16)


def test_response_time_of_a_first_order_approach():
    """A first-order approach from 0 to -0.03 with time constant 2 s, starting at 5 s, enters
    the 0.002 band at 2 ln(0.03/0.002) = 5.42 s; the 1 s moving mean lags it by about 0.5 s."""
    dt = 0.05
    t = np.arange(0, 40, dt) + dt
    y = np.where(t < 5, 0.0, -0.03 * (1 - np.exp(-(t - 5) / 2.0)))
    est = np.column_stack([y, np.zeros_like(y)])
    rt = metrics.response_time(t, est, [-0.03, 0.0], 5.0, dt)
    assert 5.42 < rt < 5.42 + 1.0
    assert metrics.response_time(t, np.zeros((len(t), 1)), [0.0], 5.0, dt) == 0.0
    ramp = np.column_stack([np.linspace(0, 1, len(t))])
    assert math.isnan(metrics.response_time(t, ramp, [2.0], 5.0, dt))


def test_spread_over_seeds():
    s = metrics.spread([1.0, 2.0, 3.0])
    assert s == {"mean": 2.0, "std": 1.0, "worst": 3.0, "best": 1.0, "n": 3}
    with pytest.raises(ValueError):
        metrics.spread([])


@pytest.mark.slow
@pytest.mark.parametrize("point", ["table2_2", "fig8"])
def test_selected_mrr_is_at_the_sensors_information_bound(point):
    """The shipped estimators' per-frame noise on every deterioration is within 15 % of the
    Cramér-Rao bound computed independently from the engine model's Fisher information: mrr-level, and
    mrr-paper trained with the noise level its cross-validation chose (0.3 x sensor; trained
    without noise, its D_com noise was three times the bound)."""
    from turboshaft.control.scenario import get
    from turboshaft.estimation import create
    from turboshaft.studies import information as inf

    sc = get(point)
    h = sc.health_events[0][1]
    bound = inf.information_bound(sc.altitude, sc.speed, h)
    _, x0 = inf.operating_point(sc.altitude, sc.speed, h)
    own = inf.estimator_noise(create("mrr-level"), x0)
    assert np.all(own <= 1.15 * bound), (own, bound)
    assert np.all(own >= 0.85 * bound), (own, bound)   # not a biased, over-smoothed estimator either
    paper_own = inf.estimator_noise(create("mrr-paper"), x0)
    assert np.all(paper_own <= 1.15 * bound) and np.all(paper_own >= 0.8 * bound), (paper_own, bound)
