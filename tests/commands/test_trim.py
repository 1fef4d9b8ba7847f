import json
import subprocess
import sys

import pytest

from turboshaft.engine.stations import TABLE1


def _run(*args):
    return subprocess.run([sys.executable, "-m", "turboshaft.cli", "trim", *args], capture_output=True, text=True,
                          timeout=120)


def test_trim_json_has_every_key_in_si():
    out = _run("--altitude", "550", "--speed", "33", "--power", "328560", "--health", "D_com=-0.03",
               "D_gas=-0.03", "D_pow=0.03", "--json")
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    for key in TABLE1 + ("Wf", "power", "SMC", "converged", "iterations"):
        assert key in r
    assert r["converged"] is True and r["power"] == pytest.approx(328560, rel=1e-7)
    assert r["H"] == 550 and r["Vx"] == 33 and 60 < r["Ng"] < 110 and r["Np"] == 100
    assert 250 < r["T2"] < 300 and 9e4 < r["p2"] < 1.1e5 and r["health"]["D_pow"] == 0.03


@pytest.mark.parametrize("args,message", [
    (("--altitude", "nan", "--speed", "0", "--power", "1e5"), "--altitude must be a finite number"),
    (("--altitude", "0", "--speed", "0", "--power", "-1"), "--power must be positive"),
    (("--altitude", "0", "--speed", "0", "--power", "5e5", "--health", "D_x=1"), "unknown health parameter"),
    (("--altitude", "0", "--speed", "0", "--power", "5e5", "--health", "D_com"), "not NAME=VALUE"),
    (("--altitude", "20000", "--speed", "0", "--power", "5e5"), "outside the troposphere"),
])
def test_bad_input_exits_with_one_line(args, message):
    out = _run(*args)
    assert out.returncode == 2
    assert message in out.stderr and len(out.stderr.strip().splitlines()) == 1


def test_non_converging_trim_exits_3():
    out = _run("--altitude", "0", "--speed", "0", "--power", "5e7")
    assert out.returncode == 3 and "did not converge" in out.stderr
