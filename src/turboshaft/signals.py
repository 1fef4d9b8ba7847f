"""The signal contract: what the host measures, what the slave estimates, and the envelope
both work in — defined once; every other module (plant, sensors, estimators, ROS conversions,
training, studies) imports it.

Channels are the paper's PS choice (section 3.2): H [m], Vx [m/s], Ng [%], Np [%], p3 [Pa],
p44 [Pa], T44 [K], T45 [K] (:data:`PAPER_INPUTS`, what the paper's estimators read), and the
engine inlet total temperature T2 [K], which a real T700's control measures (its HMU schedules
on T2) and without which no estimator can tell a hot day from a deteriorated engine: H is
measured, the day's temperature is not; and the compressor outlet total temperature T3 [K], one of
the paper's candidate measurable variables (section 3.2), which carries the day too (T3 is T2
times the compressor's temperature ratio): with it the window bound on the day halves and the E1
floor of the paper's nine points falls from 1.29 / 2.34 % (mean / worst) to 0.70 / 1.08 % (issue
20, :mod:`turboshaft.studies.information`); and the metered fuel flow Wf [kg/s], which the engine
control knows (its HMU meters it; NASA's ProDiMES counts Wf among an engine's gas-path sensors):
no estimator reads it, the sensor validation does — beside the gas path it gives the parity space
a third dimension and parts sensors that share a direction without it (issue 35,
:mod:`turboshaft.studies.detectability`; its 0.5 % of reading is an assumption, as the others');
a second Ng pickup, Ng2 [%] (without it no test tells a biased Ng from a deterioration:
:mod:`turboshaft.sensor_pairs`); and the power turbine's torque [N m] (the T700's load-share torque
sensor, TM-100991 pdf p. 19; 1 % of reading assumed): the three :data:`VALIDATION_ONLY`.
Each row says its unit, the engine-state attribute it reads (the
paper's T44 and T45 are the power-turbine inlet and outlet), its sensor noise (standard
deviation; pressures as a fraction of the reading — of the order of flight-test
instrumentation, an assumption: the paper only says "white noise"), what a working sensor can
read at all, and its field in ``turboshaft_interfaces/msg/EngineMeasurements``. Adding a sensor
is a row here, a field in the .msg, nothing else.

A frame of the channels travels as :class:`Measurements`: read by name (a read-only mapping)
or as an array in CHANNELS order, built from a mapping, an array or an engine state. Building
one checks its shape and channel names (a :class:`~turboshaft.errors.MeasurementError`
otherwise); whether its values are usable (finite, physically possible) is the adaptive
model's check, so that a faulty frame can still be carried, logged and refused there.
"""

from __future__ import annotations

import functools
import math
import operator
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from turboshaft.engine.health import PAPER_NAMES
from turboshaft.errors import MeasurementError


@dataclass(frozen=True)
class Channel:
    name: str
    unit: str
    state_attr: str                      # attribute of engine.stations.EngineState it measures
    noise: float                         # default sensor noise, standard deviation
    relative: bool                       # noise as a fraction of the reading
    physical_range: tuple[float, float]  # what a working sensor can read at all (an input fault beyond)
    msg_field: str                       # field of EngineMeasurements
    optional: bool = False               # a recording may lack it: read as no reading (the validation says so)
    backs: str = ""                      # a second sensor of this channel's quantity (read by the validation only)
    validation_only: bool = False        # read by the sensor validation alone, by no estimator


CHANNEL_TABLE = (
    Channel("H", "m", "H", 0.5, False, (-500.0, 9000.0), "altitude"),
    Channel("Vx", "m/s", "Vx", 0.1, False, (-20.0, 120.0), "forward_speed"),
    Channel("Ng", "%", "Ng", 0.02, False, (1.0, 130.0), "ng_pct"),
    Channel("Np", "%", "Np", 0.02, False, (1.0, 150.0), "np_pct"),
    Channel("p3", "Pa", "p3", 0.001, True, (5e3, 5e6), "p3"),
    Channel("p44", "Pa", "p44", 0.001, True, (5e3, 2e6), "p44"),
    Channel("T44", "K", "T44", 1.0, False, (150.0, 2000.0), "t44"),
    Channel("T45", "K", "T45", 1.0, False, (150.0, 2000.0), "t45"),
    Channel("T2", "K", "T2", 1.0, False, (150.0, 400.0), "t2"),
    Channel("T3", "K", "T3", 1.0, False, (150.0, 1500.0), "t3"),
    Channel("Wf", "kg/s", "Wf", 0.005, True, (1e-4, 1.0), "wf", optional=True, validation_only=True),
    Channel("Ng2", "%", "Ng", 0.02, False, (1.0, 130.0), "ng2_pct", optional=True, backs="Ng", validation_only=True),
    Channel("torque", "N m", "torque", 0.01, True, (1.0, 5000.0), "torque", optional=True, validation_only=True),
)
CHANNELS = tuple(c.name for c in CHANNEL_TABLE)
#: the paper's eight inputs (its PS choice, section 3.2): what the paper's estimators are trained on
PAPER_INPUTS = ("H", "Vx", "Ng", "Np", "p3", "p44", "T44", "T45")
#: channels a frame had before T2: their noise from the seed's stream as ever (sensors.py)
LEGACY_CHANNELS = len(PAPER_INPUTS)
BY_NAME = {c.name: c for c in CHANNEL_TABLE}
UNITS = {c.name: c.unit for c in CHANNEL_TABLE}
DEFAULT_NOISE = {c.name: c.noise for c in CHANNEL_TABLE}
RELATIVE = tuple(c.name for c in CHANNEL_TABLE if c.relative)
PHYSICAL_RANGE = {c.name: c.physical_range for c in CHANNEL_TABLE}
MSG_FIELD = {c.name: c.msg_field for c in CHANNEL_TABLE}
#: the channels a recorded flight may lack (its frames then carry no reading of them)
OPTIONAL = tuple(c.name for c in CHANNEL_TABLE if c.optional)
#: each channel with a second sensor of its quantity: the channel -> its second (the validation
#: compares the two; no estimator reads the second, which stands in when the first is found faulty)
SECOND = {c.backs: c.name for c in CHANNEL_TABLE if c.backs}
VALIDATION_ONLY = frozenset(c.name for c in CHANNEL_TABLE if c.validation_only)  # one left out: no estimate moves
#: the gas-path measurements of the paper's eight (the flight condition and the spool speeds are the rest)
GAS_CHANNELS = ("p3", "p44", "T44", "T45")
#: the gas-path channels a model-based estimator compares with its onboard model (the tracking
#: gain's residuals, the EKF's measurements, the onboard model's fuel match): the paper's four and T3
RESIDUAL_CHANNELS = (*GAS_CHANNELS, "T3")

#: one frame [s]: the host plant steps, measures and publishes every FRAME_DT (the paper's 50 ms)
FRAME_DT = 0.05
#: the estimated deteriorations, in this order everywhere (the paper's y = [D_com D_gas D_pow])
ESTIMATED = PAPER_NAMES
#: a Health's (or any record's) values of :data:`ESTIMATED`, as one tuple
ESTIMATED_OF = operator.attrgetter(*ESTIMATED)
#: the training envelope of the paper (section 3.4): H [m], Vx [m/s]
ENVELOPE = {"H": (0.0, 1000.0), "Vx": (0.0, 50.0)}
#: how far outside ENVELOPE a flight condition still counts as inside: H [m], Vx [m/s]
ENVELOPE_MARGIN = {"H": 50.0, "Vx": 2.5}
#: full scale of the deteriorations in the training grid (section 3.4: 0 .. 0.03)
FULL_SCALE = 0.03
#: the onboard model's health is kept within +-this even when an estimator extrapolates
HEALTH_CLIP = 0.15
#: the deteriorations the estimators are trained on (section 3.4: D_com, D_gas 0 .. -FULL_SCALE,
#: D_pow 0 .. +FULL_SCALE); an estimate further than HEALTH_MARGIN outside them is flagged as
#: outside the envelope (estimated still: a real engine can deteriorate beyond a training set)
HEALTH_ENVELOPE = {"D_com": (-FULL_SCALE, 0.0), "D_gas": (-FULL_SCALE, 0.0), "D_pow": (0.0, FULL_SCALE)}
#: half the trained range: start-up transients and the noise of a fresh estimate stay inside
HEALTH_MARGIN = 0.5 * FULL_SCALE


def health_outside(health: Mapping[str, float]) -> list[str]:
    """What of an estimate (D_com, D_gas, D_pow) lies beyond :data:`HEALTH_ENVELOPE` by more than
    :data:`HEALTH_MARGIN` (empty inside)."""
    return [f"{n} = {health[n]:+.4f} estimated (trained {lo:+g}..{hi:+g}): beyond what the estimator was built for"
            for n, (lo, hi) in HEALTH_ENVELOPE.items()
            if n in health and not lo - HEALTH_MARGIN <= health[n] <= hi + HEALTH_MARGIN]


def noise_sd(channel: str, value: float, noise: dict | None = None) -> float:
    """Standard deviation of the sensor noise of ``channel`` at reading ``value`` (its unit)."""
    sd = (noise or DEFAULT_NOISE)[channel]
    return sd * abs(value) if channel in RELATIVE else sd


def noise_levels(channels: tuple[str, ...], noise: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Each of ``channels``' noise level of ``noise`` (None: the default) and whether it is
    relative to the reading: what :func:`noise_sds` takes, for a caller to keep."""
    if noise is None:
        return _default_levels(tuple(channels))
    return np.array([noise[c] for c in channels]), np.array([c in RELATIVE for c in channels])


@functools.lru_cache(maxsize=64)
def _default_levels(channels: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    return noise_levels(channels, DEFAULT_NOISE)


def noise_sds(channels: tuple[str, ...], values: np.ndarray, levels: tuple | None = None) -> np.ndarray:
    """:func:`noise_sd` of each of ``channels`` at ``values`` (their units) as one array (what a
    filter's R is built from every frame); ``levels``: :func:`noise_levels`' (None: the
    default noise's)."""
    sd, relative = levels if levels is not None else _default_levels(tuple(channels))
    return np.where(relative, sd * np.abs(values), sd)


#: pairs of channels a running engine keeps in order, (higher, lower, why): the compressor heats
#: the air it compresses, each turbine expands and cools the gas (a frame that breaks one has a
#: sensor fault, whatever the health: no deterioration within +-LIMIT comes near reversing one)
ORDERED = (("T3", "T2", "the compressor heats the air it compresses"),
           ("p3", "p44", "the gas-generator turbine expands the gas"),
           ("T44", "T45", "the power turbine expands and cools the gas"))
_ORDERED = tuple((CHANNELS.index(hi), CHANNELS.index(lo), hi, lo, why) for hi, lo, why in ORDERED)


_RANGES = tuple(PHYSICAL_RANGE[c] for c in CHANNELS)
#: the engine-state attributes the channels measure, read at once
_STATE_ATTRS = operator.attrgetter(*(c.state_attr for c in CHANNEL_TABLE))
_OPTIONAL = tuple(c in OPTIONAL for c in CHANNELS)


def physical_fault(x) -> str | None:
    """None, or what is physically impossible in a frame (CHANNELS order): a channel beyond what
    a working sensor reads, or two channels out of the order a running engine keeps (:data:`ORDERED`).
    An :data:`OPTIONAL` channel without a reading (NaN) is no fault here."""
    v = x.tolist() if isinstance(x, np.ndarray) else [float(a) for a in x]      # plain floats: 2.5x faster here
    if all(lo <= a <= hi or (o and a != a) for a, (lo, hi), o in zip(v, _RANGES, _OPTIONAL)) \
            and all(v[i] > v[j] for i, j, *_ in _ORDERED):
        return None
    bad = [f"{c} = {v:.6g} (a working sensor reads {lo:g} to {hi:g})"
           for c, v in zip(CHANNELS, x) for lo, hi in [PHYSICAL_RANGE[c]]
           if not (lo <= v <= hi or (c in OPTIONAL and math.isnan(v)))]
    bad += [f"{hi} = {x[i]:.6g} {UNITS[hi]} is not above {lo} = {x[j]:.6g} {UNITS[lo]} ({why})"
            for i, j, hi, lo, why in _ORDERED if not x[i] > x[j]]
    return "; ".join(bad) if bad else None


def in_flight_envelope(H: float, Vx: float) -> bool:
    """The flight condition within the paper's envelope and its margins."""
    return (ENVELOPE["H"][0] - ENVELOPE_MARGIN["H"] <= H <= ENVELOPE["H"][1] + ENVELOPE_MARGIN["H"]
            and ENVELOPE["Vx"][0] - ENVELOPE_MARGIN["Vx"] <= Vx <= ENVELOPE["Vx"][1] + ENVELOPE_MARGIN["Vx"])


class Measurements(Mapping):
    """One frame of the channels (each in its unit of CHANNEL_TABLE), immutable.

    ``Measurements(x)`` takes the values in CHANNELS order; :meth:`from_mapping` takes them by
    name; :meth:`of_state` reads them from an engine state (the truth, before the sensors).
    """

    __slots__ = ("_x",)

    def __init__(self, values):
        try:
            x = np.array(values, dtype=float)
        except (TypeError, ValueError):
            raise MeasurementError(f"a measurement frame is {len(CHANNELS)} numbers ({', '.join(CHANNELS)}), "
                                   f"got {values!r}") from None
        if x.shape != (len(CHANNELS),):
            raise MeasurementError(f"a measurement frame is {len(CHANNELS)} values ({', '.join(CHANNELS)}), "
                                   f"got shape {x.shape}")
        x.flags.writeable = False
        self._x = x

    @classmethod
    def from_mapping(cls, m: Mapping) -> Measurements:
        """From a mapping of channel name to value: every channel, no other key."""
        if isinstance(m, Measurements):
            return m
        if not isinstance(m, Mapping):
            raise MeasurementError(f"a measurement frame is a mapping of {', '.join(CHANNELS)}, "
                                   f"got {type(m).__name__}")
        missing = [c for c in CHANNELS if c not in m and c not in OPTIONAL]
        extra = [c for c in m if c not in BY_NAME]
        if missing or extra:
            raise MeasurementError(f"measurement frame has missing {missing} / unexpected {extra} channels; "
                                   f"expected {', '.join(CHANNELS)} ({', '.join(OPTIONAL)} may be left out)")
        x = np.empty(len(CHANNELS))
        for i, c in enumerate(CHANNELS):
            try:
                x[i] = float(m[c]) if c in m else math.nan           # an optional channel left out: no reading
            except (TypeError, ValueError):
                raise MeasurementError(f"measurement {c} is not a number: {m[c]!r}") from None
        return cls(x)

    @classmethod
    def of_state(cls, state) -> Measurements:
        """The true values of the channels in an engine state (``engine.stations.EngineState``)."""
        return cls.wrap(np.array(_STATE_ATTRS(state), dtype=float))

    @classmethod
    def wrap(cls, x: np.ndarray) -> Measurements:
        """A frame of ``x``, a float64 array of the channels (CHANNELS order) that the caller
        gives away: made read-only and kept, not copied nor checked (the per-frame path of the
        host's sensors; :class:`Measurements` itself checks and copies)."""
        if x.dtype != np.float64 or x.shape != (len(CHANNELS),):
            raise MeasurementError(f"a measurement frame is {len(CHANNELS)} float values, got {x.dtype} {x.shape}")
        m = cls.__new__(cls)
        x.flags.writeable = False
        m._x = x
        return m

    def as_array(self) -> np.ndarray:
        """The values in CHANNELS order (a read-only array)."""
        return self._x

    def as_dict(self) -> dict[str, float]:
        return dict(zip(CHANNELS, map(float, self._x)))

    def replace(self, **values: float) -> Measurements:
        """A copy with some channels changed (e.g. a fault injected)."""
        unknown = [k for k in values if k not in BY_NAME]
        if unknown:
            raise MeasurementError(f"unknown channel(s) {unknown}; channels: {', '.join(CHANNELS)}")
        x = self._x.copy()
        for k, v in values.items():
            x[CHANNELS.index(k)] = v
        return Measurements(x)

    def __getitem__(self, name: str) -> float:
        try:
            return float(self._x[_INDEX[name]])
        except KeyError:
            raise KeyError(f"no channel {name!r}; channels: {', '.join(CHANNELS)}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(CHANNELS)

    def __len__(self) -> int:
        return len(CHANNELS)

    def __eq__(self, other) -> bool:
        if isinstance(other, Measurements):
            return bool(np.array_equal(self._x, other._x, equal_nan=True))
        return NotImplemented if not isinstance(other, Mapping) else dict(self) == dict(other)

    __hash__ = None

    def __repr__(self) -> str:
        body = ", ".join(f"{c}={v:.6g}" if math.isfinite(v) else f"{c}={v}" for c, v in zip(CHANNELS, self._x))
        return f"Measurements({body})"


_INDEX = {c: i for i, c in enumerate(CHANNELS)}


def measured(state) -> Measurements:
    """The true values of the channels in an engine state (before the sensors)."""
    return Measurements.of_state(state)
