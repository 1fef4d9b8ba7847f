"""``turboshaft report``: the paper's case studies reproduced, every method, figures."""

from __future__ import annotations

from turboshaft.commands.common import positive_int


def add_parser(sub) -> None:
    p = sub.add_parser("report", help="write reports/paper_reproduction.md: every case, every method, figures",
                       description="Run every case study with every method and write the reproduction report with "
                       "the paper's numbers beside ours and figures in the manner of Figs 4, 6, 7, 8.")
    p.add_argument("--out-dir", default="reports", help="folder for the report and its figures (default reports)")
    p.add_argument("--seeds", type=positive_int, default=10, help="sensor-noise seeds per point and method (default 10)")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.experiments.report import main

    return main(args)
