"""A real engine's recorded flight through the adaptive model (``turboshaft estimate``).

A data recorder writes its own column names in its own units at its own rate. A *column map*
(TOML) names, for the time and for each channel of the contract (:mod:`turboshaft.signals`),
the column that holds it and its unit::

    time = { column = "Time", unit = "s" }
    [channels]
    H   = { column = "ALT",  unit = "ft" }
    Vx  = { column = "TAS",  unit = "kt" }
    Ng  = { column = "NG",   unit = "%" }
    T45 = { column = "MGT",  unit = "degC" }
    ...

Units are converted to SI once, here, by one table (:data:`UNITS`); a unit the table does not
know, or one of another quantity (a pressure in ``ft``), is refused, naming the ones it knows.
The frames are put on the contract's period (:data:`~turboshaft.signals.FRAME_DT`) by linear
interpolation between recorded samples; where the recording has a gap (samples further apart
than :data:`GAP_FACTOR` × its median period) no frame is made and the gap is said. Every frame
then goes through :class:`~turboshaft.adaptive.AdaptiveModel` as the slave's would, and its
estimates, SMC and HPP come out with the flags: outside the trained envelope, refused (the
reason), held (a sensor fault suspected), the sensors found faulty.

Reading a file is :func:`read_table` (CSV here; Parquet through ``pyarrow``, imported only for
a Parquet file); everything else works on columns already read, so a caller with its own
reader (a database, a bag) passes a mapping of arrays.
"""

from __future__ import annotations

import csv
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from turboshaft.engine import units as us
from turboshaft.errors import MeasurementError
from turboshaft.signals import CHANNELS, ESTIMATED, FRAME_DT, OPTIONAL
from turboshaft.signals import UNITS as CHANNEL_UNITS


class RecordedDataError(ValueError):
    """A recorded flight or its column map that cannot be read as asked (said why)."""


#: unit -> (quantity, scale, offset): SI = value * scale + offset. Quantities: the SI unit.
UNITS: dict[str, tuple[str, float, float]] = {
    # time
    "s": ("s", 1.0, 0.0), "ms": ("s", 1e-3, 0.0), "min": ("s", 60.0, 0.0), "h": ("s", 3600.0, 0.0),
    # length (altitude)
    "m": ("m", 1.0, 0.0), "km": ("m", 1e3, 0.0), "ft": ("m", 0.3048, 0.0),
    # speed
    "m/s": ("m/s", 1.0, 0.0), "km/h": ("m/s", 1.0 / 3.6, 0.0), "kt": ("m/s", 1852.0 / 3600.0, 0.0),
    "ft/s": ("m/s", 0.3048, 0.0), "mph": ("m/s", 0.44704, 0.0),
    # spool speeds: percent of rated, or a fraction of it
    "%": ("%", 1.0, 0.0), "fraction": ("%", 100.0, 0.0),
    # pressure
    "Pa": ("Pa", 1.0, 0.0), "hPa": ("Pa", 100.0, 0.0), "mbar": ("Pa", 100.0, 0.0), "kPa": ("Pa", 1e3, 0.0),
    "bar": ("Pa", 1e5, 0.0), "MPa": ("Pa", 1e6, 0.0), "psi": ("Pa", us.PSI, 0.0), "psia": ("Pa", us.PSI, 0.0),
    "inHg": ("Pa", 3386.389, 0.0),
    # temperature
    "K": ("K", 1.0, 0.0), "degC": ("K", 1.0, 273.15), "degF": ("K", us.RANKINE, 459.67 * us.RANKINE),
    "degR": ("K", us.RANKINE, 0.0),
    # mass flow (the metered fuel)
    "kg/s": ("kg/s", 1.0, 0.0), "kg/h": ("kg/s", 1.0 / 3600.0, 0.0), "lb/s": ("kg/s", us.LBM, 0.0),
    "lb/h": ("kg/s", us.LB_PER_HR, 0.0), "pph": ("kg/s", us.LB_PER_HR, 0.0),
    # torque
    "N m": ("N m", 1.0, 0.0), "kN m": ("N m", 1e3, 0.0), "ft lbf": ("N m", us.FT_LBF, 0.0),
    "in lbf": ("N m", us.FT_LBF / 12.0, 0.0),
}
#: the SI unit of the time column and of each channel (the contract's spelling of percent)
QUANTITY = {"time": "s", **{c: CHANNEL_UNITS[c] for c in CHANNELS}}
#: samples further apart than this many median periods are a gap: no frame is made inside it
GAP_FACTOR = 2.5


@dataclass(frozen=True)
class Column:
    """Where a quantity is in the recording: its ``column`` name and ``unit`` (a key of :data:`UNITS`)."""

    column: str
    unit: str

    def to_si(self, values: np.ndarray) -> np.ndarray:
        _q, scale, offset = UNITS[self.unit]
        return values * scale + offset


@dataclass(frozen=True)
class ColumnMap:
    """The time column and a :class:`Column` for each channel of the contract (those of
    :data:`~turboshaft.signals.OPTIONAL` where the recorder has them)."""

    time: Column
    channels: dict[str, Column]

    @classmethod
    def load(cls, path: str | Path) -> ColumnMap:
        """Read and check a column map file (TOML); :class:`RecordedDataError` says what is wrong."""
        try:
            with open(path, "rb") as f:
                raw = tomllib.load(f)
        except OSError as exc:
            raise RecordedDataError(f"cannot read the column map {path}: {exc.strerror or exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise RecordedDataError(f"the column map {path} is not valid TOML: {exc}") from None
        return cls.from_dict(raw, str(path))

    @classmethod
    def from_dict(cls, raw: Mapping, where: str = "the column map") -> ColumnMap:
        extra = set(raw) - {"time", "channels"}
        if extra:
            raise RecordedDataError(f"{where}: unknown key(s) {sorted(extra)} (it holds time and [channels])")
        if "time" not in raw:
            raise RecordedDataError(f"{where}: no time = {{ column = ..., unit = \"s\" }}")
        chans = raw.get("channels", {})
        if not isinstance(chans, Mapping):
            raise RecordedDataError(f"{where}: [channels] must be a table of channel = {{ column, unit }}")
        unknown = set(chans) - set(CHANNELS)
        if unknown:
            raise RecordedDataError(f"{where}: {sorted(unknown)} are no channels of the contract "
                                    f"({', '.join(CHANNELS)})")
        missing = [c for c in CHANNELS if c not in chans and c not in OPTIONAL]
        if missing:
            raise RecordedDataError(f"{where}: no column for {', '.join(missing)}: the adaptive model reads every "
                                    f"channel of the contract ({', '.join(CHANNELS)}; {', '.join(OPTIONAL)} may be "
                                    "left out)")
        return cls(_column("time", raw["time"], where), {c: _column(c, chans[c], where) for c in CHANNELS if c in chans})


def _column(name: str, spec, where: str) -> Column:
    if not isinstance(spec, Mapping) or set(spec) != {"column", "unit"}:
        raise RecordedDataError(f"{where}: {name} must be {{ column = \"NAME\", unit = \"UNIT\" }}, got {spec!r}")
    col, unit = spec["column"], spec["unit"]
    if not isinstance(col, str) or not col:
        raise RecordedDataError(f"{where}: {name}'s column must be a name, got {col!r}")
    want = QUANTITY[name]
    if unit not in UNITS:
        known = [u for u, (q, *_r) in UNITS.items() if q == want]
        raise RecordedDataError(f"{where}: {name}: unknown unit {unit!r}; known for {name}: {', '.join(known)}")
    if UNITS[unit][0] != want:
        known = [u for u, (q, *_r) in UNITS.items() if q == want]
        raise RecordedDataError(f"{where}: {name} in {unit!r} is not a {want} quantity; give one of {', '.join(known)}")
    return Column(col, unit)


def read_table(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a CSV file (a header row, then numbers; an empty cell is NaN) or, by its
    ``.parquet`` suffix, a Parquet file (needs ``pyarrow``), as float arrays by name. Columns
    that are not numbers are kept out (a timestamp string, a flag) unless a map asks for them."""
    path = Path(path)
    if not path.is_file():
        raise RecordedDataError(f"no file {path}")
    if path.suffix.lower() in (".parquet", ".pq"):
        return _read_parquet(path)
    with open(path, newline="", encoding="utf-8-sig") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise RecordedDataError(f"{path} is empty") from None
        rows = [r for r in reader if r]
    if len(set(header)) != len(header):
        raise RecordedDataError(f"{path}: a column name appears twice in its header")
    out = {}
    for j, name in enumerate(header):
        try:
            out[name.strip()] = np.array([float(r[j]) if j < len(r) and r[j].strip() else math.nan for r in rows])
        except ValueError:
            continue                           # not a number column; refused by name if the map asks for it
    return out


def _read_parquet(path: Path) -> dict[str, np.ndarray]:
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise RecordedDataError(f"{path}: reading Parquet needs pyarrow (pip install pyarrow; make installs it)") \
            from None
    try:
        table = pq.read_table(path)
    except Exception as exc:                   # pyarrow's own error types: a damaged or foreign file
        raise RecordedDataError(f"{path} cannot be read as Parquet: {exc}") from None
    out = {}
    for name in table.column_names:
        try:
            out[name] = np.asarray(table.column(name).to_numpy(zero_copy_only=False), dtype=float)
        except (TypeError, ValueError):
            continue
    return out


@dataclass
class Frames:
    """The recording on the contract's period: ``t`` [s] from the first sample, ``x`` (n, channels)
    in SI, the recorded median period [s] and the gaps (from, to) [s] where no frame was made."""

    t: np.ndarray
    x: np.ndarray
    period: float
    gaps: list[tuple[float, float]] = field(default_factory=list)
    resampled: bool = False


def frames(table: Mapping[str, np.ndarray], cmap: ColumnMap, dt: float = FRAME_DT) -> Frames:
    """The columns of a recording, converted to SI and put on frames ``dt`` apart (see the module)."""
    def col(c: Column, what: str) -> np.ndarray:
        if c.column not in table:
            numbers = ", ".join(sorted(table)[:20])
            raise RecordedDataError(f"{what}: no number column {c.column!r} in the recording (it has {numbers})")
        return c.to_si(np.asarray(table[c.column], dtype=float))

    t = col(cmap.time, "time")
    # a channel the recorder did not have (OPTIONAL): no reading in any frame
    x = np.column_stack([col(cmap.channels[ch], ch) if ch in cmap.channels else np.full(len(t), np.nan)
                         for ch in CHANNELS])
    if len(t) < 2:
        raise RecordedDataError(f"the recording has {len(t)} sample(s): at least two are needed")
    if not np.all(np.isfinite(t)):
        raise RecordedDataError("the time column has empty or non-finite cells")
    step = np.diff(t)
    if np.any(step <= 0.0):
        k = int(np.argmax(step <= 0.0))
        raise RecordedDataError(f"the time column does not increase at row {k + 2} ({t[k]:g} s then {t[k + 1]:g} s)")
    period = float(np.median(step))
    t = t - t[0]
    gap_at = np.flatnonzero(step > GAP_FACTOR * period)
    gaps = [(float(t[k]), float(t[k + 1])) for k in gap_at]
    if abs(period - dt) <= 1e-6 * dt and not gaps:
        return Frames(t, x, period, gaps, resampled=False)
    grid = np.arange(0.0, t[-1] + 1e-9 * dt, dt)
    keep = np.ones(len(grid), dtype=bool)
    for a, b in gaps:
        keep &= ~((grid > a) & (grid < b))
    grid = grid[keep]
    xs = np.column_stack([np.interp(grid, t, x[:, j]) for j in range(x.shape[1])])
    return Frames(grid, xs, period, gaps, resampled=True)


#: the columns :func:`estimate` writes, each with its unit in the name
OUTPUT_COLUMNS = ("t_s", *ESTIMATED, "SMC", "HPP_W", "in_envelope", "refused", "held", "sensor_faults", "note")


def estimate(fr: Frames, model, progress=None) -> list[dict]:
    """Every frame of ``fr`` through ``model`` (an :class:`~turboshaft.adaptive.AdaptiveModel`),
    one row per frame (:data:`OUTPUT_COLUMNS`): the estimates, the onboard model's SMC [1] and
    HPP [W], and the flags. A refused frame holds the last estimate (NaN before the first good
    one) and gives its reason; the frame after a gap says so. ``progress(done, total)`` is called
    every 200 frames."""
    rows, gap_ends = [], {b for _a, b in fr.gaps}
    nan = math.nan
    for i, (t, x) in enumerate(zip(fr.t, fr.x)):
        note = ""
        if i and any(fr.t[i - 1] < g <= t for g in gap_ends):
            note = f"after a gap of {t - fr.t[i - 1]:.2f} s"
        try:
            r, refused = model.update(dict(zip(CHANNELS, x))), ""
        except MeasurementError as exc:
            r, refused = model.held(str(exc)), str(exc)
        row = {"t_s": float(t)}
        if r is None:
            row.update({n: nan for n in ESTIMATED}, SMC=nan, HPP_W=nan, in_envelope=False, held=False,
                       sensor_faults="")
        else:
            row.update({n: r.health[n] for n in ESTIMATED}, SMC=r.SMC, HPP_W=r.HPP,
                       in_envelope=bool(r.in_envelope and not refused), held=bool(r.held),
                       sensor_faults="; ".join(st.describe(ch) for ch, st in r.sensors.items() if st.level))
        row.update(refused=refused, note=note)
        rows.append(row)
        if progress is not None and (i + 1) % 200 == 0:
            progress(i + 1, len(fr.t))
    return rows
