"""``turboshaft train``: the shipped health estimators from the plant's steady states."""

from __future__ import annotations

from turboshaft.commands.common import add_executor


def add_parser(sub) -> None:
    p = sub.add_parser("train", help="train the shipped MRR-LSSVR health estimators on the plant's steady states",
                       description="Generate (or reuse) the 121 x 64 training grid, rank the candidates by PS, fit "
                       "the two shipped MRR-LSSVR estimators (mrr: settings chosen by cross-validation; mrr-paper: the "
                       "paper's settings), print held-out errors and write the model files.")
    p.add_argument("--out-dir", metavar="DIR", default="build/estimators",
                   help="folder for the model files (default build/estimators; the shipped ones are left alone)")
    p.add_argument("--ship", action="store_true", help="replace the shipped estimators in the package instead")
    p.add_argument("--select", action="store_true", help="choose v, gamma, Q and the training-noise level anew by "
                   "3-fold cross-validation on the training grid (minutes); prints the search table and writes "
                   "selection.md/.png/.json to --report-dir")
    p.add_argument("--report-dir", default="reports", help="folder for the --select report (default reports)")
    p.add_argument("--no-ps", action="store_true", help="skip the PS ranking")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    add_executor(p, "the 121 x 64 training grid")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.experiments.train import main

    return main(args)
