"""turboshaft bench engine: every figure, compiled and (a child process) interpreted, from one run."""

import json
import subprocess
import sys

from turboshaft.bench.engine import FIGURES, format_table


def test_bench_engine_reports_the_compiled_and_the_interpreted_figures():
    out = subprocess.run([sys.executable, "-m", "turboshaft.cli", "bench", "engine", "--json", "--no-grid",
                          "--repeats", "12"], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    r = json.loads(out.stdout)
    assert r["compiled"]["compiled"] is True and r["interpreted"]["compiled"] is False
    for key, _ in FIGURES:
        for which in ("compiled", "interpreted"):
            a = r[which][key]
            assert a["p99_us"] >= a["median_us"] > 0, (which, key)
    assert r["compiled"]["transient_step_50ms"]["gas_path_passes_per_step"] > 0
    table = format_table(r)
    assert "interpreted" in table and "target <= 3 us" in table
    assert "interpreted (NUMBA_DISABLE_JIT=1" in out.stderr    # progress on stderr, the JSON alone on stdout
