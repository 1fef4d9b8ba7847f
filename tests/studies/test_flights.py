"""Real flight: the plant with mass and the day, T2, learned models on nine channels, and the
judge of any flight — each against an independent reference (the rotor model called directly,
a trim from the command line, a window computed by hand)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from turboshaft.control.scenario import Ramp, Scenario, get
from turboshaft.engine.condition import FlightCondition
from turboshaft.evaluation import flights as judging
from turboshaft.helicopter.rotor import G0, PAPER_MASS, required_power
from turboshaft.plant import Plant
from turboshaft.signals import CHANNELS, PAPER_INPUTS, Measurements
from turboshaft.studies import flights
from turboshaft.studies.cases import PlantRun
from turboshaft.thermo.atmosphere import delta_T_from_inlet


def test_required_power_at_ten_per_cent_more_mass_is_the_rotor_models():
    sc = Scenario(name="heavy", duration=1.0, altitude=300.0, speed=20.0, mass=1.1 * PAPER_MASS)
    plant = Plant(sc)
    direct = required_power(300.0, 20.0, 0.0, weight=1.1 * PAPER_MASS * G0).per_engine
    assert plant.frame.HPP == pytest.approx(direct, rel=1e-12)
    assert plant.frame.state.power == pytest.approx(direct, rel=1e-7)          # the engine delivers it
    light = Plant(Scenario(name="paper", duration=1.0, altitude=300.0, speed=20.0)).frame.HPP
    assert direct > 1.05 * light
    assert plant.frame.mass == pytest.approx(1.1 * PAPER_MASS)


def test_a_hot_day_steady_state_is_the_command_line_trims():
    sc = Scenario(name="hot", duration=1.0, altitude=300.0, speed=20.0, delta_T=15.0)
    s = Plant(sc).frame.state
    out = subprocess.run([sys.executable, "-m", "turboshaft.cli", "trim", "--altitude", "300", "--speed", "20",
                          "--delta-t", "15", "--json"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    ref = json.loads(out.stdout)
    for key in ("Ng", "T2", "p3", "T44", "T45", "Wf", "power"):
        assert getattr(s, key) == pytest.approx(ref[key], rel=1e-6), key
    assert ref["HPP"] == pytest.approx(required_power(300.0, 20.0, 0.0, delta_T=15.0).per_engine, rel=1e-12)
    cold = Plant(Scenario(name="std", duration=1.0, altitude=300.0, speed=20.0)).frame.state
    assert s.T2 - cold.T2 == pytest.approx(15.0, abs=0.05)                     # the day reaches the inlet
    assert s.Ng > cold.Ng                                                      # a hot day needs more speed


@pytest.mark.parametrize("H,V,dT", [(0.0, 0.0, 0.0), (700.0, 44.0, 25.0), (1000.0, 50.0, -30.0), (200.0, 10.0, 3.0)])
def test_the_day_read_back_from_t2_inverts_the_inlet(H, V, dT):
    T2 = FlightCondition(H, V, dT).T2
    assert delta_T_from_inlet(H, V, T2) == pytest.approx(dT, abs=1e-6)


def test_health_ramps_drift_the_plant_and_hold_outside_changes():
    sc = Scenario(name="drift", duration=30.0, ramps=[Ramp(5.0, 20.0, "D_com", -0.02)])
    plant = Plant(sc)
    seen = {round(f.t, 2): f.state.health["D_com"] for f in plant.run()}
    assert seen[5.0] == 0.0 and seen[15.0] == pytest.approx(-0.01) and seen[30.0] == pytest.approx(-0.02)
    p2 = Plant(sc)
    p2.set_health(D_gas=-0.01)                       # from outside: stands, the scenario does not touch it
    frames = list(p2.run())
    assert frames[-1].state.health["D_gas"] == -0.01 and frames[-1].state.health["D_com"] == pytest.approx(-0.02)


def test_an_eight_channel_model_reads_thirteen_channel_frames():
    """The paper's estimator reads its eight channels by name from a frame of all of them; T2, T3,
    Wf, Ng2 and the torque, which it was never trained on, change nothing of its estimate."""
    from turboshaft.estimation.registry import create

    est = create("mrr-level")
    assert list(est.model.input_names_) == list(PAPER_INPUTS) and len(CHANNELS) == 13 and CHANNELS[:8] == PAPER_INPUTS
    from turboshaft.plant import coupled_trim

    s, _ = coupled_trim(300.0, 25.0)
    x = Measurements.of_state(s).as_array()
    y = est.estimate(x)
    assert np.array_equal(y, est.model.predict(x[:8]))
    assert np.array_equal(est.estimate(Measurements.of_state(s).replace(T2=s.T2 + 20, T3=s.T3 + 20, Ng2=s.Ng + 1).as_array()), y)


def _synthetic_run():
    sc = Scenario(name="judge-me", duration=40.0, altitude=300.0, speed=20.0,
                  health_events=[(5.0, {"D_com": -0.02, "D_gas": -0.01, "D_pow": 0.02})],
                  ramps=[Ramp(20.0, 10.0, "speed", 30.0)])
    t = np.round(np.arange(1, 801) * 0.05, 10)
    D = np.where(t[:, None] >= 5.0, np.array([-0.02, -0.01, 0.02]), 0.0)
    power = np.full(len(t), 400e3)
    smc = np.full(len(t), 0.25)
    run = PlantRun(sc, 0, 0.05, t, [], smc, power, t, t, D[-1], D_r=D, power_r=power)
    return run, t, D, power, smc


def test_the_judge_on_a_hand_computed_window_and_per_frame_errors():
    run, t, D, power, smc = _synthetic_run()
    # windows: the start, the event at 5 s and the ramp 20-30 s change the flight:
    # 15-20 s (5 s after settling, kept) and 40-40 (empty, dropped)
    assert judging.windows(run.scenario) == [(15.0, 20.0)]
    est = D.copy()
    est[(t >= 15.0) & (t <= 20.0)] = [-0.0196, -0.0103, 0.0200]    # E1: 2 %, 3 %, 0 %
    hpp = power * 1.01                                            # 1 % everywhere ...
    hpp[(t > 5.0) & (t < 19.0)] = power[0] * 1.5                 # ... 50 % just after the step: left out
    hpp[t == 25.0] = power[0] * 1.03                              # one frame 3 % off
    smc_est = smc * 0.98
    r = judging.judge(run, est, hpp, smc_est)
    (w,) = r["windows"]
    assert (w["from"], w["to"]) == (15.0, 20.0)
    assert w["D_est"]["D_gas"] == pytest.approx(-0.0103) and w["D_true"]["D_gas"] == pytest.approx(-0.01)
    assert w["E1_max_pct"] == pytest.approx(3.0) and r["E1_max_pct"] == pytest.approx(3.0)
    kept = ~((t >= 5.0) & (t < 20.0)) & (t >= 15.0)      # after the step, and the start-up
    assert r["judged_frames"] == int(kept.sum())
    assert r["HPP_err_start_max_pct"] == pytest.approx(1.0) and r["SMC_err_start_max_pct"] == pytest.approx(2.0)
    assert r["HPP_err_max_pct"] == pytest.approx(3.0) and r["HPP_err_p95_pct"] == pytest.approx(1.0)
    assert r["SMC_err_max_pct"] == pytest.approx(2.0) and r["SMC_err_p95_pct"] == pytest.approx(2.0)
    # a declared window replaces the found ones
    run.scenario.judge = [(10.0, 12.0)]
    assert [(x["from"], x["to"]) for x in judging.judge(run, est, hpp, smc_est)["windows"]] == [(10.0, 12.0)]


@pytest.mark.slow
def test_case_scenario_judges_a_suite_flight_with_json_and_a_figure(tmp_path):
    png = tmp_path / "hot.png"
    out = subprocess.run([sys.executable, "-m", "turboshaft.cli", "case", "--scenario", "hot_day", "--method", "mrr",
                          "--seeds", "2", "--json", "--plot", str(png)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    (g,) = json.loads(out.stdout)
    assert g["name"] == "hot_day" and g["seeds"] == [0, 1] and len(g["runs"]) == 2
    run = g["runs"][0]
    for key in ("windows", "HPP_err_max_pct", "HPP_err_p95_pct", "SMC_err_max_pct", "SMC_err_p95_pct"):
        assert key in run
    (w,) = run["windows"]
    assert (w["from"], w["to"]) == (15.0, 60.0)
    assert w["D_true"] == pytest.approx({"D_com": -0.02, "D_gas": -0.02, "D_pow": 0.02})
    assert png.is_file() and png.stat().st_size > 10_000
    bad = subprocess.run([sys.executable, "-m", "turboshaft.cli", "case", "fig7", "--scenario", "hot_day"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "give one of" in bad.stderr


@pytest.mark.slow
def test_the_ekf_tells_a_hot_day_from_deterioration():
    """With T2 the EKF separates the day from the engine: ISA +20 K, D = (-0.02, -0.02, 0.02)."""
    r = flights.fly(get("hot_day"), "ekf", seed=0)
    (w,) = r["windows"]
    assert w["E1_max_pct"] < 10.0, w                                           # without T2: hundreds of per cent
    assert r["HPP_err_p95_pct"] < 1.0


def test_a_hot_day_is_flagged_for_a_model_built_on_standard_days():
    """The level-line models were trained on standard days: on ISA +20 K their estimates are
    extrapolations (435 % E1 on the suite's hot day) and say so, naming the day; the EKF, which
    reads the day from T2, is not flagged."""
    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.plant import coupled_trim
    from turboshaft.sensors import SensorModel

    hot, _ = coupled_trim(300.0, 20.0, delta_T=20.0)
    std, _ = coupled_trim(300.0, 20.0)
    for state, flagged in ((hot, True), (std, False)):
        am, sensors = AdaptiveModel(method="mrr-level"), SensorModel(seed=3)
        results = [am.update(sensors.measure(Measurements.of_state(state))) for _ in range(40)]
        assert all(not r.in_envelope for r in results[5:]) is flagged
        if flagged:
            # the day named among what lies outside (the health it implies may be flagged beside it)
            assert any("the day: ISA+19." in o or "the day: ISA+20." in o for o in results[-1].outside), \
                results[-1].outside
        else:
            assert all(r.in_envelope for r in results)
    assert AdaptiveModel(method="ekf").estimator.day_range is None


@pytest.mark.slow
def test_a_warming_day_is_not_read_as_deterioration(monkeypatch):
    """The suite's front: level cruise, the air 15 K warmer in a minute (0.25 K/s). The onboard
    model follows the day and the health stays what it was (measured, seed 0: the window after
    the ramp 0.32 %, HPP / SMC per frame at most 0.73 / 0.95 %). The same flight with the day's
    old filter, a mean since its last change (``cusum:12:300:3``), and the referral by every
    move of the day: SMC per frame past 3 % (measured 4.7 % on fig7's deterioration)."""
    import turboshaft.estimation.strategy as strategy
    from turboshaft.studies.cases import simulate

    sc = get("warming_cruise")
    run = simulate(sc, 0)
    r = flights.fly(sc, "mrr", seed=0, run=run)
    before, after = r["windows"]
    assert after["from"] > 100.0 and after["E1_max_pct"] < 1.5, r["windows"]
    assert r["HPP_err_max_pct"] < 1.5 and r["SMC_err_max_pct"] < 2.0, r
    monkeypatch.setattr(strategy, "TRACKING_DAY_FILTER", "cusum:12:300:3")
    old = flights.fly(sc, "mrr", seed=0, run=run)
    assert old["SMC_err_max_pct"] > 3.0 and old["SMC_err_max_pct"] > 2 * r["SMC_err_max_pct"], old


@pytest.mark.slow
def test_a_day_that_drifts_through_an_inversion_is_the_airs_change_not_a_refinement():
    """inversion_descent, seed 2: the day changes at 0.02-0.07 K/s at each layer, and the steady
    mean of the day follows the first of it before the change is found. Taken as refinements of a
    known day, those moves re-referred the health learned before the change: the window after the
    descent 5.4 % E1. Counted as the change since its onset when it is found (measured 0.67 %); the
    same flight's window before the descent is unchanged (0.37 %)."""
    r = flights.fly(get("inversion_descent"), "mrr", seed=2)
    before, after = r["windows"]
    assert after["from"] >= 270.0 and after["E1_max_pct"] < 2.0, r["windows"]
    assert before["E1_max_pct"] < 1.0 and r["HPP_err_max_pct"] < 2.0, r


@pytest.mark.slow
def test_the_day_that_warms_through_a_manoeuvre_is_read_from_t2(monkeypatch):
    """valley_descent, seed 0: the air warms 0.1 K/s from the descent's start, through the
    collective's 8 s hold. Read from T2 through the hold, the onboard model's day moves with the
    air, and the frames after it are not taken for deterioration: SMC per frame at most 3 %
    (measured 2.95 %). With the day held through the hold (the test's threshold at infinity) the
    first frames after it alarm the health filter: 3.92 %. The windows' E1 the same (0.47 / 0.11 %)."""
    import math

    import turboshaft.estimation.strategy as strategy
    from turboshaft.studies.cases import simulate

    sc = get("valley_descent")
    run = simulate(sc, 0)
    r = flights.fly(sc, "mrr", seed=0, run=run)
    assert r["SMC_err_max_pct"] < 3.0 and all(w["E1_max_pct"] < 1.0 for w in r["windows"]), r
    monkeypatch.setattr(strategy, "HOLD_DAY_Z", math.inf)
    held = flights.fly(sc, "mrr", seed=0, run=run)
    assert held["SMC_err_max_pct"] > 3.5, held


@pytest.mark.slow
def test_the_ekf_follows_a_cold_front():
    """-10 K in 20 s (the suite's cold_front): the EKF's day and the onboard model's inlet follow
    it (windows before and after within 1.5 %, measured 0.50 / 0.27 % at seed 0)."""
    r = flights.fly(get("cold_front"), "ekf", seed=0)
    assert all(w["E1_max_pct"] < 1.5 for w in r["windows"]), r["windows"]
