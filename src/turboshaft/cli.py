"""The ``turboshaft`` command.

Every subcommand is a module of :mod:`turboshaft.commands` with ``add_parser(sub)`` and
``run(args)``; its work is imported only when it runs, so ``turboshaft --help`` stays fast and
never imports rclpy. Arguments several commands share live in :mod:`turboshaft.commands.common`.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from turboshaft._version import __version__

#: the subcommands, each a module of turboshaft.commands
COMMANDS = ("bag", "bench", "case", "demo", "doctor", "echo", "engine-report", "estimate", "launch", "linearize", "replay",
            "report", "results", "simulate", "study", "train", "trim")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="turboshaft",
        description="Adaptive onboard model of a helicopter turboshaft engine.",
    )
    parser.add_argument("--version", action="version", version=f"turboshaft {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"turboshaft.commands.{name.replace('-', '_')}").add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:   # commands that keep work on Ctrl-C say so themselves; the rest stop here
        print(f"turboshaft {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:     # `turboshaft trim | head`: the reader left; stop quietly, as cat does
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # no second error at exit's flush
        return 141


if __name__ == "__main__":
    sys.exit(main())
