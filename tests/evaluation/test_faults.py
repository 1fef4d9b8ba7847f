"""Judging a fault (evaluation.faults) on status histories built by hand: the latencies, the
verdict, false alarms and the window after are what the definitions say, computed directly."""

import math

import numpy as np

from turboshaft.evaluation import faults, metrics

T = np.arange(0.0, 60.0 + 1e-9, 0.05)
TRUE = np.tile([-0.015, -0.02, 0.015], (len(T), 1))
POWER = np.full(len(T), 5.0e5)
SMC = np.full(len(T), 0.2)


def _score(changes, truth=("T45", "bias"), onset=20.0, est=None, hpp=None, held=None):
    est = TRUE.copy() if est is None else est
    return faults.score(T, changes, np.zeros(len(T), bool) if held is None else held, onset, truth, est, TRUE,
                        POWER if hpp is None else hpp, POWER, SMC, SMC)


def test_an_isolated_fault_has_its_latencies_and_its_window_after():
    est = TRUE.copy()
    est[T < 30.0] += 0.01                    # wrong until 30 s, right after
    r = _score([[20.5, "T45", 1, "bias", 0.0], [21.5, "T45", 2, "bias", 5.1]], est=est)
    assert math.isclose(r["detected_s"], 0.5) and math.isclose(r["isolated_s"], 1.5)
    assert r["found"] == "T45" and r["channel_right"] and r["kind_right"] and r["false_alarm"] is None
    assert r["window"] == [21.5 + faults.AFTER, 60.0]
    assert r["E1_pct"] < 1e-9 and r["HPP_err_max_pct"] < 1e-9 and faults.harmless(r)


def test_the_window_figures_are_the_papers_e1_of_the_mean_and_the_largest_frame_error():
    est = TRUE + np.where(np.arange(len(T)) % 2 == 0, 0.004, -0.002)[:, None] * np.array([1.0, 0.0, 0.0])
    hpp = POWER * (1 + 0.01 * np.sin(T))
    r = _score([], est=est, hpp=hpp)
    win = T >= 20.0 + faults.AFTER - 1e-9
    assert math.isclose(r["E1_pct"], metrics.e1_max_pct(est[win].mean(0), TRUE[win].mean(0)), rel_tol=1e-12)
    assert math.isclose(r["HPP_err_max_pct"], 100 * np.max(np.abs(np.sin(T[win]))) * 0.01, rel_tol=1e-9)
    assert r["found"] == "none" and math.isnan(r["detected_s"]) and not r["channel_right"]


def test_a_drift_named_a_bias_is_its_kind_and_another_channel_is_wrong():
    assert _score([[25.0, "T45", 2, "bias", 1.0]], truth=("T45", "drift"))["kind_right"]
    r = _score([[25.0, "T44", 2, "bias", 1.0]])
    assert r["found"] == "T44" and not r["channel_right"] and not r["kind_right"]


def test_a_held_estimate_without_a_name_is_suspected():
    held = (T >= 23.0)
    r = _score([], held=held)
    assert r["found"] == faults.SUSPECTED and math.isclose(r["detected_s"], 3.0) and math.isnan(r["isolated_s"])


def test_alarms_before_the_onset_are_false_and_without_a_fault_every_one_is():
    ch = [[5.0, "T2", 1, "bias", 0.0], [6.0, "T2", 0, "", 0.0], [8.0, "p3", 2, "bias", 0.0], [40.0, "T3", 2, "bias", 0.0]]
    r = _score(ch)
    assert r["false_alarm"] == [5.0, "T2", "bias"] and r["alarms"] == 2
    none = _score(ch, truth=None)
    assert none["alarms"] == 3 and none["found"] == "T3" and not none["channel_right"]
    step = _score([[22.0, "p44", 2, "bias", 0.0]], truth=("component", "D_gas"))
    assert not step["channel_right"]        # a deterioration taken for a sensor fault
    assert _score([], truth=("component", "D_gas"))["channel_right"]


def test_summaries_and_the_confusion_matrix_count_the_runs():
    a = {**_score([[20.5, "T45", 2, "bias", 0.0]]), "truth": "T45"}
    b = {**_score([[30.0, "T44", 2, "bias", 0.0]]), "truth": "T45"}
    c = {**_score([]), "truth": "T45"}
    s = faults.summarize([a, b, c])
    assert s["n"] == 3 and math.isclose(s["detected"], 2 / 3) and math.isclose(s["isolated"], 1 / 3)
    assert math.isclose(s["isolated_s"]["median"], 5.25) and math.isclose(s["isolated_s"]["worst"], 10.0)
    assert faults.confusion([a, b, c]) == {"T45": {"T45": 1, "T44": 1, "none": 1}}
