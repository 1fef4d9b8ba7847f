"""``turboshaft case``: the paper's case studies on the host plant and the adaptive model."""

from __future__ import annotations

import json
import sys

from turboshaft.errors import TurboshaftError

NAMES = ("fig6", "fig7", "fig8", "table2", "table3", "custom")


def add_parser(sub) -> None:
    p = sub.add_parser("case", help="run a case study of the paper (plant + adaptive model) and print its figures",
                       description="fig6, fig7, fig8, table2 (4 points), table3 (2 points), or custom "
                       "(--altitude, --speed, --health). Deterioration at t = 5 s, 40 s in 50 ms frames.")
    p.add_argument("name", choices=NAMES)
    p.add_argument("--method", default="mrr", choices=("mrr", "rr", "lssvr", "bpnn", "ekf", "all"),
                   help="health estimator (default mrr, the paper's MRR-LSSVR; all: every method in one run)")
    p.add_argument("--altitude", type=float, help="custom: altitude [m]")
    p.add_argument("--speed", type=float, help="custom: forward speed [m/s]")
    p.add_argument("--health", nargs="*", default=[], metavar="NAME=VALUE", help="custom: D_com=.. D_gas=.. D_pow=..")
    p.add_argument("--seed", type=int, default=0, help="sensor-noise seed")
    p.add_argument("--json", action="store_true", help="print a JSON list, one object per point")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.commands.trim import parse_health
    from turboshaft.control.scenario import Scenario
    from turboshaft.experiments import cases

    try:
        if args.name == "custom":
            if args.altitude is None or args.speed is None:
                raise ValueError("custom needs --altitude and --speed")
            h = parse_health(args.health).as_dict()
            points = [Scenario(name="custom", duration=40.0, altitude=args.altitude, speed=args.speed,
                               health_events=[(5.0, {k: h[k] for k in ("D_com", "D_gas", "D_pow")})])]
        else:
            points = cases.scenarios(args.name)
        methods = cases.METHODS if args.method == "all" else (args.method,)
        results = []
        for method in methods:
            model = cases.estimator(method, log=lambda m: print(m, file=sys.stderr, flush=True))
            for sc in points:
                print(f"running {sc.name} ({sc.altitude:.0f} m, {sc.speed:.0f} m/s) with {method} ...",
                      file=sys.stderr, flush=True)
                results.append(cases.run_case(sc, method, model=model, seed=args.seed))
    except (ValueError, TurboshaftError) as exc:
        print(f"turboshaft case: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(results, indent=1))
        return 0
    print(f"{'method':<7}{'point':<10}{'H':>6}{'Vx':>5} | {'D_true':>23} | {'D_est':>26} | {'E1 %':>6} | {'SMC_r':>6} {'SMC':>6} "
          f"{'HPP_r kW':>9} {'HPP kW':>8} {'E2 %':>5} | {'us med/p99':>11} | {'t_resp s':>8}")
    for r in results:
        dt = " ".join(f"{v:+.3f}" for v in r["D_true"].values())
        de = " ".join(f"{v:+.4f}" for v in r["D_est"].values())
        print(f"{r['method']:<7}{r['name']:<10}{r['H']:6.0f}{r['Vx']:5.0f} | {dt:>23} | {de:>26} | {r['E1_max_pct']:6.2f} | "
              f"{r['SMC_r']:6.3f} {r['SMC']:6.3f} {r['HPP_r'] / 1e3:9.2f} {r['HPP'] / 1e3:8.2f} {r['E2_max_pct']:5.2f} | "
              f"{r['compute_us_median']:5.1f}/{r['compute_us_p99']:5.1f} | {r['response_time_s']:8.2f}")
    return 0
