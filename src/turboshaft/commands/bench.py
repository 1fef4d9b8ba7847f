"""``turboshaft bench``: benchmarks that measure and print figures (never pass/fail)."""

from __future__ import annotations

import importlib
import json
import sys

from turboshaft.commands.common import add_domain, add_json, positive_int


def _runner(module: str, options=lambda args: {}):
    """Run benchmark ``module`` (imported only then): its ``run(log=..., **options(args))``,
    progress on stderr, then its ``format_table`` or the JSON of its figures."""
    def go(args) -> int:
        bench = importlib.import_module(module)
        r = bench.run(log=lambda *m: print(*m, file=sys.stderr, flush=True), **options(args))
        print(json.dumps(r, indent=2) if args.json else bench.format_table(r))
        return 0
    return go


def add_parser(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks that measure and print figures (never pass/fail)",
                       description="Benchmarks. They print figures and same-run ratios; they assert nothing.")
    which = p.add_subparsers(dest="bench", metavar="WHAT", required=True)
    lp = which.add_parser("learning", help="MRR-LSSVR, RR-LSSVR, LSSVR and BP-NN at the paper's size",
                          description="Training time, predict latency, throughput and support-vector counts "
                          "at N=2160, 8 inputs, 3 outputs, Q=300 (synthetic data).")
    add_json(lp)
    lp.add_argument("--samples", type=positive_int, default=2160, help="training samples N (default 2160)")
    lp.add_argument("-q", "--q", type=positive_int, default=300, help="support vectors Q (default 300)")
    lp.add_argument("--repeats", type=positive_int, default=2000, help="calls per latency figure (default 2000)")
    lp.set_defaults(func=_runner("turboshaft.bench.learning", lambda a: dict(N=a.samples, Q=a.q, repeats=a.repeats)))
    ep = which.add_parser("engine", help="pass, trim and transient-step timing, compiled and interpreted, and the "
                          "121 x 64 envelope/health grid",
                          description="Median and p99 of a gas-path pass, warm and cold trims and a 50 ms transient "
                          "step, with the compiled core and (a child process, NUMBA_DISABLE_JIT=1) the same source "
                          "interpreted, side by side; wall time of the 121 x 64 grid on all cores.")
    add_json(ep)
    ep.add_argument("--repeats", type=positive_int, default=300, help="timed calls per figure (default 300)")
    ep.add_argument("--no-grid", action="store_true", help="skip the grid")
    ep.add_argument("--no-interpreted", action="store_true", help="skip the interpreted figures")
    ep.set_defaults(func=_runner("turboshaft.bench.engine", lambda a: dict(repeats=a.repeats, grid=not a.no_grid,
                                                                          interpreted=not a.no_interpreted)))
    pp = which.add_parser("plant", help="real-time factor of the host plant on one core",
                          description="Simulated seconds per wall second of the integrated plant (Heun and Euler).")
    add_json(pp)
    pp.set_defaults(func=_runner("turboshaft.bench.plant", lambda a: {}))
    ap = which.add_parser("adaptive", help="the slave's whole frame, every method, stage by stage",
                          description="Median, p99 and mean of AdaptiveModel.update on the Fig. 7 case's frames for "
                          "every method that needs no trained file, and each stage's share (a second pass, timed "
                          "stage by stage); mrr-level is the same-run baseline.")
    add_json(ap)
    ap.add_argument("--scenario", default="fig7", help="the case or flight whose frames are run (default fig7)")
    ap.set_defaults(func=_runner("turboshaft.bench.adaptive", lambda a: dict(scenario=a.scenario)))
    rp = which.add_parser("ros", help="node graph: frame-to-estimate latency, lockstep rate, memory",
                          description="Round-trip latency of a frame to its estimate, highest lockstep frame rate "
                          "with no frame lost, resident memory of each node.")
    add_json(rp)
    add_domain(rp)
    rp.set_defaults(func=_runner("turboshaft.bench.ros", lambda a: dict(domain_id=a.domain_id)))
    st = which.add_parser("study", help="study cases per second serially and on a local Dask cluster",
                          description="Cases per second in this process and on a local Dask cluster, the speed-up, "
                          "the scheduling overhead per case and the peak memory of each worker.")
    st.add_argument("--cases", type=positive_int, default=16, help="cases to run each way (default 16: with fewer, the last case on one worker while the other idles weighs)")
    st.add_argument("--workers", type=positive_int, default=2, help="workers of the local cluster (default 2)")
    add_json(st)
    st.set_defaults(func=_runner("turboshaft.bench.study", lambda a: dict(n_cases=a.cases, workers=a.workers)))
    sp = which.add_parser("soak", help="a long recorded lockstep run: frames lost per topic, memory growth, diagnostics rate",
                          description="Hover held for --frames lockstep frames (default 36,000 = 1,800 s simulated), "
                          "recorded: frames lost on every topic, resident-memory growth of each node after warm-up, "
                          "the diagnostics' rate.")
    sp.add_argument("--frames", type=positive_int, default=36000, help="frames to run (default 36000)")
    add_json(sp)
    add_domain(sp)
    sp.set_defaults(func=_runner("turboshaft.bench.soak", lambda a: dict(frames=a.frames, domain_id=a.domain_id)))
