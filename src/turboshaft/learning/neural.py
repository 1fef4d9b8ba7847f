"""BP-NN baseline of the paper's Table 3: a back-propagation multilayer perceptron.

Training uses scikit-learn's ``MLPRegressor`` (the optional ``baselines`` extra) rather than
back-propagation written by hand. The trained weights are copied out, so prediction and model
files need numpy alone.
"""

from __future__ import annotations

import numpy as np

from turboshaft.errors import ModelFileError
from turboshaft.learning.base import Estimator
from turboshaft.learning.model_file import register_estimator
from turboshaft.learning.scaling import AffineScaler, input_scaler

_ACTIVATIONS = {
    "tanh": np.tanh,
    "logistic": lambda z: 1.0 / (1.0 + np.exp(-z)),
    "relu": lambda z: np.maximum(z, 0.0),
    "identity": lambda z: z,
}


@register_estimator
class BPNN(Estimator):
    """Multilayer perceptron regressor trained by back-propagation.

    Parameters
    ----------
    hidden_layer_sizes : neurons per hidden layer (default one layer of 20).
    activation : ``tanh`` | ``logistic`` | ``relu`` | ``identity``.
    solver : MLPRegressor's optimizer (``lbfgs`` suits a few thousand samples).
    alpha : L2 penalty. max_iter : iteration cap. random_state : seed of the initial weights.
    input_scaling, output_scaling : as for the LSSVR estimators.
    """

    def __init__(self, hidden_layer_sizes=(20,), activation: str = "tanh", solver: str = "lbfgs",
                 alpha: float = 1e-6, max_iter: int = 5000, random_state: int = 0,
                 input_scaling: str = "minmax", output_scaling: str = "standard", input_ranges=None):
        self.input_ranges = input_ranges
        self.hidden_layer_sizes = hidden_layer_sizes
        self.activation = activation
        self.solver = solver
        self.alpha = alpha
        self.max_iter = max_iter
        self.random_state = random_state
        self.input_scaling = input_scaling
        self.output_scaling = output_scaling

    def fit(self, X, Y, *, input_names=None, output_names=None, input_units=None, output_units=None) -> "BPNN":
        try:
            from sklearn.neural_network import MLPRegressor
        except ImportError as exc:  # pragma: no cover - depends on the install
            raise ImportError("BPNN training needs scikit-learn: pip install 'turboshaft[baselines]'") from exc
        if self.activation not in _ACTIVATIONS:
            raise ValueError(f"activation must be one of {sorted(_ACTIVATIONS)}, got {self.activation!r}")
        X, Y, self._y_was_1d = self._check_training_data(X, Y)
        self._record_names(X, Y, input_names, output_names, input_units, output_units)
        xs = input_scaler(X, self)
        ys = AffineScaler.fit(Y, self.output_scaling)
        net = MLPRegressor(hidden_layer_sizes=tuple(self.hidden_layer_sizes), activation=self.activation,
                           solver=self.solver, alpha=self.alpha, max_iter=self.max_iter,
                           random_state=self.random_state)
        net.fit(xs.transform(X), ys.transform(Y))
        self.n_iter_ = int(net.n_iter_)
        self.loss_ = float(net.loss_)
        self._set_weights([np.asarray(w, float) for w in net.coefs_], [np.asarray(b, float) for b in net.intercepts_], xs, ys)
        return self

    def _set_weights(self, coefs, intercepts, xs, ys) -> None:
        self.coefs_, self.intercepts_ = coefs, intercepts
        self.x_scaler_, self.y_scaler_ = xs, ys
        self._act = _ACTIVATIONS[self.activation]

    def predict(self, X) -> np.ndarray:
        X, single = self._check_X(X)
        h = self.x_scaler_.transform(X)
        for W, b in zip(self.coefs_[:-1], self.intercepts_[:-1]):
            h = self._act(h @ W + b)
        out = self.y_scaler_.inverse(h @ self.coefs_[-1] + self.intercepts_[-1])
        if single:
            out = out[0]
        if getattr(self, "_y_was_1d", False):
            return float(out[0]) if single else out[:, 0]
        return out

    def _model_arrays(self) -> dict[str, np.ndarray]:
        arrays = {}
        for k, (W, b) in enumerate(zip(self.coefs_, self.intercepts_)):
            arrays[f"weight_{k}"], arrays[f"bias_{k}"] = W, b
        return arrays

    def _load_arrays(self, arrays, xs, ys, path) -> None:
        if self.activation not in _ACTIVATIONS:
            raise ModelFileError(f"{path}: unknown activation {self.activation!r}")
        self.hidden_layer_sizes = tuple(self.hidden_layer_sizes)  # JSON gave a list
        layers = len([k for k in arrays if k.startswith("weight_")])
        coefs = [arrays[f"weight_{k}"] for k in range(layers)]
        intercepts = [arrays[f"bias_{k}"] for k in range(layers)]
        width = self.n_features_in_
        for k, (W, b) in enumerate(zip(coefs, intercepts)):
            if W.ndim != 2 or W.shape[0] != width or b.shape != (W.shape[1],):
                raise ModelFileError(f"{path}: layer {k} weights {W.shape} / bias {b.shape} do not chain from width {width}")
            width = W.shape[1]
        if width != self.n_outputs_:
            raise ModelFileError(f"{path}: the last layer has {width} outputs, expected {self.n_outputs_}")
        self._set_weights(coefs, intercepts, xs, ys)
