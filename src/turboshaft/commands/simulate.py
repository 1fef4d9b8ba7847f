"""``turboshaft simulate``: run a scenario on the host plant; write every truth and sensor
channel per frame to CSV and, optionally, a figure of the main channels."""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time

from turboshaft.commands.common import add_seed, image_path
from turboshaft.errors import TurboshaftError


def add_parser(sub) -> None:
    p = sub.add_parser("simulate", help="run a scenario on the host plant (helicopter, controllers, engine, sensors)",
                       description="Run a built-in scenario (fig6, fig7, fig8, table2_1..4, table3_1..2, accel, climb), "
                       "a suite flight or a TOML scenario file in 50 ms frames; write truth and sensor channels per frame.")
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--scenario", metavar="NAME|FILE", help="closed loop: helicopter, controllers, engine, sensors")
    what.add_argument("--fuel", metavar="FILE.csv|fig9|fig10", help="open loop, the engine alone: a fuel schedule "
                      "(columns time_s and wf_lb_per_hr or wf_kg_per_s), from a trim at its first fuel flow, or the "
                      "report's step of Fig. 9 (400 -> 775 lb/hr) or Fig. 10 (400 -> 125 lb/hr); with --hold-np as "
                      "the report runs them (Np held by suppressing its integration)")
    np_ = p.add_mutually_exclusive_group()
    np_.add_argument("--hold-np", action="store_true", help="with --fuel: hold the power-turbine speed at 100 %%")
    np_.add_argument("--free-np", action="store_true",
                     help="with --fuel: let the unloaded power turbine run free (it runs away: 224 %% on fig9)")
    p.add_argument("--no-heat-sink", action="store_true",
                   help="leave out the station-4.1 heat sink (T41 follows the combustor at once)")
    p.add_argument("--altitude", type=float, default=0.0, help="with --fuel: altitude [m] (default 0)")
    p.add_argument("--speed", type=float, default=0.0, help="with --fuel: forward speed [m/s] (default 0)")
    p.add_argument("--out", required=True, metavar="run.csv", help="CSV file to write")
    p.add_argument("--plot", type=image_path, metavar="run.png", help="also draw the main channels to this image")
    add_seed(p)
    p.add_argument("--no-noise", action="store_true", help="measurements equal the truth")
    p.add_argument("--dt", type=float, default=0.05, help="frame time [s] (default 0.05)")
    p.add_argument("--integrator", choices=("euler", "heun"), default=None,
                   help="engine integrator (default: euler for --scenario, the plant's once-per-frame solve; heun, "
                   "second order, for --fuel, as engine-report runs the engine alone)")
    # before 0.2 the integrator was --method, the name every other command gives the estimator
    p.add_argument("--method", dest="integrator", choices=("euler", "heun"), help=argparse.SUPPRESS)
    p.set_defaults(func=run)


#: frame times the plant is run with [s]: below 1 ms a scenario takes millions of frames; above
#: 100 ms the explicit integration of the spool and governor dynamics is no longer accurate (at
#: 5 s Np ran to 108 %)
DT_RANGE = (1e-3, 0.1)
#: rows kept in memory for --plot (every k-th frame beyond that); the CSV gets every frame
PLOT_ROWS = 20000


def run_fuel(args) -> int:
    """Open loop: the engine alone on a fuel schedule (see the --fuel help)."""
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.dynamics import FuelSchedule, run_fuel_schedule
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.engine.report_tables import FUEL_STEPS, fuel_step, report_row
    from turboshaft.fileio import OutputError, atomic_output

    try:
        if not (args.hold_np or args.free_np):
            raise ValueError("--fuel runs the engine alone, with no load on its power turbine: give --hold-np (the "
                             "report's open-loop test, Np held at 100 %) or --free-np (Np runs away: 224 % on fig9)")
        if not (math.isfinite(args.dt) and DT_RANGE[0] <= args.dt <= DT_RANGE[1]):
            raise ValueError(f"--dt must be between {DT_RANGE[0]:g} and {DT_RANGE[1]:g} s, got {args.dt}")
        schedule = fuel_step(args.fuel) if args.fuel in FUEL_STEPS else FuelSchedule.from_csv(args.fuel)
        t0 = time.perf_counter()
        states = run_fuel_schedule(TurboshaftEngine(), FlightCondition(args.altitude, args.speed), schedule,
                                   dt=args.dt, hold_np=args.hold_np, method=args.integrator or "heun",
                                   heat_sink=not args.no_heat_sink)
        wall = time.perf_counter() - t0
    except (ValueError, TurboshaftError) as exc:
        print(f"turboshaft simulate: {exc}", file=sys.stderr)
        return 2
    rows = [report_row(i * args.dt, st) for i, st in enumerate(states)]
    try:
        with atomic_output(args.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    except OutputError as exc:
        print(f"turboshaft simulate: {exc}", file=sys.stderr)
        return 2
    hs = "no heat sink" if args.no_heat_sink else "heat sink"
    print(f"{args.fuel}: {len(rows) - 1} steps of {args.dt * 1e3:.0f} ms in {wall:.2f} s, Np "
          f"{'held' if args.hold_np else 'free (no load)'}, {hs}; wrote {args.out}")
    if args.plot:
        from turboshaft.reports.engine_report import plot_report_units

        plot_report_units([rows], args.plot, title=f"fuel schedule {args.fuel}" + (", Np held" if args.hold_np else "")
                          + f", {hs}")
        print(f"wrote {args.plot}")
    return 0


def run(args) -> int:
    import math

    from turboshaft.fileio import OutputError, check_paths

    try:
        check_paths({"--out": args.out, "--plot": args.plot},
                    {"--scenario": args.scenario, "--fuel": args.fuel})
    except OutputError as exc:
        print(f"turboshaft simulate: {exc}", file=sys.stderr)
        return 2
    if args.fuel:
        return run_fuel(args)

    from turboshaft.control.scenario import get
    from turboshaft.fileio import OutputError, atomic_output
    from turboshaft.plant import Plant
    from turboshaft.reports.plant_figure import plot
    from turboshaft.sensors import SensorModel

    try:
        if not (math.isfinite(args.dt) and DT_RANGE[0] <= args.dt <= DT_RANGE[1]):
            raise ValueError(f"--dt must be between {DT_RANGE[0]:g} and {DT_RANGE[1]:g} s, got {args.dt}")
        scenario = get(args.scenario)
        plant = Plant(scenario, SensorModel(seed=args.seed, enabled=not args.no_noise), dt=args.dt, method=args.integrator or "euler",
                      heat_sink=not args.no_heat_sink)
    except (ValueError, TurboshaftError) as exc:
        print(f"turboshaft simulate: {exc}", file=sys.stderr)
        return 2
    first = plant.frame.row()
    n_total = round(scenario.duration / args.dt)
    keep_every = max(1, math.ceil((n_total + 1) / PLOT_ROWS))
    rows = [first] if args.plot else None
    t0 = time.perf_counter()
    code, frames, note = 0, 0, ""
    try:
        with atomic_output(args.out, "w", newline="", keep_partial=True) as f:
            # rows stream to the file as they are computed: memory stays flat, and an interrupted
            # or failed run still leaves every frame it computed (the file is renamed into place
            # when the block ends, also on Ctrl-C and on a solver failure)
            w = csv.DictWriter(f, fieldnames=list(first))
            f.write(",".join(csv_column(k) for k in first) + "\r\n")    # names with their units
            w.writerow(first)
            try:
                for i, frame in enumerate(plant.run(), start=1):
                    r = frame.row()
                    w.writerow(r)
                    frames = i
                    if rows is not None and i % keep_every == 0:
                        rows.append(r)
                    if i % 200 == 0 or i == n_total:
                        print(f"  t = {frame.t:6.2f} s / {scenario.duration:.0f} s  Np {frame.state.Np:7.3f} %  "
                              f"Ng {frame.state.Ng:7.3f} %", file=sys.stderr, flush=True)
            except TurboshaftError as exc:
                code, note = 3, f"stopped at t = {plant.t:.2f} s: {exc}"
            except KeyboardInterrupt:
                code, note = 130, f"interrupted at t = {plant.t:.2f} s"
    except OutputError as exc:
        print(f"turboshaft simulate: {exc} ({frames} frames had been computed)", file=sys.stderr)
        return 2
    wall = time.perf_counter() - t0
    if code:
        print(f"turboshaft simulate: {note}; the {frames} frames computed are in {args.out}", file=sys.stderr)
        return code
    print(f"{scenario.name}: {frames} frames of {args.dt * 1e3:.0f} ms in {wall:.2f} s "
          f"(real-time factor {scenario.duration / wall:.0f}); wrote {args.out}")
    if args.plot:
        plot(rows, args.plot, title=f"{scenario.name}: {scenario.description}")
        print(f"wrote {args.plot}")
    return 0


#: how a unit is spelled in a CSV column name (as the fuel-step CSV spells them: T41_R, WF_lb_per_hr)
_UNIT_SPELLING = {"m/s": "m_per_s", "kg/s": "kg_per_s", "%": "pct", "N m": "N_m", "1": "", "": ""}


def csv_column(name: str) -> str:
    """A CSV column name of a :meth:`PlantFrame.row` record with its unit: ``T41_K``, ``p3_Pa``,
    ``Ng_pct``, ``meas_T2_K``; plain for dimensionless records (``SMC``, ``D_com``, ``limit``)."""
    from turboshaft.plant import truth_unit
    from turboshaft.signals import UNITS

    base = name[5:] if name.startswith("meas_") else name
    u = UNITS[base] if name.startswith("meas_") else truth_unit(base)
    u = _UNIT_SPELLING.get(u, u)
    return f"{name}_{u}" if u else name
