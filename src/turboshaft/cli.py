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


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="turboshaft",
        description="Adaptive onboard model of a helicopter turboshaft engine.",
    )
    parser.add_argument("--version", action="version", version=f"turboshaft {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    _add_doctor(sub)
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
