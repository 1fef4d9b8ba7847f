"""``turboshaft demo``: the main job (what ``make demo`` runs)."""

from __future__ import annotations

import sys
from pathlib import Path

from turboshaft.commands.common import add_domain


def add_parser(sub) -> None:
    p = sub.add_parser("demo", help="the main job (what make demo runs): the node graph on Fig. 7 recorded to bags/demo.mcap, its result table, then the paper's case studies beside its errors",
                       description="Runs the node graph (host, slave, recorder as processes) on the paper's Fig. 7 "
                       "case, prints the result table from the bag, then the paper's other case studies beside its "
                       "published errors.")
    p.add_argument("--record", default="bags/demo.mcap", help="bag to record (default bags/demo.mcap)")
    add_domain(p)
    p.set_defaults(func=run)


def run(args) -> int:
    """The main job: host and slave as two ROS 2 processes on the paper's Fig. 7 case, recorded
    to an MCAP bag, the result table read back from the bag; then the paper's other case
    studies (in one process) beside its published errors."""
    from turboshaft.control.scenario import get
    from turboshaft.evaluation import paper
    from turboshaft.ros.launch import exit_code_for
    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.results import format_results
    from turboshaft.studies import cases
    from turboshaft.training.baselines import build

    bag = args.record
    print(f"== 1. Node graph: engine_plant (host) + adaptive_model (slave) + recorder, paper Fig. 7, lockstep; "
          f"bag {bag} ==", flush=True)
    from turboshaft.errors import TurboshaftError

    if Path(bag).is_dir():
        import shutil

        shutil.rmtree(bag)                 # a rosbag2 bag directory from an earlier demo
    elif Path(bag).exists():
        Path(bag).unlink()
    try:
        out = launch("fig7", bag, 0.0, domain_id=args.domain_id, log=lambda m: print("  " + m, flush=True))
    except (TurboshaftError, ValueError) as exc:
        print(f"turboshaft demo: {exc}", file=sys.stderr)
        return exit_code_for(exc)
    if "results" in out:
        print("  " + format_results(out["results"]).replace("\n", "\n  "))
    if out["status"] != "ok":
        print(f"  the node graph: {out['status']}: {out['reason']}", flush=True)
    ok = out["status"] == "ok"

    print("\n== 2. The paper's case studies (host plant + adaptive model in one process, MRR-LSSVR) ==", flush=True)
    model = build("mrr")
    names = paper.POINTS
    print(f"  {'case':<9}{'H m':>6}{'Vx':>4} | {'D true':>20} | {'D estimated':>23} | {'E1 %':>5} {'paper':>5} | "
          f"{'SMC_r':>6} {'SMC':>6} | {'HPP_r kW':>8} {'HPP kW':>8} | {'E2 %':>5} | {'est. us':>7}")
    for n in names:
        r = cases.run_case(get(n), "mrr", model=model)
        dt = " ".join(f"{v:+.3f}" for v in r["D_true"].values())
        de = " ".join(f"{v:+.4f}" for v in r["D_est"].values())
        pub = paper.published_e1(n)
        pub = f"{pub:5.2f}" if pub is not None else "    -"
        print(f"  {n:<9}{r['H']:6.0f}{r['Vx']:4.0f} | {dt:>20} | {de:>23} | {r['E1_max_pct']:5.2f} {pub} | "
              f"{r['SMC_r']:6.3f} {r['SMC']:6.3f} | {r['HPP_r'] / 1e3:8.2f} {r['HPP'] / 1e3:8.2f} | "
              f"{r['E2_max_pct']:5.2f} | {r['compute_us_median']:7.1f}", flush=True)
    print("  (E1: the paper's, the largest error of the three estimates relative to the true value (a true 0 "
          "against full scale 0.03), mean of the last 5 s; E2: of SMC and HPP; one sensor seed here: the report "
          "gives means over 10 seeds — turboshaft report)")
    return 0 if ok else out["exit_code"]
