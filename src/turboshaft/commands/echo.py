"""``turboshaft echo``: a topic's messages in the layout of ``ros2 topic echo``."""

from __future__ import annotations

from turboshaft.commands.common import add_domain, positive_float, positive_int


def add_parser(sub) -> None:
    p = sub.add_parser("echo", help="print a topic's messages like ros2 topic echo",
                       description="Subscribe to one of the project's topics (QoS as the nodes use) and print each "
                       "message in the layout of ros2 topic echo. The domain: --domain-id, else ROS_DOMAIN_ID from "
                       "the environment (turboshaft launch prints the one it picked).")
    p.add_argument("topic")
    p.add_argument("--count", type=positive_int, help="stop after this many messages (at least 1)")
    p.add_argument("--timeout", type=positive_float, help="stop after this many seconds (above 0)")
    add_domain(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import sys

    from turboshaft.ros.domain import DomainError, validate
    from turboshaft.ros.echo import run as echo

    try:
        domain = None if args.domain_id is None else validate(args.domain_id)
    except DomainError as exc:
        print(f"turboshaft echo: {exc}", file=sys.stderr)
        return 2
    return echo(args.topic, args.count, args.timeout, domain_id=domain)
