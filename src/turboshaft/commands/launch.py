"""``turboshaft launch``: the node graph — host, slave and recorder as separate processes."""

from __future__ import annotations

import json
import sys

from turboshaft.estimation.registry import METHODS


def add_parser(sub) -> None:
    p = sub.add_parser("launch", help="run host (engine_plant), slave (adaptive_model) and recorder as processes",
                       description="Start the host and slave nodes (and the MCAP recorder) as separate OS "
                       "processes on a private ROS_DOMAIN_ID, run the scenario, stop them in order and print "
                       "the result table from the bag.")
    p.add_argument("--scenario", default="fig7", metavar="NAME|FILE")
    p.add_argument("--record", metavar="bags/NAME.mcap", help="record every topic to this MCAP bag")
    p.add_argument("--rtf", type=float, default=0.0, help="real-time factor (0 = lockstep, default)")
    p.add_argument("--domain-id", type=int, help="ROS_DOMAIN_ID 0-101 (default: $ROS_DOMAIN_ID, else a random free one); a domain with any node on it is refused")
    p.add_argument("--seed", type=int, default=0, help="sensor-noise seed")
    p.add_argument("--method", default="mrr", choices=tuple(METHODS),
                   help="the slave's health estimator (default mrr; baselines are trained on first use)")
    p.add_argument("--json", action="store_true", help="print the outcome as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.ros.launch import run as launch
    from turboshaft.ros.results import format_results

    from turboshaft.errors import TurboshaftError
    from turboshaft.ros.launch import EXIT_CODES

    try:
        out = launch(args.scenario, args.record, args.rtf, args.domain_id, args.seed, method=args.method)
    except TurboshaftError as exc:
        print(f"turboshaft launch: {exc}", file=sys.stderr)
        return EXIT_CODES["domain"] if type(exc).__name__ == "DomainError" else EXIT_CODES["bad-input"]
    except ValueError as exc:
        print(f"turboshaft launch: {exc}", file=sys.stderr)
        return EXIT_CODES["bad-input"]
    if args.json:
        print(json.dumps(out, indent=1))
    elif "results" in out:
        print(format_results(out["results"]))
    if out["status"] != "ok":
        print(f"turboshaft launch: {out['status']}: {out['reason']}", file=sys.stderr)
    return out["exit_code"]


def add_echo_parser(sub) -> None:
    p = sub.add_parser("echo", help="print a topic's messages like ros2 topic echo",
                       description="Subscribe to one of the project's topics (QoS as the nodes use) and print each "
                       "message in the layout of ros2 topic echo. Uses ROS_DOMAIN_ID from the environment.")
    p.add_argument("topic")
    p.add_argument("--count", type=int, help="stop after this many messages")
    p.add_argument("--timeout", type=float, help="stop after this many seconds")
    p.set_defaults(func=lambda args: __import__("turboshaft.ros.echo", fromlist=["run"]).run(
        args.topic, args.count, args.timeout))


def add_replay_parser(sub) -> None:
    p = sub.add_parser("replay", help="publish a bag's measurements again, or re-estimate it offline",
                       description="Live: publish the recorded /engine/measurements and /clock (stored bytes) at the "
                       "recorded pace x rtf, for a running slave. Offline: run the adaptive model on the bag and write "
                       "a new bag with fresh estimates.")
    p.add_argument("bag")
    p.add_argument("--offline", action="store_true", help="re-estimate without ROS transport")
    p.add_argument("--out", metavar="NEW.mcap", help="offline: the bag to write")
    p.add_argument("--rtf", type=float, default=1.0, help="live: pace factor (0 = as fast as possible)")
    p.add_argument("--model-file", help="offline: estimator model file (default the shipped one)")
    p.set_defaults(func=lambda args: __import__("turboshaft.ros.replay", fromlist=["main"]).main(args))
