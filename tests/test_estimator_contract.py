"""The contract every registered health estimator keeps (the interface of
turboshaft.estimation): names, shapes, a sensible estimate, reset, the envelope test, refusal
of a non-finite frame, and — for learned ones — a model-file round trip that changes nothing."""

import numpy as np
import pytest

from turboshaft.adaptive import AdaptiveModel
from turboshaft.engine.health import Health
from turboshaft.estimation import ESTIMATED, METHODS, LearnedEstimator
from turboshaft.estimation.strategy import TrackingEstimation
from turboshaft.learning import load_model
from turboshaft.plant import coupled_trim
from turboshaft.signals import CHANNELS, Measurements
from turboshaft.training.baselines import build

TRUTH = {"D_com": -0.02, "D_gas": -0.01, "D_pow": 0.03}


@pytest.fixture(scope="module")
def frame():
    s, _ = coupled_trim(300.0, 25.0, Health(**TRUTH))
    return Measurements.of_state(s).as_array().copy()


def _mapping(x):
    return dict(zip(CHANNELS, map(float, x)))


def _estimates(est, frame) -> np.ndarray:
    """The estimate after 30 frames (a filter, the EKF, needs frames); a tracking estimator reads
    the onboard model's residuals, so it runs in the adaptive model (200 frames: its loop and
    its change detector's mean)."""
    if est.strategy is TrackingEstimation:
        am = AdaptiveModel(est, method=est.name)
        for _ in range(200):
            r = am.update(_mapping(frame))
        return np.array([r.health[k] for k in ESTIMATED])
    return np.array([est.estimate(frame) for _ in range(30)])[-1]


@pytest.mark.slow
@pytest.mark.parametrize("method", list(METHODS))
def test_every_registered_estimator_keeps_the_contract(method, frame, tmp_path):
    est = build(method, log=lambda *a: None)
    assert est.name == method and tuple(est.outputs) == ESTIMATED and tuple(est.inputs) == CHANNELS
    est.reset()
    y = _estimates(est, frame)
    assert y.shape == (3,) and np.isfinite(y).all()
    truth = np.array([TRUTH[k] for k in ESTIMATED])
    assert np.abs(y - truth).max() < 0.004, (method, y)            # a noise-free steady state inside the grid
    assert est.in_envelope(frame) is True
    far = frame.copy()
    far[0] = 3000.0
    assert est.in_envelope(far) is False
    bad = frame.copy()
    bad[6] = np.nan
    with pytest.raises(ValueError):
        # (the loop's own refusal: its sensor validation would leave the channel out instead)
        est.estimate(bad) if est.strategy is not TrackingEstimation else \
            AdaptiveModel(est, validate_sensors=False).update(_mapping(bad))
    est.reset()
    again = _estimates(est, frame)
    # reset forgets everything (the EKF's onboard solves restart warm, so equal to their tolerance)
    np.testing.assert_allclose(again, y, rtol=0, atol=1e-7 if method == "ekf" else 1e-12)
    if isinstance(est, LearnedEstimator):
        path = est.model.save(tmp_path / f"{method}.npz")
        twin = LearnedEstimator(load_model(path), name=method)
        np.testing.assert_allclose(twin.estimate(frame), est.estimate(frame), rtol=0, atol=1e-12)
