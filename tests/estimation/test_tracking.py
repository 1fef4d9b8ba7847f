"""The tracking estimator (mrr, the default): its learned gain against a direct solve, the loop's fixed
point at the true health off the level line (another power, another day), the hold through a
manoeuvre, the envelope of its training domain, and refused model files."""

import numpy as np
import pytest

from turboshaft.adaptive import AdaptiveModel
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.estimation.filters import ChangeDetectingMean
from turboshaft.estimation.interface import EstimatorError
from turboshaft.estimation.quasi_steady import QuasiSteady
from turboshaft.estimation.registry import create
from turboshaft.signals import CHANNELS, ESTIMATED
from turboshaft.training import tracking


def _measure(cond, state) -> dict:
    return {"H": cond.altitude, "Vx": cond.speed, "Ng": state.Ng, "Np": state.Np, "p3": state.p3,
            "p44": state.p44, "T44": state.T44, "T45": state.T45, "T2": cond.T2, "T3": state.T3}


def test_the_learned_gain_is_the_weighted_least_squares_step_of_a_direct_solve():
    """At operating points the training never saw, G from the shipped model file against G from
    the engine's own finite-difference sensitivities there: within 10 % of its size, and
    I - G J a contraction."""
    est = create("mrr")
    pts = tracking.design(8, seed=99)
    for p in pts:
        row = tracking.sensitivity(p)
        assert row is not None
        data = tracking.as_gain_data(p, row)
        G = tracking.gains(data)[0]
        x = np.zeros(len(CHANNELS))
        for name, v in zip(("H", "Vx", "Ng", "Np", "T2"), data.X[0]):
            x[CHANNELS.index(name)] = v
        G_learned = est.gain(x)
        assert np.abs(G_learned - G).max() <= 0.1 * np.abs(G).max(), (p, G_learned, G)
        assert np.abs(np.linalg.eigvals(np.eye(len(est.unknowns)) - G_learned @ data.J[0])).max() < 0.5


@pytest.mark.parametrize("H,Vx,dT,power_kW,health", [
    (700.0, 35.0, 25.0, 950.0, {"D_com": -0.015, "D_gas": -0.02, "D_pow": 0.01}),    # hot, heavy
    (200.0, 10.0, -15.0, 520.0, {"D_com": -0.005, "D_gas": -0.01, "D_pow": 0.025}),  # cold, light
])
def test_the_loop_converges_to_the_true_health_off_the_level_line(H, Vx, dT, power_kW, health):
    """Noise-free measurements of an engine trimmed directly (its power and day chosen freely,
    not the rotor's): the adaptive loop, starting from a new engine, reads the health to 2e-5
    (0.2 % E1 at 0.01) within 20 s of frames — where the paper's direct estimator reads 400 %.
    (The change detector's mean weighs the first frames, linearized far from the truth, as much
    as the last: what is left of them falls as 1/n.)"""
    cond = FlightCondition(H, Vx, dT)
    st = TurboshaftEngine().trim(cond, power=power_kW * 1e3, health=Health(**health))
    am = AdaptiveModel(method="mrr")
    frame = _measure(cond, st)
    for _ in range(400):
        r = am.update(frame)
    assert r.valid and r.in_envelope
    for k in ESTIMATED:
        assert r.health[k] == pytest.approx(health[k], abs=2e-5), (k, r.health)
    assert r.HPP == pytest.approx(st.power, rel=2e-4) and r.SMC == pytest.approx(st.SMC, rel=2e-3)


def test_a_manoeuvre_is_held_and_what_its_first_frames_taught_is_taken_back():
    """Ng steady, then a ramp of 2 %/s for 2 s, then steady: the filter learns before, is put back
    to its state of half a second before the ramp was seen, holds through it and for 4 s after
    (its rates were above the limit for 2 s or more: a long manoeuvre's settle, SETTLE_LONG),
    then learns again."""
    q, f = QuasiSteady(), ChangeDetectingMean()
    ng = np.r_[np.full(60, 90.0), 90.0 + 0.1 * np.arange(1, 41), np.full(100, 94.0)]
    learned, values = [], []
    for i, g in enumerate(ng):
        ok = q.guard(f, g, 100.0)
        learned.append(ok)
        if ok:
            f(np.array([1e-3 * i, 0.0, 0.0]))     # what the estimator says: a value per frame
        values.append(None if f.y is None else float(f.y[0]))
    learned = np.array(learned)
    n = q.n                                                # frames of the rate window
    assert not learned[:n - 1].any() and learned[n - 1:60].all()   # no rate yet, then calm since the start
    first_held = int(np.argmin(learned[60:])) + 60
    assert 61 <= first_held <= 64                          # the ramp seen within a few frames
    resumed = int(np.argmax(learned[first_held:])) + first_held
    assert not learned[first_held:resumed].any() and learned[resumed:].all()
    settle = q.settle_long_frames
    assert settle == 80 and resumed - first_held >= q.long_busy_frames
    assert 100 + settle <= resumed <= 100 + settle + n     # 4 s after the rates fell, not before
    # put back: the mean is what it was before the frames just ahead of the detection, then held
    assert values[first_held] == values[first_held - 1 - q.look_ahead]
    assert all(v == values[first_held] for v in values[first_held:resumed])


def test_a_state_outside_the_training_domain_is_flagged_not_silently_extrapolated():
    est = create("mrr")
    x = np.array([300.0, 20.0, 88.0, 100.0, 1.1e6, 3.0e5, 1050.0, 1000.0, 290.0])
    assert est.in_envelope(x) and not est.outside(x)
    for name, value in (("Ng", 65.0), ("Np", 90.0), ("H", 2500.0)):
        y = x.copy()
        y[CHANNELS.index(name)] = value
        assert not est.in_envelope(y)
        assert any(o.startswith(f"{name} = ") for o in est.outside(y)), est.outside(y)
    assert est.day_range == tracking.DOMAIN["delta_T"]


def test_it_needs_the_onboard_model_and_refuses_a_model_file_that_is_not_a_gain(tmp_path):
    est = create("mrr")
    with pytest.raises(EstimatorError, match="onboard model's residuals"):
        est.estimate(np.zeros(len(CHANNELS)))
    from turboshaft.estimation.registry import shipped_model_path
    from turboshaft.estimation.tracking import TrackingEstimator
    from turboshaft.learning import load_model

    with pytest.raises(EstimatorError, match="not a tracking gain"):
        TrackingEstimator(load_model(shipped_model_path("mrr-level")))


@pytest.mark.slow
def test_training_the_gain_end_to_end_on_a_small_design(tmp_path, monkeypatch):
    """The pipeline on 256 points: the data cached, the settings cross-validated (rows scored
    and sorted, the one-standard-error choice, its edge reported), a model file written that
    records the search and that the registry reads as a tracking estimator, its contraction
    checked."""
    from turboshaft.learning import load_model
    from turboshaft.training import tracking_search as ts

    monkeypatch.setenv("TURBOSHAFT_CACHE", str(tmp_path / "cache"))
    data = tracking.gain_data(256, seed=5, workers=2)
    assert data.X.shape[1] == 5 and len(data.X) >= 250
    again = tracking.gain_data(256, seed=5)
    assert np.array_equal(again.J, data.J)                     # from the cache, identical
    rows = ts.search(data, v_grid=(0.9, 1.8), gamma_grid=(2.0**18,), q_grid=(20, 40, 60), workers=1,
                     log=lambda *a: None)
    assert len(rows) == 6 and all(r["cv_G_rel_pct"] > 0 for r in rows)
    ok = [r["cv_G_rel_pct"] for r in rows if r["contraction_max"] < ts.CONTRACTION_LIMIT]
    assert ok == sorted(ok)
    chosen = ts.choose(rows)
    margin = max(rows[0]["cv_G_rel_fold_std_pct"], ts.TOLERANCE * min(ok))
    assert chosen["cv_G_rel_pct"] <= min(ok) + margin
    assert not any(r["Q"] < chosen["Q"] and r["cv_G_rel_pct"] <= min(ok) + margin for r in rows
                   if r["contraction_max"] < ts.CONTRACTION_LIMIT)          # the smallest such Q
    assert ts.on_edge({"v": 0.9, "gamma": 2.0**18, "Q": 40}, (0.9, 1.8), (2.0**18,), (20, 40, 60)) == [
        "v = 0.9 (searched 0.9..1.8)"]
    out = tracking.train(tmp_path / "g.npz", data=data, log=lambda *a: None, Q=chosen["Q"], v=chosen["v"],
                         selection={"chosen": chosen, "rows": rows, "on_edge": ts.on_edge(chosen)})
    assert out["contraction_max"] < 0.5
    assert load_model(out["path"]).metadata_["extra"]["selection"]["chosen"]["Q"] == chosen["Q"]
    est = create("mrr", model_file=out["path"])
    assert est.shape == (4, 6) and est.tracks_day and est.refers_day   # the health and the day (and S), from the gas path, T3 and T2


@pytest.mark.slow
def test_a_slow_drift_is_followed_and_not_taken_for_noise():
    """The issue's drift case (level at 300 m, 25 m/s; D_com 0 -> -0.02 over 600 s; sensor seed 0)
    through the adaptive model: from 60 s on the estimate follows the truth within the issue's bar
    of 1e-3 (measured 0.23e-3 on this seed, 0.18-0.28e-3 on seeds 0-4, since each frame's health is
    referred to the day known from the whole flight; 0.50-1.10e-3 before, 1.57-2.16e-3 before the
    filter followed a trend), mean error under 0.2e-3 (measured 0.06e-3) — and D_gas, D_pow, which
    do not drift, stay within 1e-3 of 0 (measured 0.10e-3; 0.32e-3 the worst of seeds 0-4). A change
    detector that took the drift for noise would lag it by more than the whole bar (0.02 in 600 s is
    1e-3 every 30 s)."""
    from turboshaft.control.scenario import Ramp, Scenario
    from turboshaft.studies.cases import evaluate, simulate

    sc = Scenario(name="drift600", duration=600.0, altitude=300.0, speed=25.0,
                  ramps=[Ramp(0.0, 600.0, "D_com", -0.02)])
    run = simulate(sc, 0)
    h = evaluate(run, "mrr", record=True)["history"]
    t, est = np.array(h["t"]), np.array(h["D_est"])
    late = t >= 60.0
    err = np.abs(est[late, 0] - run.D_r[late, 0])
    assert err.max() < 1e-3 and err.mean() < 0.2e-3, (err.max(), err.mean())
    assert np.abs(est[late, 1:]).max() < 1e-3
    assert run.D_r[-1, 0] == pytest.approx(-0.02, abs=1e-4)       # the plant did drift


def test_a_step_of_the_engine_is_not_taken_for_a_move_of_the_air():
    """The paper's table2_1 (a standard day, the step at 5 s), sensor seed 13: the gain reads part
    of the step as the day until the health's restart; those frames are no move of the air. The
    day is never found moving, and the estimate is at the new engine from 1 s after the step.
    Before, the day was found moving 0.5 s after the restart, which took the restart back and held
    the old health to 14 s (98 % E1 to the end with the onboard heat sink)."""
    from turboshaft.studies.cases import scenarios, simulate

    run = simulate(scenarios("table2_1")[0], 13)
    am = AdaptiveModel(method="mrr")
    moving, est = [], []
    for m in run.measurements:
        health = am.update(m).health
        est.append([health[k] for k in ESTIMATED])
        moving.append(am.estimation._day_filter.moving)
    t, est = np.asarray(run.t), np.asarray(est)
    assert not any(moving)
    after = (t > 6.0) & (t < 12.0)
    assert np.abs(est[after] - run.D_r[after]).max() < 2e-3


def test_with_precise_sensors_a_step_of_the_engine_is_learned_not_held_as_the_air():
    """fig7 with the gas path's and T2's noise at a tenth of the contract's (the sensors a
    better engine might carry): the gain's day is then precise too, and the share of the step it
    read as the day was found moving before the health restarted; the health was held as through
    a move of the air, to the end of the flight (E1 102 %). T2 saw no change, and the gap between
    the gain's day and T2's reading moved (rule 6): the step is learned."""
    t, est, truth = _fig7_with_noise(lambda c, v: v / 10 if c in ("p3", "p44", "T44", "T45", "T3", "T2") else v)
    late, last = t > 15.0, t > t[-1] - 5.0
    assert np.abs(est[late] - truth[late]).max() < 3e-3          # held, it was off by the step: 0.01-0.03
    assert np.abs(est[last] - truth[last]).mean(axis=0).max() < 5e-4


def test_with_sensors_a_hundred_times_the_contract_s_the_step_is_learned():
    """fig7 with every channel's noise at a hundredth of the contract's: the model's own
    hundredths of a kelvin in the gain's day were found moving the day (the detector standardized
    by the readings' 0.01 K), the health's restart was taken back, and the new engine's health was
    held to the end (E1 100 %). Judged against DETECT_SD_FLOOR instead, the step is learned."""
    t, est, truth = _fig7_with_noise(lambda c, v: v / 100)
    last = t > t[-1] - 5.0
    assert np.abs(est[last] - truth[last]).mean(axis=0).max() < 2e-4


def _fig7_with_noise(scaled):
    """fig7 (seed 0) flown with each channel's noise ``scaled(channel, contract sd)`` and estimated
    by ``mrr``: the frame times [s], the estimates and the true health (frames x 3)."""
    from turboshaft.signals import DEFAULT_NOISE
    from turboshaft.studies.cases import scenarios, simulate

    run = simulate(scenarios("fig7")[0], 0, noise={c: scaled(c, v) for c, v in DEFAULT_NOISE.items()})
    am = AdaptiveModel(method="mrr")
    est = np.asarray([[am.update(m).health[k] for k in ESTIMATED] for m in run.measurements])
    return np.asarray(run.t), est, run.D_r
