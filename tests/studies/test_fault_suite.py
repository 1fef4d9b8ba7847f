"""The fault suite (studies.faults, issue 35) on its own flights: a sensor bias is found, named and
taken off; a deterioration step is not taken for a sensor fault; the report and ``case --scenario``
say so. The figures are judged against the issue's targets, not against stored numbers."""

import math

import pytest

from turboshaft.sensor_faults import KINDS
from turboshaft.studies import faults as study


def _fault(label):
    return next(f for f in study.suite() if f.label == label)


def test_the_suite_has_every_channel_kind_and_magnitude_with_component_steps_and_none():
    suite = study.suite()
    labels = [f.label for f in suite]
    assert len(labels) == len(set(labels)) == len(study.CHANNELS) * (len(study.SIGMAS) + 4) + len(study.COMPONENT) + 1
    kinds = {f.kind for f in suite if f.sensor is not None}
    assert kinds == set(KINDS) - {"spikes"}
    for f in suite:
        if f.health is not None:       # a component step stays in the trained range
            assert all(-0.03 - 1e-12 <= v <= 0.03 + 1e-12 for v in f.health.values())
        sc = study.scenario_of(study.FLIGHTS["level"], f)
        assert sc.duration == study.DURATION and len(sc.sensor_events) == (f.sensor is not None)


@pytest.mark.slow
def test_a_compressor_exit_bias_is_left_out_and_the_estimate_stays_as_without_it():
    """A T3 bias is left out as every judged channel's (taken off, its parity estimate 0.2-0.5 K
    off gave E1 after 2.4-4.8 %): the health after it is the flight's own."""
    r = study.run_one(study.FLIGHTS["climb"], _fault("T3 bias -5 sigma"), seed=0)
    clean = study.run_one(study.FLIGHTS["climb"], _fault("none"), seed=0)
    assert r["found"] == "T3" and r["kind_right"] and r["isolated_s"] <= 5.0
    assert r["E1_pct"] <= max(2.0 * clean["E1_pct"], 0.75), (r["E1_pct"], clean["E1_pct"])
    assert 3.5 <= -r["bias_final"] <= 6.5          # K: 5 sigma of 1 K, followed while left out


@pytest.mark.slow
def test_a_noisier_thermocouple_taken_for_a_bias_does_not_pull_the_model_with_it():
    """T3 5x noisier, level flight, seed 1: taken for spikes, its readings replaced by its line,
    the line through the replaced readings — an extrapolation of itself, 57 K off in 8 frames: then
    every frame refused as impossible from 2 s after the onset to the end (with T3's bias taken off
    instead of left out, the same run got away: E1 2.4 %, HPP 3.1 %). At most SPIKE_RUN readings in
    a row are replaced now."""
    r = study.run_one(study.FLIGHTS["level"], _fault("T3 noise x5"), seed=1, record=True)
    t = r["history"]["t"]
    valid = [v for tt, v in zip(t, r["history"]["valid"]) if tt > study.ONSET]
    assert all(valid)
    assert r["HPP_err_max_pct"] <= 5.0 and r["E1_pct"] <= 2.0


@pytest.mark.slow
def test_a_noisy_pressure_left_out_in_a_climb_leaves_the_health_right(monkeypatch):
    """p44 5x noisier in the climb, seed 1: found noisy a second after the onset; what the noisy
    frames taught is learned again (the going back), and while p44 is left out the health filter
    follows no drift line: E1 after 0.25 % (measured). With the line followed (``hold_trend`` a
    no-op) the line, in the direction only p44 pinned, feeds the model that feeds it: 1.96 % (13 %
    while a rewind also took the measured Ng's slope back: the climb's acceleration a second stale)."""
    from turboshaft.estimation.filters import ChangeDetectingMean

    r = study.run_one(study.FLIGHTS["climb"], _fault("p44 noise x5"), seed=1)
    assert r["found"] == "p44" and r["kind_right"] and r["isolated_s"] <= 2.0
    assert r["E1_pct"] <= 1.0 and r["HPP_err_max_pct"] <= 2.0 and r["SMC_err_max_pct"] <= 3.0
    monkeypatch.setattr(ChangeDetectingMean, "hold_trend", lambda self, held: None)
    followed = study.run_one(study.FLIGHTS["climb"], _fault("p44 noise x5"), seed=1)
    assert followed["E1_pct"] > 4.0 * r["E1_pct"], (followed["E1_pct"], r["E1_pct"])


@pytest.mark.slow
def test_a_thermocouple_bias_is_isolated_at_once_and_taken_off():
    r = study.run_one(study.FLIGHTS["level"], _fault("T45 bias +10 sigma"), seed=2)
    assert r["found"] == "T45" and r["kind_right"] and r["false_alarm"] is None
    assert r["isolated_s"] <= 2.0
    assert r["E1_pct"] <= 2.0 and r["HPP_err_max_pct"] <= 2.0 and r["SMC_err_max_pct"] <= 3.0
    # the bias it takes off at the end: 10 sigma of 1 K
    assert 8.0 <= r["bias_final"] <= 12.0


@pytest.mark.slow
def test_a_deterioration_step_is_not_a_sensor_fault():
    r = study.run_one(study.FLIGHTS["climb"], _fault("D_gas step -0.01"), seed=1)
    assert r["found"] == "none" and r["channel_right"] and math.isnan(r["detected_s"])
    assert r["E1_pct"] <= 2.0


@pytest.mark.slow
def test_case_scenario_judges_the_fault_of_a_flight_file(cli, tmp_path):
    f = tmp_path / "fault.toml"
    f.write_text('name = "t44_fault"\nduration = 60.0\n[initial]\naltitude = 300.0\nspeed = 25.0\n'
                 '[[events]]\nt = 5.0\nhealth = { D_com = -0.015, D_gas = -0.02, D_pow = 0.015 }\n'
                 '[[events]]\nt = 30.0\nsensor = { channel = "T44", kind = "stuck" }\n')
    rc, out, err = cli("case", "--scenario", str(f), "--plot", str(tmp_path / "f.png"))
    assert rc == 0, err
    assert "T44 stuck at 30 s: isolated as T44 stuck, detected after" in out
    assert (tmp_path / "f.png").stat().st_size > 10_000 and not (tmp_path / "f_fault.png").exists()


@pytest.mark.slow
def test_the_report_tables_count_what_was_flown():
    from turboshaft.evaluation.faults import summarize
    from turboshaft.reports.fault_report import _markdown

    runs = [study.run_one(study.FLIGHTS["level"], _fault(x), seed=0) for x in ("T3 dropout", "none")]
    clean = [{"flight": "fig7", "seed": 0, "method": "mrr", "hours": 0.011, "alarms": 0, "first_alarm": None,
              "held_frames": 0, "E1_max_pct": 1.0}]
    by = {r["fault"]: [r] for r in runs}
    text = "\n".join(_markdown(runs, by, {k: summarize(v) for k, v in by.items()}, clean, 1, 1, "mrr", 1.0))
    assert "| dropout | 1 | 100% | 100% |" in text
    assert "| T3 | 1 | 0 | 0 |" in text and "| none | 0 | 0 | 1 |" in text
    assert "**0 alarm(s)** (0.00 per flight hour)" in text
