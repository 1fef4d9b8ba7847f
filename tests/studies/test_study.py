"""Envelope studies: the design, Parquet storage and resume, and Dask execution equal to serial."""

from __future__ import annotations

import math
import os
import signal

import numpy as np
import pytest

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

from turboshaft.parallel.executor import LocalDaskExecutor, SerialExecutor  # noqa: E402
from turboshaft.studies.study import (  # noqa: E402
    DIMENSIONS,
    TIMING_COLUMNS,
    StudyError,
    StudySpec,
    StudyStore,
    design,
    ranges,
    run_study,
)

#: small and quick: 3 cases x 2 seeds = 6 units of ~0.3 s
SMALL = StudySpec(n_cases=3, methods=("mrr",), seeds=2, duration=12.0)
quiet = dict(log=lambda *a: None)


def _rows_by_key(rows):
    return {(r["case_id"], r["method"], r["seed"]): r for r in rows}


def assert_same_rows(a, b):
    a, b = _rows_by_key(a), _rows_by_key(b)
    assert a.keys() == b.keys()
    for k in a:
        for c, v in a[k].items():
            if c in TIMING_COLUMNS:
                continue
            w = b[k][c]
            assert v == w or (isinstance(v, float) and math.isnan(v) and math.isnan(w)), (k, c, v, w)


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    out = run_study(SMALL, tmp_path_factory.mktemp("serial"), executor=SerialExecutor(), **quiet)
    assert out.ran_rows == 6 and len(out.rows) == 6
    return out.rows


def test_the_design_is_seeded_and_fills_the_ranges():
    spec = StudySpec(n_cases=64)
    a, b = design(spec), design(spec)
    assert a == b
    x = np.array([[c.H, c.Vx, *c.health] for c in a])
    for j, name in enumerate(DIMENSIONS):
        lo, hi = ranges()[name]
        assert lo <= x[:, j].min() and x[:, j].max() <= hi
        # a space-filling design: every quarter of every range holds cases
        assert np.all(np.histogram(x[:, j], bins=4, range=(lo, hi))[0] >= 8), name
    other = design(StudySpec(n_cases=64, design_seed=1))
    assert other != a
    assert len(design(StudySpec(n_cases=10, design="lhs"))) == 10


def test_real_flight_dimensions_join_the_design():
    """mass, delta_T and climb_rate as dimensions: they fill their ranges, and a case flies them."""
    from turboshaft.studies.study import FLIGHT_DIMENSIONS

    spec = StudySpec(n_cases=64, flight=("mass", "delta_T", "climb_rate"))
    cases = design(spec)
    for name, (lo, hi) in FLIGHT_DIMENSIONS.items():
        v = np.array([getattr(c, name) for c in cases])
        assert lo <= v.min() and v.max() <= hi
        assert np.all(np.histogram(v, bins=4, range=(lo, hi))[0] >= 8), name
    c = cases[3]
    sc = c.scenario(20.0)
    assert sc.mass == c.mass and sc.delta_T == c.delta_T
    assert sc.condition(10.0)[2] == pytest.approx(c.climb_rate)
    assert sc.condition(20.0)[0] == pytest.approx(c.H + 20.0 * c.climb_rate)
    assert f"--mass {c.mass:.6g}" in c.rerun_command("mrr", 0, 20.0) and "--climb-rate" in c.rerun_command("mrr", 0, 20)
    assert StudySpec.from_json(spec.to_json()) == spec
    assert StudySpec.from_json({k: v for k, v in SMALL.to_json().items() if k != "flight"}) == SMALL  # older folders
    with pytest.raises(StudyError, match="flight dimensions"):
        StudySpec(flight=("weight",))


def test_specs_are_checked():
    with pytest.raises(StudyError, match="unknown method"):
        StudySpec(methods=("svm",))
    with pytest.raises(StudyError, match="design"):
        StudySpec(design="grid")
    with pytest.raises(StudyError, match="12 s"):
        StudySpec(duration=6.0)


@pytest.mark.slow
def test_a_local_cluster_of_two_workers_equals_the_serial_study_row_for_row(serial_rows, tmp_path):
    ex = LocalDaskExecutor(2)
    try:
        assert len(ex.workers()) == 2
        out = run_study(SMALL, tmp_path, executor=ex, **quiet)
    finally:
        ex.close()
    assert len({r["worker"] for r in out.rows}) == 2          # both workers did work
    assert_same_rows(out.rows, serial_rows)


def test_an_interrupted_study_resumes_without_running_a_finished_row_twice(serial_rows, tmp_path):
    seen = []

    def stop_after_two(rows):
        seen.append(rows)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(SMALL, tmp_path, executor=SerialExecutor(), on_rows=stop_after_two, **quiet)
    store = StudyStore(tmp_path, SMALL)
    assert len(store.done()) == 2                       # what finished before the interrupt was written
    again = []
    out = run_study(SMALL, tmp_path, executor=SerialExecutor(), on_rows=again.append, **quiet)
    assert out.ran_rows == 4 and out.skipped_rows == 2
    first = {(r["case_id"], r["seed"]) for rows in seen for r in rows}
    assert not first & {(r["case_id"], r["seed"]) for rows in again for r in rows}
    keys = [(r["case_id"], r["method"], r["seed"]) for r in out.rows]
    assert len(keys) == len(set(keys)) == 6
    assert_same_rows(out.rows, serial_rows)
    # nothing left: a third run does nothing
    assert run_study(SMALL, tmp_path, executor=SerialExecutor(), **quiet).ran_units == 0
    # the folder is a dataset as it is: Arrow's reader (what pandas and DuckDB use) takes it whole
    import pyarrow.parquet as pq

    table = pq.read_table(tmp_path)
    assert table.num_rows == 6 and {"case_id", "method", "seed", "E1_max_pct", "mass"} <= set(table.column_names)


def test_a_folder_of_another_study_or_a_damaged_part_is_refused(serial_rows, tmp_path):
    run_study(SMALL, tmp_path, executor=SerialExecutor(), **quiet)
    with pytest.raises(StudyError, match="another study"):
        StudyStore(tmp_path, StudySpec(n_cases=4, methods=("mrr",), seeds=2, duration=12.0))
    part = StudyStore(tmp_path, SMALL).parts()[0]
    part.write_bytes(b"not parquet")
    with pytest.raises(StudyError, match="damaged part"):
        StudyStore(tmp_path, SMALL).done()


@pytest.mark.slow
def test_a_killed_worker_loses_only_its_unfinished_cases(serial_rows, tmp_path):
    ex = LocalDaskExecutor(2)
    killed = {}

    def kill_one(rows):
        if not killed:
            pid = next(iter(ex.worker_pids().values()))
            os.kill(pid, signal.SIGKILL)                 # the nanny restarts it; its task runs again
            killed["pid"] = pid

    try:
        out = run_study(SMALL, tmp_path, executor=ex, on_rows=kill_one, batch_rows=1, **quiet)
    finally:
        ex.close()
    assert killed
    keys = [(r["case_id"], r["method"], r["seed"]) for r in out.rows]
    assert len(keys) == len(set(keys)) == 6              # complete, and no row twice
    assert_same_rows(out.rows, serial_rows)


@pytest.mark.slow
def test_the_training_grid_and_case_seeds_run_on_the_same_executor_with_the_same_results():
    from turboshaft.control.scenario import get
    from turboshaft.studies.cases import run_many
    from turboshaft.training.grid import HEALTH_GRID, solve_grid

    kw = dict(altitudes=(0.0, 500.0), speeds=(0.0, 25.0), healths=HEALTH_GRID[:3])
    local = solve_grid(workers=1, **kw)
    jobs = [(get("table3_1"), "mrr", s, None, None, False) for s in range(2)]
    serial = run_many(jobs, workers=1, log=None)
    ex = LocalDaskExecutor(2)
    try:
        on_dask = solve_grid(executor=ex, **kw)
        runs = run_many(jobs, log=None, executor=ex)
    finally:
        ex.close()
    assert [(p.altitude, p.speed, p.health, p.state) for p in on_dask] == \
        [(p.altitude, p.speed, p.health, p.state) for p in local]            # same points, same order
    for a, b in zip(runs, serial):
        assert (a["seed"], a["E1_max_pct"], a["D_est"]) == (b["seed"], b["E1_max_pct"], b["D_est"])


def test_a_failing_case_is_a_row_with_its_reason_and_the_report_counts_it(serial_rows, tmp_path):
    from turboshaft.reports.study_report import summarize, write_report
    from turboshaft.studies.study import StudyCase, run_unit

    bad = run_unit(StudyCase(99, 1e5, 10.0, (-0.01, -0.01, 0.01)), 0, ("mrr",), 12.0)
    assert "altitude at t = 0 = 100000 is outside" in bad[0]["error"] and math.isnan(bad[0]["E1_max_pct"])
    rows = serial_rows + bad
    s = summarize(rows, SMALL)["mrr"]
    ok = [r["E1_max_pct"] for r in serial_rows]
    assert s["rows"] == 7 and s["failed"] == 1
    assert s["E1_worst"] == max(ok) and s["within_2pct"] == sum(e <= 2.0 for e in ok) / len(ok)
    assert s["E1_p95"] == pytest.approx(np.percentile(ok, 95))
    worst = s["worst_cases"][0]
    assert worst["E1_max_pct"] == max(ok) and f"--seed {worst['seed']} --duration 12" in worst["rerun"]
    paths = write_report(rows, SMALL, tmp_path, "study")
    text = paths["markdown"].read_text()
    assert "| mrr | 7 (1) |" in text and "Cases that failed" in text and "altitude at t = 0 = 100000 is outside" in text
    assert all(p.stat().st_size > 10_000 for k, p in paths.items() if k.startswith("study_"))


def test_one_study_per_folder_unique_rows_and_the_spec_in_every_row(tmp_path):
    """A second study process on a folder is refused naming the first; rows stored twice count
    once; rows of another spec are never adopted, even with the spec file deleted; a method given
    twice is refused."""
    store = StudyStore(tmp_path, SMALL)
    with store.lock():
        lock = (tmp_path / "_lock")
        assert lock.read_text() == str(os.getpid())
        lock.write_text("1")                                   # pid 1: alive, another process
        with pytest.raises(StudyError, match="in use by the study of process 1"):
            with StudyStore(tmp_path, SMALL).lock():
                pass
        lock.write_text(str(os.getpid()))
    assert not (tmp_path / "_lock").exists()
    (tmp_path / "_lock").write_text("999999999")              # its process is gone: a stale lock
    out = run_study(SMALL, tmp_path, executor=SerialExecutor(), **quiet)
    assert out.ran_rows == 6 and not (tmp_path / "_lock").exists()
    assert {r["spec_id"] for r in out.rows} == {SMALL.key()}
    part = StudyStore(tmp_path, SMALL).parts()[0]
    (tmp_path / "part-00099.parquet").write_bytes(part.read_bytes())   # a copied part: rows twice
    assert len(StudyStore(tmp_path, SMALL).rows()) == 6
    (tmp_path / "_study.json").unlink()                       # a deleted spec, another study
    other = StudySpec(n_cases=3, methods=("mrr",), seeds=2, duration=12.0, design_seed=7)
    with pytest.raises(StudyError, match="holds rows of another study"):
        run_study(other, tmp_path, executor=SerialExecutor(), **quiet)
    with pytest.raises(StudyError, match="mrr given more than once"):
        StudySpec(methods=("mrr", "mrr"))


def test_damaged_folders_are_refused_with_a_reason(serial_rows, tmp_path):
    """A copied part, a spec file that is a folder, a part of another table, --out a file: each a
    StudyError saying what (they were tracebacks)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    run_study(SMALL, tmp_path / "a", executor=SerialExecutor(), **quiet)
    first = StudyStore(tmp_path / "a", SMALL).parts()[0]
    (tmp_path / "a" / "part-00000.copy.parquet").write_bytes(first.read_bytes())
    store = StudyStore(tmp_path / "a", SMALL)                  # numbering not thrown by the copy's name
    assert len(store.rows()) == 6
    pq.write_table(pa.table({"case_id": ["x"], "method": ["mrr"], "seed": [0]}), tmp_path / "a" / "part-00042.parquet")
    with pytest.raises(StudyError, match="is not a study part"):
        StudyStore(tmp_path / "a", SMALL).done()
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "_study.json").mkdir()
    with pytest.raises(StudyError, match="is not a study spec"):
        StudyStore(tmp_path / "b", SMALL)
    (tmp_path / "c").write_text("a file")
    with pytest.raises(StudyError, match="is a file: a study is a folder"):
        StudyStore(tmp_path / "c", SMALL)
