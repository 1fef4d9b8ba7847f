"""Envelope-wide studies: every chosen estimator over cases drawn across the flight envelope
and the deterioration space, with K sensor-noise seeds each, one row per (case, method, seed).

A *case* is a point of a seeded quasi-random design (:func:`design`: Sobol or Latin hypercube
from ``scipy.stats.qmc``) over H, Vx (the paper's envelope, :data:`turboshaft.signals.ENVELOPE`)
and D_com, D_gas, D_pow (the trained ranges, :data:`.cases.TRAINED_HEALTH`); it runs as the
paper's case studies do (:mod:`.cases`): steady flight, the deterioration at t = 5 s, the
estimate of the last 5 s judged by the paper's E1 (relative to the true value) and E2.
``--flight mass,delta_T,climb_rate`` adds real-flight dimensions to the design
(:data:`FLIGHT_DIMENSIONS`): the gross mass, the day's ISA deviation and a steady climb (or
descent) held from t = 0 to the end of the case.

The unit of work is one (case, seed): the host plant runs once and every method is judged on
the same frames (the estimators do not act on the plant), so a unit is ~1-4 s of computing:
coarse enough for a distributed scheduler (:mod:`.executor`).

Rows are stored as Parquet (pyarrow): a study folder holds ``_study.json`` (its spec; the
leading underscore makes Arrow's dataset readers skip it, so ``pyarrow.parquet.read_table``,
pandas and DuckDB read the folder as it is) and ``part-NNNNN.parquet`` files, each a batch of finished rows written atomically as they arrive.
An interrupted study resumes: the parts present say which rows are done; only the missing ones
run. Parquet rather than npz: the rows are a table that pandas, polars, DuckDB and Arrow read
directly, with column names and types, and the folder of parts is the usual appendable layout.

Why one file of some 450 lines: the spec, its design, the row store and the runner share
the rows' identity (the spec's key in every part, the (case, method, seed) key) and the lock;
split, each would import the others' private helpers.
"""

from __future__ import annotations

import json
import math
import os
import re
import time
import warnings
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from turboshaft.errors import TurboshaftError
from turboshaft.estimation.interface import ESTIMATED
from turboshaft.estimation.registry import METHODS
from turboshaft.fileio import atomic_output
from turboshaft.signals import ENVELOPE
from turboshaft.studies.cases import EVENT_TIME, TRAINED_HEALTH, custom_scenario, evaluate, simulate
from turboshaft.training.baselines import build, built

#: bump when a row's meaning changes: an old study folder is then refused, not mixed
STUDY_VERSION = 1
DESIGNS = ("sobol", "lhs")
#: the study's dimensions and ranges, in this order (H [m], Vx [m/s], deteriorations [1])
DIMENSIONS = ("H", "Vx", *ESTIMATED)
DEFAULT_METHODS = ("mrr", "mrr-paper", "bpnn", "ekf")
#: real-flight dimensions a study may add to its design, with their ranges: gross mass [kg] (light
#: to heavy within the airframe), ISA deviation [K], climb rate [m/s] (descents no faster than
#: 4 m/s: faster ones at low speed are in the vortex-ring state the rotor model refuses)
FLIGHT_DIMENSIONS = {"mass": (5000.0, 8000.0), "delta_T": (-20.0, 30.0), "climb_rate": (-4.0, 5.0)}
#: columns that are timings (differ run to run; not part of a row's result)
TIMING_COLUMNS = ("compute_us_median", "unit_wall_s", "worker")


#: the most cases one study holds (a design of 10^9 asked for 37 GiB)
MAX_CASES = 100_000
#: the spec's file in a study folder (hidden from Arrow's dataset readers by its underscore)
SPEC_FILE = "_study.json"


class StudyError(ValueError):
    """A study folder or spec that cannot be used (another spec, damaged parts)."""


def ranges() -> dict[str, tuple[float, float]]:

    return {"H": ENVELOPE["H"], "Vx": ENVELOPE["Vx"], **{k: TRAINED_HEALTH[k] for k in ESTIMATED}}


@dataclass(frozen=True)
class StudySpec:
    """What a study is: its design, methods, seeds and case length."""

    n_cases: int = 300
    design: str = "sobol"
    design_seed: int = 0
    methods: tuple[str, ...] = DEFAULT_METHODS
    seeds: int = 3                    # sensor seeds 0 .. seeds-1 per case
    duration: float = 40.0            # s per case, as the paper's case studies (deterioration at 5 s, last 5 s judged)
    version: int = STUDY_VERSION
    flight: tuple[str, ...] = ()      # real-flight dimensions added to the design (FLIGHT_DIMENSIONS names)

    def __post_init__(self):

        if self.design not in DESIGNS:
            raise StudyError(f"unknown design {self.design!r}; one of {', '.join(DESIGNS)}")
        if self.n_cases < 1 or self.seeds < 1:
            raise StudyError(f"a study needs at least one case and one seed, got {self.n_cases} and {self.seeds}")
        if self.n_cases > MAX_CASES:
            raise StudyError(f"{self.n_cases} cases is beyond {MAX_CASES:,} (a design that size does not fit in "
                             "memory, nor its runs in a day); split it over folders")
        if self.design_seed < 0:
            raise StudyError(f"the design seed must be >= 0, got {self.design_seed}")
        bad = [m for m in self.methods if m not in METHODS]
        if bad or not self.methods:
            raise StudyError(f"unknown method(s) {bad}; known: {', '.join(METHODS)}")
        twice = sorted({m for m in self.methods if self.methods.count(m) > 1})
        if twice:
            raise StudyError(f"method(s) {', '.join(twice)} given more than once (each is judged once per row)")
        unknown = [f for f in self.flight if f not in FLIGHT_DIMENSIONS]
        if unknown or len(set(self.flight)) != len(self.flight):
            raise StudyError(f"flight dimensions {list(self.flight)}: each at most once, of {', '.join(FLIGHT_DIMENSIONS)}")
        if not (math.isfinite(self.duration) and self.duration >= 12.0):
            raise StudyError(f"a case needs at least 12 s (event at 5 s, 5 s judged), got {self.duration!r}")

    def to_json(self) -> dict:
        return {**asdict(self), "methods": list(self.methods), "flight": list(self.flight)}

    def key(self) -> str:
        """The spec's identity, stored in every row (``spec_id``): rows of another spec are never
        adopted, even when the folder's ``_study.json`` was deleted."""
        import hashlib

        return hashlib.sha256(json.dumps(self.to_json(), sort_keys=True).encode()).hexdigest()[:12]

    @classmethod
    def from_json(cls, d: dict) -> StudySpec:
        return cls(**{**d, "methods": tuple(d["methods"]), "flight": tuple(d.get("flight", ()))})


@dataclass(frozen=True)
class StudyCase:
    case_id: int
    H: float                      # m
    Vx: float                     # m/s
    health: tuple[float, ...]     # D_com, D_gas, D_pow
    mass: float | None = None     # kg (None: the paper's)
    delta_T: float = 0.0          # K
    climb_rate: float = 0.0       # m/s, held from t = 0

    def scenario(self, duration: float):

        return custom_scenario(f"study{self.case_id}", self.H, self.Vx, dict(zip(ESTIMATED, self.health)), duration,
                               mass=self.mass, delta_T=self.delta_T, climb_rate=self.climb_rate,
                               event_time=EVENT_TIME, description="envelope study case")

    def rerun_command(self, method: str, seed: int, duration: float) -> str:
        h = " ".join(f"{k}={v:.6g}" for k, v in zip(ESTIMATED, self.health))
        extra = "".join(f" --{flag} {v:.6g}" for flag, v, default in
                        (("mass", self.mass, None), ("delta-t", self.delta_T, 0.0), ("climb-rate", self.climb_rate, 0.0))
                        if v is not None and v != default)
        return (f"turboshaft case custom --altitude {self.H:.6g} --speed {self.Vx:.6g} --health {h}{extra} "
                f"--method {method} --seed {seed} --duration {duration:g}")


def design(spec: StudySpec) -> list[StudyCase]:
    """The spec's cases: ``n_cases`` points of a scrambled Sobol sequence or a Latin hypercube
    (seeded by ``design_seed``) scaled to :func:`ranges`; the same spec gives the same cases."""
    from scipy.stats import qmc

    dims = (*DIMENSIONS, *spec.flight)
    d = len(dims)
    if spec.design == "sobol":
        with warnings.catch_warnings():        # a count that is not a power of 2 is fine here
            warnings.simplefilter("ignore", UserWarning)
            u = qmc.Sobol(d=d, scramble=True, seed=spec.design_seed).random(spec.n_cases)
    else:
        u = qmc.LatinHypercube(d=d, seed=spec.design_seed).random(spec.n_cases)
    r = {**ranges(), **FLIGHT_DIMENSIONS}
    lo = np.array([r[k][0] for k in dims])
    hi = np.array([r[k][1] for k in dims])
    x = lo + u * (hi - lo)
    n = len(DIMENSIONS)
    return [StudyCase(i, float(p[0]), float(p[1]), tuple(float(v) for v in p[2:n]),
                      **{k: float(v) for k, v in zip(spec.flight, p[n:])}) for i, p in enumerate(x)]


# ---------------------------------------------------------------------------- one unit


def _model(method: str):
    """The estimator of ``method``, built once per process (workers keep theirs)."""

    return built(method)


#: the result columns of a row (NaN in a row whose case or method failed)
#: the figures of a case-study result (:func:`.cases.evaluate`) a row keeps as they are
_SCALARS = ("E1_max_pct", "full_scale_err_pct", "E2_max_pct", "SMC_r", "SMC", "HPP_r", "HPP", "response_time_s",
            "compute_us_median")
RESULT_COLUMNS = (*(f"est_{k}" for k in ESTIMATED), *(f"E1_{k}_pct" for k in ESTIMATED), *_SCALARS)


def run_unit(case: StudyCase, seed: int, methods, duration: float) -> list[dict]:
    """One (case, seed): the plant once, then every method on its frames; one row per method.
    A plant or a method that fails gives rows with NaN results and the reason in ``error``
    (a failure is a finding of the study, not the end of it)."""

    t0 = time.perf_counter()
    try:
        run, plant_error = simulate(case.scenario(duration), seed), ""
    except (TurboshaftError, ValueError) as exc:
        run, plant_error = None, f"plant: {type(exc).__name__}: {exc}"
    rows = []
    for method in methods:
        row = {"case_id": case.case_id, "method": method, "seed": seed, "H": case.H, "Vx": case.Vx,
               "mass": math.nan if case.mass is None else case.mass, "delta_T": case.delta_T,
               "climb_rate": case.climb_rate}
        row.update({k: v for k, v in zip(ESTIMATED, case.health)})
        row.update(dict.fromkeys(RESULT_COLUMNS, math.nan))
        row["error"] = plant_error
        if run is not None:
            try:
                r = evaluate(run, method, model=_model(method))
            except (TurboshaftError, ValueError) as exc:
                row["error"] = f"{method}: {type(exc).__name__}: {exc}"
            else:
                row.update({f"est_{k}": r["D_est"][k] for k in ESTIMATED})
                row.update({f"E1_{k}_pct": r["E1_pct"][k] for k in ESTIMATED})
                row.update({c: r[c] for c in _SCALARS})
        rows.append(row)
    wall = time.perf_counter() - t0
    for row in rows:
        row["unit_wall_s"] = wall
        row["worker"] = os.getpid()
    return rows


# ---------------------------------------------------------------------------- storage
def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _key(row) -> tuple[int, str, int]:
    return int(row["case_id"]), str(row["method"]), int(row["seed"])


class StudyStore:
    """A study folder: ``_study.json`` and the Parquet parts of its finished rows."""

    def __init__(self, folder: str | Path, spec: StudySpec):
        self.folder = Path(folder)
        self.spec = spec
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except (FileExistsError, NotADirectoryError):
            raise StudyError(f"{self.folder} is a file: a study is a folder; give another --out") from None
        except OSError as exc:
            raise StudyError(f"cannot make the study folder {self.folder}: {exc.strerror or exc}") from None
        meta = self.folder / SPEC_FILE
        legacy = self.folder / "study.json"          # folders written before it was hidden from readers
        if legacy.is_file() and not meta.exists():
            legacy.replace(meta)
        if meta.exists():
            try:
                stored = StudySpec.from_json(json.loads(meta.read_text()))
            except (ValueError, TypeError, KeyError, OSError) as exc:
                raise StudyError(f"{meta} is not a study spec ({exc}); use another folder") from None
            if stored != spec:
                raise StudyError(f"{self.folder} holds another study ({stored}); use another folder to run {spec}")
        else:

            with atomic_output(meta, "w") as f:
                json.dump(spec.to_json(), f, indent=1)
        numbers = [int(m.group(1)) for p in self.parts() if (m := re.fullmatch(r"part-(\d+)", p.stem))]
        self._next = 1 + max(numbers, default=-1)

    def parts(self) -> list[Path]:
        return sorted(self.folder.glob("part-*.parquet"))

    def table(self):
        """Every stored row (a pyarrow Table), or None before the first part."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        tables = []
        for p in self.parts():
            try:
                tables.append(pq.read_table(p))
            except (OSError, pa.ArrowInvalid) as exc:
                raise StudyError(f"damaged part {p}: {exc}; delete it and resume to run its rows again") from None
            bad = [c for c, kind in (("case_id", pa.types.is_integer), ("seed", pa.types.is_integer),
                                     ("method", pa.types.is_string)) if c not in tables[-1].column_names
                   or not kind(tables[-1].schema.field(c).type)]
            if bad:
                raise StudyError(f"part {p} is not a study part (its {', '.join(bad)} missing or of another type); "
                                 "delete it and resume")
        if not tables:
            return None
        try:
            t = pa.concat_tables(tables, promote_options="default")
        except (pa.ArrowInvalid, pa.ArrowTypeError) as exc:
            raise StudyError(f"the parts of {self.folder} do not join ({exc}); one is not this study's") from None
        if "spec_id" in t.column_names:
            other = sorted({k for k in t.column("spec_id").to_pylist() if k is not None and k != self.spec.key()})
            if other:
                raise StudyError(f"{self.folder} holds rows of another study (spec {', '.join(other)}, this one "
                                 f"{self.spec.key()}); use another folder")
        return t

    def rows(self) -> list[dict]:
        """Every stored row once: a key (case, method, seed) stored twice (two processes that
        raced before the lock, a copied part) counts once, its first copy."""
        t = self.table()
        seen, out = set(), []
        for r in (t.to_pylist() if t is not None else []):
            k = _key(r)
            if k not in seen:
                seen.add(k)
                out.append(r)
        return out

    @contextmanager
    def lock(self):
        """One study process per folder at a time: ``_lock`` holds the owner's pid (a lock whose
        process is gone is taken over); another live owner is refused, naming it."""
        path = self.folder / "_lock"
        for _ in range(2):
            try:
                fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                try:
                    pid = int(path.read_text().strip() or 0)
                except (OSError, ValueError):
                    pid = 0
                if pid and pid != os.getpid() and _alive(pid):
                    raise StudyError(f"{self.folder} is in use by the study of process {pid} (lock {path}); wait for "
                                     "it to end or use another folder") from None
                path.unlink(missing_ok=True)             # its owner is gone: a stale lock
                continue
            with os.fdopen(fd, "w") as f:
                f.write(str(os.getpid()))
            break
        else:
            raise StudyError(f"cannot take the lock {path}")
        try:
            yield
        finally:
            try:
                if path.read_text().strip() == str(os.getpid()):
                    path.unlink()
            except OSError:
                pass

    def done(self) -> set[tuple[int, str, int]]:
        t = self.table()
        if t is None:
            return set()
        return set(zip(t.column("case_id").to_pylist(), t.column("method").to_pylist(), t.column("seed").to_pylist()))

    def write(self, rows: list[dict]) -> Path | None:
        """Write a batch of rows as the next part (atomically: a part is whole or absent)."""
        if not rows:
            return None
        import pyarrow as pa
        import pyarrow.parquet as pq


        path = self.folder / f"part-{self._next:05d}.parquet"
        self._next += 1
        with atomic_output(path, "wb") as f:
            pq.write_table(pa.Table.from_pylist(rows), f)
        return path


# ---------------------------------------------------------------------------- running
@dataclass
class StudyOutcome:
    folder: Path
    ran_units: int
    ran_rows: int
    skipped_rows: int
    wall_s: float
    executor: str
    rows: list[dict] = field(default_factory=list)     # every row of the study (stored ones too)


def pending_units(spec: StudySpec, done: set) -> list[tuple[StudyCase, int]]:
    """The (case, seed) units with at least one row missing."""
    return [(c, s) for c in design(spec) for s in range(spec.seeds)
            if any((c.case_id, m, s) not in done for m in spec.methods)]


def run_study(spec: StudySpec, folder: str | Path, executor=None, log=print, batch_rows: int = 40,
              batch_seconds: float = 20.0, on_rows=None) -> StudyOutcome:
    """Run the rows of ``spec`` that ``folder`` does not hold yet on ``executor`` (default:
    a :class:`~.executor.LocalDaskExecutor` on this machine's cores); rows are written in
    batches of ``batch_rows`` or every ``batch_seconds``, and at the end — also when
    interrupted, so a resumed study reruns only what was not finished. ``on_rows(rows)`` is
    called after each unit (tests use it). One study process per folder (:meth:`StudyStore.lock`)."""
    store = StudyStore(folder, spec)
    with store.lock():
        return _run_locked(spec, store, executor, log, batch_rows, batch_seconds, on_rows)


def _run_locked(spec, store, executor, log, batch_rows, batch_seconds, on_rows) -> StudyOutcome:
    from turboshaft.parallel.executor import LocalDaskExecutor
    from turboshaft.parallel.progress import Progress

    done = store.done()
    units = pending_units(spec, done)
    total_rows = spec.n_cases * spec.seeds * len(spec.methods)
    log(f"study {store.folder}: {spec.n_cases} cases x {len(spec.methods)} methods x {spec.seeds} seeds = "
        f"{total_rows} rows; {len(done)} stored, {len(units)} units to run")
    t0 = time.monotonic()
    ran_rows = 0
    name = "none"
    if units:
        # baselines are trained (or found in the cache) here once, not by every worker at once

        for m in spec.methods:
            build(m, log=log)
        own = executor is None
        executor = executor or LocalDaskExecutor(log=log)
        name = executor.describe()
        buffer: list[dict] = []
        spec_id = spec.key()
        last_write = time.monotonic()
        progress = Progress(len(units), "study", log=log, every=5.0, unit="units")
        try:
            for rows in executor.map_unordered(run_unit, [(c, s, spec.methods, spec.duration) for c, s in units]):
                new = [{**r, "spec_id": spec_id} for r in rows if _key(r) not in done]
                buffer += new
                done.update(_key(r) for r in new)
                ran_rows += len(new)
                progress.advance()
                if on_rows is not None:
                    on_rows(new)
                if len(buffer) >= batch_rows or time.monotonic() - last_write > batch_seconds:
                    store.write(buffer)
                    buffer, last_write = [], time.monotonic()
        finally:
            store.write(buffer)
            if own:
                executor.close()
        progress.done()
    rows = store.rows()
    return StudyOutcome(store.folder, len(units), ran_rows, len(done) - ran_rows, time.monotonic() - t0, name, rows)
