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
``ekf``         extended Kalman filter on the onboard engine model (no training)
==============  ===========================================================================

:func:`create` builds any of them from a model file (shipped ones need none): it is the one
road to an estimator. It never trains: a baseline's model file is made by a command before
anything runs (``turboshaft train --baselines``, or ``launch`` / ``case`` / ``study --method X``,
which call ``turboshaft.training.baselines``), and a baseline without one is refused with the
command that makes it.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from turboshaft.estimation.interface import EstimatorError, HealthEstimator, LearnedEstimator


@dataclass(frozen=True)
class Method:
    name: str
    label: str                       # for tables and figures
    kind: str                        # "shipped" | "baseline" | "model-based"
    model_file: str | None = None    # package data file of a shipped method
    filter: str = "none"             # default filter of the adaptive loop (filters.make_filter)
    onboard: str = "steady"          # how the onboard model is solved (turboshaft.estimation.fuel.ONBOARD)
    gain: bool = False               # its model file is a tracking gain (turboshaft.estimation.tracking)
    estimator: str | None = None     # the class its model file must hold (turboshaft.learning)


#: The filter on learned estimates before they correct the onboard model, chosen on the case
#: studies' E1, E2 and response time (the report's filter table).
LEARNED_FILTER = "cusum"
#: mrr's (the tracking gain's): the same change detector, restarting at a change's onset (the mean of the frames
#: since its sum left zero) rather than at the one frame that raised the alarm, its threshold 12
#: and each innovation clipped at 3 standard deviations (at 8, unclipped, white noise alone raised
#: 12 alarms in 600 s, each restarting the mean from few frames), and a significant drift followed
#: by a line (``trend``). Issue 20's drift case (D_com 0 -> -0.02 over 600 s, seeds 0-4), worst
#: error from 60 s on: 1.57-2.16e-3 with "cusum:8:30::onset", 0.20-0.34e-3 with this; the nine
#: points (10 seeds) mean / worst E1 2.09 / 3.89 % -> 1.88 / 3.49 %. ``revert``: a restart that a
#: second alarm within 2 s undoes, back to the level before it, was a burst of bad frames (issue
#: 33: five frames of T44 40 % high left D_gas 1.6e-3 off 1 s after, from the few frames after them)
TRACKING_FILTER = "cusum:12:30:3:onset,trend,revert"

METHODS: dict[str, Method] = {m.name: m for m in (
    Method("mrr", "MRR-LSSVR tracking gain", "shipped", "estimator_mrr.npz", TRACKING_FILTER, "gas-path", gain=True,
           estimator="MRRLSSVR"),
    Method("mrr-level", "MRR-LSSVR (level line)", "shipped", "estimator_mrr_level.npz", LEARNED_FILTER,
           estimator="MRRLSSVR"),
    Method("mrr-paper", "MRR-LSSVR (paper's settings)", "shipped", "estimator_mrr_paper.npz", LEARNED_FILTER,
           estimator="MRRLSSVR"),
    Method("rr", "RR-LSSVR", "baseline", None, LEARNED_FILTER, estimator="RRLSSVR"),
    Method("lssvr", "full LSSVR", "baseline", None, LEARNED_FILTER, estimator="LSSVR"),
    Method("bpnn", "BP-NN", "baseline", None, LEARNED_FILTER, estimator="BPNN"),
    Method("ekf", "EKF", "model-based", None, "none"),
)}


def method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise EstimatorError(f"unknown estimation method {name!r}; methods: {', '.join(METHODS)}") from None


def defaults_for(name: str, estimator) -> Method | None:
    """The registry entry whose defaults (filter, onboard model) suit ``estimator`` run as method
    ``name``: the method's own, unless its model file is of the other learned kind — a tracking
    gain given to a level-line method, or a level-line map to ``mrr`` — whose defaults are then
    those of the shipped method of that kind (``mrr``, ``mrr-level``). None for a name not
    registered."""
    m = METHODS.get(name)
    if m is None or m.kind == "model-based":
        return m
    tracking = bool(getattr(estimator, "tracks_onboard", False))
    if m.gain == tracking:
        return m
    return next(o for o in METHODS.values() if o.kind == "shipped" and o.gain == tracking)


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
    """The estimator of method ``name``; learned ones from ``model_file`` (shipped methods
    default to their package file)."""
    m = method(name)
    if m.kind == "model-based":
        from turboshaft.estimation.ekf import ExtendedKalmanFilter

        return ExtendedKalmanFilter()
    if model_file is None:
        if m.kind != "shipped":
            raise EstimatorError(missing_model_file(name))
        model_file = shipped_model_path(name)
    from turboshaft.estimation.tracking import KIND, TrackingEstimator
    from turboshaft.learning import load_model

    # the file must hold the method's class (an RR-LSSVR file is not run, nor labelled, as bpnn);
    # within MRR-LSSVR a tracking gain and a level-line map may stand in for each other (defaults_for)
    model = load_model(model_file, expected=m.estimator)
    if (getattr(model, "metadata_", None) or {}).get("extra", {}).get("kind") == KIND:
        return TrackingEstimator(model, name=name)
    return LearnedEstimator(model, name=name)
