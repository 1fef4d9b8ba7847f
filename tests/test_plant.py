"""The integrated host plant."""

import numpy as np
import pytest

from turboshaft.control.governor import NGREF, T45REF
from turboshaft.control.scenario import Scenario, get
from turboshaft.engine.health import Health
from turboshaft.plant import Plant, coupled_trim
from turboshaft.sensors import SensorModel
from turboshaft.signals import CHANNELS


@pytest.mark.slow
def test_hover_to_50_mps_and_back_holds_np_within_1_percent():
    p = Plant(get("accel"), SensorModel(enabled=False))
    frames = list(p.run())
    np_ = np.array([f.state.Np for f in frames])
    assert np.all(np.abs(np_ - 100.0) <= 1.0), (np_.min(), np_.max())
    assert max(f.state.Ng for f in frames) <= NGREF
    assert max(f.state.T44 for f in frames) <= T45REF
    assert max(f.state.Vx for f in frames) == pytest.approx(50.0)


def test_simulated_steady_state_equals_the_coupled_trim():
    sc = Scenario(name="hold", duration=40.0, altitude=550.0, speed=33.0,
                  health_events=[(5.0, {"D_com": -0.03, "D_gas": -0.03, "D_pow": 0.03})])
    p = Plant(sc, SensorModel(enabled=False))
    last = list(p.run())[-1]
    ref, hpp = coupled_trim(550.0, 33.0, Health(D_com=-0.03, D_gas=-0.03, D_pow=0.03))
    for name in ("Ng", "Np", "T41", "T44", "p3", "p44", "Wf", "power"):
        assert getattr(last.state, name) == pytest.approx(getattr(ref, name), rel=1e-3), name
    assert last.HPP == pytest.approx(hpp, rel=1e-3)


def test_same_seed_same_output_and_noise_can_be_switched_off():
    def run(seed, enabled=True):
        p = Plant(get("fig6"), SensorModel(seed=seed, enabled=enabled))
        return [f.measurements for f in p.run(3.0)], p
    a, _ = run(7)
    b, _ = run(7)
    c, _ = run(8)
    assert a == b and a != c
    quiet, p = run(7, enabled=False)
    s = p.frame.state
    assert quiet[-1] == {"H": s.H, "Vx": s.Vx, "Ng": s.Ng, "Np": s.Np, "p3": s.p3, "p44": s.p44,
                         "T44": s.T44, "T45": s.T45, "T2": s.T2, "T3": s.T3, "Wf": s.Wf, "Ng2": s.Ng,
                         "torque": s.torque}
    assert set(quiet[-1]) == set(CHANNELS)


def test_health_event_is_applied_at_its_time():
    p = Plant(get("fig6"), SensorModel(enabled=False))
    frames = list(p.run(6.0))
    assert frames[98].state.health["D_com"] == 0.0      # t = 4.95 s
    assert frames[99].state.health["D_com"] == -0.03    # t = 5.00 s


def test_a_failed_engine_step_holds_the_last_state_when_asked():
    """With hold_on_failure (the host node), a step the engine cannot solve keeps the last
    state for that frame, says why in frame.fault, and the next frame goes on; without it the
    error is raised and the frame count is left as it was."""
    from turboshaft.control.scenario import get
    from turboshaft.errors import ConvergenceError
    from turboshaft.plant import Plant

    plant = Plant(get("fig6"), hold_on_failure=True)
    before = plant.step()
    real = plant.transient.step

    def failing(*a, **k):
        raise ConvergenceError("gas path did not converge (injected)")

    plant.transient.step = failing
    held = plant.step()
    assert held.fault.startswith("engine step failed at t = 0.10 s") and "injected" in held.fault
    assert held.state is before.state and held.t == pytest.approx(0.10) and plant.n == 2
    plant.transient.step = real
    after = plant.step()
    assert after.fault == "" and after.t == pytest.approx(0.15)

    strict = Plant(get("fig6"))
    strict.transient.step = failing
    with pytest.raises(ConvergenceError):
        strict.step()
    assert strict.n == 0 and strict.t == 0.0


def test_available_power_sits_on_the_governors_limits():
    """The engine's most at a condition is at Ng 101 % unless T45 would pass its limit first;
    checked against direct trims at the two limits."""
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.plant import available_power

    e = TurboshaftEngine()
    for H, V, dT in ((0.0, 0.0, 0.0), (1000.0, 40.0, 30.0), (500.0, 20.0, -20.0)):
        cond = FlightCondition(H, V, dT)
        p = available_power(e, cond)
        at_ng = e.trim_at_speed(cond, NGREF)
        if at_ng.T44 <= T45REF:
            assert p == at_ng.power
        else:
            lim = e.trim(cond, power=p)
            assert abs(lim.T44 - T45REF) < 0.5 and lim.Ng < NGREF
            assert p < at_ng.power


def test_preflight_refuses_what_the_rotor_or_engine_cannot_fly():
    from turboshaft.control.scenario import Ramp, Scenario
    from turboshaft.errors import EnvelopeError
    from turboshaft.plant import preflight

    def sc(*ramps, **kw):
        return Scenario("x", 40.0, altitude=1000.0, ramps=list(ramps), **kw)

    preflight(sc(Ramp(1.0, 10.0, "altitude", 1100.0)))             # 10 m/s: within the engines
    with pytest.raises(EnvelopeError, match=r"t = 1\.\d s .*climb \+300\.0 m/s.*needs .* kW of each engine"):
        preflight(sc(Ramp(1.0, 1.0, "altitude", 1300.0)))
    with pytest.raises(EnvelopeError, match="vortex-ring"):
        preflight(sc(Ramp(1.0, 20.0, "altitude", 0.0)))
    with pytest.raises(EnvelopeError, match="needs"):                # heavy, hot and high: a level hover
        preflight(Scenario("x", 10.0, altitude=6000.0, mass=9979.0, delta_T=40.0))
    with pytest.raises(EnvelopeError):
        Plant(sc(Ramp(1.0, 1.0, "altitude", 1300.0)))


def test_preflight_looks_at_health_events_and_host_parameters_at_the_governor_s_limits():
    """Issue 33 (10): a deterioration of -0.2 at 5 s on a hot heavy day passed the preflight and
    the host died at start-up ("rotor speed ... outside", no time given); setting altitude, mass
    and the day together during a run was accepted (a coupled trim exists past the governor's
    limits, at Ng 106 %) and the rotor decayed. Both are refused, the preflight giving the time."""
    from turboshaft.control.scenario import Scenario, get
    from turboshaft.errors import EnvelopeError
    from turboshaft.plant import preflight
    from turboshaft.ros.host_parameters import unsolvable

    heavy = Scenario("x", 20.0, altitude=0.0, mass=8500.0, delta_T=30.0,
                     health_events=[(5.0, {"D_com": -0.2, "D_gas": -0.2})])
    with pytest.raises(EnvelopeError, match=r"at t = 5\.0 s .*needs .* kW of each engine, which gives at most"):
        preflight(heavy)
    plant = Plant(get("fig7"))
    assert unsolvable(plant, {"condition.altitude": 300.0}) is None
    why = unsolvable(plant, {"condition.altitude": 3000.0, "condition.speed": 0.0, "condition.mass": 9979.0,
                             "condition.delta_T": 40.0})
    assert why and "which gives at most" in why and "Ng 101 %" in why
