"""``turboshaft results BAG``: the result table of any bag the project records — by
``launch --record``, ``demo``, ``replay --offline`` — and, with ``--plot``, its figure."""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from turboshaft.commands.common import add_json, image_path


def add_parser(sub) -> None:
    p = sub.add_parser("results", help="the result table (and a figure) of a recorded or replayed bag",
                       description="Read a bag back (an .mcap file or a rosbag2 folder; a killed recorder's bag is "
                       "recovered first, in a temporary folder) and print the result table launch prints: true "
                       "against estimated health over the last 5 s, SMC and HPP, the frames, the sensor faults.")
    p.add_argument("bag", metavar="BAG")
    p.add_argument("--plot", type=image_path, metavar="PNG",
                   help="draw truth against estimate, SMC and HPP, and the flight, frame by frame, to PNG")
    p.add_argument("--namespace", metavar="NS",
                   help="the graph of this namespace (a bag of several graphs, e.g. /engine1 and /engine2: each "
                   "one's table by default)")
    add_json(p, "the result table as JSON (several graphs: an object by namespace)")
    p.set_defaults(func=run)


def run(args) -> int:
    from turboshaft.ros.bag import BagError, is_finalized, recover, resolve
    from turboshaft.ros.results import bag_namespaces, format_graphs, results_from_bag, series_from_bag

    try:
        bag = resolve(args.bag)
        with tempfile.TemporaryDirectory(prefix="turboshaft-results-") as tmp:
            if not is_finalized(bag):
                fixed = Path(tmp) / "recovered.mcap"
                recover(bag, fixed, log=lambda m: print(m, file=sys.stderr))
                print(f"{bag} was not finalized (its recorder was killed?): results from its recovered messages",
                      file=sys.stderr)
                bag = fixed
            spaces = [args.namespace] if args.namespace else (bag_namespaces(str(bag)) or ["/"])
            tables = {ns: results_from_bag(str(bag), namespace=ns) for ns in spaces}
            bad = any("error" in r for r in tables.values())
            if args.plot and not bad:
                from turboshaft.reports.bag_figure import plot_bag

                for ns in spaces:
                    fig = Path(args.plot)
                    png = args.plot if len(spaces) == 1 else str(fig.with_name(
                        f"{fig.stem}_{ns.strip('/').replace('/', '_')}{fig.suffix}"))
                    plot_bag(series_from_bag(str(bag), namespace=ns), png,
                             title=f"{args.bag}" + (f" {ns}" if ns != "/" else ""))
    except (FileNotFoundError, BagError, ValueError) as exc:
        print(f"turboshaft results: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:                      # a file the MCAP reader cannot read
        print(f"turboshaft results: cannot read {args.bag}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(tables[spaces[0]] if len(spaces) == 1 else tables, indent=1))
    else:
        print(format_graphs(tables))
    if args.plot and not bad:
        print(f"wrote {args.plot}" + (" (one per graph, the namespace in its name)" if len(spaces) > 1 else ""),
              file=sys.stderr if args.json else sys.stdout)
    return 0 if not bad else 3
