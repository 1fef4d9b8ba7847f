"""``turboshaft bag``: repair and inspect recorded bags."""

from __future__ import annotations

import sys


def add_parser(sub) -> None:
    p = sub.add_parser("bag", help="repair or inspect a recorded MCAP bag",
                       description="recover: rewrite the bag of a recorder that was killed (no footer, a torn last "
                       "chunk) as a finalized bag that rosbags, mcap and turboshaft read; info: finalized or not, "
                       "and the messages per topic.")
    which = p.add_subparsers(dest="bag_command", required=True, metavar="{info,recover}", title="what to do",
                             description="turboshaft bag info BAG | turboshaft bag recover IN OUT")
    r = which.add_parser("recover", help="rewrite a crashed recorder's bag as a finalized one")
    r.add_argument("src", metavar="IN.mcap")
    r.add_argument("dst", metavar="OUT.mcap")
    r.set_defaults(func=run_recover)
    i = which.add_parser("info", help="finalized or not, messages per topic")
    i.add_argument("src", metavar="BAG.mcap")
    i.set_defaults(func=run_info)


def run_recover(args) -> int:
    from turboshaft.errors import TurboshaftError
    from turboshaft.ros.bag import recover, resolve

    try:
        recover(resolve(args.src), args.dst)
    except (TurboshaftError, OSError, ValueError) as exc:
        print(f"turboshaft bag recover: {exc}", file=sys.stderr)
        return 2
    return 0


def run_info(args) -> int:
    from collections import Counter
    from pathlib import Path

    from turboshaft.ros.bag import BagError, is_finalized, read_partial, resolve

    try:
        src = resolve(args.src)
    except (FileNotFoundError, BagError) as exc:
        print(f"turboshaft bag info: {exc}", file=sys.stderr)
        return 2
    counts = Counter(topic for topic, _schema, _rec in read_partial(str(src)))
    state = "finalized" if is_finalized(src) else "NOT finalized (turboshaft bag recover IN OUT repairs it)"
    print(f"{args.src}: {state}" + (f" ({src.name})" if src != Path(args.src) else ""))
    for topic, n in sorted(counts.items()):
        print(f"  {topic:<24} {n:7d} messages")
    return 0
