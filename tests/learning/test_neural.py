import numpy as np
import pytest

from turboshaft.learning import BPNN
from turboshaft.learning.synthetic import smooth_problem

pytest.importorskip("sklearn")


def test_bpnn_learns_a_smooth_map_and_predicts_like_sklearn():
    from sklearn.neural_network import MLPRegressor

    X, Y = smooth_problem(n=400, d=4, seed=0)
    Xt, Yt = smooth_problem(n=200, d=4, seed=1)
    net = BPNN(hidden_layer_sizes=(16,), max_iter=3000).fit(X, Y)
    err = np.sqrt(((net.predict(Xt) - Yt) ** 2).mean(axis=0)) / Yt.std(axis=0)
    assert err.max() < 0.05
    # The numpy forward pass equals scikit-learn's on the same weights and scaling.
    ref = MLPRegressor(hidden_layer_sizes=(16,), activation="tanh", solver="lbfgs", alpha=1e-6,
                       max_iter=3000, random_state=0).fit(net.x_scaler_.transform(X), net.y_scaler_.transform(Y))
    np.testing.assert_allclose(net.predict(Xt), net.y_scaler_.inverse(ref.predict(net.x_scaler_.transform(Xt))),
                               rtol=1e-10, atol=1e-12)
    assert net.predict(Xt[0]).shape == (3,)


def test_bpnn_refuses_unknown_activation():
    X, Y = smooth_problem(n=50, d=4)
    with pytest.raises(ValueError, match="activation must be one of"):
        BPNN(activation="swish").fit(X, Y)
