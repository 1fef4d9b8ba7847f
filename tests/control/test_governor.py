import pytest

from turboshaft.control.governor import AWFP, BWFP, RATIO_UNIT, Governor
from turboshaft.engine import units as u


def _gov():
    return Governor(anticipation=(0.02, 6e-8))


def test_hmu_limits_bracket_the_table_b1_fuel_flows():
    # NASA TM-100991 Table B.1: Wf (lbm/hr) and Ps3 (psia) at Ng (rpm/447 = %) for its three trims
    g = _gov()
    for wf, ps3, ng in ((476.3, 176.34, 93.15), (349.3, 142.13, 88.97), (267.7, 114.27, 85.17)):
        lo, hi = g.limits(ng, 288.15, ps3 * u.PSI)
        assert lo < wf * u.LB_PER_HR < hi


def test_deceleration_schedule_is_the_reports():
    g = _gov()
    lo, _ = g.limits(90.0, 288.15, 1.0e6)
    assert lo == pytest.approx(min(max(AWFP * 90.0 + BWFP, 1.45), 2.10) * RATIO_UNIT * 1.0e6)


def test_speed_loop_adds_fuel_when_np_droops_and_limits_cut_it():
    g = _gov()
    base = g.command(0.05, 100.0, 92.0, 900.0, 288.15, 1.2e6, 6e5)
    g2 = _gov()
    low = g2.command(0.05, 99.0, 92.0, 900.0, 288.15, 1.2e6, 6e5)
    assert low > base and g2.last_limit == "none"
    g3 = _gov()
    hot = g3.command(0.05, 99.0, 92.0, 1200.0, 288.15, 1.2e6, 6e5)
    assert hot < low and g3.last_limit in ("T45", "deceleration")
    g4 = _gov()
    fast = g4.command(0.05, 99.0, 103.0, 900.0, 288.15, 1.2e6, 6e5)
    assert fast < low and g4.last_limit in ("Ng", "deceleration")


def test_non_finite_inputs_are_refused():
    with pytest.raises(ValueError, match="Np is not finite"):
        _gov().command(0.05, float("nan"), 92.0, 900.0, 288.15, 1.2e6, 6e5)
