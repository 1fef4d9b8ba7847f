"""One interface for every estimator: names matched, registry, filter."""

import numpy as np
import pytest

from turboshaft.estimation import ESTIMATED, METHODS, EstimatorError, LearnedEstimator, LowPassFilter, create
from turboshaft.learning import MRRLSSVR
from turboshaft.sensors import CHANNELS


def _model(inputs, outputs):
    rng = np.random.default_rng(0)
    X = rng.uniform(size=(80, 8))
    Y = np.column_stack([X[:, 0] - X[:, 1], X[:, 2] * 0.5, X[:, 3] ** 2])
    return X, Y, MRRLSSVR(Q=40, gamma=1e3, v=0.8).fit(X, Y, input_names=list(inputs), output_names=list(outputs))


def test_columns_are_matched_by_name_not_position():
    """A model trained with inputs and outputs in another order gives the same answer through
    the interface as one trained in the contract's order."""
    X, Y, straight = _model(CHANNELS, ESTIMATED)
    perm_in = [5, 2, 7, 0, 1, 6, 4, 3]
    perm_out = [2, 0, 1]
    _, _, permuted = _model([CHANNELS[i] for i in perm_in], [ESTIMATED[j] for j in perm_out])
    permuted.fit(X[:, perm_in], Y[:, perm_out], input_names=[CHANNELS[i] for i in perm_in],
                 output_names=[ESTIMATED[j] for j in perm_out])
    a, b = LearnedEstimator(straight), LearnedEstimator(permuted)
    for x in X[:5]:
        np.testing.assert_allclose(b.estimate(x), a.estimate(x), rtol=1e-6, atol=1e-8)


def test_a_model_with_other_channels_or_outputs_is_refused():
    _, _, m = _model([*CHANNELS[:7], "T3"], ESTIMATED)
    with pytest.raises(EstimatorError, match="missing \\['T45'\\]"):
        LearnedEstimator(m)
    _, _, m = _model(CHANNELS, ("D_com", "D_gas", "D_com_eff"))
    with pytest.raises(EstimatorError, match="lack \\['D_pow'\\]"):
        LearnedEstimator(m)


def test_registry_builds_the_shipped_and_model_based_methods():
    assert set(METHODS) == {"mrr", "mrr-paper", "rr", "lssvr", "bpnn", "ekf"}
    for name in ("mrr", "mrr-paper", "ekf"):
        est = create(name)
        assert est.name == name and est.outputs == ESTIMATED
    with pytest.raises(EstimatorError, match="needs a trained model file"):
        create("rr")
    with pytest.raises(EstimatorError, match="unknown estimation method 'svm'"):
        create("svm")


def test_low_pass_filter_is_the_discrete_first_order_lag():
    f = LowPassFilter(tau=1.0, dt=0.05)
    assert f(np.array([1.0]))[0] == 1.0                 # starts at its first value
    y = [f(np.array([0.0]))[0] for _ in range(20)]      # one time constant of frames
    assert y[-1] == pytest.approx((1 / 1.05) ** 20)      # (tau / (tau + dt))^n
    assert y[-1] == pytest.approx(np.exp(-1.0), rel=0.03)
    f.reset()
    assert f(np.array([5.0]))[0] == 5.0
    assert LowPassFilter(0.0)(np.array([3.0]))[0] == 3.0
    with pytest.raises(ValueError):
        LowPassFilter(-1.0)
