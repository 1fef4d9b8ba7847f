"""The onboard model's fuel matched to the measured gas path (estimation/fuel.py): the engine's
sensitivity along the fuel against a direct solve, the matched fuel and power against a direct
solve at another fuel, and the adaptive model through a fuel step of the engine's own transient
(with its heat sink) against the steady onboard model."""

import math

import numpy as np
import pytest

from turboshaft.adaptive import AdaptiveModel
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.engine.matching import TRANSIENT_STEP
from turboshaft.estimation.fuel import FUEL_STEP, MAX_OFFSET, fuel_sensitivity, match_fuel, sensitivity
from turboshaft.estimation.interface import HealthEstimator
from turboshaft.signals import RESIDUAL_CHANNELS

COND = FlightCondition(400.0, 25.0, 10.0)
STEP_AT = 20          # frames before the fuel step
HEALTH = Health(D_com=-0.01, D_gas=-0.015, D_pow=0.01)


def _at_fuel(eng, cond, st, wf, health):
    """The engine at the speeds of ``st`` burning ``wf`` [kg/s]: the two flow balances solved
    directly (Newton from a cold start at the trim's pressures), the power balance let go."""
    res = eng.solve(TRANSIENT_STEP, cond, {"NGc": st.NGc, "Wf": wf}, [st.ps3 / st.p2, st.p44 / st.p41], st.Np,
                    health=health, tol=1e-11)
    assert res.success
    return eng.gas_path(cond, st.NGc, res.x[0], res.x[1], wf, st.Np, health=health).state


@pytest.mark.parametrize("with_chord", [True, False])
def test_the_step_along_the_fuel_is_a_direct_solve_at_that_fuel(with_chord):
    eng = TurboshaftEngine()
    st = eng.trim_at_speed(COND, 92.0, 100.0, health=HEALTH)
    if not with_chord:
        eng.solver.speed_jacobian = None          # a trim that left no Jacobian: differenced here
    along = eng.along_fuel(COND, st, FUEL_STEP, health=HEALTH)
    direct = _at_fuel(TurboshaftEngine(), COND, st, st.Wf * (1 + FUEL_STEP), HEALTH)
    for c in (*RESIDUAL_CHANNELS, "power", "SMC"):
        moved = getattr(direct, c) - getattr(st, c)
        assert getattr(along, c) - getattr(st, c) == pytest.approx(moved, rel=0.02), c
    assert abs(along.power / st.power - 1) > 0.005    # the fuel moves the power: the check has teeth
    with pytest.raises(ValueError, match="fuel step"):
        eng.along_fuel(COND, st, 0.0)


@pytest.mark.parametrize("ratio", [0.85, 1.0, 1.12])
def test_the_matched_fuel_explains_a_gas_path_at_another_fuel(ratio):
    """The 'measured' gas path an engine gives at ``ratio`` times the steady fuel at its speeds
    (a direct solve): the offset found is ln(ratio), the power and stall margin those of the
    direct solve (to first order: 1 % and 2 % at a 15 % fuel step, exact at none)."""
    eng = TurboshaftEngine()
    st = eng.trim_at_speed(COND, 90.0, 100.0, health=HEALTH)
    real = _at_fuel(TurboshaftEngine(), COND, st, st.Wf * ratio, HEALTH)
    fm = match_fuel([getattr(real, c) for c in RESIDUAL_CHANNELS], st,
                    fuel_sensitivity(st, eng.along_fuel(COND, st, FUEL_STEP, health=HEALTH)))
    assert fm.offset == pytest.approx(math.log(ratio), abs=0.1 * abs(math.log(ratio)) + 1e-9)
    assert fm.HPP == pytest.approx(real.power, rel=0.01 if ratio != 1.0 else 1e-9)
    assert fm.SMC == pytest.approx(real.SMC, rel=0.02 if ratio != 1.0 else 1e-9)
    assert not fm.clipped


def test_a_channel_left_out_is_not_read_by_the_match():
    """A failed T44 the validation replaced by the model's own value: read, it pulls the match to the
    model's fuel; left out, the match is what the other channels alone give (the offset from a
    direct solve at another fuel, as above), whatever the left-out value is."""
    eng = TurboshaftEngine()
    st = eng.trim_at_speed(COND, 90.0, 100.0, health=HEALTH)
    real = _at_fuel(TurboshaftEngine(), COND, st, st.Wf * 1.1, HEALTH)
    along = fuel_sensitivity(st, eng.along_fuel(COND, st, FUEL_STEP, health=HEALTH))
    y = np.array([getattr(real, c) for c in RESIDUAL_CHANNELS])
    k = RESIDUAL_CHANNELS.index("T44")
    y[k] = st.T44                                      # the model's value in its place
    pulled = match_fuel(y, st, along)
    left = match_fuel(y, st, along, left_out={"T44"})
    y[k] = 2 * st.T44                                  # whatever it reads, it is not read
    assert match_fuel(y, st, along, left_out={"T44"}).offset == left.offset
    assert left.offset == pytest.approx(math.log(1.1), rel=0.1)
    assert abs(pulled.offset - math.log(1.1)) > 2 * abs(left.offset - math.log(1.1))


def test_a_gas_path_no_fuel_explains_is_clipped_and_bad_readings_refused():
    eng = TurboshaftEngine()
    st = eng.trim_at_speed(COND, 90.0, 100.0, health=HEALTH)
    along = fuel_sensitivity(st, eng.along_fuel(COND, st, FUEL_STEP, health=HEALTH))
    y = np.array([getattr(st, c) for c in RESIDUAL_CHANNELS])
    fm = match_fuel(y * 3.0, st, along)
    assert fm.clipped and fm.offset == MAX_OFFSET
    with pytest.raises(ValueError, match="positive"):
        match_fuel(np.r_[y[:3], -1.0], st, along)
    with pytest.raises(ValueError, match="positive"):
        match_fuel(y[:3], st, along)
    with pytest.raises(ValueError, match="positive"):
        sensitivity(st, st, 0.0)


def test_a_day_error_is_read_from_the_gas_path_while_the_day_is_uncertain():
    """The model solved on a day 1.5 K too cold (what one 1 K reading of T2 can give) against the
    engine's gas path at the same speeds (a direct trim on the true day): with the day a second
    unknown under a 1 K prior, the day's error comes back to 0.1 K and HPP to 0.1 % of the
    engine's; with the fuel alone HPP stays over 1 % off (measured 1.8 %); with a tight prior (a well-read day)
    the day is left alone."""
    eng, warm_eng = TurboshaftEngine(), TurboshaftEngine()
    real = TurboshaftEngine().trim_at_speed(COND, 90.0, 100.0, health=HEALTH)
    cold = FlightCondition(COND.altitude, COND.speed, COND.delta_T - 1.5)
    st = eng.trim_at_speed(cold, 90.0, 100.0, health=HEALTH)
    fuel = fuel_sensitivity(st, eng.along_fuel(cold, st, FUEL_STEP, health=HEALTH))
    day = sensitivity(st, warm_eng.trim_at_speed(FlightCondition(cold.altitude, cold.speed, cold.delta_T + 1.0),
                                                  90.0, 100.0, health=HEALTH), 1.0)
    y = [getattr(real, c) for c in RESIDUAL_CHANNELS]
    both = match_fuel(y, st, fuel, day, day_sd=1.0)
    assert both.day_offset == pytest.approx(1.5, abs=0.1)          # measured 1.48 K
    assert both.HPP == pytest.approx(real.power, rel=1e-3)           # measured 0.02 %
    assert abs(match_fuel(y, st, fuel).HPP / real.power - 1) > 0.01
    assert abs(match_fuel(y, st, fuel, day, day_sd=1e-3).day_offset) < 1e-3


class KnownHealth(HealthEstimator):
    """An estimator that knows the engine's health: the onboard model alone is judged."""

    def estimate(self, x):
        return np.array([HEALTH.D_com, HEALTH.D_gas, HEALTH.D_pow])


def test_through_a_fuel_step_the_gas_path_model_follows_the_engine_and_the_steady_one_does_not():
    """The engine's own transient (heat sink on, Np held, noise-free) after a +12 % fuel step: the
    onboard model with the true health, solved at its speeds frame by frame. The 'gas-path'
    model's power is within 0.5 % of the engine's in every frame from the step on (measured:
    0.26 % in its first frame, the heat sink's lag what is left); the steady model's is 5 % off
    in the step's first frame."""
    eng = TurboshaftEngine()
    st0 = eng.trim(COND, power=700e3, health=HEALTH)
    tr = EngineTransient(TurboshaftEngine(), st0, COND, hold_np=True, health=HEALTH)
    models = {m: AdaptiveModel(KnownHealth(), estimate_filter="none", onboard=m) for m in ("steady", "gas-path")}
    err = {m: [] for m in models}
    offsets = []
    for i in range(STEP_AT + 60):
        s = st0 if i == 0 else tr.step(0.05, st0.Wf * (1.12 if i > STEP_AT else 1.0))
        frame = {"H": COND.altitude, "Vx": COND.speed, "Ng": s.Ng, "Np": s.Np, "T2": COND.T2,
                 **{c: getattr(s, c) for c in RESIDUAL_CHANNELS}}
        for m, am in models.items():
            r = am.update(frame)
            if i > STEP_AT:
                err[m].append(abs(r.HPP / s.power - 1))
                offsets += [r.fuel_offset] if m == "gas-path" else []
    assert max(err["gas-path"]) < 0.005, max(err["gas-path"])
    assert max(err["steady"][:3]) > 0.05
    # the step's first frame burns more than the balance at its speeds (measured 0.063; 0.067 with the
    # spool in balance); 3 s on, the measured acceleration in the model's balance leaves almost
    # nothing to match (measured -5e-4)
    assert offsets[0] > 0.05 and abs(offsets[-1]) < 2e-3


def test_an_unknown_onboard_model_is_refused_and_each_method_has_its_own():
    with pytest.raises(ValueError, match="one of steady, gas-path"):
        AdaptiveModel(KnownHealth(), onboard="dynamic")
    assert AdaptiveModel(method="mrr").onboard == "gas-path"
    assert AdaptiveModel(method="mrr-paper").onboard == "steady"      # the paper's reproduction, unchanged
    # a model file of the other learned kind keeps the defaults of its kind, not the name's
    from turboshaft.estimation.registry import METHODS, shipped_model_path

    level = AdaptiveModel(shipped_model_path("mrr-level"), method="mrr")
    assert (level.onboard, level.filter_spec) == ("steady", METHODS["mrr-level"].filter)
    gain = AdaptiveModel(shipped_model_path("mrr"), method="mrr-paper")
    assert (gain.onboard, gain.filter_spec) == ("gas-path", METHODS["mrr"].filter)



def test_a_day_that_moves_under_the_inlet_s_mean_is_followed_by_the_outputs(monkeypatch):
    """Level flight while the air warms 0.2 K/s for 20 s (the host's plant, T2 with its 1 K of
    noise, the other channels noise-free, a new engine the estimator knows; seeds 0-4): the inlet's
    change-detecting mean finds the ramp seconds late, and a model solved on its day is behind
    the air. With the outputs' floor on the day's uncertainty the match reads the day from the gas
    path: HPP within 0.4 % of the engine's shaft power in every frame from 1 s on (measured
    0.14-0.31 %), its mean error over the ramp 0.03-0.05 %; with no floor (the day as well known as
    its mean says) that mean is over twice as large (measured 0.05-0.14 %, worst frames to 0.98 %)."""
    import turboshaft.estimation.fuel as fuel_mod
    from turboshaft.control.scenario import Scenario
    from turboshaft.plant import Plant
    from turboshaft.sensors import SensorModel
    from turboshaft.signals import DEFAULT_NOISE

    class New(HealthEstimator):
        def estimate(self, x):
            return np.zeros(3)

    sc = Scenario.from_dict({"name": "warming", "duration": 40.0, "initial": {"altitude": 300.0, "speed": 25.0},
                             "events": [{"t": 10.0, "ramp": {"delta_T": 4.0, "duration": 20.0}}]})
    noise = {c: (v if c == "T2" else 0.0) for c, v in DEFAULT_NOISE.items()}
    flights = [list(Plant(sc, SensorModel(noise=noise, seed=seed)).run()) for seed in range(5)]

    def errors(frames):
        am = AdaptiveModel(New(), estimate_filter="none", onboard="gas-path")
        e = np.array([abs(am.update(f.measurements).HPP / f.state.power - 1) for f in frames])
        return e[20:].max(), e[200:600].mean()          # from 1 s on; over the ramp (10-30 s)

    with_floor = np.array([errors(f) for f in flights])
    monkeypatch.setattr(fuel_mod, "DAY_SD_FLOOR", 0.0)
    without = np.array([errors(f) for f in flights])
    assert with_floor[:, 0].max() < 0.004, with_floor
    assert without[:, 1].mean() > 2 * with_floor[:, 1].mean(), (without, with_floor)


def test_a_day_sensitivity_out_of_reach_costs_the_frame_nothing(monkeypatch):
    """The trim on a day 1 K warmer that gives the day's sensitivity fails (as at an envelope's
    edge): the frame's outputs still come, from the fuel alone the first time (as the steady
    match's), from the last sensitivity after; it is tried again the next frame."""
    from turboshaft.errors import ConvergenceError
    from turboshaft.estimation.onboard import OnboardModel

    ob = OnboardModel("gas-path")
    st = ob.solve(COND.altitude, COND.speed, COND.delta_T, 90.0, 100.0, HEALTH)
    from turboshaft.signals import CHANNELS

    y = np.array([getattr(st, c) for c in RESIDUAL_CHANNELS]) * 1.002     # a gas path 0.2 % off the model's
    x = np.zeros(len(CHANNELS))
    for c, v in zip(RESIDUAL_CHANNELS, y):
        x[CHANNELS.index(c)] = v
    good = ob.output(x, st, HEALTH, 0.03)
    calls = []

    def fails(*a, **k):
        calls.append(1)
        raise ConvergenceError("out of reach")

    fresh = OnboardModel("gas-path")
    st2 = fresh.solve(COND.altitude, COND.speed, COND.delta_T, 90.0, 100.0, HEALTH)
    monkeypatch.setattr(fresh._warm_engine, "trim_at_speed", fails)
    alone = fresh.output(x, st2, HEALTH, 0.03)
    assert math.isfinite(alone.HPP) and alone.HPP != good.HPP        # the fuel alone: no day read
    fresh.output(x, st2, HEALTH, 0.03)
    assert len(calls) == 2                                           # tried again the next frame
    monkeypatch.undo()
    fresh._warm_engine = TurboshaftEngine()
    assert fresh.output(x, st2, HEALTH, 0.03).HPP == pytest.approx(good.HPP, rel=1e-6)
