import json
import subprocess
import sys

import pytest


def test_bench_learning_json_reports_every_figure():
    out = subprocess.run(
        [sys.executable, "-m", "turboshaft.cli", "bench", "learning", "--json", "--samples", "400", "-q", "60",
         "--repeats", "50"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["settings"]["N"] == 400 and r["settings"]["Q"] == 60
    for k in ("mrr", "rr", "lssvr"):
        assert r["train_s"][k]["best_s"] > 0
        assert r["predict_one_us"][k]["p99_us"] >= r["predict_one_us"][k]["median_us"] > 0
        assert r["batch_samples_per_s"][k] > 0
        assert len(r["test_rel_rmse"][k]) == 3
    assert r["n_support"]["mrr"] == 60 and r["n_support"]["rr_total"] <= 180
    for k in ("mrr", "mrr-level", "mrr-paper"):
        assert r["shipped_frame_us"][k]["p99_us"] >= r["shipped_frame_us"][k]["median_us"] > 0
    assert "training MRR-LSSVR" in out.stderr  # progress goes to stderr, the JSON alone to stdout


@pytest.mark.slow
def test_demo_runs_end_to_end():
    out = subprocess.run([sys.executable, "-m", "turboshaft.cli", "demo"],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    assert "exit codes: slave 0, recorder 0, host 0" in out.stdout
    assert "table3_2" in out.stdout and "0 frames without an estimate" in out.stdout
