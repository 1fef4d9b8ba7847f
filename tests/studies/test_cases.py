"""The paper's case studies: the figures of merit of every point, over several sensor seeds,
against the accuracy the paper publishes (E1 below 2 %, Tables 2-3 and Figs 6-8)."""

import numpy as np
import pytest

from turboshaft.control.scenario import get
from turboshaft.evaluation import paper
from turboshaft.studies.cases import run_case, run_many, run_seeds, summarize

# its module fixtures built once, on one worker (make test runs with --dist loadgroup)
pytestmark = pytest.mark.xdist_group("seed_runs")

SEEDS = 10


@pytest.fixture(scope="module")
def seed_runs():
    """Every point, mrr, mrr-level and mrr-paper, sensor seeds 0-9 (270 closed-loop runs on all cores)."""
    jobs = [(p, m, s, None, None, False) for m in ("mrr", "mrr-level", "mrr-paper") for p in paper.POINTS for s in range(SEEDS)]
    runs = run_many(jobs, log=lambda *a: None)
    by = {}
    for j, r in zip(jobs, runs):
        by.setdefault((j[1], j[0]), []).append(r)
    return by


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mrr", "mrr-level"])
def test_selected_mrr_reaches_the_papers_accuracy_over_ten_seeds(seed_runs, method):
    """The default (the tracking gain, trained over the engine's operating range, not on these
    points' line) and the level-line model with its cross-validated settings: worst point (mean
    over 10 seeds) <= 1.5 %, mean over points <= 1.0 %, E2 <= 0.3 % in every run, response at
    Figs 6 and 7 <= 9 s (the paper: about 9 and 8 s). Measured (10 seeds): mrr 0.77 / 1.45 %
    (table2_2), E2 worst 0.18 %, 3.8 / 7.9 s; mrr-level 0.74 / 1.16 %, 0.22 %, 2.0 / 8.8 s."""
    e1 = {p: np.mean([r["E1_max_pct"] for r in seed_runs[(method, p)]]) for p in paper.POINTS}
    assert max(e1.values()) <= 1.5, e1
    assert np.mean(list(e1.values())) <= 1.0, e1
    assert max(r["E2_max_pct"] for p in paper.POINTS for r in seed_runs[(method, p)]) <= 0.3
    for p in ("fig6", "fig7"):
        assert np.mean([r["response_time_s"] for r in seed_runs[(method, p)]]) <= 9.0, p


@pytest.mark.slow
def test_papers_settings_fall_short_of_the_papers_claim_at_three_points(seed_runs):
    """Q = 300, gamma = 2^18, v = 1.2 (training noise 0.3 x sensor, the cross-validation's
    choice for them): the points (mean over seeds) are below the paper's 2 % except Fig. 7 and
    Table 2, points 3 and 4 (measured 2.09, 2.56, 2.34 %), where the wide kernel's bias keeps
    them under 3 %; the selected settings are better on the mean."""
    e1 = {p: np.mean([r["E1_max_pct"] for r in seed_runs[("mrr-paper", p)]]) for p in paper.POINTS}
    short = {p for p, v in e1.items() if v > paper.E1_CLAIM_PCT}
    assert short <= {"fig7", "table2_3", "table2_4"}, e1
    assert max(e1.values()) <= 3.0, e1
    sel = {p: np.mean([r["E1_max_pct"] for r in seed_runs[("mrr-level", p)]]) for p in paper.POINTS}
    assert np.mean(list(sel.values())) < np.mean(list(e1.values()))


def test_short_case_runs_and_reports_every_key():
    """15 s after the event (at 10 s the heat soak is still settling: E2 1.02 % measured; at 15 s
    0.08 %)."""
    sc = get("table3_2")
    sc = type(sc)(name="short", duration=20.0, altitude=sc.altitude, speed=sc.speed,
                  health_events=sc.health_events)
    r = run_case(sc, "mrr")
    for key in ("H", "Vx", "method", "seed", "D_true", "D_est", "E1_max_pct", "E1_pct", "full_scale_err_pct", "SMC_r",
                "SMC", "HPP_r", "HPP", "E2_max_pct", "compute_us_median", "compute_us_p99", "response_time_s",
                "filter"):
        assert key in r
    assert r["D_true"] == {"D_com": -0.03, "D_gas": -0.03, "D_pow": 0.03}
    assert r["E1_max_pct"] == pytest.approx(max(r["E1_pct"].values()))
    assert r["E2_max_pct"] < 1.0


def test_seeds_are_summarized_by_mean_spread_and_worst():
    sc = get("table3_2")
    sc = type(sc)(name="short", duration=10.0, altitude=sc.altitude, speed=sc.speed,
                  health_events=sc.health_events)
    out = run_seeds(sc, "mrr", seeds=[0, 1, 2])
    e1 = [r["E1_max_pct"] for r in out["runs"]]
    assert [r["seed"] for r in out["runs"]] == [0, 1, 2]
    assert len(set(e1)) == 3                                   # the seeds differ
    s = out["summary"]["E1_max_pct"]
    assert s["mean"] == pytest.approx(np.mean(e1)) and s["worst"] == max(e1) and s["n"] == 3
    assert summarize(out["runs"])["E1_max_pct"] == s


def test_ekf_baseline_tracks_a_deterioration():
    """18 s after the event (the heat sink's soak slows the plant's settling: measured E1 3.0 %
    at 20 s, 15.7 % at 12 s; without the heat sink 3.6 % and 8.2 %)."""
    from turboshaft.control.scenario import Scenario

    sc = Scenario(name="short", duration=20.0, altitude=300.0, speed=25.0,
                  health_events=[(2.0, {"D_com": -0.02, "D_gas": -0.01, "D_pow": 0.03})])
    r = run_case(sc, "ekf")
    assert r["E1_max_pct"] < 6.0
    # four engine solves per frame: far slower than MRR's step, in the same run (measured 6.5x: 155
    # against 24 us; an absolute floor of 200 us failed on a fast hour of this machine, 160 us)
    assert r["compute_us_median"] > 3.0 * run_case(sc, "mrr")["compute_us_median"]


@pytest.mark.slow
def test_report_writes_tables_and_figures(tmp_path, monkeypatch):
    from turboshaft.reports import paper_report as report

    monkeypatch.setattr(report, "FILTER_GRID", ("none", "cusum"))
    monkeypatch.setattr(report, "FILTER_SEEDS", 1)
    monkeypatch.setattr(report, "TRAINING_DRAWS", 1)
    path = report.run(tmp_path, methods=("mrr", "mrr-paper", "bpnn"), seeds=2, log=lambda *a: None)
    text = path.read_text()
    assert "| *paper mrr* |" in text and "| *paper bpnn* |" in text and "### table3_2" in text
    assert "## The paper's own numbers, re-checked" in text and "## The adaptive loop's filter" in text
    for fig in ("fig4_test_errors.png", "fig6.png", "fig7.png", "fig8.png", "e1_by_point.png"):
        assert (tmp_path / fig).stat().st_size > 10_000
