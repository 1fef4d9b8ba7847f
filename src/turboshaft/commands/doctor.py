"""``turboshaft doctor``: can this install run the node graph?"""

from __future__ import annotations

from turboshaft.commands.common import add_domain


def add_parser(sub) -> None:
    p = sub.add_parser(
        "doctor",
        help="check numpy/scipy, rclpy, the interface package and a two-process ROS 2 exchange",
        description="Check that this install can run the node graph: imports, and EngineMeasurements "
        "sent from one OS process to another on a private ROS_DOMAIN_ID.",
    )
    add_domain(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.ros.doctor import run as doctor

    return doctor(args)
