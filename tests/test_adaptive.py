"""The adaptive model: estimates on clean frames, refuses malformed ones and keeps the last."""

import math

import pytest

from turboshaft.adaptive import AdaptiveModel
from turboshaft.engine.health import Health
from turboshaft.errors import MeasurementError
from turboshaft.plant import coupled_trim
from turboshaft.signals import Measurements


def _frame(state):
    return Measurements.of_state(state).as_dict()


@pytest.fixture(scope="module")
def point():
    s, hpp = coupled_trim(300.0, 25.0, Health(D_com=-0.02, D_gas=-0.01, D_pow=0.03))
    return s, hpp


def test_clean_frame_recovers_the_health_and_the_outputs(point):
    """A map from one frame's sensors (mrr-level) reads the health from the first frame; the
    default mrr's loop is tested in tests/estimation/test_tracking.py."""
    s, hpp = point
    am = AdaptiveModel(method="mrr-level")
    r = am.update(_frame(s))
    assert r.valid and r.in_envelope
    assert r.health["D_com"] == pytest.approx(-0.02, abs=0.002)
    assert r.health["D_gas"] == pytest.approx(-0.01, abs=0.002)
    assert r.health["D_pow"] == pytest.approx(0.03, abs=0.002)
    assert r.SMC == pytest.approx(s.SMC, rel=0.01) and r.HPP == pytest.approx(hpp, rel=0.01)
    assert r.Ng == pytest.approx(s.Ng) and r.compute_time > 0


@pytest.mark.parametrize("change,message", [
    ({"T45": math.nan}, "T45 is not finite"),
    ({"p3": "high"}, "p3 is not a number"),
    ({"extra": 1.0}, "unexpected \\['extra'\\]"),
])
def test_malformed_frames_are_refused_and_the_last_estimate_kept(point, change, message):
    s, _ = point
    am = AdaptiveModel()
    good = am.update(_frame(s))
    with pytest.raises(MeasurementError, match=message):
        am.update({**_frame(s), **change})
    assert am.last is good
    frame = _frame(s)
    del frame["Ng"]
    with pytest.raises(MeasurementError, match="missing \\['Ng'\\]"):
        am.update(frame)
    assert am.last is good


def test_outside_the_envelope_is_flagged(point):
    s, _ = point
    r = AdaptiveModel().update({**_frame(s), "H": 3000.0})
    assert r.in_envelope is False


@pytest.mark.parametrize("change", [{"p3": -1.0}, {"Ng": 0.0}, {"T44": 0.0}, {"H": 1e6}, {"p44": 3e7}, {"Vx": -60.0}])
def test_physically_impossible_frames_are_input_faults(point, change):
    """A reading no working sensor gives is refused (and the last estimate kept), not estimated
    as an operating point outside the envelope."""
    s, _ = point
    am = AdaptiveModel()
    good = am.update(_frame(s))
    with pytest.raises(MeasurementError, match="physically impossible measurement: " + list(change)[0]):
        am.update({**_frame(s), **change})
    assert am.last is good


@pytest.mark.parametrize("method,np_off", [("mrr-level", 101.0), ("mrr", 104.0)])
def test_ordinary_sensor_noise_is_inside_the_envelope(point, method, np_off):
    """The level-line training held Np at 100 % exactly; its sensor noise (0.02 %) must not make
    every frame 'outside the trained envelope' (it did on 30-70 % of normal frames); the default's
    gain was trained on Np 97-103 %."""
    from turboshaft.sensors import SensorModel

    s, _ = point
    sensors = SensorModel(seed=7)
    am = AdaptiveModel(method=method)
    inside = [am.update(sensors.measure(_frame(s))).in_envelope for _ in range(300)]
    assert all(inside)
    assert am.update({**_frame(s), "Np": np_off}).in_envelope is False     # outside the trained Np
