"""The scripts of examples/ run as their docstrings say, and print what they promise (each
against the flight's own truth: the health the plant flew)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(name: str, *args: str, cwd: Path) -> str:
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=cwd, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


def test_every_script_is_tested_here():
    assert {p.name for p in EXAMPLES.glob("*.py")} == {"fly_and_judge.py", "estimate_a_csv.py",
                                                       "train_on_your_data.py"}


@pytest.mark.slow
def test_fly_and_judge_finds_the_example_fault(tmp_path):
    out = run("fly_and_judge.py", cwd=tmp_path)
    assert "sensor fault T45 bias +5 K at 40 s: found T45" in out
    assert float(re.search(r"window\s+15.0- 80.0 s: E1 ([\d.]+) %", out).group(1)) < 2.0


@pytest.mark.slow
def test_estimate_a_csv_recovers_the_flown_health(tmp_path):
    out = run("estimate_a_csv.py", str(tmp_path / "ex"), cwd=tmp_path)
    assert "801 frames" in out and ", 0 refused" in out
    for flown, est in re.findall(r"flown ([-+][\d.]+), estimated ([-+][\d.]+)", out):
        assert abs(float(flown) - float(est)) <= 5e-4
    assert (tmp_path / "ex" / "recorder.csv").is_file()


@pytest.mark.slow
def test_train_on_your_data_fits_saves_and_flies(tmp_path):
    out = run("train_on_your_data.py", str(tmp_path / "ex"), cwd=tmp_path)
    assert "saved and loaded back: predictions equal True" in out
    assert float(re.search(r"E1 ([\d.]+) %", out).group(1)) < 5.0
    assert (tmp_path / "ex" / "my_estimator.npz").is_file()
