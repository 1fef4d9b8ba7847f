"""``turboshaft train``: the shipped health estimators from the plant's steady states, and the
baselines' model files."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from turboshaft.commands.common import add_executor
from turboshaft.fileio import to_stderr


def add_parser(sub) -> None:
    p = sub.add_parser("train", help="train the shipped MRR-LSSVR health estimators on the plant's steady states",
                       description="Generate (or reuse) the 121 x 64 level-line training grid, rank the candidates by PS, fit "
                       "the two level-line MRR-LSSVR estimators (mrr-level: settings chosen by cross-validation; "
                       "mrr-paper: the paper's settings), print held-out errors and write the model files. With "
                       "--tracking: the default method mrr's gain over the engine's operating range instead.")
    p.add_argument("--out-dir", metavar="DIR", default="build/estimators",
                   help="folder for the model files (default build/estimators; the shipped ones are left alone)")
    p.add_argument("--ship", action="store_true", help="replace the shipped estimators in the package instead")
    p.add_argument("--select", action="store_true", help="choose v, gamma, Q and the training-noise level anew by "
                   "3-fold cross-validation on the training grid (minutes); prints the search table and writes "
                   "selection.md/.png/.json to --report-dir. With --tracking: v, gamma and Q of the gain by 3-fold "
                   "cross-validation on its operating points (about 8 minutes on two cores), the table printed")
    p.add_argument("--report-dir", default="reports", help="folder for the --select report (default reports)")
    p.add_argument("--no-ps", action="store_true", help="skip the PS ranking")
    p.add_argument("--ps-range", action="store_true",
                   help="only rank the PS candidates and T2 over the engine's operating range (1024 Sobol states: "
                   "H, Vx, ISA -20..+30 K, Ng, Np and the health; the paper's Eqs. 6-10), print it; about a minute")
    p.add_argument("--baselines", nargs="?", const="rr,lssvr,bpnn", metavar="rr,lssvr,bpnn",
                   help="instead: train (or find in the cache) the baselines' model files, trained like mrr-level, and "
                   "print their paths (default all three); the slave node needs one for a baseline method")
    p.add_argument("--tracking", action="store_true",
                   help="instead: the default method mrr's gain over the engine's operating range (4,096 Sobol operating "
                   "points, a minute on two cores; estimator_mrr.npz in --out-dir, or the package with --ship)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    add_executor(p, "the 121 x 64 training grid")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.errors import TurboshaftError

    try:
        if args.baselines:
            return _baselines(args)
        if args.ps_range:
            return _ps_range(args)
        return _tracking(args) if args.tracking else _train(args)
    except TurboshaftError as exc:
        print(f"turboshaft train: {exc}", file=sys.stderr)
        return 2


def _baselines(args) -> int:
    from turboshaft.errors import EstimatorError
    from turboshaft.estimation.registry import METHODS, method
    from turboshaft.training.baselines import train_baseline

    known = ", ".join(n for n, m in METHODS.items() if m.kind == "baseline")
    names = [n.strip() for n in args.baselines.split(",") if n.strip()]
    if not names:
        raise EstimatorError(f"--baselines {args.baselines!r} names no baseline (baselines: {known})")
    for n in names:
        if method(n).kind != "baseline":           # an EstimatorError for an unknown name
            raise EstimatorError(f"{n!r} is not a baseline: it is {method(n).kind}, nothing to train "
                                 f"(baselines: {known})")
    log = to_stderr
    paths = {n: str(train_baseline(n, log=log)) for n in names}
    print(json.dumps(paths, indent=1) if args.json else "\n".join(f"{n:6} {p}" for n, p in paths.items()))
    return 0


def _ps_range(args) -> int:
    from turboshaft.training.fit import format_ps, rank_candidates
    from turboshaft.training.tracking import range_states

    log = to_stderr
    variables, health = range_states(log=log)
    log(f"PS over {len(variables)} candidates (the paper's 17 and T2), {len(health)} operating-range states ...")
    r = rank_candidates(variables, health, n_keep=9, log=log)
    print(json.dumps(r, indent=2) if args.json else format_ps(r))
    return 0


def _tracking(args) -> int:
    from turboshaft.estimation.registry import shipped_model_path
    from turboshaft.training.tracking import gain_data, train

    path = shipped_model_path("mrr") if args.ship else Path(args.out_dir) / shipped_model_path("mrr").name
    _writable(path.parent)
    log = to_stderr
    settings, selection = {}, None
    data = gain_data(log=log)
    if args.select:
        from turboshaft.training.tracking_search import select

        settings, selection = select(data, log=log)
    r = train(path, data=data, log=log, selection=selection, **settings)
    print(json.dumps(r, indent=2) if args.json else r["path"])
    return 0


def _writable(out_dir: Path) -> None:
    """Make ``out_dir`` and check a model file can be written into it, before any work (an
    OutputError otherwise)."""
    import os

    from turboshaft.fileio import OutputError

    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = out_dir / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputError(f"cannot write model files into {out_dir}: {exc.strerror or exc}") from None


def _train(args) -> int:
    from turboshaft.estimation.registry import shipped_model_path
    from turboshaft.parallel.executor import CONNECT_TIMEOUT, executor_for
    from turboshaft.training.fit import format_report, run

    out_dir = shipped_model_path("mrr-level").parent if args.ship else Path(args.out_dir)
    _writable(out_dir)
    log = to_stderr
    executor = executor_for(getattr(args, "scheduler", None), getattr(args, "workers", None), log=log,
                            timeout=getattr(args, "scheduler_timeout", CONNECT_TIMEOUT))
    try:
        r = run(out_dir, ps=not args.no_ps, select=args.select, log=log, executor=executor)
    finally:
        if executor is not None:
            executor.close()
    if "selection" in r:
        from turboshaft.reports.selection_report import write_selection_report

        sel = r["selection"]
        sel["report"] = str(write_selection_report(sel.pop("rows"), sel["chosen"], Path(args.report_dir)))
    print(json.dumps(r, indent=2) if args.json else format_report(r))
    return 0
