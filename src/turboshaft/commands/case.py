"""``turboshaft case``: the paper's case studies on the host plant and the adaptive model."""

from __future__ import annotations

import json
import sys

from turboshaft.commands.common import add_executor, add_health, add_json, add_seed, add_seeds, image_path
from turboshaft.errors import TurboshaftError
from turboshaft.estimation.fuel import ONBOARD
from turboshaft.estimation.registry import METHODS
from turboshaft.fileio import to_stderr
from turboshaft.sensor_faults import SensorFault

NAMES = ("fig6", "fig7", "fig8", "table2", "table3", "all", "custom")


def add_parser(sub) -> None:
    p = sub.add_parser("case", help="run a case study of the paper (plant + adaptive model) and print its figures",
                       description="fig6, fig7, fig8, table2 (4 points), table3 (2 points), all (the nine points), or "
                       "custom (--altitude, --speed, --health). Deterioration at t = 5 s, 40 s in 50 ms frames. E1 is "
                       "the paper's: relative to the true value (a true 0 against full scale 0.03); 'fs %' is the "
                       "error against full scale 0.03. With --seeds K every figure is the mean over K sensor-noise "
                       "seeds, with its worst seed beside it.")
    p.add_argument("name", choices=NAMES, nargs="?", help="a paper point or group (or --scenario)")
    p.add_argument("--scenario", metavar="NAME|FILE",
                   help="judge any flight instead: a suite flight (turboshaft/data/flights), a built-in scenario, a "
                   "TOML file, or 'suite' (every suite flight). Reports the paper's E1 of the mean estimate in each "
                   "judged window ([[judge]] in the file, else every quasi-steady stretch from 10 s after the last "
                   "change) and the onboard model's per-frame HPP and SMC errors (max, p95; not in the 15 s after a "
                   "step of health)")
    p.add_argument("--model-file", metavar="NPZ",
                   help="a learned model file for --method (e.g. turboshaft train's build/estimators/estimator_mrr_level.npz) "
                   "instead of the shipped or cached one")
    p.add_argument("--plot", type=image_path, metavar="PNG", help="--scenario: the figure of the first seed's flight at PNG (one flight and method: its own, or its sensor fault's; "
                   "several: one overview, a row each)")
    p.add_argument("--method", default="mrr", choices=(*METHODS, "all"),
                   help="health estimator (default mrr: MRR-LSSVR's tracking gain on the onboard model's residuals, "
                   "for any flight; mrr-level: MRR-LSSVR trained on the level line; mrr-paper: the same with the "
                   "paper's settings; all: every method)")
    p.add_argument("--altitude", type=float, help="custom: altitude [m]")
    p.add_argument("--speed", type=float, help="custom: forward speed [m/s]")
    p.add_argument("--duration", type=float, default=40.0, help="custom: seconds to run (default 40; event at 5 s)")
    p.add_argument("--mass", type=float, help="custom: gross mass [kg] (default the paper's 6,356 kg)")
    p.add_argument("--delta-t", type=float, default=0.0, help="custom: ISA deviation of the day [K] (default 0)")
    p.add_argument("--climb-rate", type=float, default=0.0,
                   help="custom: climb rate held from t = 0 [m/s] (negative: a descent; default 0)")
    add_health(p, "custom: D_com=.. D_gas=.. D_pow=.. (any of the six; the estimators see three)")
    add_seed(p, "first sensor-noise seed (default 0)")
    add_seeds(p)
    p.add_argument("--filter", metavar="SPEC", help="the adaptive loop's filter on the estimates: none, "
                   "lowpass:TAU (TAU in s) or cusum (mean since the last detected change; default: the method's)")
    p.add_argument("--onboard", choices=ONBOARD, help="how the onboard model is solved at the measured speeds: "
                   "steady (both spools in balance, the paper's) or gas-path (its fuel matched to the measured gas "
                   "path every frame, so that SMC and HPP follow a manoeuvre); default: the method's (gas-path for "
                   "mrr, steady for the others)")
    add_executor(p, "the seeds' runs (with --seeds K)")
    add_json(p, "a JSON list, one object per point and method")
    p.set_defaults(func=run)


def _flag(r: dict) -> str:
    return "  << outside the training envelope: " + "; ".join(r["outside"]) if r.get("outside") else ""


def _row(r: dict) -> str:
    if "summary" not in r:
        dt = " ".join(f"{v:+.3f}" for v in r["D_true"].values())
        de = " ".join(f"{v:+.4f}" for v in r["D_est"].values())
        return (f"{r['method']:<10}{r['name']:<10}{r['H']:6.0f}{r['Vx']:5.0f} | {dt:>20} | {de:>23} | "
                f"{r['E1_max_pct']:6.2f} {r['full_scale_err_pct']:6.2f} | {r['SMC_r']:6.3f} {r['SMC']:6.3f} "
                f"{r['HPP_r'] / 1e3:8.2f} {r['HPP'] / 1e3:8.2f} {r['E2_max_pct']:5.2f} | "
                f"{r['compute_us_median']:5.1f}/{r['compute_us_p99']:6.1f} | {r['response_time_s']:6.2f}{_flag(r)}")
    s = r["summary"]
    dt = " ".join(f"{v:+.3f}" for v in r["D_true"].values())
    de = " ".join(f"{s['D_est'][n]['mean']:+.4f}" for n in r["D_true"])
    e1, fs, e2, rt = s["E1_max_pct"], s["full_scale_err_pct"], s["E2_max_pct"], s["response_time_s"]
    return (f"{r['method']:<10}{r['name']:<10}{r['H']:6.0f}{r['Vx']:5.0f} | {dt:>20} | {de:>23} | "
            f"{e1['mean']:5.2f} ±{e1['std']:4.2f} {e1['worst']:5.2f} | {fs['mean']:5.2f} | "
            f"{e2['mean']:5.2f} {e2['worst']:5.2f} | {s['compute_us_median']['mean']:6.1f} | "
            f"{rt['mean']:5.1f} {rt['worst']:5.1f}{_flag(r['runs'][0])}")


def _flight_rows(results: list[dict], seeds: int) -> list[str]:
    lines = [f"{seeds} seed(s): mean ± std over seeds (worst seed); E1 the paper's, of the mean estimate in each "
             "window; HPP/SMC: the onboard model against the real engine, per frame",
             f"{'flight':<18}{'method':<10} | {'E1 % worst window':>22} | {'per window E1 % (mean)':<34} | "
             f"{'HPP max %':>15} {'p95':>6} | {'SMC max %':>15} {'p95':>6}"]
    for r in results:
        s = r["summary"]
        e1, hm, hp, sm, sp = (s[k] for k in ("E1_max_pct", "HPP_err_max_pct", "HPP_err_p95_pct", "SMC_err_max_pct",
                                             "SMC_err_p95_pct"))
        per = ", ".join(f"{w['mean']:.2f}" for w in s["windows"]) or "(no window)"
        lines.append(f"{r['name']:<18}{r['method']:<10} | {e1['mean']:8.2f} ±{e1['std']:6.2f} ({e1['worst']:6.2f}) | "
                     f"{per:<34} | {hm['mean']:6.2f} ({hm['worst']:6.2f}) {hp['mean']:6.2f} | "
                     f"{sm['mean']:6.2f} ({sm['worst']:6.2f}) {sp['mean']:6.2f}")
    for r in results:
        lines += _fault_lines(r)
    return lines


def _fault_lines(r: dict) -> list[str]:
    """The sensor validation's verdict on each seed of one flight and method: what the first
    fault event became (or, with none, the alarms raised)."""
    out = []
    for run in r["runs"]:
        f = run["faults"]
        if f["fault"] == "none":
            if f["alarms"]:
                a = f["false_alarm"]
                out.append(f"  {r['name']} {r['method']} seed {run['seed']}: no fault injected, {f['alarms']} "
                           f"alarm(s), the first {a[1]} {a[2]} at {a[0]:.2f} s")
            continue
        found = {"none": "not detected", "suspected": "detected, not isolated (the estimate held)"}.get(
            f["found"], f"isolated as {f['found']} {f['found_kind']}" + ("" if f["channel_right"] else " (WRONG)"))
        after = "" if f["window"] is None else (
            f"; from {f['window'][0]:.1f} s: E1 {f['E1_pct']:.2f} %, HPP {f['HPP_err_max_pct']:.2f} %, SMC "
            f"{f['SMC_err_max_pct']:.2f} % max, {f['held_share']:.0%} held")
        det = "" if f["detected_s"] != f["detected_s"] else f", detected after {f['detected_s']:.2f} s"
        iso = "" if f["isolated_s"] != f["isolated_s"] else f", isolated after {f['isolated_s']:.2f} s"
        out.append(f"  {r['name']} {r['method']} seed {run['seed']}: {f['fault']} at {f['onset']:g} s: {found}"
                   f"{det}{iso}{after}")
    return out


def run_flights(args, methods, log) -> int:
    """``case --scenario``: judge flights (:func:`turboshaft.studies.flights.fly_all`, judged by
    :mod:`turboshaft.evaluation.flights`), print or draw them."""
    from turboshaft.control.scenario import get
    from turboshaft.reports.flight_report import plot_flights
    from turboshaft.studies import flights

    flown = flights.suite() if args.scenario == "suite" else [get(args.scenario)]
    grouped = flights.fly_all(flown, methods, range(args.seed, args.seed + args.seeds), args.model_file,
                              args.onboard, record_first=bool(args.plot), log=log)
    if args.plot:
        if _plot_faults(grouped, flown, args.plot, log):
            for g in grouped:
                g["runs"][0].pop("history", None)
        else:
            plot_flights(grouped, args.plot, log=log)
    if args.json:
        print(json.dumps(grouped, indent=1))
        return 0
    for line in _flight_rows(grouped, args.seeds):
        print(line)
    return 0


def _plot_faults(grouped: list[dict], flown: list, path, log) -> bool:
    """One flight and method with a sensor fault: PATH is its fault figure instead (the first
    seed: the reading, the channel's status, the estimates against the same flight without the
    fault); True when it drew. Several: the overview is drawn, and how to get a fault's own
    figure said."""
    from dataclasses import replace

    from turboshaft.reports.fault_report import plot_fault
    from turboshaft.studies.faults import recorded

    scenarios = {sc.name: sc for sc in flown}
    faulty = [g for g in grouped if any(isinstance(f, SensorFault) for _, f in scenarios[g["name"]].sensor_events)]
    if not faulty:
        return False
    if len(grouped) > 1:
        log("figure: a sensor fault's own figure is drawn for one flight and one method (--method M)")
        return False
    g = faulty[0]
    sc, seed = scenarios[g["name"]], g["seeds"][0]
    plot_fault(recorded(sc, seed, g["method"]), recorded(replace(sc, sensor_events=[]), seed, g["method"]), path)
    log(f"figure: {path} (the fault, its status, the estimates against the flight without it)")
    return True


def _points(args, log) -> list:
    """The paper's points the arguments name (or the custom one)."""
    from turboshaft.commands.trim import parse_health
    from turboshaft.evaluation.paper import POINTS
    from turboshaft.studies import cases

    if args.name == "all":
        return [s for n in POINTS for s in cases.scenarios(n)]
    if args.name != "custom":
        return cases.scenarios(args.name)
    if args.altitude is None or args.speed is None:
        raise ValueError("custom needs --altitude and --speed")
    given = parse_health(args.health).as_dict()
    # every parameter given deteriorates the host's engine; the estimators see only three
    h = {k: v for k, v in given.items() if v != 0.0 or k in ("D_com", "D_gas", "D_pow")}
    for w in cases.outside_paper_ranges(args.altitude, args.speed, h):
        log(f"note: {w}")
    return [cases.custom_scenario("custom", args.altitude, args.speed, h, args.duration, mass=args.mass,
                                  delta_T=args.delta_t, climb_rate=args.climb_rate)]


def _check(args) -> None:
    from turboshaft.estimation.registry import method as registered

    if args.seeds < 1:
        raise ValueError(f"--seeds must be at least 1, got {args.seeds}")
    if args.model_file is not None and (args.method == "all" or registered(args.method).kind == "model-based"):
        raise ValueError(f"--model-file is a learned model for one learned method, not --method {args.method}")
    if (args.scenario is None) == (args.name is None):
        raise ValueError("give one of: a paper point (fig6 ... custom), or --scenario NAME|FILE|suite")


def run(args) -> int:
    from turboshaft.studies import cases

    methods = tuple(METHODS) if args.method == "all" else (args.method,)
    try:
        _check(args)
        if args.scenario is not None:
            return run_flights(args, methods, to_stderr)
        results = cases.run_points(_points(args, to_stderr), methods, range(args.seed, args.seed + args.seeds),
                                   args.filter, args.model_file, args.onboard, scheduler=args.scheduler,
                                   workers=args.workers, scheduler_timeout=args.scheduler_timeout, log=to_stderr)
    except (ValueError, TurboshaftError) as exc:
        print(f"turboshaft case: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(results, indent=1))
        return 0
    if args.seeds == 1:
        print(f"{'method':<10}{'point':<10}{'H':>6}{'Vx':>5} | {'D_true':>20} | {'D_est':>23} | {'E1 %':>6} {'fs %':>6} | "
              f"{'SMC_r':>6} {'SMC':>6} {'HPP_r kW':>8} {'HPP kW':>8} {'E2 %':>5} | {'us med/p99':>12} | {'t_resp':>6}")
    else:
        print(f"{args.seeds} seeds from {args.seed}: mean ± std and worst seed")
        print(f"{'method':<10}{'point':<10}{'H':>6}{'Vx':>5} | {'D_true':>20} | {'D_est (mean)':>23} | "
              f"{'E1 % mean':>10} {'worst':>5} | {'fs %':>5} | {'E2 %':>5} {'worst':>5} | {'us':>6} | "
              f"{'t_resp':>5} {'worst':>5}")
    for r in results:
        print(_row(r))
    print("E1: the paper's (relative to the true value; a true 0 against full scale 0.03). fs: largest error "
          "against full scale 0.03. E2: SMC and HPP. t_resp: s after the event.")
    return 0
