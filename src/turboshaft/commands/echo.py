"""``turboshaft echo``: a topic's messages in the layout of ``ros2 topic echo``."""

from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("echo", help="print a topic's messages like ros2 topic echo",
                       description="Subscribe to one of the project's topics (QoS as the nodes use) and print each "
                       "message in the layout of ros2 topic echo. Uses ROS_DOMAIN_ID from the environment.")
    p.add_argument("topic")
    p.add_argument("--count", type=int, help="stop after this many messages")
    p.add_argument("--timeout", type=float, help="stop after this many seconds")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.ros.echo import run as echo

    return echo(args.topic, args.count, args.timeout)
