"""The host node's run-time parameters: what each may be, and whether a change can be flown.

No rclpy here: the rules are plain functions of values, tested without a node
(``tests/ros/test_host_rules.py``); :mod:`turboshaft.ros.host` declares the parameters and
applies what these functions accept.
"""

from __future__ import annotations

import math

from turboshaft.control.scenario import LIMITS
from turboshaft.engine.health import LIMIT, NAMES
from turboshaft.sensor_faults import KINDS, SensorFault
from turboshaft.signals import CHANNELS, UNITS

#: the real-time factors the host runs at (0 = lockstep)
RTF_RANGE = (0.0, 1000.0)
#: the health parameters and the plant's health parameter each sets: all six
#: (health.d_com, health.d_com_eff, health.d_gas_flow, health.d_gas, health.d_pow, health.d_pow_eff)
HEALTH_PARAMS = {f"health.{n.lower()}": n for n in NAMES}
#: the flight-condition parameters and the plant's quantity each holds
CONDITION_PARAMS = {"condition.altitude": "altitude", "condition.speed": "speed", "condition.mass": "mass",
                    "condition.delta_T": "delta_T"}
ALT, SPD, MASS, DT = (LIMITS[q] for q in ("altitude", "speed", "mass", "delta_T"))
#: altitude and speed follow the scenario again when set negative
FOLLOWABLE = ("altitude", "speed")

#: the sensor-fault parameters ``fault.<channel>.<kind>`` -> (channel, kind): set, the fault
#: from now on (in place of any the channel had); 0, none (noise: 1 too)
FAULT_PARAMS = {f"fault.{c}.{k}": (c, k) for c in CHANNELS for k in KINDS}
#: the kinds a fault parameter switches on (1) and off (0), with no value
SWITCHED = ("stuck", "dropout")
FAULT_VALUE = {"bias": "offset [{u}]", "drift": "rate [{u}/s]", "noise": "factor on its noise [1]",
               "spikes": "outliers of this size [{u}], on 2 % of frames", "stuck": "1: frozen at its reading now",
               "dropout": "1: no reading"}


def fault_description(name: str) -> str:
    ch, kind = FAULT_PARAMS[name]
    return (f"sensor fault on the monitoring channel {ch}: {kind}, " + FAULT_VALUE[kind].format(u=UNITS[ch])
            + "; 0: none (the engine control's own sensors stay healthy)")


def fault_of(name: str, value: float) -> SensorFault | None:
    """The fault that setting parameter ``name`` to ``value`` injects, or None (it clears the
    channel's); a ValueError naming what is wrong."""
    ch, kind = FAULT_PARAMS[name]
    if value == 0.0 or (kind == "noise" and value == 1.0):
        return None
    if kind in SWITCHED:
        if value != 1.0:
            raise ValueError(f"{kind} is switched: 1 (on) or 0 (off), got {value!r}")
        return SensorFault(ch, kind)
    return SensorFault(ch, kind, value=value)


#: (what is valid, the test) of every parameter that changes the run
RULES = {
    "rtf": ("a finite float >= 0 (0 = lockstep)", lambda v: v >= 0),
    "lockstep_timeout": ("a finite float > 0 [s]", lambda v: v > 0),
    "condition.altitude": (f"a finite float <= {ALT[1]:g} m (negative: follow the scenario)", lambda v: v <= ALT[1]),
    "condition.speed": (f"a finite float <= {SPD[1]:g} m/s (negative: follow the scenario)", lambda v: v <= SPD[1]),
    "condition.mass": (f"a gross mass within the airframe's {MASS[0]:.0f}..{MASS[1]:.0f} kg",
                       lambda v: MASS[0] <= v <= MASS[1]),
    "condition.delta_T": (f"an ISA deviation within {DT[0]:g}..{DT[1]:g} K", lambda v: DT[0] <= v <= DT[1]),
    **{n: (f"a finite float with |value| <= {LIMIT}", lambda v: abs(v) <= LIMIT) for n in HEALTH_PARAMS},
}


def numeric(value):
    """A parameter's value as the rules read it: an integer as the float it stands for
    (``ros2 param set /engine_plant condition.altitude 500`` sends an integer); anything else as
    it is."""
    return float(value) if isinstance(value, int) and not isinstance(value, bool) else value


def check(name: str, value) -> str | None:
    """None, or why ``value`` is not valid for parameter ``name`` (parameters without a rule:
    None); an integer counts as its float (:func:`numeric`)."""
    value = numeric(value)
    if name in FAULT_PARAMS:
        if not isinstance(value, float) or not math.isfinite(value):
            return f"must be a finite float, got {value!r}"
        try:
            fault_of(name, value)
        except ValueError as exc:
            return str(exc)
        return None
    if name not in RULES:
        return None
    what, ok = RULES[name]
    if not isinstance(value, float) or not math.isfinite(value) or not ok(value):
        return f"must be {what}, got {value!r}"
    return None


def held_at_start(scenario, altitude: float, speed: float, mass: float, delta_T: float) -> dict[str, float]:
    """The flight-condition quantities the start-up parameters hold instead of the scenario's:
    altitude [m] and speed [m/s] when not negative, mass [kg] and ISA deviation [K] when they
    differ from the scenario's values at t = 0 (their defaults)."""
    held = {q: v for q, v in (("altitude", altitude), ("speed", speed)) if v >= 0}
    held.update({q: v for q, v in (("mass", mass), ("delta_T", delta_T)) if v != getattr(scenario, q)})
    return held


def condition_change(name: str, value: float) -> dict[str, float | None]:
    """What setting condition parameter ``name`` to ``value`` does to the plant's held quantities
    (:meth:`turboshaft.plant.Plant.set_condition`: None = follow the scenario again)."""
    q = CONDITION_PARAMS[name]
    return {q: None if q in FOLLOWABLE and value < 0 else value}


def unsolvable(plant, changes: dict[str, float]) -> str | None:
    """None, or why ``plant`` would have no steady state with the flight condition and health
    ``changes`` (parameter name -> new value) make (the rotor needs more than the engine gives
    within its governor's limits, or a coupled trim there fails): such a change is refused, not
    run into."""
    if not any(n.startswith(("condition.", "health.")) for n in changes):
        return None
    from turboshaft.errors import TurboshaftError
    from turboshaft.plant import check_flyable, coupled_trim

    fp = plant.flight_at(plant.t)
    sfp = plant.scenario.flight(plant.t)
    cond = {q: getattr(fp, q) for q in ("altitude", "speed", "mass", "delta_T")}
    for n, q in CONDITION_PARAMS.items():
        if n in changes:
            v = changes[n]
            cond[q] = getattr(sfp, q) if q in FOLLOWABLE and v < 0 else v
    health = plant.health.replace(**{HEALTH_PARAMS[n]: v for n, v in changes.items() if n in HEALTH_PARAMS})
    try:
        check_flyable(cond["altitude"], cond["speed"], 0.0, cond["mass"], cond["delta_T"], health)
        coupled_trim(cond["altitude"], cond["speed"], health, mass=cond["mass"], delta_T=cond["delta_T"])
    except (TurboshaftError, ValueError) as exc:
        return (f"the plant has no steady state at {cond['altitude']:g} m, {cond['speed']:g} m/s, "
                f"{cond['mass']:.0f} kg, ISA{cond['delta_T']:+g} K with that health: {exc}")
    return None
