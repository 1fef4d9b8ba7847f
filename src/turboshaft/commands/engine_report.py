"""``turboshaft engine-report``: the engine from idle to maximum power and in the report's fuel steps."""

from __future__ import annotations

import sys


def add_parser(sub) -> None:
    p = sub.add_parser("engine-report", help="the engine's operating line, Table B.1 and the report's fuel steps",
                       description="Cold-start trims along the sea-level-static operating line (by fuel flow and by "
                       "gas-generator speed), Table B.1, and the report's Fig. 9 and Fig. 10 fuel steps with Np held, "
                       "with and without the station-4.1 heat sink; figures and a Markdown report.")
    p.add_argument("--out", default="reports/engine", help="folder to write (default reports/engine)")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.errors import TurboshaftError
    from turboshaft.fileio import to_stderr
    from turboshaft.reports.engine_report import run as write

    try:
        write(args.out, log=to_stderr)
    except (TurboshaftError, OSError) as exc:
        print(f"turboshaft engine-report: {exc}", file=sys.stderr)
        return 2
    return 0
