"""The change-detecting mean's compiled frame (turboshaft.estimation.filter_kernels): the same
source run as Python (NUMBA_DISABLE_JIT=1) gives the compiled numbers, through steps, a ramp
the line follows, a burst undone and the carried day, in both specs the registry ships; and the
EKF's compiled measurement update against the textbook's numpy, LU solves and all."""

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


def _textbook_update(x, P, hx, H, z, sd, relative):
    """The EKF's update as Simon (2006, ch. 13) prints it, in numpy with LU solves."""
    R = np.diag(np.where(relative, sd * np.abs(z), sd) ** 2)
    S = H @ P @ H.T + R
    nu = z - hx
    K = np.linalg.solve(S, H @ P).T
    A = np.eye(len(x)) - K @ H
    return x + K @ nu, A @ P @ A.T + K @ R @ K.T, float(nu @ np.linalg.solve(S, nu)), nu[-1] / np.sqrt(S[-1, -1])


@pytest.mark.parametrize("m", [6, 5, 3])
def test_the_ekf_update_kernel_is_the_textbook_update(m):
    from turboshaft.estimation.filter_kernels import ekf_update

    rng = np.random.default_rng(m)
    for _ in range(20):
        n = 4
        B = rng.standard_normal((n, n))
        P = B @ B.T * 1e-4 + 1e-6 * np.eye(n)
        H = rng.standard_normal((m, n)) * rng.uniform(0.1, 10.0, (m, 1))
        z = rng.uniform(1e5, 2e6, m) * np.where(np.arange(m) % 2, 1.0, 1e-3)
        hx = z * (1.0 + 1e-3 * rng.standard_normal(m))
        sd = rng.uniform(1e-3, 1.0, m)
        relative = np.arange(m) % 2 == 1
        x = rng.standard_normal(n) * 1e-2
        x_out, P_out = np.empty(n), np.empty((n, n))
        nis, e_last, status = ekf_update(x, P, hx, H, z, sd, relative, x_out, P_out)
        x_ref, P_ref, nis_ref, e_ref = _textbook_update(x, P, hx, H, z, sd, relative)
        assert status == 0
        np.testing.assert_allclose(x_out, x_ref, rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(P_out, P_ref, rtol=1e-9, atol=1e-14 * np.abs(P_ref).max())
        assert nis == pytest.approx(nis_ref, rel=1e-9)
        assert e_last == pytest.approx(e_ref, rel=1e-9)


def test_the_ekf_update_kernel_refuses_a_covariance_that_is_not_positive_definite():
    from turboshaft.estimation.filter_kernels import ekf_update

    P = -np.eye(4)          # H P H' + R negative: no Cholesky factor, nothing written
    x_out, P_out = np.full(4, 7.0), np.full((4, 4), 7.0)
    *_, status = ekf_update(np.zeros(4), P, np.zeros(2), np.ones((2, 4)), np.ones(2), np.full(2, 0.1),
                            np.zeros(2, bool), x_out, P_out)
    assert status == 1 and (x_out == 7.0).all() and (P_out == 7.0).all()
