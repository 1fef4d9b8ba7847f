"""Every registered estimation method, ready to run: the shipped ones from their files, the
baselines trained on first use by a command (``train --baselines``, ``launch``, ``case``,
``study``, ``report``) and cached, the EKF as it is. Nodes never come here: they get their
estimator from :func:`turboshaft.estimation.registry.create` and a model file.

The baselines are trained like ``mrr-level`` so that the comparison is of methods, not of data:
the same 2160 samples with the same training noise, the same input scaling and, for the
kernel methods, the same kernel width and regularization (``mrr-level``'s, recorded in its shipped
file); RR-LSSVR gets ``mrr-level``'s Q for each of its outputs. Cache files are keyed by the grid and
by every setting (``$TURBOSHAFT_CACHE`` or ``~/.cache/turboshaft``).
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass, field

from turboshaft.engine.stations import unit
from turboshaft.errors import EstimatorError, ModelFileError
from turboshaft.estimation import registry
from turboshaft.estimation.interface import ESTIMATED, HealthEstimator
from turboshaft.fileio import cache_dir
from turboshaft.learning import FORMAT_VERSION, load_model
from turboshaft.signals import PAPER_INPUTS
from turboshaft.training.data import grid_data, input_ranges, training_set
from turboshaft.training.fit import settings_of


@dataclass(frozen=True)
class Baseline:
    """How a baseline is trained: its learning class (the registry row's), which of
    ``mrr-level``'s settings it takes, and its own."""

    learner: str
    shared: tuple[str, ...]           # mrr-level's settings it is trained with
    own: dict = field(default_factory=dict)


#: the baselines: BP-NN with one hidden layer of 20 neurons (the paper gives no architecture);
#: RR-LSSVR with mrr-level's Q for each output
BASELINES: dict[str, Baseline] = {name: Baseline(registry.METHODS[name].learner, *how) for name, how in (
    ("rr", (("Q", "epsilon", "gamma", "v", "noise_scale"),)),
    ("lssvr", (("gamma", "v", "noise_scale"),)),
    ("bpnn", (("noise_scale",), {"hidden_layer_sizes": [20]})),
)}
#: settings whose constructor argument has another type than their JSON record
_AS = {"Q": int, "hidden_layer_sizes": tuple}


def baseline(method: str) -> Baseline:
    try:
        return BASELINES[method]
    except KeyError:
        raise EstimatorError(f"{method!r} is not a baseline to train; baselines: {', '.join(BASELINES)}") from None


def baseline_settings(method: str) -> dict:
    """The settings ``method`` is trained with (what its cache key and model file record)."""
    b, s = baseline(method), settings_of("mrr-level")
    return {**{k: s[k] for k in b.shared}, **b.own}


def baseline_path(method: str):
    grid = grid_data()
    # the model-file format too: a turboshaft that reads another version never finds this one's file
    settings = {"method": method, "grid": grid.key, "n_train": 2160, "seed": 0, "model_format": FORMAT_VERSION,
                **baseline_settings(method)}
    key = hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:12]
    return cache_dir() / f"estimator-{method}-{key}.npz", settings


def cached_model_file(path, expected: str | None = None, what: str = "model", log=print) -> bool:
    """Whether a cached model file at ``path`` can be used: it loads (verified, not trusted:
    its checksums, its format version, its class ``expected``). A damaged or outdated one is
    removed with a one-line note, to be made again."""
    if not path.is_file():
        return False
    try:
        load_model(path, expected=expected)
        return True
    except ModelFileError as exc:
        log(f"cached {what} cannot be used ({exc}): making it again")
        path.unlink(missing_ok=True)
        return False


def train_baseline(method: str, log=print):
    """Train (or load from the cache) the model file of baseline ``method``; returns its path."""
    import turboshaft.learning

    path, settings = baseline_path(method)
    learner = baseline(method).learner
    if cached_model_file(path, learner, f"{method} baseline", log):
        return path
    log(f"training the {method} baseline on the same data as mrr-level (cached in {path.parent}) ...")
    t0 = time.perf_counter()
    grid = grid_data(log=log)
    s = baseline_settings(method)
    ts = training_set(grid=grid, noise_scale=s["noise_scale"])
    params = {k: _AS.get(k, lambda v: v)(v) for k, v in s.items() if k != "noise_scale"}
    model = getattr(turboshaft.learning, learner)(**params, input_ranges=input_ranges(grid))
    model.fit(ts.X, ts.Y, input_names=list(PAPER_INPUTS), output_names=list(ESTIMATED),
              input_units=[unit(n) for n in PAPER_INPUTS], output_units=["1"] * 3)
    tmp = path.with_name(path.stem + ".tmp.npz")
    model.save(tmp, extra={"method": method, "settings": settings, "training": ts.settings})
    tmp.replace(path)
    log(f"trained the {method} baseline in {time.perf_counter() - t0:.0f} s")
    return path


def build(method: str = "mrr", model_file=None, log=print) -> HealthEstimator:
    """The estimator of ``method`` through the registry, from ``model_file`` when given (e.g.
    what ``turboshaft train`` wrote), training a baseline's file first if it is not cached."""
    if model_file is None and method in BASELINES:
        model_file = train_baseline(method, log=log)
    return registry.create(method, model_file)


_BUILT: dict = {}


def built(method: str = "mrr", model_file=None) -> HealthEstimator:
    """:func:`build` once per process and (method, model file): what workers running many cases
    keep (an EKF is reset by the case runner before each run)."""
    key = (method, None if model_file is None else str(model_file))
    if key not in _BUILT:
        _BUILT[key] = build(method, model_file, log=lambda *_: None)
    return _BUILT[key]
