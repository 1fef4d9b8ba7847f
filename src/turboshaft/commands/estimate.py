"""``turboshaft estimate DATA --columns MAP.toml``: a recorded flight (CSV or Parquet, the
recorder's own column names and units) through the adaptive model (:mod:`turboshaft.recorded`)."""

from __future__ import annotations

import csv
import json
import sys

from turboshaft.commands.common import add_json, image_path
from turboshaft.estimation.registry import METHODS


def add_parser(sub) -> None:
    p = sub.add_parser("estimate", help="run the adaptive model on a recorded flight (CSV or Parquet)",
                       description="Read a recorded flight, convert its columns to the contract's channels and SI "
                       "units with a column map (TOML: time and each channel's column and unit), put it on 50 ms "
                       "frames (resampled, gaps said), and run every frame through the adaptive model: the health "
                       "estimates, SMC and HPP, and the flags (outside the envelope, refused, held, sensors found "
                       "faulty). examples/columns.toml is a column map.")
    p.add_argument("data", metavar="DATA.csv|DATA.parquet")
    p.add_argument("--columns", required=True, metavar="MAP.toml", help="the column map (see examples/columns.toml)")
    p.add_argument("--method", default="mrr", choices=tuple(m for m, spec in METHODS.items() if spec.kind != "baseline"),
                   help="the health estimator (default mrr)")
    p.add_argument("--model-file", metavar="NPZ", help="a learned model file for --method instead of the shipped one")
    p.add_argument("--out", metavar="OUT.csv", help="write every frame's estimates and flags here")
    p.add_argument("--plot", type=image_path, metavar="PNG", help="draw the estimates, SMC, HPP and the flight")
    add_json(p, "the summary as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.errors import TurboshaftError
    from turboshaft.fileio import OutputError, atomic_output, check_paths
    from turboshaft.parallel.progress import Progress
    from turboshaft.recorded import OUTPUT_COLUMNS, ColumnMap, estimate, frames, read_table
    from turboshaft.signals import ESTIMATED

    log = (lambda m: print(m, file=sys.stderr)) if args.json else print
    try:
        check_paths({"--out": args.out, "--plot": args.plot}, {"DATA": args.data, "--columns": args.columns})
        cmap = ColumnMap.load(args.columns)
        fr = frames(read_table(args.data), cmap)
        model = AdaptiveModel(args.model_file, method=args.method)
    except (ValueError, TurboshaftError, OSError) as exc:
        print(f"turboshaft estimate: {exc}", file=sys.stderr)
        return 2
    log(f"{args.data}: {len(fr.t)} frames of 50 ms over {fr.t[-1]:.1f} s (recorded every {fr.period * 1e3:.1f} ms"
        f"{', resampled' if fr.resampled else ''}); {len(fr.gaps)} gap(s)"
        + "".join(f"; no frames {a:.2f}-{b:.2f} s" for a, b in fr.gaps[:5]))
    bar = Progress(len(fr.t), "estimate", log=lambda m: print(m, file=sys.stderr), unit="frames")
    rows = estimate(fr, model, progress=lambda done, _n: bar.advance(done - bar.done_n))
    bar.advance(len(fr.t) - bar.done_n)
    if args.out:
        try:
            with atomic_output(args.out, "w", newline="", inputs=[args.data, args.columns]) as f:
                w = csv.DictWriter(f, fieldnames=list(OUTPUT_COLUMNS))
                w.writeheader()
                w.writerows(rows)
        except OutputError as exc:
            print(f"turboshaft estimate: {exc}", file=sys.stderr)
            return 2
        log(f"wrote {args.out}")
    last = [r for r in rows if r["t_s"] > rows[-1]["t_s"] - 5.0 + 1e-9 and not r["refused"]]
    summary = {
        "frames": len(rows), "period_s": fr.period, "resampled": fr.resampled, "gaps": fr.gaps,
        "refused": sum(1 for r in rows if r["refused"]), "outside_envelope": sum(1 for r in rows if not r["in_envelope"]),
        "held": sum(1 for r in rows if r["held"]),
        "sensor_faults": sorted({f for r in rows for f in r["sensor_faults"].split("; ") if f}),
        "last_5s": {n: float(np.mean([r[n] for r in last])) if last else float("nan")
                    for n in (*ESTIMATED, "SMC", "HPP_W")},
    }
    if args.plot:
        from turboshaft.reports.bag_figure import plot_bag

        plot_bag(_series(rows, fr), args.plot, title=f"{args.data} ({args.method})")
        log(f"wrote {args.plot}")
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        e = summary["last_5s"]
        print("last 5 s: " + "  ".join(f"{n} {e[n]:+.4f}" for n in ESTIMATED)
              + f"  SMC {e['SMC']:.4f}  HPP {e['HPP_W'] / 1e3:.1f} kW")
        print(f"frames: {summary['frames']}, refused {summary['refused']}, outside the envelope "
              f"{summary['outside_envelope']}, held {summary['held']}; sensors found faulty: "
              f"{'; '.join(summary['sensor_faults'][:6]) or 'none'}")
    return 0


def _series(rows: list[dict], fr) -> dict:
    """The rows as the series the bag figure draws (no truth: a recorded flight has none)."""
    import numpy as np

    from turboshaft.signals import CHANNELS, ESTIMATED

    col = {c: j for j, c in enumerate(CHANNELS)}
    return {"t": fr.t, "H": fr.x[:, col["H"]], "Vx": fr.x[:, col["Vx"]],
            "D_est": np.array([[r[n] for n in ESTIMATED] for r in rows]),
            "SMC": np.array([r["SMC"] for r in rows]), "HPP": np.array([r["HPP_W"] for r in rows]),
            "in_envelope": np.array([r["in_envelope"] for r in rows]), "held": np.array([r["held"] for r in rows]),
            "method": ""}
