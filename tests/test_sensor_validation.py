"""Sensor validation (issue 35): each kind of fault injected on a short level flight is found,
named and accommodated; a flight without one raises nothing and changes nothing."""

import math

import numpy as np
import pytest

from turboshaft.adaptive import AdaptiveModel
from turboshaft.control.scenario import Scenario
from turboshaft.errors import MeasurementError
from turboshaft.plant import Plant
from turboshaft.sensor_faults import SensorFault
from turboshaft.sensor_validation import ERROR, OK, WARN
from turboshaft.sensors import SensorModel
from turboshaft.signals import CHANNELS, ESTIMATED

ONSET = 25.0          # after the deterioration at 2 s has settled
TRUTH = {"D_com": -0.015, "D_gas": -0.02, "D_pow": 0.015}


def _fly(fault=None, duration=36.0, method="mrr", validate=True):
    sc = Scenario(name="level", duration=duration, altitude=300.0, speed=25.0, health_events=[(2.0, dict(TRUTH))],
                  sensor_events=[(ONSET, fault)] if fault else [])
    plant = Plant(sc, SensorModel(seed=1))
    am = AdaptiveModel(method=method, validate_sensors=validate)
    out = []
    for f in [plant.frame, *plant.run()]:
        try:
            out.append((f.t, am.update(f.measurements)))
        except MeasurementError:
            out.append((f.t, None))
    return out


def _found(run, channel, level=ERROR):
    """(the first time [s] after the onset the channel reaches ``level``, its level and kind there)."""
    for t, r in run:
        if r is not None and r.sensors[channel].level >= level:
            return t - ONSET, r.sensors[channel].level, r.sensors[channel].kind
    return None


@pytest.fixture(scope="module")
def clean():
    return _fly()


def test_a_flight_without_a_fault_raises_nothing_and_changes_nothing(clean):
    assert all(r is not None and not r.held and all(st.level == OK for st in r.sensors.values()) for _, r in clean)
    off = _fly(validate=False)
    np.testing.assert_array_equal([[r.health[k] for k in ESTIMATED] for _, r in clean],
                                  [[r.health[k] for k in ESTIMATED] for _, r in off])


@pytest.mark.parametrize("fault, channel, kind, latency", [
    (SensorFault("T45", "stuck"), "T45", "stuck", 1.0),
    (SensorFault("p3", "dropout"), "p3", "dropout", 0.1),
    (SensorFault("T45", "bias", sigma=10.0), "T45", "bias", 2.0),
    (SensorFault("T3", "bias", sigma=-5.0), "T3", "bias", 5.0),
    (SensorFault("T2", "spikes", sigma=10.0, rate=0.1), "T2", "spikes", 5.0),
    # the compressor's pressure, which before the metered fuel joined the test took 16-22 s at 5 sigma
    (SensorFault("p3", "bias", sigma=5.0), "p3", "bias", 5.0),
    (SensorFault("Wf", "bias", sigma=-5.0), "Wf", "bias", 2.0),
    # the speed the onboard model runs at, found against its second pickup and told from it by the
    # gas path (before Ng2, never: its bias lies in the health's span); and the second pickup itself
    (SensorFault("Ng", "bias", sigma=5.0), "Ng", "bias", 2.0),
    (SensorFault("Ng", "bias", sigma=-3.0), "Ng", "bias", 2.0),
    (SensorFault("Ng2", "bias", sigma=-5.0), "Ng2", "bias", 2.0),
    (SensorFault("Ng", "stuck"), "Ng", "stuck", 1.0),
])
def test_each_kind_is_isolated_and_the_estimate_stays_right(clean, fault, channel, kind, latency):
    run = _fly(fault)
    found = _found(run, channel)
    assert found is not None, f"{fault.describe()} not found"
    t, level, got = found
    assert level == ERROR and got == kind and 0.0 <= t <= latency, found
    # nothing else is blamed; the estimate after it is as good as the same flight's without the fault
    last = run[-1][1]
    assert [c for c, st in last.sensors.items() if st.level] == [channel]
    est = np.mean([[r.health[k] for k in ESTIMATED] for tt, r in run if r is not None and tt > ONSET + 6], axis=0)
    ref = np.mean([[r.health[k] for k in ESTIMATED] for tt, r in clean if tt > ONSET + 6], axis=0)
    assert np.abs(est - ref).max() < 0.002, (est, ref)
    assert sum(r is None for _, r in run) == 0                     # accommodated, not refused
    if kind == "bias":
        from turboshaft.plant import coupled_trim
        from turboshaft.signals import BY_NAME, noise_sd

        reading = getattr(coupled_trim(300.0, 25.0)[0], BY_NAME[channel].state_attr)   # a new engine's: the size to 1-2 %
        assert last.sensors[channel].bias == pytest.approx(fault.sigma * noise_sd(channel, reading), rel=0.35)


def test_a_biased_ng_is_read_through_its_second_pickup_and_nothing_is_held():
    """A 5-sigma Ng bias: from its isolation Ng reads Ng2's reading (the frames' Ng, what the
    onboard model runs at, is within Ng2's noise of the truth), the estimate is not held, and
    what was learned from the biased speed before the isolation is undone (its health within
    1e-3 of the truth's, where the bias alone moved it by 0.004-0.005)."""
    run = _fly(SensorFault("Ng", "bias", sigma=5.0), duration=40.0)
    t_iso = _found(run, "Ng")[0] + ONSET
    after = [(t, r) for t, r in run if t > t_iso + 0.2]
    assert not any(r.held for _, r in after)
    assert all(r.sensors["Ng"].describe("Ng").startswith("Ng ERROR bias +0.1") for _, r in after[-5:])
    from turboshaft.engine.health import Health
    from turboshaft.plant import coupled_trim

    true_ng = coupled_trim(300.0, 25.0, health=Health(**TRUTH))[0].Ng     # the level flight, the engine deteriorated
    assert abs(np.mean([r.Ng for _, r in after]) - true_ng) < 0.02          # 0.1 % off, were the bias read
    est = np.mean([[r.health[k] for k in ESTIMATED] for t, r in run if t > t_iso + 6.0], axis=0)
    assert np.abs(est - np.array([TRUTH[k] for k in ESTIMATED])).max() < 1e-3, est


@pytest.mark.parametrize("missing", [("Ng2",), ("torque",), ("Wf", "Ng2", "torque")])
def test_a_recording_without_the_validations_own_channels_says_so_and_estimates_as_with_them(clean, missing):
    """Ng2, the torque or every channel only the validation reads missing from every frame (a
    recorder with one Ng pickup, no torque, no fuel): each is ERROR dropout, no frame is refused
    nor held, and every estimate is the one the same flight gives with them (no estimator reads
    them; the drift line, held while a sensor an estimator reads is left out, is not held)."""
    sc = Scenario(name="level", duration=36.0, altitude=300.0, speed=25.0, health_events=[(2.0, dict(TRUTH))])
    plant = Plant(sc, SensorModel(seed=1))
    am = AdaptiveModel(method="mrr")
    run = [(f.t, am.update({c: v for c, v in f.measurements.items() if c not in missing}))
           for f in [plant.frame, *plant.run()]]
    assert all(r.sensors[c].level == ERROR and r.sensors[c].kind == "dropout" for _, r in run for c in missing)
    assert not any(r.held for _, r in run)
    assert [c for c, st in run[-1][1].sensors.items() if st.level] == [c for c in CHANNELS if c in missing]
    np.testing.assert_array_equal([[r.health[k] for k in ESTIMATED] for _, r in run],
                                  [[r.health[k] for k in ESTIMATED] for _, r in clean])


def test_a_thermocouple_dead_from_the_first_frame_is_left_out_and_the_engine_still_read():
    """T45 without a reading from the first frame (a slave that starts with a dead sensor): no
    frame is refused (the onboard model's value is read in its place from the first), T45 is ERROR
    dropout throughout, and the deterioration at 2 s is learned from the other channels, not taken
    for a fault of theirs. Before, every frame was refused; with the reading in place but the
    parity space still holding T45, the step was suspected and the estimate held to the end."""
    sc = Scenario(name="level", duration=36.0, altitude=300.0, speed=25.0, health_events=[(2.0, dict(TRUTH))])
    plant = Plant(sc, SensorModel(seed=1))
    am = AdaptiveModel(method="mrr")
    run = [(f.t, am.update({**f.measurements, "T45": math.nan})) for f in [plant.frame, *plant.run()]]
    assert all(r.sensors["T45"].level == ERROR and r.sensors["T45"].kind == "dropout" for _, r in run)
    assert not any(r.held for t, r in run if t > 5.0)
    assert [c for c, st in run[-1][1].sensors.items() if st.level] == ["T45"]
    est = np.mean([[r.health[k] for k in ESTIMATED] for t, r in run if t > 20.0], axis=0)
    assert np.abs(est - np.array([TRUTH[k] for k in ESTIMATED])).max() < 1e-3, est
    # without T2 there is no day to solve the model at: refused, and said why
    with pytest.raises(MeasurementError, match="T2 is not finite"):
        AdaptiveModel(method="mrr").update({**plant.frame.measurements, "T2": math.nan})


def test_a_fault_that_cannot_be_isolated_holds_the_estimate_and_says_so():
    run = _fly(SensorFault("p44", "bias", sigma=10.0), duration=50.0)
    flagged = [(t, r) for t, r in run if r is not None and any(st.level for st in r.sensors.values())]
    assert flagged, "a 10-sigma p44 bias was not detected"
    t, r = flagged[-1]                    # the flight's end: what the fault has come to
    levels = {c: st.level for c, st in r.sensors.items() if st.level}
    if WARN in levels.values():           # suspected, not isolated: held and said so
        assert r.held and any("not isolated" in w for w in r.warnings)
    else:
        assert levels == {"p44": ERROR}
    est = np.array([r.health[k] for k in ESTIMATED])
    assert np.abs(est - np.array([TRUTH[k] for k in ESTIMATED])).max() < 0.004
    assert not math.isnan(r.HPP)


@pytest.mark.slow
def test_a_bias_that_goes_away_leaves_the_channel_ok_and_the_health_right():
    sc = Scenario(name="level", duration=60.0, altitude=300.0, speed=25.0, health_events=[(2.0, dict(TRUTH))],
                  sensor_events=[(ONSET, SensorFault("T45", "bias", sigma=6.0)), (40.0, "T45")])
    plant = Plant(sc, SensorModel(seed=1))
    am = AdaptiveModel(method="mrr")
    levels = [(f.t, am.update(f.measurements)) for f in [plant.frame, *plant.run()]]
    during = [r.sensors["T45"].level for t, r in levels if 30.0 <= t < 40.0]
    assert all(x == ERROR for x in during)
    end = [r for t, r in levels if t >= 52.0]
    assert all(r.sensors["T45"].level == OK for r in end), end[0].sensors["T45"]
    est = np.mean([[r.health[k] for k in ESTIMATED] for r in end], axis=0)
    from turboshaft.evaluation.metrics import e1_max_pct

    assert e1_max_pct(est, [TRUTH[k] for k in ESTIMATED]) <= 2.0


@pytest.mark.slow
@pytest.mark.parametrize("fault, suspects", [
    (SensorFault("T44", "bias", value=10.0), {"T44"}),
    # Ng's pickups apart from the first frame: which moved, no past can say (a bias of Ng lies in
    # the health's span), so both are suspected, whichever it was
    (SensorFault("Ng2", "bias", sigma=5.0), {"Ng", "Ng2"}),
])
def test_a_sensor_wrong_from_the_first_frame_is_suspected_not_blamed_on_another(fault, suspects):
    """No clean past to tell it from (the estimator learned the start with it): the fault is flagged
    and the estimates held, and no other channel is isolated (a T44 bias from the start was once
    isolated as p44)."""
    sc = Scenario(name="level", duration=20.0, altitude=300.0, speed=25.0, health_events=[(2.0, dict(TRUTH))],
                  sensor_events=[(0.0, fault)])
    plant = Plant(sc, SensorModel(seed=0))
    am = AdaptiveModel(method="mrr")
    results = [am.update(f.measurements) for f in [plant.frame, *plant.run()]]
    assert not any(st.level == ERROR for r in results for st in r.sensors.values())
    assert results[-1].held and suspects <= {c for c, st in results[-1].sensors.items() if st.level == WARN}


@pytest.mark.slow
def test_a_drift_isolated_young_stays_isolated_and_the_estimate_right():
    """A p3 drift to 10 sigma in 120 s on the fault suite's climb (seed 1), isolated at 2.6 sigma:
    once ERROR it stays so to the end (before, the bias followed over its first eight frames read
    1.5 sigma, the channel was cleared 0.4 s after its isolation and the estimate learned the drift
    for 20 s more: E1 after 6.15 %; measured now 0.41 %)."""
    from turboshaft.studies import faults as F

    fault = SensorFault("p3", "drift", sigma=10.0 / 120.0)
    r = F.run_one(F.FLIGHTS["climb"], F.Fault(fault.describe(), "p3", "drift", sensor=fault), 1, record=True)
    p3 = [(t, level) for t, c, level, *_ in r["history"]["sensor_changes"] if c == "p3"]
    first = next(i for i, (_, level) in enumerate(p3) if level == ERROR)
    assert all(level == ERROR for _, level in p3[first:]), p3
    assert r["channel_right"] and r["E1_pct"] < 1.5, r["E1_pct"]


def test_a_ramps_onset_is_the_brute_force_least_squares_change_point():
    """_ramp_onset against a direct search: for each k, numpy's least squares of a(j) = s (j - k)
    from k on (0 before); the k whose fit removes the most of the series' sum of squares. And a
    drift of 0.01 a frame in unit noise is found within 5 % of the frames after it of its start."""
    from turboshaft.sensor_validation import _ramp_onset

    rng = np.random.default_rng(12)
    a = rng.normal(size=300)
    a[180:] += 0.02 * np.arange(120)
    gain = []
    for k in range(len(a)):
        x = np.maximum(np.arange(len(a)) - k, 0.0)[:, None]
        _, res, *_ = np.linalg.lstsq(x, a, rcond=None) if k < len(a) - 1 else (None, [a @ a])
        gain.append(a @ a - (res[0] if len(res) else a @ a))
    k, llr = _ramp_onset(a)
    assert k == int(np.argmax(gain)) and llr == pytest.approx(max(gain), rel=1e-9)
    for start in (100, 400):
        b = rng.normal(size=700)
        b[start:] += 0.01 * np.arange(700 - start)
        assert abs(_ramp_onset(b)[0] - start) <= 0.05 * (700 - start)


def test_a_drift_is_followed_alike_without_the_channels_no_estimator_reads():
    """slow_drift (a deterioration drifting, the estimate's drift line following it) from frames
    without Wf and the torque: every estimate is the one the full frames give. Before, a left-out
    channel held the drift line whoever read it: up to 1.2e-3 of health apart, E1 of the last 10 s
    7.6 % against 6.3 %."""
    from turboshaft.control.scenario import get
    from turboshaft.studies.cases import simulate

    run = simulate(get("slow_drift"), 0)
    got = {}
    for missing in ((), ("Wf", "torque")):
        am = AdaptiveModel(method="mrr")
        results = [am.update({c: v for c, v in m.items() if c not in missing}) for m in run.measurements]
        got[missing] = [[r.health[k] for k in ESTIMATED] for r in results]
    np.testing.assert_array_equal(got[()], got[("Wf", "torque")])


def test_a_noisy_channel_no_estimator_reads_is_named_and_nothing_is_unlearned(clean):
    """The torque (read by the validation alone) five times noisier from ONSET: named noisy, and
    the loop is not taken back to where the noise began — nothing learned read it. Before, the
    rewind forgot 5 s of good frames (descent_cruise seed 10, a false alarm of the torque's noise
    5 s into the descent)."""
    run = _fly(SensorFault("torque", "noise", value=5.0))
    assert _found(run, "torque")[1:] == (ERROR, "noise")
    np.testing.assert_array_equal([[r.health[k] for k in ESTIMATED] for _, r in run],
                                  [[r.health[k] for k in ESTIMATED] for _, r in clean])


def test_a_rewind_keeps_the_measured_speeds_slope():
    """A fault found late takes the learning stages back; the onboard model's slope of the
    measured Ng (what the gas generator's balance takes as its acceleration) is what the engine
    did since, and stays: a model rewound 5 s into a descent and one never rewound read the same
    acceleration in every frame after. Before, the slope was taken 5 s back with them: the fuel
    match clipped, HPP 29 % off and 2.7 s of frames refused (descent_cruise, seed 10)."""
    from turboshaft.control.scenario import get
    from turboshaft.studies.cases import simulate

    run = simulate(get("descent_cruise"), 0)
    twins = [AdaptiveModel(method="mrr") for _ in range(2)]
    k = int(round(42.0 / run.dt))           # 2 s into the descent, Ng falling
    accel = [[], []]
    for i, m in enumerate(run.measurements[: k + 20]):
        if i == k:
            twins[1].sensors.rewind = twins[1].sensors.frame - 100
        for j, am in enumerate(twins):
            am.update(m)
            accel[j].append(am.onboard_model._accel)
    assert abs(accel[0][k + 5]) > 0.1              # the descent's: %/s
    np.testing.assert_array_equal(accel[0], accel[1])


@pytest.mark.parametrize("flight", ["descent_cruise", "valley_descent"])
def test_a_reading_that_falls_fast_is_not_taken_for_noise(flight):
    """The torque falls 60 % in the descent's first 2 s (its noise a share of its reading): the
    scatter test takes each second difference in its own reading's sigma, and the flight raises
    nothing. Before, in the newest reading's sigma, the torque read 2.8 x its noise, named noisy
    at 42.0 s (sensor seed 10, both descents from 900 m: the only alarms of the suite's 240 runs
    over 15 seeds)."""
    from turboshaft.control.scenario import get
    from turboshaft.studies.cases import simulate

    run = simulate(get(flight), 10)
    am = AdaptiveModel(method="mrr")
    for m in run.measurements:
        r = am.update(m)
        assert all(st.level == OK for st in r.sensors.values()), (r.warnings, r.sensors)
