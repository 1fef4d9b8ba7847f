"""A recorded flight in (``turboshaft.recorded``, ``turboshaft estimate``): a CSV written as a
data recorder would — the host plant's sensors under other names, in other units — gives the
estimates the same frames give in process; the column map's mistakes and the recording's gaps
are said."""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from turboshaft.adaptive import AdaptiveModel
from turboshaft.control.scenario import get
from turboshaft.errors import MeasurementError
from turboshaft.plant import Plant
from turboshaft.recorded import ColumnMap, RecordedDataError, estimate, frames, read_table
from turboshaft.sensors import SensorModel
from turboshaft.signals import CHANNELS, ESTIMATED

ROOT = Path(__file__).resolve().parents[1]
COLUMNS = ROOT / "examples" / "columns.toml"
#: SI -> the recorder's unit, written out independently of the module's table (NIST SP 811 factors)
TO_RECORDER = {"H": lambda v: v / 0.3048, "Vx": lambda v: v / 0.514444444444444, "Ng": lambda v: v,
               "Np": lambda v: v, "p3": lambda v: v / 6894.757293168, "p44": lambda v: v / 1000.0,
               "T44": lambda v: v - 273.15, "T45": lambda v: v - 273.15, "T2": lambda v: v - 273.15,
               "T3": lambda v: (v - 273.15) * 9.0 / 5.0 + 32.0, "Wf": lambda v: v * 3600.0 / 0.45359237,
               "Ng2": lambda v: v, "torque": lambda v: v / 1.3558179483314004}


@pytest.fixture(scope="module")
def flown():
    plant = Plant(replace(get("fig7"), duration=20.0), SensorModel(seed=3))
    return [plant.frame, *plant.run()]


def write_recorder(path: Path, flown, every: int = 1, drop=None) -> None:
    cmap = ColumnMap.load(COLUMNS)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([cmap.time.column, "COMMENT", *(cmap.channels[c].column for c in CHANNELS)])
        for i, fr in enumerate(flown):
            if i % every or (drop is not None and drop[0] <= fr.t <= drop[1]):
                continue
            w.writerow([repr(fr.t * 1000.0), "ok", *(repr(TO_RECORDER[c](fr.measurements[c])) for c in CHANNELS)])


def in_process(flown) -> list:
    model, out = AdaptiveModel(method="mrr"), []
    for fr in flown:
        try:
            out.append(model.update(fr.measurements))
        except MeasurementError:
            out.append(None)
    return out


def test_a_recorders_csv_gives_the_in_process_estimates(flown, tmp_path):
    write_recorder(tmp_path / "rec.csv", flown)
    fr = frames(read_table(tmp_path / "rec.csv"), ColumnMap.load(COLUMNS))
    assert not fr.resampled and len(fr.t) == len(flown) and fr.gaps == []
    rows = estimate(fr, AdaptiveModel(method="mrr"))
    ref = in_process(flown)
    d = np.array([[r[n] for n in ESTIMATED] for r in rows])
    d_ref = np.array([[r.health[n] for n in ESTIMATED] for r in ref])
    # the readings through a unit conversion and back differ by an ulp, and the onboard model's
    # heat-sink metal, integrated on gas solved to a tolerance, carries that into the health: 2e-12
    # measured (of a health of 1e-2; 6e-13 without the heat sink, a margin of 1.5 to the 1e-12 this was)
    assert np.max(np.abs(d - d_ref)) < 1e-10
    # the onboard model's SMC and HPP come out of a Newton solve that stops at its tolerance, so
    # readings a unit conversion moved by an ulp move them by more than an ulp (5e-12 measured)
    assert np.max(np.abs(np.array([r["HPP_W"] for r in rows]) / np.array([r.HPP for r in ref]) - 1.0)) < 1e-9
    assert np.max(np.abs(np.array([r["SMC"] for r in rows]) - np.array([r.SMC for r in ref]))) < 1e-9
    assert abs(d[-1, 1] - flown[-1].state.health["D_gas"]) < 2e-3     # and it is the engine's health


def test_a_recorder_without_the_metered_fuel_gives_the_same_estimates_and_says_so(flown, tmp_path):
    """Wf is the one channel a column map may leave out: every frame then has no reading of it, the
    sensor validation names it (dropout, from the first frame) and the estimates, which do not read
    it, are those of the frames with it."""
    import tomllib

    write_recorder(tmp_path / "rec.csv", flown)
    raw = tomllib.loads(COLUMNS.read_text())
    del raw["channels"]["Wf"]
    fr = frames(read_table(tmp_path / "rec.csv"), ColumnMap.from_dict(raw))
    assert np.isnan(fr.x[:, CHANNELS.index("Wf")]).all() and np.isfinite(np.delete(fr.x, CHANNELS.index("Wf"), 1)).all()
    rows = estimate(fr, AdaptiveModel(method="mrr"))
    ref = in_process(flown)
    assert not any(r["refused"] for r in rows)
    d = np.array([[r[n] for n in ESTIMATED] for r in rows])
    d_ref = np.array([[r.health[n] for n in ESTIMATED] for r in ref])
    # the same ulps as above, with no reading of the fuel either way
    assert np.max(np.abs(d - d_ref)) < 1e-10
    assert all(r["sensor_faults"].startswith("Wf ERROR dropout") for r in rows[1:])


def test_a_gap_makes_no_frames_and_is_said(flown, tmp_path):
    write_recorder(tmp_path / "rec.csv", flown, drop=(10.0, 11.0))
    fr = frames(read_table(tmp_path / "rec.csv"), ColumnMap.load(COLUMNS))
    assert len(fr.gaps) == 1 and fr.gaps[0][0] == pytest.approx(9.95) and fr.gaps[0][1] == pytest.approx(11.05)
    assert not np.any((fr.t > 9.96) & (fr.t < 11.04))
    rows = estimate(fr, AdaptiveModel(method="mrr"))
    assert [r["note"] for r in rows if r["note"]] == ["after a gap of 1.10 s"]


def test_a_faster_recording_is_put_on_50_ms_frames(flown, tmp_path):
    # every 50 ms frame kept, but with a sample 25 ms between each pair: the resampled frames are the originals
    cmap = ColumnMap.load(COLUMNS)
    with open(tmp_path / "rec.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([cmap.time.column, *(cmap.channels[c].column for c in CHANNELS)])
        for a, b in zip(flown, flown[1:] + [None]):
            w.writerow([a.t * 1000.0, *(TO_RECORDER[c](a.measurements[c]) for c in CHANNELS)])
            if b is not None:
                mid = [(TO_RECORDER[c](a.measurements[c]) + TO_RECORDER[c](b.measurements[c])) / 2 for c in CHANNELS]
                w.writerow([(a.t + 0.025) * 1000.0, *mid])
    fr = frames(read_table(tmp_path / "rec.csv"), cmap)
    assert fr.resampled and fr.period == pytest.approx(0.025) and len(fr.t) == len(flown)
    x_ref = np.array([[fr_.measurements[c] for c in CHANNELS] for fr_ in flown])
    assert np.allclose(fr.x, x_ref, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("change, says", [
    ({"T45": {"column": "MGT_DEGC", "unit": "Celsius"}}, "unknown unit 'Celsius'; known for T45: K, degC, degF, degR"),
    ({"p3": {"column": "P3_PSIA", "unit": "ft"}}, "p3 in 'ft' is not a Pa quantity"),
    ({"Tx": {"column": "X", "unit": "K"}}, "no channels of the contract"),
    ({"T2": None}, "no column for T2"),
])
def test_a_bad_column_map_is_refused_saying_why(change, says):
    import tomllib

    raw = tomllib.loads(COLUMNS.read_text())
    for k, v in change.items():
        if v is None:
            del raw["channels"][k]
        else:
            raw["channels"][k] = v
    with pytest.raises(RecordedDataError, match=says.replace("(", r"\(").replace(")", r"\)")):
        ColumnMap.from_dict(raw)


def test_a_column_that_is_not_there_and_time_that_goes_back_are_refused(flown, tmp_path):
    write_recorder(tmp_path / "rec.csv", flown[:50])
    table = read_table(tmp_path / "rec.csv")
    assert "COMMENT" not in table                       # a text column is kept out
    cmap = ColumnMap.load(COLUMNS)
    with pytest.raises(RecordedDataError, match="no number column 'ALT_FT'"):
        frames({k: v for k, v in table.items() if k != "ALT_FT"}, cmap)
    table["TIME_MS"][10] = table["TIME_MS"][9]
    with pytest.raises(RecordedDataError, match="does not increase at row 11"):
        frames(table, cmap)


@pytest.mark.slow
def test_the_command_reads_csv_and_parquet_alike(flown, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    import pyarrow as pa

    write_recorder(tmp_path / "rec.csv", flown)
    table = read_table(tmp_path / "rec.csv")
    pq.write_table(pa.table(table), tmp_path / "rec.parquet")
    outs = {}
    for name in ("rec.csv", "rec.parquet"):
        r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "estimate", name, "--columns", str(COLUMNS),
                            "--out", f"{name}.out.csv"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        assert "last 5 s: D_com" in r.stdout
        outs[name] = read_table(tmp_path / f"{name}.out.csv")
    for n in ESTIMATED:
        assert np.array_equal(outs["rec.csv"][n], outs["rec.parquet"][n])
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "estimate", "rec.csv", "--columns", "nope.toml"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "cannot read the column map nope.toml" in r.stderr
    assert math.isfinite(outs["rec.csv"]["HPP_W"][-1])
