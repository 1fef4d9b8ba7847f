"""What every estimator of :mod:`turboshaft.learning` shares.

The face is scikit-learn's without depending on it: ``__init__`` stores hyperparameters as
given, ``fit`` validates them and returns ``self``, learned attributes end in ``_``,
``predict`` takes one sample (1-D) or a batch (2-D) and refuses an unfitted model.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Sequence

import numpy as np

from turboshaft.errors import DimensionError, NotFittedError
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.scaling import AffineScaler


class Estimator:
    """get_params / set_params from the ``__init__`` signature, and input validation."""

    @classmethod
    def _param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        return [p.name for p in sig.parameters.values() if p.name != "self" and p.kind != p.VAR_KEYWORD]

    def get_params(self, deep: bool = True) -> dict:
        return {name: getattr(self, name) for name in self._param_names()}

    def set_params(self, **params) -> "Estimator":
        valid = self._param_names()
        for name, value in params.items():
            if name not in valid:
                raise ValueError(f"{type(self).__name__} has no parameter {name!r}; parameters are {valid}")
            setattr(self, name, value)
        return self

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({args})"

    # ----------------------------------------------------------------- model files
    def save(self, path, extra: dict | None = None):
        """Write the fitted model to a ``.npz`` model file (see :mod:`.model_file`); returns the path."""
        from turboshaft.learning.model_file import save_model

        return save_model(self, path, extra)

    @classmethod
    def load(cls, path):
        """Read a model file written by :meth:`save`; refuses a file holding another estimator."""
        from turboshaft.learning.model_file import load_model

        return load_model(path, expected=cls)

    # ----------------------------------------------------------------- validation
    def _check_fitted(self) -> None:
        if not hasattr(self, "n_features_in_"):
            raise NotFittedError(f"this {type(self).__name__} is not fitted yet: call fit(X, Y) first")

    @staticmethod
    def _check_training_data(X, Y) -> tuple[np.ndarray, np.ndarray, bool]:
        """Return X (n, d), Y (n, m) as float arrays and whether Y was 1-D."""
        X = np.asarray(X, dtype=float)
        Y = np.asarray(Y, dtype=float)
        if X.ndim != 2:
            raise DimensionError(f"X must be 2-D (samples x inputs), got shape {X.shape}")
        y_was_1d = Y.ndim == 1
        if y_was_1d:
            Y = Y[:, None]
        if Y.ndim != 2 or len(Y) != len(X):
            raise DimensionError(f"Y must have {len(X)} rows (one per sample of X), got shape {Y.shape}")
        if len(X) < 2:
            raise DimensionError(f"need at least 2 training samples, got {len(X)}")
        for name, A in (("X", X), ("Y", Y)):
            bad = ~np.isfinite(A)
            if bad.any():
                row, col = np.argwhere(bad)[0]
                raise ValueError(f"{name} holds {int(bad.sum())} non-finite values (first at row {row}, column {col})")
        return X, Y, y_was_1d

    def _check_X(self, X) -> tuple[np.ndarray, bool]:
        """Return X as a (n, d) float array and whether one sample was given as 1-D."""
        self._check_fitted()
        X = np.asarray(X, dtype=float)
        single = X.ndim == 1
        if single:
            X = X[None, :]
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise DimensionError(
                f"{type(self).__name__} was fitted on {self.n_features_in_} inputs, got input of shape {np.shape(X)}"
            )
        if not np.isfinite(X).all():
            bad = np.argwhere(~np.isfinite(X))[0]
            name = self.input_names_[bad[1]] if getattr(self, "input_names_", None) else f"column {bad[1]}"
            raise ValueError(f"input holds a non-finite value ({name}, sample {bad[0]})")
        return X, single

    def _record_names(self, X, Y, input_names, output_names, input_units, output_units) -> None:
        d, m = X.shape[1], Y.shape[1]
        self.n_features_in_ = d
        self.n_outputs_ = m
        self.input_names_ = _names(input_names, d, "x", "input_names")
        self.output_names_ = _names(output_names, m, "y", "output_names")
        self.input_units_ = _names(input_units, d, None, "input_units")
        self.output_units_ = _names(output_units, m, None, "output_units")
        # The training envelope: each input's range over the training set.
        self.input_min_ = X.min(axis=0)
        self.input_max_ = X.max(axis=0)

    def in_envelope(self, X, margin: float = 0.0) -> np.ndarray:
        """True where every input lies within its training range widened by ``margin`` x range."""
        X, single = self._check_X(X)
        span = self.input_max_ - self.input_min_
        lo, hi = self.input_min_ - margin * span, self.input_max_ + margin * span
        ok = ((X >= lo) & (X <= hi)).all(axis=1)
        return bool(ok[0]) if single else ok


def _names(given: Sequence[str] | None, n: int, prefix: str | None, what: str) -> list[str]:
    if given is None:
        return [f"{prefix}{i}" for i in range(n)] if prefix else [""] * n
    given = [str(s) for s in given]
    if len(given) != n:
        raise DimensionError(f"{what} has {len(given)} entries for {n} columns")
    return given


class KernelExpansion(Estimator):
    """Models of the form f_m(x) = sum_i alpha_{i,m} k(x_i, x) + b_m (Eqs. 5 and 13), in
    scaled coordinates, with the scalers folded into a fast single-sample path."""

    def _set_expansion(self, support_vectors, dual_coef, intercept, x_scaler: AffineScaler, y_scaler: AffineScaler):
        """Store the learned expansion (support vectors in scaled coordinates) and precompute
        the constants of the single-sample path."""
        self.support_vectors_ = np.ascontiguousarray(support_vectors, dtype=float)
        self.dual_coef_ = np.ascontiguousarray(dual_coef, dtype=float)
        self.intercept_ = np.ascontiguousarray(intercept, dtype=float)
        self.x_scaler_ = x_scaler
        self.y_scaler_ = y_scaler
        # exp(-|z - s|^2 c) = exp(-c|z|^2) * exp(c(2 s.z - |s|^2)), with z = (x - o) / w:
        c = 1.0 / (2.0 * float(self.v) ** 2)
        inv_w = 1.0 / x_scaler.scale
        S = self.support_vectors_
        self._fast = (
            np.ascontiguousarray(2.0 * c * S * inv_w),                       # (Q, d), acts on raw x
            -c * np.einsum("ij,ij->i", S, S) - 2.0 * c * (S * inv_w) @ x_scaler.offset,
            x_scaler.offset.copy(), inv_w.copy(), c,
            np.ascontiguousarray(self.dual_coef_ * y_scaler.scale),            # (Q, m)
            self.intercept_ * y_scaler.scale + y_scaler.offset,
        )

    def _model_arrays(self) -> dict[str, np.ndarray]:
        return {
            "support_vectors": self.support_vectors_, "dual_coef": self.dual_coef_,
            "intercept": self.intercept_, "support_indices": np.asarray(self.support_indices_, dtype=np.int64),
        }

    def _load_arrays(self, arrays, x_scaler, y_scaler, path) -> None:
        from turboshaft.errors import ModelFileError

        sv, A, b = arrays["support_vectors"], arrays["dual_coef"], arrays["intercept"]
        d, m = self.n_features_in_, self.n_outputs_
        if sv.ndim != 2 or sv.shape[1] != d:
            raise ModelFileError(f"{path}: support_vectors has shape {sv.shape}, expected (n, {d})")
        if A.shape != (len(sv), m) or b.shape != (m,):
            raise ModelFileError(
                f"{path}: dual_coef {A.shape} / intercept {b.shape} do not match {len(sv)} support vectors and {m} outputs")
        self.support_indices_ = arrays["support_indices"]
        self.n_support_ = len(sv)
        self._set_expansion(sv, A, b, x_scaler, y_scaler)

    def decision_scaled(self, Z: np.ndarray) -> np.ndarray:
        """Outputs in scaled units for inputs already in scaled units."""
        return gaussian_kernel(Z, self.support_vectors_, self.v) @ self.dual_coef_ + self.intercept_

    def predict(self, X) -> np.ndarray:
        """Predict outputs for one sample (shape (d,) -> (m,) or scalar) or a batch ((n, d) -> (n, m))."""
        if (type(X) is np.ndarray and X.ndim == 1 and X.dtype == np.float64
                and X.shape[0] == getattr(self, "n_features_in_", -1)):
            # Fast path for the one-frame-at-a-time use of the onboard model: a non-finite input
            # makes the scaled distance non-finite, which _predict_one checks (not x itself).
            out = self._predict_one(X)
            return float(out[0]) if self._y_was_1d else out
        X, single = self._check_X(X)
        if single:
            out = self._predict_one(X[0])
        else:
            Z = self.x_scaler_.transform(X)
            out = self.y_scaler_.inverse(self.decision_scaled(Z))
        if getattr(self, "_y_was_1d", False):
            return out[..., 0] if not single else float(out[0])
        return out

    def _predict_one(self, x: np.ndarray) -> np.ndarray:
        W, a0, off, inv_w, c, A, b = self._fast
        z = (x - off) * inv_w
        zz = c * float(z @ z)
        if not zz <= 300.0:  # far outside the training range (the factored form would overflow), or NaN
            if not math.isfinite(zz):
                self._check_X(x)  # raises for a non-finite input, naming it (a finite one overflowed z.z)
            return self.y_scaler_.inverse(self.decision_scaled(z[None, :]))[0]
        # here every input is finite (zz is) and every exponent below is at most zz: the output too
        k = np.exp(a0 + W @ x)
        return math.exp(-zz) * (k @ A) + b
