"""``turboshaft report``: the paper's case studies reproduced, and the flight suite judged;
every method, figures."""

from __future__ import annotations

from turboshaft.commands.common import positive_int
from turboshaft.fileio import to_stderr


def add_parser(sub) -> None:
    p = sub.add_parser("report", help="write reports/paper_reproduction.md, reports/flights.md, reports/bound.md and "
                       "reports/faults.md: every case and every suite flight, every method, the sensors' floor, the "
                       "sensor-fault suite, figures",
                       description="Run every case study of the paper with every method and write the reproduction "
                       "report with the paper's numbers beside ours and figures in the manner of Figs 4, 6, 7, 8; then "
                       "fly the built-in flight suite with every method and write reports/flights.md; then the E1 floor the sensors "
                       "allow (the window bound with the day read from T2) beside mrr's, reports/bound.md; then the sensor-fault suite "
                       "judged (detection, isolation, latency, false alarms, the estimates after), reports/faults.md.")
    p.add_argument("--out-dir", default="reports", help="folder for the reports and their figures (default reports)")
    p.add_argument("--seeds", type=positive_int, default=10, help="sensor-noise seeds per point and method (default 10)")
    p.add_argument("--flight-seeds", type=positive_int, default=5,
                   help="sensor-noise seeds per suite flight and method (default 5)")
    p.add_argument("--fault-seeds", type=positive_int, default=3,
                   help="sensor-noise seeds per fault and flight of the fault suite (default 3; the no-fault flights "
                   "for false alarms take --flight-seeds)")
    p.add_argument("--only", choices=("paper", "flights", "bound", "faults"),
                   help="write one report only (bound: reports/bound.md, the E1 the sensors allow against mrr's; "
                   "faults: reports/faults.md, the sensor-fault suite, some 35 min on two cores)")
    p.set_defaults(func=run)


def run(args) -> int:
    import sys

    log = to_stderr
    try:
        return _run(args, log)
    except KeyboardInterrupt:
        print("turboshaft report: interrupted; a report is written whole or not at all (the ones finished stand)",
              file=sys.stderr)
        return 130


def _run(args, log) -> int:
    from pathlib import Path

    if args.only in (None, "paper"):
        from turboshaft.reports.paper_report import run as paper_report

        print(f"wrote {paper_report(Path(args.out_dir), seeds=args.seeds, log=log)}")
    if args.only in (None, "flights"):
        from turboshaft.reports.flight_report import run as flights_report

        print(f"wrote {flights_report(Path(args.out_dir), seeds=args.flight_seeds, log=log)}")
    if args.only in (None, "bound"):
        from turboshaft.reports.bound_report import run as bound_report

        print(f"wrote {bound_report(Path(args.out_dir), seeds=args.seeds, flight_seeds=args.flight_seeds, log=log)}")
    if args.only in (None, "faults"):
        from turboshaft.reports.fault_report import run as faults_report

        print(f"wrote {faults_report(Path(args.out_dir), seeds=args.fault_seeds, clean_seeds=args.flight_seeds, log=log)}")
    return 0
