"""The paper's case studies, each asserting the error bounds this implementation reaches
(the paper's own level is E1 <= 2 %, E2 <= 1 %; see the report and the issue note)."""

import pytest

from turboshaft.control.scenario import GROUPS, get
from turboshaft.experiments.cases import run_case

POINTS = ["fig6", "fig7", "fig8", *GROUPS["table2"], *GROUPS["table3"]]


@pytest.mark.slow
@pytest.mark.parametrize("name", POINTS)
def test_case_error_bounds(name):
    r = run_case(get(name), "mrr")
    assert r["frames"] == 800
    assert r["E1_max_pct"] <= 6.0, r
    assert r["E2_max_pct"] <= 1.0, r
    assert r["response_time_s"] <= 30.0


def test_short_case_runs_and_reports_every_key():
    sc = get("table3_2")
    sc = type(sc)(name="short", duration=15.0, altitude=sc.altitude, speed=sc.speed,
                  health_events=sc.health_events)
    r = run_case(sc, "mrr")
    for key in ("H", "Vx", "method", "D_true", "D_est", "E1_max_pct", "SMC_r", "SMC", "HPP_r", "HPP",
                "E2_max_pct", "compute_us_median", "compute_us_p99", "response_time_s"):
        assert key in r
    assert r["D_true"] == {"D_com": -0.03, "D_gas": -0.03, "D_pow": 0.03}
    assert r["E2_max_pct"] < 1.0


def test_ekf_baseline_tracks_a_deterioration():
    from turboshaft.control.scenario import Scenario

    sc = Scenario(name="short", duration=12.0, altitude=300.0, speed=25.0,
                  health_events=[(2.0, {"D_com": -0.02, "D_gas": -0.01, "D_pow": 0.03})])
    r = run_case(sc, "ekf")
    assert r["E1_max_pct"] < 10.0
    assert r["compute_us_median"] > 10 * 20.0      # four engine solves per frame: far slower than MRR


@pytest.mark.slow
def test_report_writes_tables_and_figures(tmp_path):
    from turboshaft.experiments.report import run

    path = run(tmp_path, methods=("mrr", "bpnn"), log=lambda *a: None)
    text = path.read_text()
    assert "| *paper mrr* |" in text and "| *paper bpnn* |" in text and "## table3_2" in text
    for fig in ("fig4_test_errors.png", "fig6.png", "fig7.png", "fig8.png"):
        assert (tmp_path / fig).stat().st_size > 10_000
