"""Flight scenarios: the flight condition over time and events, from a TOML file or a built-in.

Format (TOML; SI units)::

    name = "fig7"
    description = "..."
    duration = 40.0                 # s
    [initial]
    altitude = 0.0                  # m
    speed = 0.0                     # m/s
    mass = 6356.0                   # kg, gross mass (default the paper's 6,356 kg = 14,012 lb)
    delta_T = 0.0                   # K, ISA temperature deviation of the day (default 0)
    health = { D_com = -0.01 }      # in force from t = 0 (fractions)
    [day]                           # optional: the day with height (default ISA's lapse, no layer)
    lapse_rate = 9.8                # K/km, cooler with height (ISA: 6.5)
    layers = [ { bottom = 200.0, top = 400.0, lapse_rate = -10.0 } ]   # an inversion [m, K/km]
    [[events]]
    t = 5.0                         # s
    health = { D_com = -0.01, D_gas = -0.02, D_pow = 0.03 }   # set at t (fractions)
    [[events]]
    t = 10.0
    ramp = { speed = 50.0, duration = 20.0 }                  # linear ramp to a value over a time
    [[events]]
    t = 40.0
    ramp = { altitude = 300.0, duration = 30.0 }              # a climb (rate = change / duration)
    [[events]]
    t = 0.0
    ramp = { mass = 6000.0, duration = 600.0 }                # a fuel burn
    [[events]]
    t = 0.0
    ramp = { D_com = -0.02, duration = 600.0 }                # slow deterioration (any of the six)
    [[events]]
    t = 30.0
    sensor = { channel = "T45", kind = "bias", sigma = 5.0 }  # a sensor fault (turboshaft.sensor_faults)
    [[events]]
    t = 60.0
    sensor = { channel = "T45", kind = "clear" }              # ... and its end
    [[events]]
    t = 20.0
    engine = 2                                                # one engine's (a twin: turboshaft.twin)
    health = { D_gas = -0.02 }
    [[judge]]                                                 # optional: the windows to judge [s]
    from = 30.0
    to = 40.0

The day's ISA deviation is ``delta_T`` (and its ramps) at altitude 0, plus what ``[day]`` makes
of the height (:class:`turboshaft.thermo.atmosphere.DayProfile`; altitudes are pressure
altitudes): a climb through an inversion meets warmer air. A ramp of any of :data:`RAMPED` (``speed``, ``altitude``, ``mass``, ``delta_T`` and the six
health parameters) starts from the value at its start time; the climb rate is the altitude
ramp's slope. Ramps of one quantity may not overlap, nor may a health event fall inside a ramp
of the same parameter. Health events set the named parameters (others keep theirs). The flight
controller is this schedule: the rotor's power demand follows the flight condition, the mass
and the day's density; the engine breathes the day's air. A sensor event injects a fault in one
monitoring channel (kinds and values: :mod:`turboshaft.sensor_faults`; ``clear`` ends it). Every
value is range-checked
(:data:`LIMITS`, the health parameters' +-LIMIT); a refused key names the closest valid one.
An event with ``engine = 1`` or ``2`` happens to that engine of a twin only (its health, its
sensors: :class:`turboshaft.twin.TwinPlant`); without one, to every engine. The flight is the
helicopter's: an engine's event ramps no flight-condition quantity. A one-engine plant flies
engine 1's view (:meth:`Scenario.for_engine`).

Why one file of some 500 lines: the file format, its validation (one range table, one check
of every key) and the built-in scenarios are the scenario contract; every reader (plant,
host, case, study) goes through :func:`get` and :class:`Scenario`.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from turboshaft.engine.health import LIMIT, NAMES, Health
from turboshaft.fileio import read_text_file
from turboshaft.helicopter.rotor import MASS_RANGE, PAPER_MASS
from turboshaft.sensor_faults import SensorFault
from turboshaft.signals import CHANNELS, FRAME_DT
from turboshaft.thermo.atmosphere import ISA_LAPSE_K_PER_KM, DayProfile, Layer

#: what a flight condition may be: quantity -> (lowest, highest, unit). Altitude and speed are
#: the plant's limits (the rotor model and the ISA troposphere hold there), the mass the
#: airframe's (helicopter.rotor.MASS_RANGE), the ISA deviation +-50 K (hotter or colder than any
#: recorded day at these altitudes).
LIMITS = {"altitude": (-500.0, 6000.0, "m"), "speed": (0.0, 90.0, "m/s"), "mass": (*MASS_RANGE, "kg"),
          "delta_T": (-50.0, 50.0, "K")}
#: a day's lapse rate, of the whole or a layer [K/km]: from a strong inversion to beyond the dry
#: adiabat (9.8 K/km) near a sun-heated ground (an assumption of this project: wide, not a record)
LAPSE_LIMITS = (-30.0, 30.0)
#: the fastest mass ramp [kg/s] that is a fuel burn (quasi-steady flight, not a change for the
#: judge): 12 x the engine's highest fuel flow, 0.079 kg/s hovering at the maximum gross mass at
#: sea level (measured, :func:`turboshaft.plant.coupled_trim`), room for a fuel burn run faster
#: than life (the suite's fuel_burn loses 0.33 kg/s). A faster ramp, or a gain of mass (cargo, a
#: hoist), is a change of the flight like any other ramp
FUEL_BURN_MAX = 1.0
#: how fast a held flight condition set from outside (the host's condition.* parameters) moves
#: to its new value, per second: altitude 5 m/s (the climb rates the studies fly, -4..+5 m/s),
#: speed 2 m/s^2 (about 0.2 g of level acceleration), mass 100 kg/s (a load taken on or off a
#: hook over some seconds, not a step), ISA deviation 0.5 K/s (the fastest change of the day
#: issue 36 flies: a front crossed in a minute). Assumptions of this project, not published
#: limits of the UH-60A: a set condition is a manoeuvre the plant can fly, not a jump.
CONDITION_RATES = {"altitude": 5.0, "speed": 2.0, "mass": 100.0, "delta_T": 0.5}
#: the shortest scenario [s]: one 50 ms frame of the plant
MIN_DURATION = FRAME_DT
#: the largest scenario file read [bytes] (a 50 MB file of events ran with 900 MB of memory)
MAX_FILE_BYTES = 1_000_000
#: the flight-condition quantities, in FlightPoint order
CONDITION = ("altitude", "speed", "mass", "delta_T")
#: every quantity a ramp may change
RAMPED = CONDITION + NAMES


@dataclass(frozen=True)
class Ramp:
    t0: float            # s
    duration: float      # s
    quantity: str        # one of RAMPED
    target: float        # in the quantity's unit (health: a fraction)


@dataclass(frozen=True)
class FlightPoint:
    """The flight condition the scenario prescribes at one time."""

    altitude: float      # m
    speed: float         # m/s, true forward speed
    climb_rate: float    # m/s, up positive (the altitude ramp's slope)
    mass: float          # kg, gross mass
    delta_T: float       # K, ISA deviation


def check_value(quantity: str, value: float, where: str = "") -> float:
    """``value`` if it lies within its quantity's range (:data:`LIMITS`, health +-LIMIT), else a
    ValueError that gives the range."""
    if quantity in NAMES:
        lo, hi, unit = -LIMIT, LIMIT, "(a fraction)"
    elif quantity in LIMITS:
        lo, hi, unit = LIMITS[quantity]
    else:
        near = difflib.get_close_matches(quantity, RAMPED, n=1)
        raise ValueError(f"unknown quantity {quantity!r}" + (f"; did you mean {near[0]!r}?" if near else "")
                         + f" (valid: {', '.join(RAMPED)})")
    if not math.isfinite(value):
        raise ValueError(f"{quantity} must be a finite number{' (' + where + ')' if where else ''}, got {value}")
    if not lo <= value <= hi:
        raise ValueError(f"{quantity}{' ' + where if where else ''} = {value:g} is outside {lo:g} .. {hi:g} {unit}"
                         + (" (the airframe's empty to maximum gross mass)" if quantity == "mass" else ""))
    return value


@dataclass
class Scenario:
    name: str
    duration: float                  # s
    altitude: float = 0.0            # m, at t = 0
    speed: float = 0.0               # m/s, at t = 0
    description: str = ""
    ramps: list[Ramp] = field(default_factory=list)
    health_events: list[tuple[float, dict[str, float]]] = field(default_factory=list)
    initial_health: dict[str, float] = field(default_factory=dict)
    mass: float = PAPER_MASS         # kg, gross mass at t = 0
    delta_T: float = 0.0             # K, ISA deviation at t = 0
    #: declared judging windows (from, to) [s]; empty: the judge finds the quasi-steady ones
    judge: list[tuple[float, float]] = field(default_factory=list)
    #: sensor faults (t [s], the fault, or the name of the channel whose fault ends then)
    sensor_events: list[tuple[float, SensorFault | str]] = field(default_factory=list)
    #: the events of one engine of a twin only: engine -> {"health_events", "ramps", "sensor_events"}
    engine_events: dict[int, dict] = field(default_factory=dict)
    #: the day with height (ISA's lapse, no layer: the deviation delta_T at every altitude)
    day: DayProfile = field(default_factory=DayProfile)

    def __post_init__(self):
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"scenario {self.name}: duration must be positive, got {self.duration!r}")
        if self.duration < MIN_DURATION:
            raise ValueError(f"scenario {self.name}: duration {self.duration:g} s is shorter than one frame "
                             f"({MIN_DURATION:g} s): nothing would run")
        late = [t for t, _ in self.health_events + self.sensor_events if t > self.duration] + \
            [r.t0 for r in self.ramps if r.t0 > self.duration]
        if late:
            raise ValueError(f"scenario {self.name}: an event at t = {min(late):g} s is after the end "
                             f"(duration {self.duration:g} s) and would never happen")
        for q in CONDITION:
            check_value(q, getattr(self, q), "at t = 0")
        Health.from_mapping(self.initial_health)
        for _, h in self.health_events:
            Health.from_mapping(h)  # validates names and ranges
        for r in self.ramps:
            check_value(r.quantity, r.target, f"(ramp target at t={r.t0:g})")
            if not (math.isfinite(r.duration) and r.duration > 0):
                raise ValueError(f"ramp at t={r.t0:g} needs a positive duration")
        self.ramps.sort(key=lambda r: r.t0)
        self.health_events.sort(key=lambda e: e[0])
        for (ta, a), (tb, b) in zip(self.health_events, self.health_events[1:]):
            both = sorted(set(a) & set(b))
            if ta == tb and both:
                raise ValueError(f"scenario {self.name}: two events set {', '.join(both)} at t={ta:g}: "
                                 "one value at a time")
        for q in RAMPED:
            rs = [r for r in self.ramps if r.quantity == q]
            for a, b in zip(rs, rs[1:]):
                if b.t0 < a.t0 + a.duration:
                    raise ValueError(f"scenario {self.name}: {q} ramps at t={a.t0} and t={b.t0} overlap")
            for te, h in self.health_events:
                for r in rs:
                    if q in h and r.t0 <= te < r.t0 + r.duration:
                        raise ValueError(f"scenario {self.name}: the {q} event at t={te:g} falls inside its ramp "
                                         f"from t={r.t0:g} to {r.t0 + r.duration:g} (a ramp starts from the value "
                                         "in force before it: put the event before the ramp, or ramp from it)")
        self._check_sensor_events()
        self._check_day()
        for i, own in self.engine_events.items():
            if i not in ENGINES:
                raise ValueError(f"scenario {self.name}: engine {i!r} is not one of {', '.join(map(str, ENGINES))}")
            self.for_engine(i)          # each engine's events checked with the common ones
        for a, b in self.judge:
            if not (0.0 <= a < b <= self.duration + 1e-9):
                raise ValueError(f"scenario {self.name}: judging window {a}..{b} s must satisfy "
                                 f"0 <= from < to <= duration ({self.duration} s)")
            if math.floor(b / FRAME_DT + 1e-9) * FRAME_DT < a - 1e-9:
                raise ValueError(f"scenario {self.name}: judging window {a:g}..{b:g} s holds no frame (the plant's "
                                 f"frames are {FRAME_DT:g} s apart): nothing would be judged")

    def _check_day(self) -> None:
        """The day's lapse rates within :data:`LAPSE_LIMITS`, its layers within the altitudes, and
        the deviation within its limits wherever and whenever the scenario flies."""
        if self.day.standard:
            return
        lo, hi = LAPSE_LIMITS
        for what, rate in (("the day's lapse rate", self.day.lapse_rate),
                           *((f"the layer {ly.bottom:g}..{ly.top:g} m's lapse rate", ly.lapse_rate)
                             for ly in self.day.layers)):
            if not lo <= rate <= hi:
                raise ValueError(f"scenario {self.name}: {what} {rate:g} K/km is outside {lo:g}..{hi:g} K/km")
        for ly in self.day.layers:
            for h in (ly.bottom, ly.top):
                check_value("altitude", h, "(a layer of the day)")
        heights = [self.altitude, *(r.target for r in self.ramps if r.quantity == "altitude")]
        days = [self.delta_T, *(r.target for r in self.ramps if r.quantity == "delta_T")]
        a, b = min(heights), max(heights)
        at = [a, b, *(h for ly in self.day.layers for h in (ly.bottom, ly.top) if a < h < b)]
        for h in at:                          # the deviation is piecewise linear in the height
            for d in days:
                check_value("delta_T", d + self.day.offset(h), f"(the day at {h:g} m)")

    def for_engine(self, engine: int) -> "Scenario":
        """The scenario as engine ``engine`` (1 or 2) of a twin meets it: the common events and its
        own (checked together: two events of one parameter at one time are refused)."""
        from dataclasses import replace

        if engine not in ENGINES:
            raise ValueError(f"engine {engine!r} is not one of {', '.join(map(str, ENGINES))}")
        if not self.engine_events:
            return self
        own = self.engine_events.get(engine, {})
        return replace(self, health_events=self.health_events + own.get("health_events", []),
                       ramps=self.ramps + own.get("ramps", []),
                       sensor_events=self.sensor_events + own.get("sensor_events", []), engine_events={})

    def _check_sensor_events(self) -> None:
        self.sensor_events.sort(key=lambda e: e[0])
        seen = set()
        for t, f in self.sensor_events:
            ch = f.channel if isinstance(f, SensorFault) else f
            if not isinstance(f, SensorFault) and f not in CHANNELS:
                raise ValueError(f"scenario {self.name}: a sensor event at t={t:g} clears unknown channel {f!r}")
            if (t, ch) in seen:
                raise ValueError(f"scenario {self.name}: two sensor events on {ch} at t={t:g}: one at a time")
            seen.add((t, ch))

    def sensor_changes(self, t0: float, t1: float) -> list[SensorFault | str]:
        """The sensor events due in the frame (t0, t1] [s], in order: faults, or channels cleared."""
        return [f for te, f in self.sensor_events if t0 + 1e-9 < te <= t1 + 1e-9]

    def _start(self, q: str) -> float:
        if q in NAMES:
            return float(self.initial_health.get(q, 0.0))
        return getattr(self, q)

    def _steps(self, q: str) -> list:
        """The ramps and events of ``q`` in time order, (start [s], Ramp or value): built once per
        quantity and kept while the scenario's lists keep their length (a frame of the plant asks
        for four quantities; the sort cost it 1 us each)."""
        kept = self.__dict__.get("_step_cache")
        if kept is None or kept[0] != len(self.ramps) or kept[1] != len(self.health_events):
            kept = self.__dict__["_step_cache"] = (len(self.ramps), len(self.health_events), {})
        steps = kept[2].get(q)
        if steps is None:
            steps = [(r.t0, r) for r in self.ramps if r.quantity == q]
            if q in NAMES:
                steps += [(te, h[q]) for te, h in self.health_events if q in h]
            steps = kept[2][q] = sorted(steps, key=lambda e: e[0])
        return steps

    def _value(self, q: str, t: float) -> tuple[float, float]:
        """(value, rate per second) of ``q`` at time ``t`` [s] (health: events included)."""
        v, rate, _ = self._value_until(q, t)
        return v, rate

    def _value_until(self, q: str, t: float) -> tuple[float, float, float]:
        """(value, rate per second, until [s]) of ``q`` at time ``t`` [s]: ``q`` keeps the value
        at every time from ``t`` to before ``until`` (-inf: it moves at ``t``, in a ramp)."""
        v = self._start(q)
        for t0, what in self._steps(q):
            if not isinstance(what, Ramp):
                if t0 <= t + 1e-9:                  # an event at t is in force at t (frame clocks round)
                    v = what
                    continue
                return v, 0.0, t0 - 2e-9            # (not yet in force before t0 - 1e-9)
            r = what
            if t <= r.t0:
                return v, 0.0, r.t0                 # (at r.t0 itself the ramp has not moved it: kept short)
            if t >= r.t0 + r.duration:
                v = r.target
                continue
            rate = (r.target - v) / r.duration
            return v + rate * (t - r.t0), rate, -math.inf
        return v, 0.0, math.inf

    def condition(self, t: float) -> tuple[float, float, float]:
        """(altitude [m], forward speed [m/s], climb rate [m/s]) at time ``t`` [s]."""
        H, climb = self._value("altitude", t)
        V, _ = self._value("speed", t)
        return H, V, climb

    def flight(self, t: float) -> FlightPoint:
        """The whole flight condition at time ``t`` [s]. Between ramps, where none of its
        quantities moves, the point is kept and given again for the times up to the next ramp
        (a level stretch of the plant's frames: 0.5 us a frame, against 3.3 us to read its four
        quantities); the scenario's start values and ramps are its key."""
        key = (len(self.ramps), self.altitude, self.speed, self.mass, self.delta_T, self.day)
        kept = self.__dict__.get("_kept_flight")
        if kept is not None and kept[0] <= t < kept[1] and kept[2] == key:
            return kept[3]
        H, climb, u_H = self._value_until("altitude", t)
        V, _, u_V = self._value_until("speed", t)
        mass, _, u_m = self._value_until("mass", t)
        dT, _, u_T = self._value_until("delta_T", t)
        fp = FlightPoint(H, V, climb, mass, dT + self.day.offset(H))
        self.__dict__["_kept_flight"] = (t, min(u_H, u_V, u_m, u_T), key, fp)
        return fp

    def health_at(self, t: float) -> Health:
        """The health the scenario prescribes at ``t`` [s] (events and ramps)."""
        return Health.from_mapping({q: self._value(q, t)[0] for q in NAMES})

    def health_changes(self, t0: float, t1: float) -> dict[str, float]:
        """What the scenario sets during the frame (t0, t1] [s]: the parameters of the events due
        in it and of the ramps running in it, each at its value at t1 (the plant applies them
        on top of the health in force, so a change from outside stands until the scenario
        touches that parameter again)."""
        names = {q for te, h in self.health_events if t0 + 1e-9 < te <= t1 + 1e-9 for q in h}
        names |= {r.quantity for r in self.ramps if r.quantity in NAMES and r.t0 < t1 + 1e-9
                  and t0 < r.t0 + r.duration + 1e-9}
        return {q: self._value(q, t1)[0] for q in NAMES if q in names}

    def changes(self) -> list[tuple[float, float]]:
        """When the flight changes, as (start, end) [s]: ramps of altitude, speed, ISA deviation
        and health, and health events (start = end). A fuel burn (a mass ramp losing at most
        :data:`FUEL_BURN_MAX`) is quasi-steady flight and is not a change; any other mass ramp is."""
        out = [(r.t0, r.t0 + r.duration) for r in self.ramps if not self._fuel_burn(r)]
        out += [(te, te) for te, _ in self.health_events]
        return sorted(out)

    def _fuel_burn(self, r: Ramp) -> bool:
        """A mass ramp the fuel flow can make: a loss of at most FUEL_BURN_MAX."""
        if r.quantity != "mass":
            return False
        rate = (r.target - self._value("mass", r.t0)[0]) / r.duration
        return -FUEL_BURN_MAX <= rate <= 0.0

    @classmethod
    def from_dict(cls, d: dict, origin: str = "scenario") -> "Scenario":
        try:
            _check_keys(d, _TOP_KEYS, "the file")
            ini = _table(d.get("initial", {}), "initial")
            _check_keys(ini, _INITIAL_KEYS, "[initial]")
            common = {"ramps": [], "health_events": [], "sensor_events": []}
            engines: dict[int, dict] = {}
            if not isinstance(d.get("events", []), list):
                raise ValueError("events must be an array of tables ([[events]])")
            for ev in d.get("events", []):
                ev = _table(ev, "an event")
                _check_keys(ev, _EVENT_KEYS, "an event")
                t = _number(ev["t"], "event time t")
                if t < 0:
                    raise ValueError(f"event time t must be >= 0 s, got {t}")
                lists = common
                if "engine" in ev:
                    engine = ev["engine"]
                    if isinstance(engine, bool) or engine not in ENGINES:
                        raise ValueError(f"the event at t={t}: engine must be one of {', '.join(map(str, ENGINES))}, "
                                         f"got {engine!r}")
                    lists = engines.setdefault(engine, {"ramps": [], "health_events": [], "sensor_events": []})
                ramps, events, sensors = lists["ramps"], lists["health_events"], lists["sensor_events"]
                if "health" in ev:
                    h = _table(ev["health"], f"health at t={t}")
                    _check_keys(h, NAMES, f"the health at t={t}")
                    events.append((t, {k: _number(v, f"health {k} at t={t}") for k, v in h.items()}))
                if "ramp" in ev:
                    rp = dict(_table(ev["ramp"], f"ramp at t={t}"))
                    _check_keys(rp, _RAMP_KEYS, f"the ramp at t={t}")
                    if "duration" not in rp:
                        raise ValueError(f"the ramp at t={t} needs a duration [s]")
                    dur = _number(rp.pop("duration"), f"ramp duration at t={t}")
                    if dur <= 0:
                        raise ValueError(f"ramp at t={t} needs a positive duration")
                    if not rp:
                        raise ValueError(f"the ramp at t={t} ramps nothing (one or more of {', '.join(RAMPED)})")
                    for q, target in rp.items():
                        if lists is not common and q in CONDITION:
                            raise ValueError(f"the ramp at t={t} of engine {ev['engine']}: {q} is the helicopter's "
                                             "flight, not one engine's (leave engine out)")
                        ramps.append(Ramp(t, dur, q, _number(target, f"ramp {q} at t={t}")))
                if "sensor" in ev:
                    sensors.append((t, _sensor_event(_table(ev["sensor"], f"sensor at t={t}"), t)))
                if not ({"health", "ramp", "sensor"} & set(ev)):
                    raise ValueError(f"event at t={t} has none of 'health', 'ramp', 'sensor'")
            if not isinstance(d.get("judge", []), list):
                raise ValueError("judge must be an array of tables ([[judge]] with from and to [s])")
            judge = []
            for w in d.get("judge", []):
                w = _table(w, "a judging window")
                _check_keys(w, ("from", "to"), "a judging window")
                judge.append((_number(w["from"], "judging window from"), _number(w["to"], "judging window to")))
            day = _day(_table(d.get("day", {}), "day"))
            h0 = _table(ini.get("health", {}), "initial health")
            _check_keys(h0, NAMES, "the initial health")
            return cls(name=str(d.get("name", origin)), duration=_number(d["duration"], "duration"),
                       altitude=_number(ini.get("altitude", 0.0), "initial altitude"),
                       speed=_number(ini.get("speed", 0.0), "initial speed"),
                       mass=_number(ini.get("mass", PAPER_MASS), "initial mass"),
                       delta_T=_number(ini.get("delta_T", 0.0), "initial delta_T"),
                       description=str(d.get("description", "")), ramps=common["ramps"],
                       health_events=common["health_events"],
                       initial_health={k: _number(v, f"initial health {k}") for k, v in h0.items()}, judge=judge,
                       sensor_events=common["sensor_events"], engine_events=engines, day=day)
        except KeyError as exc:
            raise ValueError(f"{origin}: missing key {exc}") from None
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{origin}: {exc}") from None

    @classmethod
    def load(cls, path: str | Path) -> "Scenario":
        """A scenario file: a regular file (a FIFO or a device, or a link to one, would block or
        never end) of at most MAX_FILE_BYTES of UTF-8 TOML (a byte-order mark allowed)."""
        path = Path(path)
        try:
            data = tomllib.loads(read_text_file(path, MAX_FILE_BYTES, "a scenario file"))
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, ValueError) as exc:
            raise ValueError(f"cannot read scenario {path}: {exc}") from None
        except RecursionError:
            raise ValueError(f"cannot read scenario {path}: nested too deeply to be a scenario") from None
        return cls.from_dict(data, origin=str(path))


_TOP_KEYS = ("name", "description", "duration", "initial", "events", "judge", "day")
_DAY_KEYS = ("lapse_rate", "layers")
_LAYER_KEYS = ("bottom", "top", "lapse_rate")
_INITIAL_KEYS = ("altitude", "speed", "mass", "delta_T", "health")
_EVENT_KEYS = ("t", "health", "ramp", "sensor", "engine")
#: the engines of a twin an event may name
ENGINES = (1, 2)
_SENSOR_KEYS = ("channel", "kind", "value", "sigma", "rate")
_RAMP_KEYS = ("duration", *RAMPED)


def _check_keys(d: dict, allowed, where: str) -> None:
    """Refuse a key that is not ``allowed``, naming the closest valid one."""
    for k in d:
        if k not in allowed:
            near = difflib.get_close_matches(str(k), allowed, n=1)
            raise ValueError(f"unknown key {k!r} in {where}" + (f"; did you mean {near[0]!r}?" if near else "")
                             + f" (valid: {', '.join(allowed)})")


def _day(d: dict) -> DayProfile:
    """The ``[day]`` table: its lapse rate [K/km] and layers (bottom, top [m], lapse rate [K/km])."""
    _check_keys(d, _DAY_KEYS, "[day]")
    if not isinstance(d.get("layers", []), list):
        raise ValueError("day.layers must be an array of tables (bottom, top [m], lapse_rate [K/km])")
    layers = []
    for ly in d.get("layers", []):
        ly = _table(ly, "a layer of the day")
        _check_keys(ly, _LAYER_KEYS, "a layer of the day")
        for k in _LAYER_KEYS:
            if k not in ly:
                raise ValueError(f"a layer of the day needs {', '.join(_LAYER_KEYS)}; {k} is missing")
        layers.append(Layer(_number(ly["bottom"], "layer bottom"), _number(ly["top"], "layer top"),
                            _number(ly["lapse_rate"], "layer lapse_rate")))
    return DayProfile(_number(d.get("lapse_rate", ISA_LAPSE_K_PER_KM), "day lapse_rate"), tuple(layers))


def _sensor_event(ev: dict, t: float) -> SensorFault | str:
    """A ``sensor = {...}`` event: a fault, or (``kind = "clear"``) the channel whose fault ends."""
    _check_keys(ev, _SENSOR_KEYS, f"the sensor event at t={t}")
    for key in ("channel", "kind"):
        if not isinstance(ev.get(key), str):
            raise ValueError(f"the sensor event at t={t} needs a {key} (a string), got {ev.get(key)!r}")
    if ev["kind"] == "clear":
        if set(ev) - {"channel", "kind"}:
            raise ValueError(f"the sensor event at t={t} clears {ev['channel']}: it takes no value")
        return ev["channel"]
    num = {k: _number(ev[k], f"sensor {k} at t={t}") for k in ("value", "sigma", "rate") if k in ev}
    return SensorFault(ev["channel"], ev["kind"], **num)


def _table(v, what: str) -> dict:
    if not isinstance(v, dict):
        raise ValueError(f"{what} must be a table of names and values, got {v!r}")
    return v


def _number(v, what: str) -> float:
    """A finite number (not a bool, not a string)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{what} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v}")
    return v


def _case(name, H, V, dc, dg, dp, description, duration=40.0) -> Scenario:
    return Scenario(name=name, duration=duration, altitude=H, speed=V, description=description,
                    health_events=[(5.0, {"D_com": dc, "D_gas": dg, "D_pow": dp})])


#: The paper's case studies (deteriorations set at t = 5 s) and two manoeuvres.
BUILTIN: dict[str, Scenario] = {s.name: s for s in [
    _case("fig6", 0.0, 0.0, -0.03, 0.0, 0.0, "paper Fig. 6: compressor flow loss on the ground"),
    _case("fig7", 0.0, 0.0, -0.01, -0.02, 0.03, "paper Fig. 7: three deteriorations on the ground"),
    _case("fig8", 800.0, 30.0, -0.02, -0.03, 0.01, "paper Fig. 8: three deteriorations at 800 m, 30 m/s"),
    _case("table2_1", 100.0, 12.0, -0.01, -0.03, 0.02, "paper Table 2, point 1 (outside the training grid)"),
    _case("table2_2", 300.0, 25.0, -0.02, -0.01, 0.03, "paper Table 2, point 2"),
    _case("table2_3", 700.0, 44.0, -0.03, -0.02, 0.01, "paper Table 2, point 3 (outside the training grid)"),
    _case("table2_4", 1000.0, 50.0, -0.03, -0.03, 0.03, "paper Table 2, point 4"),
    _case("table3_1", 0.0, 0.0, -0.03, -0.03, 0.03, "paper Table 3, design point"),
    _case("table3_2", 550.0, 33.0, -0.03, -0.03, 0.03, "paper Table 3, outside the training grid"),
    Scenario(name="accel", duration=70.0, description="hover, accelerate to 50 m/s in 20 s, hold, back to hover",
             ramps=[Ramp(5.0, 20.0, "speed", 50.0), Ramp(40.0, 20.0, "speed", 0.0)]),
    Scenario(name="climb", duration=80.0, speed=25.0, description="25 m/s, climb to 300 m at 5 m/s, hold",
             ramps=[Ramp(5.0, 60.0, "altitude", 300.0)]),
]}
GROUPS = {"table2": [f"table2_{i}" for i in range(1, 5)], "table3": ["table3_1", "table3_2"]}


def flight_names() -> tuple[str, ...]:
    """The built-in flight suite: the TOML files of ``turboshaft/data/flights`` (runnable by
    name: ``turboshaft case --scenario climb_heavy``), in name order."""
    d = resources.files("turboshaft.data").joinpath("flights")
    return tuple(sorted(f.name[:-5] for f in d.iterdir() if f.name.endswith(".toml")))


def flight_file(name: str) -> Path:
    return Path(str(resources.files("turboshaft.data").joinpath("flights", f"{name}.toml")))


def get(name_or_file: str) -> Scenario:
    """A built-in scenario or suite flight by name, or a TOML file by path."""
    if name_or_file in BUILTIN:
        return BUILTIN[name_or_file]
    if name_or_file in flight_names():
        return Scenario.load(flight_file(name_or_file))
    p = Path(name_or_file)
    if p.suffix == ".toml" or p.exists():
        return Scenario.load(p)
    known = (*BUILTIN, *flight_names())
    near = difflib.get_close_matches(name_or_file, known, n=1)
    raise ValueError(f"unknown scenario {name_or_file!r}" + (f" (did you mean {near[0]!r}?)" if near else "")
                     + f": built-ins are {', '.join(BUILTIN)}; flights {', '.join(flight_names())}; "
                     "or give a .toml file")


__all__ = ["Scenario", "Ramp", "FlightPoint", "BUILTIN", "GROUPS", "LIMITS", "RAMPED", "get", "flight_names",
           "check_value", "NAMES"]
