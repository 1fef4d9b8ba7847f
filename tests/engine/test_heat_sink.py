"""The station-4.1 heat sink (report Eqs. 48-53) against its closed-form lead-lag, Eq. (50)."""

import math

import pytest

from turboshaft.engine import heat_sink as hs
from turboshaft.engine import units as u
from turboshaft.engine.maps import load_t700_maps


def test_a_step_of_the_combustor_temperature_gives_the_lead_lag_of_eq_50():
    """Frozen time constants, T41ss steps by 100 K: T41(t) = 100 (1 - (1 - tau1/tau2) e^(-t/tau2))."""
    times = hs.HeatSinkTimes(tau1=1.6, tau_c=0.9)
    Tm, S, dt = 1000.0, 1100.0, 1e-4
    for n in range(1, 30001):
        T41 = hs.gas_temperature(S, Tm, times)
        # midpoint rule on dTm/dt = (T41 - Tm)/tau1 = (S - Tm)/tau2
        half = Tm + 0.5 * dt * hs.metal_rate(T41, Tm, times)
        Tm += dt * hs.metal_rate(hs.gas_temperature(S, half, times), half, times)
        t = n * dt
        if n in (1, 5000, 10000, 30000):
            want = 1000.0 + 100.0 * (1.0 - (1.0 - times.tau1 / times.tau2) * math.exp(-t / times.tau2))
            assert hs.gas_temperature(S, Tm, times) == pytest.approx(want, abs=1e-3), t
    assert times.tau2 == pytest.approx(2.5)


def test_the_time_constants_follow_eqs_51_to_53():
    maps = load_t700_maps()
    W41, T41 = 7.0 * u.LBM, 2300.0 * u.RANKINE             # 7 lbm/s, 2300 degR
    t = hs.time_constants(maps, W41, 85.0, T41)
    assert t.tau_c == pytest.approx(maps.heat_sink(85.0) / 7.0)        # T41sgn / W41, W41 in lbm/s
    assert t.tau1 == pytest.approx(0.29 * math.sqrt(2300.0) / 7.0)     # TCT41 sqrt(T41) / W41, report units
    assert t.tau2 == pytest.approx(t.tau1 + t.tau_c)
    # more flow, faster heat sink
    assert hs.time_constants(maps, 2 * W41, 85.0, T41).tau2 < t.tau2
    with pytest.raises(ValueError, match="positive turbine flow"):
        hs.time_constants(maps, 0.0, 85.0, T41)


def test_a_trimmed_transient_is_at_rest_with_the_metal_at_t41(hover, report_condition):
    from turboshaft.engine.dynamics import EngineTransient

    eng, st = hover
    tr = EngineTransient(eng, st, report_condition, J_load=1e12)
    s = tr.step(0.5, st.Wf, load_torque=st.torque)
    assert tr.T_metal == pytest.approx(st.T41, abs=1e-3) and s.T41 == pytest.approx(st.T41, abs=1e-3)
    assert s.Ng == pytest.approx(st.Ng, abs=1e-5)
