"""``turboshaft launch``: the node graph — host, slave and recorder as separate processes."""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from turboshaft.commands.common import add_domain, add_json
from turboshaft.estimation.registry import METHODS
from turboshaft.ros.host_parameters import RTF_RANGE


def add_parser(sub) -> None:
    p = sub.add_parser("launch", help="run host (engine_plant), slave (adaptive_model) and recorder as processes",
                       description="Start the host and slave nodes (and the MCAP recorder) as separate OS "
                       "processes on a private ROS_DOMAIN_ID, run the scenario, stop them in order and print "
                       "the result table from the bag.")
    p.add_argument("--scenario", default="fig7", metavar="NAME|FILE")
    p.add_argument("--record", metavar="bags/NAME.mcap", help="keep the recording of every topic in this MCAP bag "
                   "(a folder bags/NAME: a rosbag2 bag; an existing one is refused without --force); without it the "
                   "run is recorded into a temporary bag, for the result table, and not kept")
    p.add_argument("--force", action="store_true", help="replace an existing --record bag")
    p.add_argument("--rtf", type=float, default=0.0,
                   help=f"real-time factor {RTF_RANGE[0]:g}..{RTF_RANGE[1]:g} (0 = lockstep, default)")
    add_domain(p)
    p.add_argument("--seed", type=int, default=0, help="sensor-noise seed")
    p.add_argument("--method", default="mrr", choices=tuple(METHODS),
                   help="the slave's health estimator (default mrr; a baseline's model file is trained here, "
                   "with progress, before the nodes start, or found in the cache)")
    p.add_argument("--model-file", metavar="NPZ",
                   help="a learned model file for the slave's --method (e.g. turboshaft train's output) instead of "
                   "the shipped or cached one")
    p.add_argument("--clock", choices=("sim", "wall"),
                   help="the slave's and the recorder's node clock: sim follows the host's /clock (use_sim_time; "
                   "diagnostics and bag log times in simulated time, as the frames' stamps are; ros2 topic delay "
                   "--use-sim-time tells the truth), wall the system clock (for a real engine's driver, whose "
                   "stamps are its wall clock). Default: sim where the host runs, wall for --only slave")
    p.add_argument("--use-sim-time", dest="clock", action="store_const", const="sim", help="the same as --clock sim")
    p.add_argument("--namespace", metavar="NS",
                   help="run every node in this namespace (e.g. /engine1: topics /engine1/engine/measurements, ..., "
                   "services /engine1/engine_plant/restart; /clock and /diagnostics stay global), so that two graphs "
                   "share a domain apart")
    p.add_argument("--engines", type=int, choices=(1, 2), default=1,
                   help="2: the host flies both engines of the rotor (each its own health and sensors, the ECU's load "
                   "sharing), one slave each on /engine1/... and /engine2/..., one bag, a result table per engine; "
                   "events with engine = 1|2 in the scenario happen to that engine")
    p.add_argument("--install-base", metavar="DIR",
                   help="run the entry points of a colcon install tree (e.g. build/colcon/install after "
                   "`make colcon`) instead of this package's modules")
    p.add_argument("--fault", action="append", default=[], metavar="CHANNEL.KIND=VALUE",
                   help="a sensor fault the host starts with, by its parameter fault.CHANNEL.KIND (e.g. T45.bias=5 "
                   "for 5 K; stuck and dropout take 1); repeatable. At run time: ros2 param set /engine_plant "
                   "fault.T45.bias 5.0")
    p.add_argument("--only", choices=("slave", "host"),
                   help="run one node alone, in the foreground, for a partner started elsewhere: slave (until "
                   "Ctrl-C; for a host, a replay or an external driver) or host (joins --domain-id, where its slave "
                   "runs); nothing is recorded")
    add_json(p, "the outcome as JSON")
    p.set_defaults(func=run)


def _faults(given: list[str]) -> dict[str, float]:
    out = {}
    for g in given:
        name, _, value = g.partition("=")          # no "=": an empty value, refused as no number
        try:
            out[f"fault.{name.strip()}"] = float(value)
        except ValueError:
            raise ValueError(f"--fault {g!r}: give CHANNEL.KIND=VALUE, e.g. T45.bias=5") from None
    return out


def _sim_time(args) -> bool:
    """--clock, or its default: simulated time where the host runs (it publishes /clock)."""
    return (args.clock or ("wall" if args.only == "slave" else "sim")) == "sim"


def _run_one(args, log) -> int:
    from turboshaft.ros.launch import exit_code_for, run_one

    if args.record or args.json or args.engines > 1:
        print("turboshaft launch: --only runs one node without a recorder; --record, --json and --engines 2 need "
              "the graph", file=sys.stderr)
        return 2
    try:
        return run_one(args.only, args.scenario, args.rtf, args.domain_id, args.seed, method=args.method,
                       model_file=args.model_file, sim_time=_sim_time(args), install_base=args.install_base,
                       faults=_faults(args.fault), log=log, namespace=args.namespace)
    except ValueError as exc:
        print(f"turboshaft launch: {exc}", file=sys.stderr)
        return exit_code_for(exc)


def run(args) -> int:
    from turboshaft.fileio import to_stderr
    from turboshaft.ros.launch import exit_code_for
    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.results import format_graphs

    log = to_stderr if args.json else print
    if args.only:
        return _run_one(args, log)
    try:
        model_file = args.model_file
        if model_file is None and METHODS[args.method].kind == "baseline":
            # the node never trains: the command makes (or finds) the file first
            from turboshaft.control.scenario import get
            from turboshaft.plant import preflight
            from turboshaft.training.baselines import train_baseline

            preflight(get(args.scenario))       # a bad scenario is refused before minutes of training
            model_file = str(train_baseline(args.method, log=log))
        faults = _faults(args.fault)
        with tempfile.TemporaryDirectory(prefix="turboshaft-launch-") as tmp:
            # without --record the run is recorded all the same, into a bag that goes with the
            # command: the result table is read from a bag either way (one judge of a run)
            record = args.record or str(Path(tmp) / "run.mcap")
            out = launch(args.scenario, record, args.rtf, args.domain_id, args.seed, method=args.method,
                         sim_time=_sim_time(args), install_base=args.install_base, model_file=model_file,
                         replace=args.force or not args.record, log=log, faults=faults, namespace=args.namespace,
                         engines=args.engines)
    except ValueError as exc:          # DomainError and every input error of the project are ValueErrors
        print(f"turboshaft launch: {exc}", file=sys.stderr)
        return exit_code_for(exc)
    if args.json:
        print(json.dumps(out, indent=1))
    elif "results" in out:
        r = out["results"]
        print(format_graphs(r if args.engines > 1 else {"/": r}))
    if out["status"] != "ok":
        print(f"turboshaft launch: {out['status']}: {out['reason']}", file=sys.stderr)
    return out["exit_code"]
