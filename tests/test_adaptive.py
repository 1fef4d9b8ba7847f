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


def test_a_reading_that_is_not_there_is_a_dropout_not_a_refused_frame(point):
    """Issue 35: a NaN is a channel without its sensor. On the first frame the onboard model
    trimmed at the frame stands in for it (before any model has run); after a good frame, the
    channel reads the onboard model's value; each time it is reported (ERROR, dropout), the
    estimate unmoved; without sensor validation it is refused."""
    s, _ = point
    am = AdaptiveModel()
    first = am.update({**_frame(s), "T45": math.nan})
    assert first.valid and first.sensors["T45"].level == 2 and first.sensors["T45"].kind == "dropout"
    good = am.update(_frame(s))
    r = am.update({**_frame(s), "T45": math.nan})
    assert r.sensors["T45"].level == 2 and r.sensors["T45"].kind == "dropout"
    assert all(abs(r.health[k] - good.health[k]) < 1e-3 for k in ("D_com", "D_gas", "D_pow"))
    off = AdaptiveModel(validate_sensors=False)
    off.update(_frame(s))
    with pytest.raises(MeasurementError, match="T45 is not finite"):
        off.update({**_frame(s), "T45": math.nan})


@pytest.mark.parametrize("change,message", [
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


#: the frame the bad ones start at, and how many frames a run has
AT, FRAMES = 150, 200
_CLEAN: dict = {}


def _run_with(method, state, bad, seed=3):
    """Frames of ``state`` with sensor noise through ``method``; frames AT..AT+len(bad) changed by
    ``bad`` (a list of dicts, one a frame). Returns each frame's published health (D_com, D_gas,
    D_pow; the held one where a frame was refused) and which frames were refused."""
    import numpy as np

    from turboshaft.sensors import SensorModel

    sensors = SensorModel(seed=seed)
    am = AdaptiveModel(method=method)
    out, refused = [], []
    for i in range(FRAMES):
        m = sensors.measure(_frame(state))
        if AT <= i < AT + len(bad):
            m = m.replace(**bad[i - AT])
        try:
            r = am.update(m)
        except MeasurementError as exc:
            refused.append(i)
            r = am.held(str(exc))
            assert r.valid is False and r.in_envelope is False
        out.append([r.health[k] for k in ("D_com", "D_gas", "D_pow")])
    return np.array(out), refused


def _clean(method, state):
    """The same run without bad frames (computed once per method)."""
    if method not in _CLEAN:
        _CLEAN[method] = _run_with(method, state, [])[0]
    return _CLEAN[method]


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mrr", "ekf"])
@pytest.mark.parametrize("bad", [
    [{"T3": 200.0}] * 5,          # below T2: no running compressor
    [{"T3": 400.0}] * 5,          # above T2, 200 K below what any health gives at these speeds
    [{"T2": 155.0}] * 5,          # ISA-133 K: no day the host flies
    "T3-90K",                     # in every band, but only a health beyond +-LIMIT gives it
], ids=["T3-below-T2", "T3-400", "T2-155", "T3-90K"])
def test_impossible_readings_never_capture_the_estimate(point, method, bad):
    """Issue 33 (1): five frames of T3 = 200 K took mrr's D_com to -2.00 and kept it there; T2 =
    155 K to -2.10; the EKF's D_com moved to -0.05 and was still -0.02 five seconds on. Each
    frame is refused, nothing is learned from it: the published health never leaves +-HEALTH_CLIP,
    is held through the bad frames (the EKF's gate skips a T3 90 K low rather than refusing it),
    and is within 1e-3 of the run without them 1 s after."""
    import numpy as np

    from turboshaft.signals import HEALTH_CLIP

    s, _ = point
    gated = bad == "T3-90K" and method == "ekf"     # the EKF's innovation gate skips it instead
    if bad == "T3-90K":
        bad = [{"T3": s.T3 - 90.0}] * 5
    est, refused = _run_with(method, s, bad)
    ref = _clean(method, s)
    assert refused == ([] if gated else list(range(AT, AT + len(bad))))
    assert np.abs(est).max() <= HEALTH_CLIP
    assert np.array_equal(est[AT:AT + 5], np.repeat(est[AT - 1:AT], 5, axis=0))     # held
    assert np.abs(est[AT + 25:] - ref[AT + 25:]).max() < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mrr", "ekf"])
def test_a_handful_of_wrong_but_possible_frames_do_not_capture_the_estimate(point, method):
    """Five frames of T44 40 % high (inside every band: any health within +-HEALTH_CLIP moves
    T44 by up to 76 % at given speeds) are estimated, not refused: the estimate is back within
    1e-3 of the run without them 1 s after the last (the change detector restarts twice; the
    EKF gates them as outliers)."""
    import numpy as np

    s, _ = point
    est, refused = _run_with(method, s, [{"T44": 1.4 * s.T44}] * 5)
    assert np.abs(est[AT + 25:] - _clean(method, s)[AT + 25:]).max() < 1e-3


@pytest.mark.parametrize("method", ["mrr", "ekf"])
def test_warming_up_leaves_the_model_as_it_was(point, method):
    """warm_up runs frames through a copy: a warmed model then estimates a noisy flight exactly as
    one that never saw a frame (the same code in the same process: equal to the bit)."""
    from turboshaft.sensors import SensorModel

    s, _ = point
    sensors = SensorModel(seed=3)
    frames = [sensors.measure(Measurements.of_state(s)) for _ in range(40)]
    warmed, fresh = AdaptiveModel(method=method), AdaptiveModel(method=method)
    assert warmed.warm_up() > 0.0
    assert warmed.last is None
    for f in frames:
        a, b = warmed.update(f), fresh.update(f)
        assert (a.health, a.SMC, a.HPP, a.sensors.keys()) == (b.health, b.SMC, b.HPP, b.sensors.keys())
