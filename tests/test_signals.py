"""The signal contract and its typed measurement frame."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from turboshaft.errors import MeasurementError
from turboshaft.signals import CHANNEL_TABLE, CHANNELS, MSG_FIELD, Measurements

MSG = Path(__file__).resolve().parents[1] / "ros_ws/src/turboshaft_interfaces/msg/EngineMeasurements.msg"


def msg_fields() -> list[tuple[str, str]]:
    """(type, name) of the .msg file's fields, read from its text (not from the generated class)."""
    out = []
    for line in MSG.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            typ, name = line.split()[:2]
            out.append((typ, name))
    return out


def test_every_channel_has_a_float64_field_in_the_message_and_nothing_else_does():
    fields = msg_fields()
    floats = [n for t, n in fields if t == "float64"]
    assert floats == [MSG_FIELD[c] for c in CHANNELS]           # same fields, same order
    assert [t for t, _ in fields if t != "float64"] == ["std_msgs/Header"]


def test_the_message_comments_give_each_channel_its_contract_unit():
    text = MSG.read_text()
    for c in CHANNEL_TABLE:
        line = next(ln for ln in text.splitlines() if re.match(rf"float64\s+{c.msg_field}\b", ln))
        assert f"[{c.unit}" in line, (c.name, line)


def test_a_frame_reads_by_name_and_as_an_array_in_channel_order():
    x = np.arange(1.0, len(CHANNELS) + 1)
    m = Measurements(x)
    assert list(m) == list(CHANNELS) and len(m) == len(CHANNELS)
    assert [m[c] for c in CHANNELS] == list(x)
    np.testing.assert_array_equal(m.as_array(), x)
    assert Measurements.from_mapping(m.as_dict()) == m
    assert Measurements.from_mapping(dict(reversed(list(m.as_dict().items())))) == m   # order of keys irrelevant


def test_a_frame_is_immutable_and_replace_makes_a_new_one():
    m = Measurements(np.ones(len(CHANNELS)))
    with pytest.raises(ValueError):
        m.as_array()[0] = 5.0
    n = m.replace(T45=700.0)
    assert n["T45"] == 700.0 and m["T45"] == 1.0


def test_an_optional_channel_left_out_of_a_frame_is_no_reading_and_no_fault():
    """Wf, Ng2 and the torque, the optional channels, may be left out of a frame (a host or a recorder without
    them): they read NaN, which the physical checks let through (no estimator reads them); any other
    channel missing, or Wf infinite, is refused."""
    from turboshaft.plant import coupled_trim
    from turboshaft.signals import OPTIONAL, physical_fault
    from turboshaft.validation import check_frame

    assert OPTIONAL == ("Wf", "Ng2", "torque")
    full = Measurements.of_state(coupled_trim(300.0, 25.0)[0]).as_dict()
    m = Measurements.from_mapping({c: v for c, v in full.items() if c not in OPTIONAL})
    assert math.isnan(m["Wf"]) and math.isnan(m["Ng2"]) and math.isnan(m["torque"]) and physical_fault(m.as_array()) is None
    assert check_frame(m.as_array()) == pytest.approx(check_frame(Measurements.from_mapping(full).as_array()))
    with pytest.raises(MeasurementError, match="Wf is not finite"):
        check_frame(Measurements.from_mapping({**full, "Wf": math.inf}).as_array())
    assert "Wf = 0" in physical_fault(Measurements.from_mapping({**full, "Wf": 0.0}).as_array())


def test_a_frame_carries_a_nan_for_the_adaptive_model_to_refuse():
    m = Measurements.from_mapping({c: (math.nan if c == "p3" else 1.0) for c in CHANNELS})
    assert math.isnan(m["p3"])
    assert m == Measurements(m.as_array())                  # NaN frames compare equal to themselves


@pytest.mark.parametrize("bad, words", [
    ({c: 1.0 for c in CHANNELS if c != "T3"}, "missing"),
    ({**{c: 1.0 for c in CHANNELS}, "T9": 1.0}, "unexpected"),
    ({**{c: 1.0 for c in CHANNELS}, "Ng": "fast"}, "not a number"),
    ([1.0, 2.0], "a mapping"),
])
def test_malformed_frames_raise_a_measurement_error_that_names_the_problem(bad, words):
    with pytest.raises(MeasurementError, match=words):
        Measurements.from_mapping(bad)


def test_wrong_shapes_and_unknown_channels_are_refused():
    with pytest.raises(MeasurementError, match="shape"):
        Measurements(np.ones(len(CHANNELS) + 1))
    with pytest.raises(MeasurementError, match="numbers"):
        Measurements(["a"] * len(CHANNELS))
    with pytest.raises(MeasurementError, match="unknown"):
        Measurements(np.ones(len(CHANNELS))).replace(T9=1.0)
    with pytest.raises(KeyError, match="channels"):
        Measurements(np.ones(len(CHANNELS)))["T9"]


def test_a_health_beyond_the_trained_range_is_named_and_flown_flagged():
    """An estimate further than HEALTH_MARGIN outside the trained deteriorations is flagged (not
    refused): the slave's in_envelope false and its WARN say so; inside, nothing is said."""
    from turboshaft.signals import HEALTH_ENVELOPE, HEALTH_MARGIN, health_outside
    from turboshaft.studies.cases import custom_scenario, run_case

    assert health_outside({"D_com": -0.03, "D_gas": 0.001, "D_pow": 0.03 + HEALTH_MARGIN}) == []
    (said,) = health_outside({"D_com": -0.2, "D_gas": 0.0, "D_pow": 0.01})
    assert said.startswith("D_com = -0.2000 estimated (trained -0.03..+0)")
    assert HEALTH_ENVELOPE["D_pow"] == (0.0, 0.03)
    r = run_case(custom_scenario("beyond", 300.0, 25.0, {"D_com": -0.08}, duration=30.0), "mrr")
    assert abs(r["D_est"]["D_com"] + 0.08) < 2e-3                 # still estimated
    assert r["frames_outside_envelope"] > 300 and any("D_com" in w for w in r["outside"])


def test_noise_sds_are_noise_sd_channel_by_channel():
    from turboshaft.signals import CHANNELS, DEFAULT_NOISE, noise_levels, noise_sd, noise_sds

    rng = np.random.default_rng(3)
    x = rng.uniform(0.5, 2.0, len(CHANNELS)) * np.array([300.0, 25.0, 95.0, 100.0, 1e6, 3e5, 900.0, 800.0, 290.0, 600.0, 0.04, 95.0, 540.0])
    want = [noise_sd(c, v) for c, v in zip(CHANNELS, x)]
    np.testing.assert_allclose(noise_sds(CHANNELS, x), want, rtol=1e-15)
    louder = {c: 2.0 * v for c, v in DEFAULT_NOISE.items()}
    np.testing.assert_allclose(noise_sds(CHANNELS, x, noise_levels(CHANNELS, louder)), 2.0 * np.array(want), rtol=1e-15)


def test_the_sensors_add_their_bias_and_their_noise_level_and_no_noise_where_there_is_none():
    """Over 4000 frames of one truth: each channel's mean is truth + bias and its scatter its
    noise_sd (relative for the pressures); a channel with no noise reads truth + bias exactly;
    disabled, every channel does."""
    from turboshaft.sensors import SensorModel
    from turboshaft.signals import CHANNELS, DEFAULT_NOISE, Measurements, noise_sd

    truth = Measurements([300.0, 25.0, 95.0, 100.0, 1.1e6, 2.4e5, 880.0, 730.0, 288.0, 640.0, 0.04, 95.0, 540.0])
    noise = {**DEFAULT_NOISE, "T44": 0.0, "p3": 2e-3}
    bias = {"T45": 5.0, "p44": 300.0}
    s = SensorModel(noise=noise, bias=bias, seed=9)
    x = np.array([s.measure(truth).as_array() for _ in range(4000)])
    t = truth.as_array()
    for i, c in enumerate(CHANNELS):
        if c == "T44":
            assert np.all(x[:, i] == t[i]), c
            continue
        sd = noise_sd(c, t[i], noise)
        assert abs(x[:, i].mean() - t[i] - bias.get(c, 0.0)) < 4 * sd / np.sqrt(len(x)), c
        assert abs(x[:, i].std(ddof=1) / sd - 1.0) < 0.06, c
    off = SensorModel(noise=noise, bias=bias, enabled=False).measure(truth).as_array()
    assert np.array_equal(off, t + np.array([bias.get(c, 0.0) for c in CHANNELS]))


def test_each_frame_reads_the_streams_the_sensor_model_documents_across_its_drawn_blocks():
    """The noise of frame k is the k-th draw of each channel's stream, as drawn one frame at a
    time straight from numpy (the paper's channels: eight a frame from default_rng(seed); each
    added channel one a frame from its own default_rng([seed, 1 + i])), over more frames than
    one block the model draws ahead, so the block's seams change no reading."""
    from turboshaft.sensors import NOISE_BLOCK, SensorModel
    from turboshaft.signals import CHANNELS, LEGACY_CHANNELS, Measurements, noise_sds

    truth = Measurements([300.0, 25.0, 95.0, 100.0, 1.1e6, 2.4e5, 880.0, 730.0, 288.0, 640.0, 0.04, 95.0, 540.0])
    n, seed = 2 * NOISE_BLOCK + 37, 11
    s = SensorModel(seed=seed)
    got = np.array([s.measure(truth).as_array() for _ in range(n)])
    legacy = np.random.default_rng(seed)
    added = [np.random.default_rng([seed, 1 + i]) for i in range(len(CHANNELS) - LEGACY_CHANNELS)]
    sd = noise_sds(CHANNELS, truth.as_array())
    for k in range(n):
        z = np.concatenate([legacy.standard_normal(LEGACY_CHANNELS), [r.standard_normal() for r in added]])
        np.testing.assert_allclose(got[k], truth.as_array() + z * sd, rtol=1e-14, atol=0, err_msg=f"frame {k}")
