"""Multi-input multi-output least-squares support vector regression (the paper's Eqs. 1-5).

The dual of Eq. (1) is the bordered linear system of Eq. (4)

    [ 0   1^T ] [ b     ]   [ 0 ]
    [ 1   Kbar] [ alpha ] = [ Y ],      Kbar = K + I / gamma,

with one column of alpha and one entry of b per output. ``Kbar`` is symmetric positive
definite, so it is factorized once (Cholesky) and every output is solved from that one
factorization by block elimination of the border:

    Kbar eta = 1,  Kbar nu = Y,  b = 1^T nu / 1^T eta,  alpha = nu - eta b.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from turboshaft.errors import ConvergenceError
from turboshaft.learning.base import KernelExpansion
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.model_file import register_estimator
from turboshaft.learning.scaling import AffineScaler, input_scaler


def solve_lssvr_dual(K: np.ndarray, Y: np.ndarray, gamma: float, fit_intercept: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Solve Eq. (4) for all outputs at once; return ``(alpha (N, M), b (M,))``.

    ``K`` is the (N, N) kernel matrix, ``Y`` the (N, M) targets. Without intercept the border
    is dropped and ``(K + I/gamma) alpha = Y`` is solved (kernel ridge regression with
    ``alpha_ridge = 1/gamma``).
    """
    Kbar = K.copy()
    Kbar.flat[:: len(K) + 1] += 1.0 / gamma
    try:
        factor = scipy.linalg.cho_factor(Kbar, lower=True, check_finite=False)
        solve = lambda rhs: scipy.linalg.cho_solve(factor, rhs, check_finite=False)  # noqa: E731
    except np.linalg.LinAlgError:
        # Round-off made K + I/gamma numerically indefinite: fall back to an LU factorization.
        lu = scipy.linalg.lu_factor(Kbar, check_finite=False)
        solve = lambda rhs: scipy.linalg.lu_solve(lu, rhs, check_finite=False)  # noqa: E731
    if not fit_intercept:
        alpha = solve(Y)
        return alpha, np.zeros(Y.shape[1])
    rhs = np.column_stack([np.ones(len(K)), Y])
    sol = solve(rhs)
    eta, nu = sol[:, 0], sol[:, 1:]
    denom = eta.sum()
    if not np.isfinite(denom) or denom == 0.0:
        raise ConvergenceError(f"LSSVR dual: 1^T (K + I/gamma)^-1 1 = {denom!r}; the kernel system is singular")
    b = nu.sum(axis=0) / denom
    alpha = nu - np.outer(eta, b)
    return alpha, b


@register_estimator
class LSSVR(KernelExpansion):
    """Full (non-sparse) MIMO LSSVR with a Gaussian kernel: every training sample is a support vector.

    Parameters
    ----------
    gamma : regularization constant of Eq. (1), > 0.
    v : Gaussian kernel width, in scaled input units, > 0.
    fit_intercept : solve for the offsets b_m (Eq. 4); without, the model is kernel ridge
        regression with ridge 1/gamma.
    input_scaling, output_scaling : ``minmax`` | ``standard`` | ``none`` (see :mod:`.scaling`).
    """

    def __init__(self, gamma: float = 2.0**18, v: float = 1.2, fit_intercept: bool = True,
                 input_scaling: str = "minmax", output_scaling: str = "standard", input_ranges=None):
        self.input_ranges = input_ranges
        self.gamma = gamma
        self.v = v
        self.fit_intercept = fit_intercept
        self.input_scaling = input_scaling
        self.output_scaling = output_scaling

    def _validate_params(self) -> None:
        if not (np.isfinite(self.gamma) and self.gamma > 0):
            raise ValueError(f"gamma must be a positive number, got {self.gamma!r}")
        if not (np.isfinite(self.v) and self.v > 0):
            raise ValueError(f"v (kernel width) must be a positive number, got {self.v!r}")

    def fit(self, X, Y, *, input_names=None, output_names=None, input_units=None, output_units=None) -> "LSSVR":
        self._validate_params()
        X, Y, self._y_was_1d = self._check_training_data(X, Y)
        self._record_names(X, Y, input_names, output_names, input_units, output_units)
        xs = input_scaler(X, self)
        ys = AffineScaler.fit(Y, self.output_scaling)
        Z, T = xs.transform(X), ys.transform(Y)
        K = gaussian_kernel(Z, Z, self.v)
        alpha, b = solve_lssvr_dual(K, T, float(self.gamma), bool(self.fit_intercept))
        self.support_indices_ = np.arange(len(X))
        self._set_expansion(Z, alpha, b, xs, ys)
        return self
