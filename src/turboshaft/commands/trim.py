"""``turboshaft trim``: one steady state of the engine (at a given power or fuel flow) or of the
coupled helicopter and engine (without ``--power`` and ``--fuel``: the engine delivers the
rotor's required power at Np = 100 % for the gross mass and the day), printed as JSON or a
table."""

from __future__ import annotations

import json
import math
import sys

from turboshaft.commands.common import add_health
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import NAMES, Health
from turboshaft.engine.stations import TABLE1, unit
from turboshaft.errors import TurboshaftError


def add_parser(sub) -> None:
    p = sub.add_parser(
        "trim", help="steady state of the engine at a flight condition and load",
        description="Solve the engine's steady state (Newton-Raphson) at a flight condition, power-turbine "
        "speed and delivered power. SI units; Ng and Np in percent of rated.")
    p.add_argument("--altitude", type=float, required=True, metavar="M", help="altitude H [m]")
    p.add_argument("--speed", type=float, required=True, metavar="MPS", help="forward speed Vx [m/s]")
    p.add_argument("--power", type=float, default=None, metavar="W",
                   help="power-turbine shaft power [W]; without it and --fuel, the rotor's required power (coupled trim)")
    p.add_argument("--fuel", type=float, default=None, metavar="KGPS",
                   help="fuel flow [kg/s] instead of a power (the report's Figs 6-7 are against fuel flow; ground idle "
                   "is about 0.016 kg/s = 125 lb/hr at sea level)")
    p.add_argument("--mass", type=float, default=None, metavar="KG",
                   help="coupled trim: helicopter gross mass [kg] (default the paper's 6,356 kg; the airframe's "
                   "range is refused beyond)")
    p.add_argument("--climb-rate", type=float, default=0.0, metavar="MPS",
                   help="climb rate for the coupled trim [m/s] (default 0)")
    p.add_argument("--np", type=float, default=100.0, metavar="PCT", dest="np_pct",
                   help="power-turbine speed [%% of 20900 rpm] (default 100)")
    add_health(p, f"health parameters, fractions (-0.01 = 1 %%); names: {', '.join(NAMES)}")
    p.add_argument("--ram-recovery", type=float, default=1.0, metavar="R",
                   help="fraction of the isentropic ram pressure rise recovered (default 1)")
    p.add_argument("--delta-t", type=float, default=0.0, metavar="K", help="ISA temperature offset [K]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def parse_health(items: list[str]) -> Health:
    values = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"health item {item!r} is not NAME=VALUE")
        if name.strip() in values:
            raise ValueError(f"--health gives {name.strip()} twice ({values[name.strip()]:g} and {value}): give it once")
        try:
            values[name.strip()] = float(value)
        except ValueError:
            raise ValueError(f"health value of {name!r} is not a number: {value!r}") from None
    return Health.from_mapping(values)


def run(args) -> int:
    try:
        for name in ("altitude", "speed", "power", "fuel", "mass", "np_pct", "ram_recovery", "delta_t", "climb_rate"):
            v = getattr(args, name)
            if v is not None and not math.isfinite(v):
                raise ValueError(f"--{name.replace('_pct', '').replace('_', '-')} must be a finite number, got {v}")
        if args.power is not None and args.fuel is not None:
            raise ValueError("give --power [W] or --fuel [kg/s], not both")
        if args.power is not None and args.power <= 0:
            raise ValueError(f"--power must be positive (watts delivered by the power turbine), got {args.power}; "
                             "for idle, where the power turbine may absorb power, trim by --fuel")
        if args.fuel is not None and args.fuel <= 0:
            raise ValueError(f"--fuel must be positive (kg/s), got {args.fuel}")
        from turboshaft.control.scenario import check_value

        check_value("delta_T", args.delta_t)
        if args.mass is not None:
            check_value("mass", args.mass)
        health = parse_health(args.health)
        hpp = None
        if args.power is None and args.fuel is None:
            from turboshaft.helicopter.rotor import PAPER_MASS
            from turboshaft.plant import check_flyable, coupled_trim

            if args.np_pct != 100.0 or args.ram_recovery != 1.0:
                raise ValueError("the coupled trim (no --power, no --fuel) runs at Np = 100 % and full ram recovery: "
                                 "for another --np or --ram-recovery give --power W or --fuel KGPS")
            mass = PAPER_MASS if args.mass is None else args.mass
            # past the governor's limits the engine holds its limit and the rotor slows: no steady state
            check_flyable(args.altitude, args.speed, args.climb_rate, mass, args.delta_t, health)
            state, hpp = coupled_trim(args.altitude, args.speed, health, climb_rate=args.climb_rate,
                                      mass=mass, delta_T=args.delta_t)
        else:
            if args.mass is not None or args.climb_rate != 0.0:
                raise ValueError("--mass and --climb-rate belong to the coupled trim (no --power, no --fuel)")
            cond = FlightCondition(args.altitude, args.speed, args.delta_t, args.ram_recovery)
            state = TurboshaftEngine(health).trim(cond, power=args.power, wf=args.fuel, np_pct=args.np_pct)
    except (ValueError, TurboshaftError) as exc:
        print(f"turboshaft trim: {exc}", file=sys.stderr)
        return 3 if isinstance(exc, RuntimeError) else 2
    out = {name: float(getattr(state, name)) for name in TABLE1}
    out.update(Wf=float(state.Wf), power=float(state.power), torque=float(state.torque), SMC=float(state.SMC),
               converged=bool(state.converged), iterations=int(state.iterations),
               residual_norm=float(state.residual_norm), warnings=state.warnings, health=state.health)
    if hpp is not None:
        out["HPP"] = float(hpp)
    if args.json:
        print(json.dumps(out))
    else:
        for key in list(TABLE1) + ["Wf", "power", "torque", "SMC", "iterations"] + (["HPP"] if hpp else []):
            print(f"{key:>10} = {out[key]:.6g} {unit(key) if key != 'iterations' else ''}".rstrip())
        for w in state.warnings:
            print(f"warning: {w}")
    return 0
