"""The ``turboshaft`` command.

Each subcommand lives in the module that owns its work and is imported only when it runs,
so ``turboshaft --help`` stays fast and never imports rclpy.
"""

from __future__ import annotations

import argparse
import sys

from turboshaft._version import __version__


def _add_doctor(sub) -> None:
    p = sub.add_parser(
        "doctor",
        help="check numpy/scipy, rclpy, the interface package and a two-process ROS 2 exchange",
        description="Check that this install can run the node graph: imports, and EngineMeasurements "
        "sent from one OS process to another on a private ROS_DOMAIN_ID.",
    )
    p.set_defaults(func=lambda args: __import__("turboshaft.ros.doctor", fromlist=["run"]).run(args))


def _add_bench(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks that measure and print figures (never pass/fail)",
                       description="Benchmarks. They print figures and same-run ratios; they assert nothing.")
    which = p.add_subparsers(dest="bench", metavar="WHAT", required=True)
    lp = which.add_parser("learning", help="MRR-LSSVR, RR-LSSVR, LSSVR and BP-NN at the paper's size",
                          description="Training time, predict latency, throughput and support-vector counts "
                          "at N=2160, 8 inputs, 3 outputs, Q=300 (synthetic data).")
    lp.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    lp.add_argument("--samples", type=int, default=2160, help="training samples N (default 2160)")
    lp.add_argument("-q", "--q", type=int, default=300, help="support vectors Q (default 300)")
    lp.add_argument("--repeats", type=int, default=2000, help="calls per latency figure (default 2000)")
    lp.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_learning", fromlist=["main"]).main(args))
    ep = which.add_parser("engine", help="trim and transient-step timing, and the 121 x 64 envelope/health grid",
                          description="Median and p99 of warm and cold trims and of a 50 ms transient step; wall "
                          "time of the 121 x 64 grid on all cores.")
    ep.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    ep.add_argument("--repeats", type=int, default=300, help="timed calls per figure (default 300)")
    ep.add_argument("--no-grid", action="store_true", help="skip the grid")
    ep.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_engine", fromlist=["main"]).main(args))
    pp = which.add_parser("plant", help="real-time factor of the host plant on one core",
                          description="Simulated seconds per wall second of the integrated plant (Heun and Euler).")
    pp.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    pp.set_defaults(func=lambda args: __import__("turboshaft.experiments.bench_plant", fromlist=["main"]).main(args))


#: The paper's Tables 2 and 3: (H m, Vx m/s, D_com, D_gas, D_pow, SMC_r, HPP_r kW)
PAPER_POINTS = [
    (100.0, 12.0, -0.01, -0.03, 0.02, 0.25987, 498.34822),
    (300.0, 25.0, -0.02, -0.01, 0.03, 0.29188, 356.27485),
    (700.0, 44.0, -0.03, -0.02, 0.01, 0.28130, 334.47487),
    (1000.0, 50.0, -0.03, -0.03, 0.03, 0.27076, 357.22745),
    (0.0, 0.0, -0.03, -0.03, 0.03, 0.26028, 584.77101),
    (550.0, 33.0, -0.03, -0.03, 0.03, 0.28091, 328.55633),
]


def _demo(args) -> int:
    """What the project can do end to end today: the plant at the paper's operating points,
    the ROS 2 transport of the sensor frames between two processes, and the paper's estimator
    against its baselines at the paper's size."""
    from turboshaft.engine.engine import FlightCondition, TurboshaftEngine
    from turboshaft.engine.health import Health
    from turboshaft.experiments import bench_learning
    from turboshaft.helicopter.rotor import required_power
    from turboshaft.ros.doctor import exchange

    print("== 1. The plant at the paper's Table 2/3 points: rotor power -> engine trim (deteriorated) ==")
    print(f"  {'H m':>6} {'Vx m/s':>7} {'D_com':>6} {'D_gas':>6} {'D_pow':>6} | {'HPP kW':>8} {'paper':>8} | "
          f"{'Ng %':>6} {'T45 K':>7} {'Wf g/s':>7} | {'SMC':>6} {'paper':>6}")
    for H, V, dc, dg, dp, smc_r, hpp_r in PAPER_POINTS:
        hpp = required_power(H, V).per_engine
        s = TurboshaftEngine(Health(D_com=dc, D_gas=dg, D_pow=dp)).trim(FlightCondition(H, V), power=hpp)
        print(f"  {H:6.0f} {V:7.0f} {dc:6.2f} {dg:6.2f} {dp:6.2f} | {hpp / 1e3:8.2f} {hpp_r:8.2f} | "
              f"{s.Ng:6.2f} {s.T45:7.1f} {s.Wf * 1e3:7.2f} | {s.SMC:6.3f} {smc_r:6.3f}")
    print("  (HPP: calibrated rotor model, within 5 % of the paper's; SMC: this engine's surge line, not the "
          "paper's model)\n", flush=True)

    print("== 2. ROS 2: EngineMeasurements from a host process to a slave process ==", flush=True)
    rep = exchange(count=5, timeout=30.0)
    for row in rep["frames"]:
        print(f"  frame {row['stamp_sec']}: H={row['altitude']:.3f} m  Vx={row['forward_speed']:.3f} m/s  "
              f"Ng={row['ng_pct']:.3f} %  Np={row['np_pct']:.3f} %  p3={row['p3']:.1f} Pa  "
              f"p44={row['p44']:.1f} Pa  T44={row['t44']:.3f} K  T45={row['t45']:.3f} K")
    print(f"  {len(rep['frames'])} frames, values {'equal' if rep['match'] else 'DIFFERENT'} to those sent, "
          f"{rep['seconds']:.1f} s on ROS_DOMAIN_ID={rep['domain_id']}\n", flush=True)
    print("== 3. MRR-LSSVR against RR-LSSVR, full LSSVR and BP-NN (paper's sizes, synthetic data) ==", flush=True)
    r = bench_learning.run(repeats=args.repeats, log=lambda m: print("  " + m, flush=True))
    print()
    print(bench_learning.format_table(r))
    return 0 if rep["match"] else 1


def _add_demo(sub) -> None:
    p = sub.add_parser("demo", help="the main job as far as it exists (what make demo runs)",
                       description="Runs the most complete job the project can do now: a two-process ROS 2 "
                       "exchange of sensor frames, then the estimator comparison at the paper's size.")
    p.add_argument("--repeats", type=int, default=1000, help="calls per latency figure")
    p.set_defaults(func=_demo)


def _add_train(sub) -> None:
    p = sub.add_parser("train", help="train the MRR-LSSVR health estimator on the plant's steady states",
                       description="Generate (or reuse) the 121 x 64 training grid, rank the candidates by PS, fit "
                       "MRR-LSSVR with the paper's settings, print held-out errors and write the model file.")
    p.add_argument("--out", metavar="PATH", help="model file to write (default: the shipped one in the package)")
    p.add_argument("--no-ps", action="store_true", help="skip the PS ranking")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(func=lambda args: __import__("turboshaft.experiments.train", fromlist=["main"]).main(args))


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
    _add_train(sub)
    from turboshaft.commands import case, simulate, trim

    case.add_parser(sub)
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
