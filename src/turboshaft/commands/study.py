"""``turboshaft study``: every chosen estimator over cases drawn across the envelope."""

from __future__ import annotations

import sys

from turboshaft.commands.common import add_scheduler_timeout, positive_int
from turboshaft.fileio import to_stderr


def add_parser(sub) -> None:
    from turboshaft.studies.study import DEFAULT_METHODS, DESIGNS

    p = sub.add_parser("study", help="accuracy of every estimator over the whole envelope (Dask; resumable)",
                       description="Draw --cases cases over H 0-1000 m, Vx 0-50 m/s and the trained deteriorations "
                       "(a seeded Sobol or Latin-hypercube design), run each closed-loop case with --seeds sensor "
                       "seeds, judge every --methods estimator on it, and store one row per (case, method, seed) as "
                       "Parquet in --out. An interrupted study resumes where it stopped. Runs on a Dask cluster: "
                       "--scheduler tcp://HOST:8786, or a local one on this machine's cores.")
    p.add_argument("--cases", type=positive_int, default=300, help="cases in the design (default 300)")
    p.add_argument("--design", choices=DESIGNS, default="sobol", help="quasi-random design (default sobol)")
    p.add_argument("--design-seed", type=int, default=0, help="seed of the design (default 0)")
    p.add_argument("--methods", default=",".join(DEFAULT_METHODS),
                   help=f"comma-separated estimators (default {','.join(DEFAULT_METHODS)})")
    p.add_argument("--seeds", type=positive_int, default=3, help="sensor-noise seeds per case (default 3)")
    from turboshaft.studies.study import FLIGHT_DIMENSIONS

    p.add_argument("--flight", default="", metavar="DIMS",
                   help="real-flight dimensions added to the design, comma-separated: " + ", ".join(
                       f"{k} {lo:g}..{hi:g}" for k, (lo, hi) in FLIGHT_DIMENSIONS.items())
                   + " (mass kg, delta_T K, climb_rate m/s held for the whole case)")
    p.add_argument("--duration", type=float, default=40.0, help="seconds per case (default 40 as the paper's; event at 5 s)")
    p.add_argument("--out", default="build/study", help="study folder (default build/study)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="tcp://HOST:8786", help="an existing Dask scheduler")
    where.add_argument("--workers", type=positive_int, help="local cluster: worker processes (default: cores)")
    where.add_argument("--serial", action="store_true", help="run in this process, no Dask")
    add_scheduler_timeout(p)
    p.add_argument("--report", nargs="?", const="reports/study", metavar="DIR",
                   help="write the maps and tables of the study to DIR (default reports/study) once it is complete")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.parallel.executor import make_executor
    from turboshaft.studies.study import StudyError, StudySpec, run_study

    log = to_stderr
    try:
        spec = StudySpec(n_cases=args.cases, design=args.design, design_seed=args.design_seed,
                         methods=tuple(m.strip() for m in args.methods.split(",") if m.strip()),
                         seeds=args.seeds, duration=args.duration,
                         flight=tuple(f.strip() for f in args.flight.split(",") if f.strip()))
        executor = make_executor(args.scheduler, args.workers, args.serial, log=log,
                                 timeout=args.scheduler_timeout)
    except (StudyError, ConnectionError, RuntimeError, ValueError, OSError) as exc:
        print(f"turboshaft study: {exc}", file=sys.stderr)
        return 2
    try:
        log(f"running on {executor.describe()}")
        out = run_study(spec, args.out, executor=executor, log=log)
    except StudyError as exc:
        print(f"turboshaft study: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"turboshaft study: interrupted; finished rows are kept in {args.out}: run the same command to "
              "resume", file=sys.stderr)
        return 130
    finally:
        executor.close()
    print(f"{out.folder}: {len(out.rows)} rows ({out.ran_rows} run now in {out.wall_s:.0f} s on {out.executor}, "
          f"{out.skipped_rows} already stored)")
    if args.report:
        from turboshaft.reports.study_report import write_report

        paths = write_report(out.rows, spec, args.report, args.out, out.wall_s if out.ran_rows else None,
                             out.executor if out.ran_rows else None)
        print(f"report: {paths['markdown']}")
    return 0
