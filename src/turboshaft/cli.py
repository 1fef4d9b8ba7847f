"""The ``turboshaft`` command.

Each subcommand lives in the module that owns its work and is imported only when it runs,
so ``turboshaft --help`` stays fast and never imports rclpy.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from turboshaft._version import __version__


def _add_doctor(sub) -> None:
    p = sub.add_parser(
        "doctor",
        help="check numpy/scipy, rclpy, the interface package and a two-process ROS 2 exchange",
        description="Check that this install can run the node graph: imports, and EngineMeasurements "
        "sent from one OS process to another on a private ROS_DOMAIN_ID.",
    )
    p.add_argument("--domain-id", type=int, help=_DOMAIN_HELP)
    p.set_defaults(func=lambda args: __import__("turboshaft.ros.doctor", fromlist=["run"]).run(args))


_DOMAIN_HELP = "ROS_DOMAIN_ID 0-101 (default: $ROS_DOMAIN_ID, else a random free one); a domain in use is refused"


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1 (argparse turns the ValueError into a usage error)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def _add_bench(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks that measure and print figures (never pass/fail)",
                       description="Benchmarks. They print figures and same-run ratios; they assert nothing.")
    which = p.add_subparsers(dest="bench", metavar="WHAT", required=True)
    lp = which.add_parser("learning", help="MRR-LSSVR, RR-LSSVR, LSSVR and BP-NN at the paper's size",
                          description="Training time, predict latency, throughput and support-vector counts "
                          "at N=2160, 8 inputs, 3 outputs, Q=300 (synthetic data).")
    lp.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    lp.add_argument("--samples", type=_positive_int, default=2160, help="training samples N (default 2160)")
    lp.add_argument("-q", "--q", type=_positive_int, default=300, help="support vectors Q (default 300)")
    lp.add_argument("--repeats", type=_positive_int, default=2000, help="calls per latency figure (default 2000)")
    lp.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_learning", fromlist=["main"]).main(args))
    ep = which.add_parser("engine", help="trim and transient-step timing, and the 121 x 64 envelope/health grid",
                          description="Median and p99 of warm and cold trims and of a 50 ms transient step; wall "
                          "time of the 121 x 64 grid on all cores.")
    ep.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    ep.add_argument("--repeats", type=_positive_int, default=300, help="timed calls per figure (default 300)")
    ep.add_argument("--no-grid", action="store_true", help="skip the grid")
    ep.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_engine", fromlist=["main"]).main(args))
    pp = which.add_parser("plant", help="real-time factor of the host plant on one core",
                          description="Simulated seconds per wall second of the integrated plant (Heun and Euler).")
    pp.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    pp.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_plant", fromlist=["main"]).main(args))
    rp = which.add_parser("ros", help="node graph: frame-to-estimate latency, lockstep rate, memory",
                          description="Round-trip latency of a frame to its estimate, highest lockstep frame rate "
                          "with no frame lost, resident memory of each node.")
    rp.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    rp.add_argument("--domain-id", type=int, help=_DOMAIN_HELP)
    rp.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_ros", fromlist=["main"]).main(args))
    sp = which.add_parser("soak", help="a long recorded lockstep run: frames lost per topic, memory growth, diagnostics rate",
                          description="Hover held for --frames lockstep frames (default 36,000 = 1,800 s simulated), "
                          "recorded: frames lost on every topic, resident-memory growth of each node after warm-up, "
                          "the diagnostics' rate.")
    sp.add_argument("--frames", type=_positive_int, default=36000, help="frames to run (default 36000)")
    sp.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    sp.add_argument("--domain-id", type=int, help=_DOMAIN_HELP)
    sp.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_soak", fromlist=["main"]).main(args))


def _demo(args) -> int:
    """The main job: host and slave as two ROS 2 processes on the paper's Fig. 7 case, recorded
    to an MCAP bag, the result table read back from the bag; then the paper's other case
    studies (in one process) beside its published errors."""
    from turboshaft.control.scenario import get
    from turboshaft.experiments import cases, paper
    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.results import format_results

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
    except TurboshaftError as exc:
        print(f"turboshaft demo: {exc}", file=sys.stderr)
        return 6
    if "results" in out:
        print("  " + format_results(out["results"]).replace("\n", "\n  "))
    if out["status"] != "ok":
        print(f"  the node graph: {out['status']}: {out['reason']}", flush=True)
    ok = out["status"] == "ok"

    print("\n== 2. The paper's case studies (host plant + adaptive model in one process, MRR-LSSVR) ==", flush=True)
    model = cases.estimator("mrr")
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


def _add_demo(sub) -> None:
    p = sub.add_parser("demo", help="the main job as far as it exists (what make demo runs)",
                       description="Runs the node graph (host, slave, recorder as processes) on the paper's Fig. 7 "
                       "case, prints the result table from the bag, then the paper's other case studies beside its "
                       "published errors.")
    p.add_argument("--record", default="bags/demo.mcap", help="bag to record (default bags/demo.mcap)")
    p.add_argument("--domain-id", type=int, help=_DOMAIN_HELP)
    p.set_defaults(func=_demo)


def _add_train(sub) -> None:
    p = sub.add_parser("train", help="train the shipped MRR-LSSVR health estimators on the plant's steady states",
                       description="Generate (or reuse) the 121 x 64 training grid, rank the candidates by PS, fit "
                       "the two shipped MRR-LSSVR estimators (mrr: settings chosen by cross-validation; mrr-paper: the "
                       "paper's settings), print held-out errors and write the model files.")
    p.add_argument("--out-dir", metavar="DIR", default="build/estimators",
                   help="folder for the model files (default build/estimators; the shipped ones are left alone)")
    p.add_argument("--ship", action="store_true", help="replace the shipped estimators in the package instead")
    p.add_argument("--select", action="store_true", help="choose v, gamma, Q and the training-noise level anew by "
                   "3-fold cross-validation on the training grid (minutes); prints the search table and writes "
                   "selection.md/.png/.json to --report-dir")
    p.add_argument("--report-dir", default="reports", help="folder for the --select report (default reports)")
    p.add_argument("--no-ps", action="store_true", help="skip the PS ranking")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(func=lambda args: __import__("turboshaft.experiments.train", fromlist=["main"]).main(args))


def _add_report(sub) -> None:
    p = sub.add_parser("report", help="write reports/paper_reproduction.md: every case, every method, figures",
                       description="Run every case study with every method and write the reproduction report with "
                       "the paper's numbers beside ours and figures in the manner of Figs 4, 6, 7, 8.")
    p.add_argument("--out-dir", default="reports", help="folder for the report and its figures (default reports)")
    p.add_argument("--seeds", type=int, default=10, help="sensor-noise seeds per point and method (default 10)")
    p.set_defaults(func=lambda args: __import__("turboshaft.experiments.report", fromlist=["main"]).main(args))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="turboshaft",
        description="Adaptive onboard model of a helicopter turboshaft engine.",
    )
    parser.add_argument("--version", action="version", version=f"turboshaft {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    _add_bench(sub)
    _add_demo(sub)
    _add_doctor(sub)
    _add_report(sub)
    _add_train(sub)
    from turboshaft.commands import bag, case, launch, simulate, trim

    bag.add_parser(sub)
    case.add_parser(sub)
    launch.add_parser(sub)
    launch.add_echo_parser(sub)
    launch.add_replay_parser(sub)
    simulate.add_parser(sub)
    trim.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
