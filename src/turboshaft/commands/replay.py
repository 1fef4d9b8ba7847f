"""``turboshaft replay``: publish a bag's frames again, or re-estimate it offline."""

from __future__ import annotations

import sys
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser("replay", help="publish a bag's measurements again, or re-estimate it offline",
                       description="Live: publish the recorded /engine/measurements and /clock (stored bytes) at the "
                       "recorded pace x rtf, for a running slave. Offline: run the adaptive model on the bag and write "
                       "a new bag with fresh estimates.")
    p.add_argument("bag")
    p.add_argument("--offline", action="store_true", help="re-estimate without ROS transport")
    p.add_argument("--out", metavar="NEW.mcap", help="offline: the bag to write")
    p.add_argument("--rtf", type=float, default=1.0,
                   help="live: pace by the frames' stamps at this factor of real time (0 = lockstep: each frame "
                   "waits for the slave's estimate of it); exit 3 when nobody subscribed or frames went unanswered")
    p.add_argument("--model-file", help="offline: estimator model file (default the shipped one)")
    p.add_argument("--domain-id", type=int, metavar="N",
                   help="live: the ROS_DOMAIN_ID of the slave to feed (what `launch --only slave` printed; default "
                   "$ROS_DOMAIN_ID); discovery kept on this host, as the launcher keeps it")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.offline:
        if not args.out:
            print("turboshaft replay: --offline needs --out NEW.mcap", file=sys.stderr)
            return 2
        from turboshaft.errors import TurboshaftError

        try:
            from turboshaft.fileio import check_paths

            check_paths({"--out": args.out}, {"BAG": args.bag, "--model-file": args.model_file})
            from turboshaft.ros.replay import offline

            offline(args.bag, args.out, args.model_file)
        except (TurboshaftError, OSError) as exc:
            print(f"turboshaft replay: {exc}", file=sys.stderr)
            return 2
        except Exception as exc:  # a bag the MCAP reader cannot read
            print(f"turboshaft replay: cannot read {args.bag}: {type(exc).__name__}: {exc}", file=sys.stderr)
            return 2
        return 0
    import tempfile

    from turboshaft.ros.bag import BagError, check_frames, is_finalized, recover, resolve

    try:
        bag = resolve(args.bag)
        with tempfile.TemporaryDirectory(prefix="turboshaft-replay-") as tmp:
            if not is_finalized(bag):              # a killed recorder's bag: replay what it holds
                fixed = Path(tmp) / "recovered.mcap"
                recover(bag, fixed)
                print(f"{bag} was not finalized (its recorder was killed?): replaying its recovered messages")
                bag = fixed
            check_frames(bag)
            if args.domain_id is not None:
                import os

                from turboshaft.ros.domain import validate

                # read by rclpy when the replay's node starts: the launcher's children run so too
                os.environ["ROS_DOMAIN_ID"] = str(validate(args.domain_id))
                os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
            from turboshaft.ros.replay import live

            return live(str(bag), args.rtf)
    except (FileNotFoundError, BagError, ValueError) as exc:     # DomainError is a ValueError
        print(f"turboshaft replay: {exc}", file=sys.stderr)
        return 2

