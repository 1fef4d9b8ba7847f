"""Flight scenarios: the flight condition over time and events, from a TOML file or a built-in.

Format (TOML; SI units)::

    name = "fig7"
    description = "..."
    duration = 40.0                 # s
    [initial]
    altitude = 0.0                  # m
    speed = 0.0                     # m/s
    [[events]]
    t = 5.0                         # s
    health = { D_com = -0.01, D_gas = -0.02, D_pow = 0.03 }   # set at t (fractions)
    [[events]]
    t = 10.0
    ramp = { speed = 50.0, duration = 20.0 }                  # linear ramp to a value over a time
    [[events]]
    t = 40.0
    ramp = { altitude = 300.0, duration = 30.0 }              # a climb (rate = change / duration)

A ramp of ``speed`` or ``altitude`` (or both) starts from the value at its start time; the climb
rate is the altitude ramp's slope. Health events set the named parameters (others keep theirs).
The flight controller is this schedule: the rotor's power demand follows the flight condition.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from turboshaft.engine.health import NAMES, Health


@dataclass(frozen=True)
class Ramp:
    t0: float
    duration: float
    quantity: str        # "speed" | "altitude"
    target: float


@dataclass
class Scenario:
    name: str
    duration: float
    altitude: float = 0.0
    speed: float = 0.0
    description: str = ""
    ramps: list[Ramp] = field(default_factory=list)
    health_events: list[tuple[float, dict[str, float]]] = field(default_factory=list)
    initial_health: dict[str, float] = field(default_factory=dict)

    def __post_init__(self):
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"scenario {self.name}: duration must be positive, got {self.duration!r}")
        for _, h in self.health_events:
            Health.from_mapping(h)  # validates names and ranges
        self.ramps.sort(key=lambda r: r.t0)
        self.health_events.sort(key=lambda e: e[0])
        for q in ("speed", "altitude"):
            rs = [r for r in self.ramps if r.quantity == q]
            for a, b in zip(rs, rs[1:]):
                if b.t0 < a.t0 + a.duration:
                    raise ValueError(f"scenario {self.name}: {q} ramps at t={a.t0} and t={b.t0} overlap")

    def _value(self, q: str, t: float) -> tuple[float, float]:
        """(value, rate) of ``q`` at time ``t``."""
        v = getattr(self, q)
        for r in (r for r in self.ramps if r.quantity == q):
            if t <= r.t0:
                break
            start = v
            if t >= r.t0 + r.duration:
                v = r.target
                continue
            rate = (r.target - start) / r.duration
            return start + rate * (t - r.t0), rate
        return v, 0.0

    def condition(self, t: float) -> tuple[float, float, float]:
        """(altitude [m], forward speed [m/s], climb rate [m/s]) at time ``t`` [s]."""
        H, climb = self._value("altitude", t)
        V, _ = self._value("speed", t)
        return H, V, climb

    def health_at(self, t: float) -> Health:
        values = dict(self.initial_health)
        for te, h in self.health_events:
            if te <= t:
                values.update(h)
        return Health.from_mapping(values)

    @classmethod
    def from_dict(cls, d: dict, origin: str = "scenario") -> "Scenario":
        try:
            _check_keys(d, _TOP_KEYS, "the file")
            ini = _table(d.get("initial", {}), "initial")
            _check_keys(ini, _INITIAL_KEYS, "[initial]")
            ramps, events = [], []
            if not isinstance(d.get("events", []), list):
                raise ValueError("events must be an array of tables ([[events]])")
            for ev in d.get("events", []):
                ev = _table(ev, "an event")
                _check_keys(ev, _EVENT_KEYS, "an event")
                t = _number(ev["t"], "event time t")
                if t < 0:
                    raise ValueError(f"event time t must be >= 0 s, got {t}")
                if "health" in ev:
                    events.append((t, {k: _number(v, f"health {k} at t={t}")
                                       for k, v in _table(ev["health"], f"health at t={t}").items()}))
                if "ramp" in ev:
                    rp = dict(_table(ev["ramp"], f"ramp at t={t}"))
                    _check_keys(rp, _RAMP_KEYS, f"the ramp at t={t}")
                    dur = _number(rp.pop("duration"), f"ramp duration at t={t}")
                    if dur <= 0:
                        raise ValueError(f"ramp at t={t} needs a positive duration")
                    for q, target in rp.items():
                        if q not in ("speed", "altitude"):
                            raise ValueError(f"ramp quantity {q!r} is not speed or altitude")
                        ramps.append(Ramp(t, dur, q, _number(target, f"ramp {q} at t={t}")))
                if not ({"health", "ramp"} & set(ev)):
                    raise ValueError(f"event at t={t} has neither 'health' nor 'ramp'")
            return cls(name=str(d.get("name", origin)), duration=_number(d["duration"], "duration"),
                       altitude=_number(ini.get("altitude", 0.0), "initial altitude"),
                       speed=_number(ini.get("speed", 0.0), "initial speed"),
                       description=str(d.get("description", "")), ramps=ramps, health_events=events,
                       initial_health={k: _number(v, f"initial health {k}")
                                       for k, v in _table(ini.get("health", {}), "initial health").items()})
        except KeyError as exc:
            raise ValueError(f"{origin}: missing key {exc}") from None
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{origin}: {exc}") from None

    @classmethod
    def load(cls, path: str | Path) -> "Scenario":
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise ValueError(f"cannot read scenario {path}: {exc}") from None
        return cls.from_dict(data, origin=str(path))


_TOP_KEYS = ("name", "description", "duration", "initial", "events")
_INITIAL_KEYS = ("altitude", "speed", "health")
_EVENT_KEYS = ("t", "health", "ramp")
_RAMP_KEYS = ("duration", "speed", "altitude")


def _check_keys(d: dict, allowed, where: str) -> None:
    """Refuse a key that is not ``allowed``, naming the closest valid one."""
    import difflib

    for k in d:
        if k not in allowed:
            near = difflib.get_close_matches(str(k), allowed, n=1)
            raise ValueError(f"unknown key {k!r} in {where}" + (f"; did you mean {near[0]!r}?" if near else "")
                             + f" (valid: {', '.join(allowed)})")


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


def get(name_or_file: str) -> Scenario:
    """A built-in scenario by name, or a TOML file by path."""
    if name_or_file in BUILTIN:
        return BUILTIN[name_or_file]
    p = Path(name_or_file)
    if p.suffix == ".toml" or p.exists():
        return Scenario.load(p)
    raise ValueError(f"unknown scenario {name_or_file!r}: built-ins are {', '.join(BUILTIN)}; or give a .toml file")


__all__ = ["Scenario", "Ramp", "BUILTIN", "GROUPS", "get", "NAMES"]
