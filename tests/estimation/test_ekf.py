"""The EKF in the filterpy shape: predict() (time update) apart from update(z) (measurement
update, Joseph form), estimate() both; against a direct re-computation of one update."""

import copy

import numpy as np
import pytest

from turboshaft.control.scenario import get
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.health import Health
from turboshaft.estimation.ekf import MEASURED, ExtendedKalmanFilter
from turboshaft.plant import Plant
from turboshaft.sensors import SensorModel
from turboshaft.signals import CHANNELS, DEFAULT_NOISE, RESIDUAL_CHANNELS, noise_sd


@pytest.fixture(scope="module")
def frames():
    p = Plant(get("fig7"), SensorModel(seed=4))
    return [p.frame.measurements.as_array()] + [f.measurements.as_array() for f, _ in zip(p.run(), range(60))]


def test_estimate_is_predict_then_update(frames):
    a, b = ExtendedKalmanFilter(), ExtendedKalmanFilter()
    for f in frames[:20]:
        ya = a.estimate(f)
        b.predict()
        yb = b.update(f)
        assert np.array_equal(ya, yb) and np.array_equal(a.P, b.P)


def test_predict_grows_the_covariance_by_q_and_moves_nothing(frames):
    ekf = ExtendedKalmanFilter()
    ekf.predict()                                       # before the first frame: nothing known yet
    assert ekf.x is None
    ekf.estimate(frames[0])
    x, P = ekf.x.copy(), ekf.P.copy()
    ekf.predict()
    assert np.array_equal(ekf.x, x) and np.allclose(ekf.P - P, np.diag([ekf.q**2] * 3 + [ekf.q_T**2]), atol=0)


def test_one_update_against_a_direct_computation_and_the_covariance_stays_symmetric_positive(frames):
    """x+ = x- + K (z - h), K = P- H' (H P- H' + R)^-1, Joseph P+ = (I-KH) P- (I-KH)' + K R K' —
    recomputed here from the filter's own h and Jacobian; equal to (I - K H) P- within round-off."""
    ekf = ExtendedKalmanFilter()
    for f in frames[:10]:
        ekf.estimate(f)
    f = frames[10]
    ekf.predict()
    x0, P0 = ekf.x.copy(), ekf.P.copy()
    engine = copy.deepcopy(ekf.engine)          # the same warm starts: the same solves as the filter's
    H, V, Ng, Np = (f[CHANNELS.index(c)] for c in ("H", "Vx", "Ng", "Np"))

    def h(s):       # the onboard engine at health s[:3] on a day s[3] off ISA: trim_at_speed, one at a time
        cond = FlightCondition(H, max(V, 0.0), float(s[3]))
        st = engine.trim_at_speed(cond, Ng, Np, health=Health(D_com=float(s[0]), D_gas=float(s[1]), D_pow=float(s[2])))
        return np.array([*(getattr(st, c) for c in RESIDUAL_CHANNELS), cond.T2])

    hx = h(x0)
    Hj = np.column_stack([(h(x0 + np.eye(4)[j] * ekf._steps[j]) - hx) / ekf._steps[j] for j in range(4)])
    z = np.asarray(f)[[list(ExtendedKalmanFilter.input_names_).index(c) for c in MEASURED]]
    R = np.diag([noise_sd(c, v, DEFAULT_NOISE) ** 2 for c, v in zip(MEASURED, z)])
    K = P0 @ Hj.T @ np.linalg.inv(Hj @ P0 @ Hj.T + R)
    ekf.update(f)
    np.testing.assert_allclose(ekf.x, x0 + K @ (z - hx), rtol=0, atol=1e-12)
    simple = (np.eye(4) - K @ Hj) @ P0
    np.testing.assert_allclose(ekf.P, simple, rtol=1e-6, atol=1e-14)
    for g in frames[11:]:
        ekf.estimate(g)
        assert np.array_equal(ekf.P, ekf.P.T) or np.allclose(ekf.P, ekf.P.T, rtol=1e-12, atol=0)
        assert np.all(np.linalg.eigvalsh(0.5 * (ekf.P + ekf.P.T)) > 0)


@pytest.mark.slow
def test_a_day_that_warms_under_the_helicopter_is_not_read_as_deterioration():
    """Level cruise, fig7's deterioration at 5 s, the air warming 10 K over 40 s from 30 s: after
    the ramp the EKF's mean estimate is within 3 % E1 again (without the moving-day detector:
    111 % on a 15 K ramp, measured), and on a steady day the detector never fires."""
    from turboshaft.control.scenario import Scenario
    from turboshaft.evaluation import metrics
    from turboshaft.studies.cases import run_case, scenarios

    sc = Scenario.from_dict({"name": "warming", "duration": 100.0, "initial": {"altitude": 300.0, "speed": 25.0},
                             "events": [{"t": 5.0, "health": {"D_com": -0.01, "D_gas": -0.02, "D_pow": 0.03}},
                                        {"t": 30.0, "ramp": {"delta_T": 10.0, "duration": 40.0}}]})
    def after_the_ramp(ekf):
        r = run_case(sc, "ekf", model=ekf, seed=0, record=True)
        t, est = np.array(r["history"]["t"]), np.array(r["history"]["D_est"])
        return metrics.e1_max_pct(est[t > 80.0].mean(axis=0), [-0.01, -0.02, 0.03])

    ekf = ExtendedKalmanFilter()
    e1 = after_the_ramp(ekf)
    assert e1 < 3.0 and ekf.day_alarms > 0, (e1, ekf.day_alarms)
    assert after_the_ramp(ExtendedKalmanFilter(q_T_moving=0.0)) > 10.0     # the slow day alone: the engine takes it
    quiet = ExtendedKalmanFilter()
    run_case(scenarios("fig7")[0], "ekf", model=quiet, seed=1)
    assert quiet.day_alarms == 0
