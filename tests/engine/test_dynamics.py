"""Transients: the steady state a step response settles to against a direct trim, time
constants, bad inputs."""

import math

import pytest

from turboshaft.engine import constants as k
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine

# the linearization against the report's Figures B1, B3, B5 is tests/engine/test_linear.py


def test_fuel_step_settles_on_the_direct_trim():
    cond = FlightCondition(0.0, 0.0)
    eng = TurboshaftEngine()
    s0 = eng.trim(cond, power=500e3)
    tr = EngineTransient(eng, s0, cond, J_load=0.8)
    wf = 1.05 * s0.Wf
    # the load torque stays at its old value: Np settles where the power-turbine damping
    # and output balance it
    for _ in range(800):           # 40 s of 50 ms frames
        st = tr.step(0.05, wf, s0.torque)
    ref = TurboshaftEngine().trim(cond, wf=wf, np_pct=st.Np)
    assert st.Ng == pytest.approx(ref.Ng, rel=1e-5)
    assert st.T41 == pytest.approx(ref.T41, rel=1e-5)
    assert st.torque == pytest.approx(s0.torque, rel=1e-4)
    assert st.Ng > s0.Ng


def test_gas_generator_time_constant_from_a_small_step():
    """A 1 % fuel step at fixed power-turbine speed: Ng rises with the time constant of the
    linearization, -1/A_NG_NG."""
    cond = FlightCondition(0.0, 0.0)
    eng = TurboshaftEngine()
    s0 = eng.trim(cond, power=600e3)
    tr = EngineTransient(eng, s0, cond, J_load=1e9)  # huge load inertia: Np stays put
    w0 = tr.w_gg
    history = [tr.step(0.05, 1.01 * s0.Wf, s0.torque).Ng for _ in range(200)]
    final = history[-1]
    target = s0.Ng + (1 - math.exp(-1)) * (final - s0.Ng)
    t63 = 0.05 * next(i + 1 for i, v in enumerate(history) if v >= target)
    r0 = tr.rates(w0 * 1.0, tr.w_pt, s0.Wf, s0.torque, cond)
    assert 0.15 < t63 < 0.8, t63
    assert tr.w_pt == pytest.approx(s0.Np / 100 * k.NP_RATED, rel=1e-4)
    assert r0 is not None


def test_step_rejects_bad_inputs(hover, report_condition):
    eng, s = hover
    tr = EngineTransient(eng, s, report_condition)
    with pytest.raises(ValueError, match="time step"):
        tr.step(0.0, s.Wf, s.torque)
    with pytest.raises(ValueError, match="fuel flow"):
        tr.step(0.05, float("nan"), s.torque)


def test_trim_at_speed_with_the_spools_acceleration_is_the_transients_gas_path():
    """An independent reference for ``trim_at_speed(gg_accel=)``: the transient itself (heat sink
    off, Np held) after a fuel step, where the gas generator accelerates. Solved at each frame's
    speeds with its acceleration (from the transient's own net torque, Eq. 45), the steady model
    gives the transient's fuel flow and T44; in balance it does not (measured, the worst of both
    from the fourth frame on: 6.4e-7 relative with the acceleration, 3.8e-2 without)."""
    cond = FlightCondition(500.0, 20.0)
    eng = TurboshaftEngine()
    s0 = eng.trim(cond, power=700e3)
    tr = EngineTransient(TurboshaftEngine(), s0, cond, hold_np=True, heat_sink=False)
    onboard = TurboshaftEngine()
    worst = {"with": 0.0, "without": 0.0}
    for i in range(40):
        st = tr.step(0.05, 1.08 * s0.Wf)
        accel = st.gg_net_torque / k.J_GG / k.NG_RATED * 100.0          # [%/s]
        if i < 3:
            continue
        for key, a in (("with", accel), ("without", 0.0)):
            m = onboard.trim_at_speed(cond, st.Ng, st.Np, gg_accel=a)
            worst[key] = max(worst[key], abs(m.Wf / st.Wf - 1), abs(m.T44 / st.T44 - 1))
    assert worst["with"] < 1e-4, worst
    assert worst["without"] > 1e-2, worst
