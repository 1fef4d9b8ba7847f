"""The change-detecting mean's compiled frame (turboshaft.estimation.filter_kernels): the same
source run as Python (NUMBA_DISABLE_JIT=1) gives the compiled numbers, through steps, a ramp
the line follows, a burst undone and the carried day, in both specs the registry ships."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

RUN = """
import json
import numpy as np
from turboshaft.estimation.filters import make_filter
from turboshaft.estimation.registry import LEARNED_FILTER, TRACKING_FILTER
from turboshaft.jit import COMPILED
rng = np.random.default_rng(11)
out = {"compiled": COMPILED}
for spec, carry in ((TRACKING_FILTER, 1), (LEARNED_FILTER, 0)):
    f = make_filter(spec, 0.05, carry=carry)
    rows = []
    for i in range(2400):
        level = np.array([-0.01, -0.02, 0.01]) + (0.005 if i > 600 else 0.0) - (2e-6 * (i - 1400) if i > 1400 else 0.0)
        x = level + 2e-4 * rng.standard_normal(3)
        if 1000 <= i < 1008:
            x = x + 0.01                      # a burst of wild frames
        y = f(np.append(x, 3.0 + 0.01 * rng.standard_normal()) if carry else x)
        sd = f.sd()
        rows.append([*map(float, y), *(map(float, sd) if sd is not None else [])])
    out[spec] = {"rows": rows, "alarms": f.alarms, "reverts": getattr(f, "reverts", 0)}
print(json.dumps(out))
"""


def _run(disable_jit: bool) -> dict:
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1" if disable_jit else "0"}
    done = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


@pytest.mark.slow
def test_the_interpreted_filter_gives_the_compiled_numbers():
    compiled, interpreted = _run(False), _run(True)
    assert compiled.pop("compiled") and not interpreted.pop("compiled")
    for spec, c in compiled.items():
        i = interpreted[spec]
        assert c["alarms"] >= 2 and (c["alarms"], c["reverts"]) == (i["alarms"], i["reverts"]), spec
        for a, b in zip(c["rows"], i["rows"], strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=0.0)
    assert compiled[next(iter(compiled))]["reverts"] >= 1       # the burst was undone (the tracking spec)
