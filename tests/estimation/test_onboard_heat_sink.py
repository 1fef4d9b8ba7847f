"""The onboard model's heat sink (estimation/onboard.py, HEAT_SINK) against the engine's own
transient: after a fuel step the real engine's hot-section metal lags its gas (NASA TM-100991
Eqs. 48-53); the onboard model, solved frame by frame at the measured speeds, carries the same
metal, so the seconds the tracking loop learns from after a change of power (from 2 s on, the
quasi-steady guard's settling time) are not read as deterioration. And a step of the model's own
health, which the real engine's metal knows nothing of, moves nothing."""

import numpy as np
import pytest

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.estimation.onboard import REBALANCE, OnboardModel

COND = FlightCondition(400.0, 25.0, 10.0)
HEALTH = Health(D_com=-0.01, D_gas=-0.015, D_pow=0.01)
DT = 0.05
STEP_AT = 20          # frames before the fuel step


def _onboard(heat_sink: bool) -> OnboardModel:
    return OnboardModel("steady", day_digits=2, frame_period=DT, heat_sink=heat_sink)


def test_after_a_fuel_step_the_onboard_metal_and_gas_path_follow_the_engine_s():
    """The engine's transient (Heun, heat sink on, Np held, noise-free) after a +12 % fuel step; the
    onboard model with the true health at its speeds. Measured, from 2 s to 10 s after the step:
    T45 off by 0.13 K at most with the heat sink, 0.39 K without (its noise is 1 K: the loop's mean
    of 40 frames sees 0.16 K); the onboard metal within 0.46 K of the engine's. Before the step both
    models are the steady one."""
    st0 = TurboshaftEngine().trim(COND, power=700e3, health=HEALTH)
    tr = EngineTransient(TurboshaftEngine(), st0, COND, hold_np=True, health=HEALTH)
    models = {hs: _onboard(hs) for hs in (True, False)}
    t45 = {hs: [] for hs in models}
    metal = []
    for i in range(STEP_AT + 200):
        s = st0 if i == 0 else tr.step(DT, st0.Wf * (1.12 if i > STEP_AT else 1.0))
        got = {hs: ob.solve(COND.altitude, COND.speed, COND.delta_T, s.Ng, s.Np, HEALTH) for hs, ob in models.items()}
        if i < STEP_AT:
            assert got[True].T45 == pytest.approx(got[False].T45, abs=1e-6)      # in balance: no heat soak
        elif i >= STEP_AT + 40:                                                  # 2 s after the step, on
            for hs in models:
                t45[hs].append(abs(got[hs].T45 - s.T45))
            metal.append(abs(models[True].metal - tr.T_metal))
    assert max(t45[True]) < 0.2, max(t45[True])
    assert max(t45[False]) > 0.3, max(t45[False])
    assert max(t45[True]) < 0.5 * max(t45[False])
    assert max(metal) < 1.0, max(metal)


@pytest.mark.parametrize("step", [0.5 * REBALANCE, 3 * REBALANCE])
def test_a_step_of_the_model_s_own_health_is_not_a_heat_soak(step):
    """A steady engine; the onboard model's health steps (a correction of the estimate, not of the
    engine: small ones are referred along dT4/dD, large ones exactly). Its gas path is then that of
    the steady model at the new health, frame after frame (measured: T45 within 1.2e-3 K, the metal
    within 0.07 K of its gas: what the tracking trims' last iterations moved after the step)."""
    eng = TurboshaftEngine()
    st = eng.trim(COND, power=650e3, health=HEALTH)
    moved = Health(D_com=HEALTH.D_com - step, D_gas=HEALTH.D_gas + step, D_pow=HEALTH.D_pow + step)
    hs, steady = _onboard(True), _onboard(False)
    worst = 0.0
    for i in range(60):
        h = HEALTH if i < 20 else moved
        a = hs.solve(COND.altitude, COND.speed, COND.delta_T, st.Ng, st.Np, h)
        b = steady.solve(COND.altitude, COND.speed, COND.delta_T, st.Ng, st.Np, h)
        if i >= 22:                           # the tracking trims have closed on the new health
            assert a.T45 == pytest.approx(b.T45, abs=0.02), (i, a.T45 - b.T45)
            assert np.isclose(hs.metal, a.T4, atol=0.25), (i, hs.metal - a.T4)
            worst = max(worst, abs(a.T45 - b.T45))
    assert worst > 0.0                        # the two models are not the same object


def test_a_refused_frame_takes_the_metal_back():
    """The metal is learned state: what :meth:`OnboardModel.state` saved comes back."""
    st0 = TurboshaftEngine().trim(COND, power=700e3, health=HEALTH)
    tr = EngineTransient(TurboshaftEngine(), st0, COND, hold_np=True, health=HEALTH)
    ob = _onboard(True)
    for i in range(30):
        s = st0 if i == 0 else tr.step(DT, st0.Wf * (1.1 if i > 10 else 1.0))
        ob.solve(COND.altitude, COND.speed, COND.delta_T, s.Ng, s.Np, HEALTH)
    saved, before = ob.state(), ob.metal
    s = tr.step(DT, st0.Wf * 1.1)
    ob.solve(COND.altitude, COND.speed, COND.delta_T, s.Ng, s.Np, HEALTH)
    ob.restore(saved)
    assert ob.metal == before and ob.state()[1] == saved[1]


def test_a_change_of_the_engine_caught_up_with_puts_the_metal_in_balance():
    """The engine deteriorates (the paper's table2_2 step) and its fuel rises over 5 s, as a
    governor's would; the onboard model runs on the new engine's health meanwhile (the loop's
    health held through the manoeuvre) and then steps to the true one. Its metal, which had
    followed a gas 300 K too hot, starts again in balance with the new gas: measured, from the
    step on, within 1.4 K of the engine's metal and T45 within 0.03 K (the lag kept across the step
    instead: the metal 13 K low, T45 0.31 K, a third of the sensor's noise, for seconds)."""
    new, worn = Health(), Health(D_com=-0.02, D_gas=-0.01, D_pow=0.03)
    st0 = TurboshaftEngine().trim(COND, power=700e3, health=new)
    tr = EngineTransient(TurboshaftEngine(), st0, COND, hold_np=True, health=new)
    ob = _onboard(True)
    caught_up = STEP_AT + 130                     # 6.5 s after the change
    metal, t45 = [], []
    for i in range(caught_up + 40):
        if i == STEP_AT:
            tr.health = worn
        s = st0 if i == 0 else tr.step(DT, st0.Wf * (1.0 + 0.04 * min(1.0, max(0, i - STEP_AT) / 100)))
        got = ob.solve(COND.altitude, COND.speed, COND.delta_T, s.Ng, s.Np, new if i < caught_up else worn)
        if i == caught_up - 1:
            assert ob.metal - tr.T_metal > 200.0       # the old engine's gas at the new one's speeds
        if i > caught_up:
            metal.append(abs(ob.metal - tr.T_metal))
            t45.append(abs(got.T45 - s.T45))
    assert max(metal) < 3.0, max(metal)
    assert max(t45) < 0.1, max(t45)
