"""The registry of health-estimation methods: one list for the CLI, the case runner and the
slave node's ``method`` parameter.

==============  ===========================================================================
method          what it is
==============  ===========================================================================
``mrr``         the default: MRR-LSSVR learning the gain on the onboard model's residuals over
                the engine's operating range (:mod:`turboshaft.estimation.tracking`; settings
                by cross-validation on its operating points; ``estimator_mrr.npz``)
``mrr-level``   MRR-LSSVR mapping the sensors to the health, trained on the level-flight line
                at ISA, settings chosen by cross-validation on that grid (``estimator_mrr_level.npz``;
                accurate on the paper's nine points, not off the line: a climb, a weight or a
                day it was not trained on reads as deterioration)
``mrr-paper``   the paper's reproduction: ``mrr-level``'s training with the paper's settings
                Q = 300, gamma = 2^18, v = 1.2 (``estimator_mrr_paper.npz``)
``rr``          RR-LSSVR, one support set per output (baseline; its model file made by a command)
``lssvr``       full LSSVR, every training sample a support vector (baseline; its model file made by a command)
``bpnn``        BP neural network (baseline; its model file made by a command)
``ekf``         extended Kalman filter on the onboard engine model (no training); its SMC and
                HPP from the fuel-matched onboard model, as mrr's (``gas-path``: the steady one
                was 12-24 % off in the frames after a descent began or ended; 2-5 % matched)
==============  ===========================================================================

:func:`create` builds any of them from a model file (shipped ones need none), by its row's
``build``: it is the one road to an estimator, and a new method is a row (and, if it is not a
learned model, a class; ``docs/design/adaptive-loop.md``). It never trains: a baseline's model
file is made by a command before anything runs (``turboshaft train --baselines``, or
``launch`` / ``case`` / ``study --method X``, which call ``turboshaft.training.baselines``), and
a baseline without one is refused with the command that makes it.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Callable

from turboshaft.errors import EstimatorError
from turboshaft.estimation.ekf import ExtendedKalmanFilter
from turboshaft.estimation.interface import HealthEstimator, LearnedEstimator
from turboshaft.estimation.strategy import DirectEstimation, TrackingEstimation
from turboshaft.estimation.tracking import TrackingEstimator, is_gain
from turboshaft.learning import load_model


def learned(method: Method, model_file: Path) -> HealthEstimator:
    """The estimator of a learned method from its model file, which must hold the method's
    learning class (an RR-LSSVR file is not run, nor labelled, as bpnn). A tracking gain and a
    level-line map of MRR-LSSVR may stand in for each other (:func:`defaults_for`): what the
    file is decides how it runs."""
    return of_model(load_model(model_file, expected=method.learner), method.name)


def of_model(model, name: str) -> HealthEstimator:
    """A fitted learning model as the estimator of method ``name``: a tracking gain runs as one
    (:class:`~turboshaft.estimation.tracking.TrackingEstimator`), any other model maps the
    measurements to the health (:class:`~turboshaft.estimation.interface.LearnedEstimator`)."""
    return (TrackingEstimator if is_gain(model) else LearnedEstimator)(model, name=name)


@dataclass(frozen=True)
class Method:
    name: str
    label: str                       # for tables and figures
    kind: str                        # "shipped" | "baseline" | "model-based"
    #: how it is built: (its row, its model file or None) -> the estimator
    build: Callable[[Method, Path | None], HealthEstimator] = learned
    model_file: str | None = None    # package data file of a shipped method
    filter: str = "none"             # default filter of the adaptive loop (filters.make_filter)
    onboard: str = "steady"          # how the onboard model is solved (turboshaft.estimation.fuel.ONBOARD)
    #: how its estimator takes part in the adaptive loop (turboshaft.estimation.strategy)
    strategy: type = DirectEstimation
    learner: str | None = None       # the learning class its model file must hold (turboshaft.learning)


#: The filter on learned estimates before they correct the onboard model, chosen on the case
#: studies' E1, E2 and response time (the report's filter table).
LEARNED_FILTER = "cusum"
#: mrr's (the tracking gain's): the change detector restarting at a change's onset, its threshold
#: 12, innovations clipped at 3 standard deviations, a significant drift followed by a line, a
#: restart that a second alarm within 2 s undoes reverted (why, and what each bought:
#: docs/design/change-detector.md)
TRACKING_FILTER = "cusum:12:30:3:onset,trend,revert"

METHODS: dict[str, Method] = {m.name: m for m in (
    Method("mrr", "MRR-LSSVR tracking gain", "shipped", model_file="estimator_mrr.npz", filter=TRACKING_FILTER,
           onboard="gas-path", strategy=TrackingEstimation, learner="MRRLSSVR"),
    Method("mrr-level", "MRR-LSSVR (level line)", "shipped", model_file="estimator_mrr_level.npz",
           filter=LEARNED_FILTER, learner="MRRLSSVR"),
    Method("mrr-paper", "MRR-LSSVR (paper's settings)", "shipped", model_file="estimator_mrr_paper.npz",
           filter=LEARNED_FILTER, learner="MRRLSSVR"),
    Method("rr", "RR-LSSVR", "baseline", filter=LEARNED_FILTER, learner="RRLSSVR"),
    Method("lssvr", "full LSSVR", "baseline", filter=LEARNED_FILTER, learner="LSSVR"),
    Method("bpnn", "BP-NN", "baseline", filter=LEARNED_FILTER, learner="BPNN"),
    Method("ekf", "EKF", "model-based", build=ExtendedKalmanFilter.for_method, onboard="gas-path"),
)}


def method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise EstimatorError(f"unknown estimation method {name!r}; methods: {', '.join(METHODS)}") from None


def resolve(estimator, name: str = "mrr") -> tuple[HealthEstimator, Method | None]:
    """The estimator a caller means, and the registry row whose defaults (filter, onboard model)
    suit it run as method ``name`` (:func:`defaults_for`). ``estimator``: None (method
    ``name``'s), a model file path, a fitted learning model, or a HealthEstimator."""
    if estimator is None or isinstance(estimator, (str, Path)):
        estimator = create(name, estimator)
    elif not isinstance(estimator, HealthEstimator):
        estimator = of_model(estimator, name)
    return estimator, defaults_for(name, estimator)


def defaults_for(name: str, estimator: HealthEstimator) -> Method | None:
    """The registry entry whose defaults (filter, onboard model) suit ``estimator`` run as method
    ``name``: the method's own, unless the estimator runs by the other strategy — a tracking gain
    given to a level-line method, or a level-line map to ``mrr`` — whose defaults are then those
    of the shipped method of that strategy (``mrr``, ``mrr-level``). None for a name not
    registered."""
    m = METHODS.get(name)
    if m is None or estimator.strategy is m.strategy:
        return m
    return next(o for o in METHODS.values() if o.kind == "shipped" and o.strategy is estimator.strategy)


def shipped_model_path(name: str = "mrr") -> Path:
    """The package's model file of a shipped method."""
    m = method(name)
    if m.model_file is None:
        raise EstimatorError(f"method {name!r} has no shipped model file (it is {m.kind})")
    return Path(str(resources.files("turboshaft.data").joinpath(m.model_file)))


def missing_model_file(name: str) -> str:
    """Why a baseline cannot start without its model file, and the commands that make it."""
    return (f"method {name!r} needs its trained model file (model_file): 'turboshaft train --baselines {name}' "
            f"makes it and prints its path; 'turboshaft launch --method {name}' and 'turboshaft case --method "
            f"{name}' make it themselves before they start")


def create(name: str = "mrr", model_file: str | Path | None = None) -> HealthEstimator:
    """The estimator of method ``name``, built by its row; learned ones from ``model_file``
    (shipped methods default to their package file; a baseline needs one)."""
    m = method(name)
    if model_file is None and m.kind == "shipped":
        model_file = shipped_model_path(name)
    elif model_file is None and m.kind == "baseline":
        raise EstimatorError(missing_model_file(name))
    return m.build(m, None if model_file is None else Path(model_file))
