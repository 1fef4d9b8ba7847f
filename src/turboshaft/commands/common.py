"""What several subcommands share: argument types and arguments defined once."""

from __future__ import annotations

import argparse

DOMAIN_HELP = "ROS_DOMAIN_ID 0-101 (default: $ROS_DOMAIN_ID, else a random free one); a domain in use is refused"


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1 (argparse turns the error into a usage message)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number above 0, got {text}")
    return v


def bounded(kind, lo, hi, unit: str = ""):
    """argparse type: a finite ``kind`` (int or float) within lo..hi."""
    import math

    def parse(text: str):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not {'an integer' if kind is int else 'a number'}: {text!r}") from None
        if not (math.isfinite(v) and lo <= v <= hi):
            raise argparse.ArgumentTypeError(f"must be within {lo}..{hi}{' ' + unit if unit else ''}, got {text}")
        return v

    return parse


def add_seed(p, what: str = "sensor-noise seed (default 0)") -> None:
    """--seed, a sensor-noise seed within what the sensor model and the host node take."""
    from turboshaft.sensors import SEED_RANGE

    p.add_argument("--seed", type=bounded(int, *SEED_RANGE), default=0, help=what)


def image_path(text: str) -> str:
    """argparse type: a file name whose suffix matplotlib can draw to (checked before any work, so
    a run is never spent on a figure that cannot be written)."""
    from pathlib import Path

    from matplotlib.backend_bases import FigureCanvasBase

    kinds = FigureCanvasBase.get_supported_filetypes()
    suffix = Path(text).suffix.lower().lstrip(".")
    if suffix not in kinds:
        raise argparse.ArgumentTypeError(f"{text!r}: a figure is written as one of "
                                         f"{', '.join('.' + k for k in sorted(kinds))}")
    return text


def add_domain(p) -> None:
    """--domain-id, for every command that starts ROS 2 nodes."""
    p.add_argument("--domain-id", type=int, help=DOMAIN_HELP)


def add_json(p, what: str = "one JSON object instead of a table") -> None:
    p.add_argument("--json", action="store_true", help=f"print {what}")


def add_health(p, what: str = "D_com=.. D_gas=.. D_pow=.. (any of the six health parameters)") -> None:
    p.add_argument("--health", nargs="*", default=[], metavar="NAME=VALUE", help=what)


def add_seeds(p, default: int = 1) -> None:
    p.add_argument("--seeds", type=positive_int, default=default, metavar="K",
                   help=f"run K sensor-noise seeds and report mean and worst (default {default})")


def add_executor(p, what: str = "the work") -> None:
    """--scheduler and --workers: where long batches run (see parallel.executor)."""
    p.add_argument("--scheduler", metavar="tcp://HOST:8786",
                   help=f"run {what} on an existing Dask cluster (dask scheduler / dask worker)")
    p.add_argument("--workers", type=positive_int,
                   help="worker processes of a local Dask cluster started for the run (default: no Dask, "
                   "this machine's processes)")
    add_scheduler_timeout(p)


def add_scheduler_timeout(p) -> None:
    """--scheduler-timeout: how long a scheduler address has to answer before it is refused."""
    from turboshaft.parallel.executor import CONNECT_TIMEOUT

    p.add_argument("--scheduler-timeout", type=positive_float, default=CONNECT_TIMEOUT, metavar="SECONDS",
                   help=f"refuse a --scheduler address that has not answered in SECONDS (default {CONNECT_TIMEOUT:g})")

