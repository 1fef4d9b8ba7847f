"""Sensor faults in the host's monitoring channels (issue 35, part 1): each kind does to its
channel what it says, against the same flight without it; nothing else moves; every value is
range-checked, in the scenario file as in code."""

import math

import numpy as np
import pytest

from turboshaft.control.scenario import Scenario
from turboshaft.plant import Plant
from turboshaft.sensor_faults import SensorFault
from turboshaft.sensors import SensorModel
from turboshaft.signals import CHANNELS, DEFAULT_NOISE

ONSET = 1.0
FRAMES = 200                # 10 s
DT = 0.05


def _flight(events=()) -> list:
    sc = Scenario(name="level", duration=FRAMES * DT, altitude=300.0, speed=25.0, sensor_events=list(events))
    plant = Plant(sc, SensorModel(seed=3))
    return [plant.frame, *plant.run()]


@pytest.fixture(scope="module")
def clean():
    return _flight()


def _channel(frames, ch):
    return np.array([f.measurements[ch] for f in frames])


def _after(frames):
    return np.array([f.t >= ONSET - 1e-9 for f in frames])


@pytest.mark.parametrize("kind, ch, kw", [("bias", "T45", {"value": 5.0}), ("bias", "p3", {"sigma": -5.0}),
                                          ("drift", "T44", {"value": 0.5}), ("stuck", "Ng", {}),
                                          ("noise", "T3", {"value": 5.0}), ("dropout", "p44", {}),
                                          ("spikes", "T2", {"sigma": 10.0, "rate": 0.1})])
def test_each_kind_does_what_it_says_and_nothing_else(clean, kind, ch, kw):
    faulted = _flight([(ONSET, SensorFault(ch, kind, **kw))])
    on = _after(clean)
    # the flight itself is the same flight: the engine control reads its own, healthy sensors
    np.testing.assert_array_equal([f.state.Ng for f in faulted], [f.state.Ng for f in clean])
    for other in CHANNELS:
        if other != ch:
            np.testing.assert_array_equal(_channel(faulted, other), _channel(clean, other))
    a, b = _channel(faulted, ch), _channel(clean, ch)
    np.testing.assert_array_equal(a[~on], b[~on])                  # nothing before the onset
    d = a[on] - b[on]
    t = np.array([f.t for f in clean])[on]
    if kind == "bias" and "value" in kw:
        np.testing.assert_allclose(d, kw["value"], rtol=0, atol=1e-9)
    elif kind == "bias":                                             # p3 is relative: sigma of the true reading
        true = np.array([f.state.p3 for f in clean])[on]
        np.testing.assert_allclose(d, kw["sigma"] * DEFAULT_NOISE["p3"] * true, rtol=1e-9)
    elif kind == "drift":
        np.testing.assert_allclose(d, kw["value"] * (t - ONSET), rtol=0, atol=1e-9)
    elif kind == "stuck":
        assert np.all(a[on] == a[on][0]) and abs(a[on][0] - b[on][0]) < 1e-12    # frozen at its reading then
    elif kind == "noise":
        true = np.array([f.state.T3 for f in clean])[on]
        np.testing.assert_allclose(a[on] - true, kw["value"] * (b[on] - true), rtol=1e-9, atol=1e-9)
    elif kind == "dropout":
        assert np.isnan(a[on]).all()
    else:                                                            # spikes: +-10 sigma on about 10 % of frames
        hit = np.abs(d) > 1e-9
        np.testing.assert_allclose(np.abs(d[hit]), kw["sigma"] * DEFAULT_NOISE["T2"], rtol=1e-9)
        assert 0.03 < hit.mean() < 0.2 and (d[hit] > 0).any() and (d[hit] < 0).any()
    # what was injected is in the frame's truth, from its onset
    assert faulted[-1].sensor_faults and faulted[-1].sensor_faults[0].startswith(f"{ch} {kind}")
    assert faulted[0].sensor_faults == ()


def test_a_cleared_fault_ends_and_a_fault_at_t0_starts_with_the_flight(clean):
    f = _flight([(0.0, SensorFault("T45", "bias", value=3.0)), (5.0, "T45")])
    d = _channel(f, "T45") - _channel(clean, "T45")
    t = np.array([x.t for x in clean])
    np.testing.assert_allclose(d[t <= 5.0 - 1e-9], 3.0, atol=1e-9)
    np.testing.assert_allclose(d[t >= 5.0 - 1e-9], 0.0, atol=1e-12)
    assert f[-1].sensor_faults == ()


@pytest.mark.parametrize("kw, message", [
    ({"channel": "T46", "kind": "bias", "value": 1.0}, "unknown channel"),
    ({"channel": "T45", "kind": "offset", "value": 1.0}, "unknown kind"),
    ({"channel": "T45", "kind": "bias"}, "needs one of value"),
    ({"channel": "T45", "kind": "bias", "value": 1.0, "sigma": 1.0}, "needs one of value"),
    ({"channel": "T45", "kind": "bias", "sigma": 500.0}, "at most 100"),
    ({"channel": "T45", "kind": "bias", "value": 1e5}, "at most"),
    ({"channel": "T45", "kind": "bias", "value": math.nan}, "finite"),
    ({"channel": "Ng", "kind": "stuck", "value": 1.0}, "takes no value"),
    ({"channel": "T3", "kind": "noise", "sigma": 2.0}, "factor"),
    ({"channel": "T3", "kind": "noise", "value": -1.0}, "within"),
    ({"channel": "T2", "kind": "spikes", "sigma": 5.0, "rate": 2.0}, "rate"),
])
def test_every_value_is_range_checked(kw, message):
    with pytest.raises(ValueError, match=message):
        SensorFault(**kw)


def _scenario(sensor: str, t: float = 2.0) -> dict:
    import tomllib

    return tomllib.loads(f"name = 'x'\nduration = 10.0\n[[events]]\nt = {t}\nsensor = {sensor}\n")


def test_the_scenario_file_takes_sensor_events_and_refuses_bad_ones():
    sc = Scenario.from_dict(_scenario('{ channel = "T45", kind = "drift", sigma = 0.1 }'))
    assert sc.sensor_events == [(2.0, SensorFault("T45", "drift", sigma=0.1))]
    assert Scenario.from_dict(_scenario('{ channel = "T45", kind = "clear" }')).sensor_events == [(2.0, "T45")]
    for text, message in (('{ channel = "T45", kind = "bias", valu = 1.0 }', "did you mean 'value'"),
                          ('{ channel = "T45", kind = "clear", value = 1.0 }', "takes no value"),
                          ('{ kind = "bias", value = 1.0 }', "needs a channel"),
                          ('{ channel = "X", kind = "clear" }', "unknown channel"),
                          ('{ channel = "T45", kind = "bias", value = "5" }', "must be a number")):
        with pytest.raises(ValueError, match=message):
            Scenario.from_dict(_scenario(text))
    with pytest.raises(ValueError, match="after the end"):
        Scenario.from_dict(_scenario('{ channel = "T45", kind = "stuck" }', t=20.0))
    with pytest.raises(ValueError, match="two sensor events on T45"):
        Scenario(name="x", duration=10.0, sensor_events=[(2.0, SensorFault("T45", "stuck")), (2.0, "T45")])
