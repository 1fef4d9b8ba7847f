"""turboshaft bench adaptive: the whole frame of every method that needs no trained file, and
where it goes, stage by stage, from one run."""

import json
import subprocess
import sys

from turboshaft.bench.adaptive import METHODS, STAGES, format_table


def test_bench_adaptive_times_every_method_and_its_stages():
    out = subprocess.run([sys.executable, "-m", "turboshaft.cli", "bench", "adaptive", "--json"],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    r = json.loads(out.stdout)
    assert set(r["methods"]) == set(METHODS) and not r["skipped"]     # none of them needs a trained file
    for name, v in r["methods"].items():
        assert v["p99_us"] >= v["median_us"] > 0 and v["frames_per_s"] > 0, name
        stages = v["stages_us"]
        assert {f"{o}.{n}" for o, n in STAGES} <= set(stages) | {"sensors.report"}, name
        assert 0 < sum(stages.values()) < v["timed_frame_us"], name      # the stages are parts of the frame
    ekf, mrr = r["methods"]["ekf"]["stages_us"], r["methods"]["mrr"]["stages_us"]
    # the EKF estimates before the onboard model runs (its five trims), the tracking loop after it
    assert ekf["estimation.before"] > 0.3 * sum(ekf.values()) and ekf["estimation.after"] < mrr["estimation.after"]
    assert mrr["estimation.correct"] > 10 * ekf["estimation.correct"]
    assert r["methods"]["mrr-level"]["ratio_to_mrr_level"] == 1.0
    table = format_table(r)
    assert "target <= 80 us" in table and "target <= 250 us" in table and "the rest" in table
    assert "round 1 of" in out.stderr          # progress on stderr, the JSON alone on stdout
