"""The signal contract: what the host measures, what the slave estimates, and the envelope
both work in — defined once; every other module (plant, sensors, estimators, ROS conversions,
experiments) imports it.

Channels are the paper's PS choice (section 3.2): H [m], Vx [m/s], Ng [%], Np [%], p3 [Pa],
p44 [Pa], T44 [K], T45 [K]. Each row says its unit, the engine-state attribute it reads (the
paper's T44 and T45 are the power-turbine inlet and outlet), its sensor noise (standard
deviation; pressures as a fraction of the reading — of the order of flight-test
instrumentation, an assumption: the paper only says "white noise"), what a working sensor can
read at all, and its field in ``turboshaft_interfaces/msg/EngineMeasurements``. Adding a sensor
is a row here, a field in the .msg, nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

from turboshaft.engine.health import PAPER_NAMES


@dataclass(frozen=True)
class Channel:
    name: str
    unit: str
    state_attr: str                      # attribute of engine.stations.EngineState it measures
    noise: float                         # default sensor noise, standard deviation
    relative: bool                       # noise as a fraction of the reading
    physical_range: tuple[float, float]  # what a working sensor can read at all (an input fault beyond)
    msg_field: str                       # field of EngineMeasurements


CHANNEL_TABLE = (
    Channel("H", "m", "H", 0.5, False, (-500.0, 9000.0), "altitude"),
    Channel("Vx", "m/s", "Vx", 0.1, False, (-20.0, 120.0), "forward_speed"),
    Channel("Ng", "%", "Ng", 0.02, False, (1.0, 130.0), "ng_pct"),
    Channel("Np", "%", "Np", 0.02, False, (1.0, 150.0), "np_pct"),
    Channel("p3", "Pa", "p3", 0.001, True, (5e3, 5e6), "p3"),
    Channel("p44", "Pa", "p44", 0.001, True, (5e3, 2e6), "p44"),
    Channel("T44", "K", "T44", 1.0, False, (150.0, 2000.0), "t44"),
    Channel("T45", "K", "T45", 1.0, False, (150.0, 2000.0), "t45"),
)
CHANNELS = tuple(c.name for c in CHANNEL_TABLE)
BY_NAME = {c.name: c for c in CHANNEL_TABLE}
UNITS = {c.name: c.unit for c in CHANNEL_TABLE}
DEFAULT_NOISE = {c.name: c.noise for c in CHANNEL_TABLE}
RELATIVE = tuple(c.name for c in CHANNEL_TABLE if c.relative)
PHYSICAL_RANGE = {c.name: c.physical_range for c in CHANNEL_TABLE}
MSG_FIELD = {c.name: c.msg_field for c in CHANNEL_TABLE}
#: the gas-path measurements (the flight condition and the spool speeds are the rest)
GAS_CHANNELS = ("p3", "p44", "T44", "T45")

#: the estimated deteriorations, in this order everywhere (the paper's y = [D_com D_gas D_pow])
ESTIMATED = PAPER_NAMES
#: the training envelope of the paper (section 3.4): H [m], Vx [m/s]
ENVELOPE = {"H": (0.0, 1000.0), "Vx": (0.0, 50.0)}
#: how far outside ENVELOPE a flight condition still counts as inside: H [m], Vx [m/s]
ENVELOPE_MARGIN = {"H": 50.0, "Vx": 2.5}
#: full scale of the deteriorations in the training grid (section 3.4: 0 .. 0.03)
FULL_SCALE = 0.03
#: the onboard model's health is kept within +-this even when an estimator extrapolates
HEALTH_CLIP = 0.15


def noise_sd(channel: str, value: float, noise: dict | None = None) -> float:
    """Standard deviation of the sensor noise of ``channel`` at reading ``value`` (its unit)."""
    sd = (noise or DEFAULT_NOISE)[channel]
    return sd * abs(value) if channel in RELATIVE else sd


def physical_fault(x) -> str | None:
    """None, or what is physically impossible in a frame (CHANNELS order)."""
    bad = [f"{c} = {v:.6g} (a working sensor reads {lo:g} to {hi:g})"
           for c, v in zip(CHANNELS, x) for lo, hi in [PHYSICAL_RANGE[c]] if not lo <= v <= hi]
    return "; ".join(bad) if bad else None


def in_flight_envelope(H: float, Vx: float) -> bool:
    """The flight condition within the paper's envelope and its margins."""
    return (ENVELOPE["H"][0] - ENVELOPE_MARGIN["H"] <= H <= ENVELOPE["H"][1] + ENVELOPE_MARGIN["H"]
            and ENVELOPE["Vx"][0] - ENVELOPE_MARGIN["Vx"] <= Vx <= ENVELOPE["Vx"][1] + ENVELOPE_MARGIN["Vx"])


def measured(state) -> dict[str, float]:
    """The true values of the channels in an engine state (before the sensors)."""
    return {c.name: getattr(state, c.state_attr) for c in CHANNEL_TABLE}
