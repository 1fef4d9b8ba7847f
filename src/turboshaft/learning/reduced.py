"""Recursive reduced LSSVR: the paper's MRR-LSSVR (Eqs. 11-20) and the single-output RR-LSSVR.

Notation (the paper's): N training patterns, M outputs, S the selected support set with
|S| = n, P the rest. K is the full N x N kernel matrix; its column i is k̂_i. The reduced
problem Eq. (11) has the normal equations of Eq. (12)/(15)

    A_S [b; alpha] = g,   A_S = [[N, 1^T K̂^T], [K̂ 1, K̂ K̂^T + K_SS / gamma]],
                          g_m = [ô_m; Ŷ_S,m],  ô_m = sum_i y_i,m,  Ŷ_m = K Y_m,

with K̂ = K[S, :]. U^n = A_S^-1 is grown one pattern at a time by Eq. (16), the coefficients
by Eq. (17), and the next pattern is the one in P whose single-coordinate step lowers the
summed objective most (Eqs. 18-20). Three remarks where the printed equations are terse:

* In Eq. (16), beta and zeta use the coupling k_S,q / gamma and the diagonal k_qq / gamma of
  R = diag(0, K/gamma) — the /gamma that Eq. (19) shows is dropped there in print.
* Eq. (17) ends with "gamma (beta^T g - ŷ_q)"; the factor is zeta. Since beta^T g equals the
  residual r_q of Eq. (19), the update reads theta <- [theta; 0] + zeta r_q [beta; -1].
* Like the paper (after Ref. 10), a small ``jitter`` (default 1e-8) is added to the diagonal
  of A_S so that it stays invertible; the direct solve it replaces must add it too.

Before the first pattern, S is empty and the model is the bias alone, U^0 = 1/N,
b^0 = ô / N. Eq. (19) writes r^0 = -ŷ, which is the same thing when the outputs are centred
(the default output scaling standardizes them).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from turboshaft.learning.base import KernelExpansion
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.scaling import AffineScaler, input_scaler

#: A pattern whose Schur complement falls below this fraction of its diagonal is numerically
#: dependent on the support set already chosen; it is skipped.
_DEPENDENT = 1e-10


@dataclass
class ReducedStep:
    """The state after step n of the recursion (arrays are the live ones: copy to keep)."""

    n: int                    # support vectors selected so far
    support: np.ndarray       # (n,) indices into the training set, in selection order
    U: np.ndarray             # (n+1, n+1) inverse of A_S (Eq. 16)
    theta: np.ndarray         # (n+1, M) [b; alpha] (Eq. 17)
    residual: np.ndarray      # (N, M) r^n of Eq. (19) for every pattern
    objective: float          # L^n of Eq. (14) at the optimum, = -sum_m g_m^T theta_m
    max_residual: float       # max over P of sum_m |r_i,m| (the stopping test)
    gain: float = field(default=np.nan)  # -L^{n+1} of Eq. (20) for the pattern just added
    refreshes: int = 0        # times U was recomputed directly because the recursion drifted


def iter_recursive_reduced(
    K: np.ndarray, T: np.ndarray, gamma: float, Q: int, epsilon: float = 0.0, jitter: float = 1e-8,
    refresh_tol: float = 1e-11,
) -> Iterator[ReducedStep]:
    """Run Eqs. (16)-(20) on kernel matrix ``K`` (N, N) and scaled targets ``T`` (N, M).

    Yields the state before the first selection (n = 0) and after every added pattern;
    stops at ``Q`` support vectors, when max_P sum_m |r| < ``epsilon``, or when no pattern of
    P is independent of S any more.
    """
    N, M = T.shape
    Yhat = K @ T                                   # ŷ_i,m = k̂_i^T Y_m
    o_hat = T.sum(axis=0)                          # ô_m = sum_i y_i,m
    # diagonal of the augmented system for a candidate i: k_ii / gamma + k̂_i^T k̂_i (Eq. 18)
    d = np.diag(K) / gamma + np.einsum("ij,ij->j", K, K) + jitter
    # C[j] holds, for every pattern i, the coupling of coordinate j of theta with i:
    # C[0] = 1^T k̂_i, C[1 + s] = k̂_s^T k̂_i + k_s,i / gamma for the s-th support vector.
    C = np.empty((Q + 1, N))
    C[0] = K.sum(axis=0)
    U = np.array([[1.0 / (N + jitter)]])
    A = np.array([[N + jitter]])                   # A_S itself, kept to check U against
    theta = U @ o_hat[None, :]                      # b^0
    r = np.outer(C[0], theta[0]) - Yhat             # Eq. (19)
    g = [o_hat]                                     # rows of the right-hand side [ô; Ŷ_S]
    support: list[int] = []
    available = np.ones(N, dtype=bool)
    refreshes = 0

    def objective() -> float:
        return -float(np.einsum("im,im->", np.asarray(g), theta))

    def max_res() -> float:
        return float(np.abs(r[available]).sum(axis=1).max()) if available.any() else 0.0

    yield ReducedStep(0, np.array(support, dtype=int), U, theta, r, objective(), max_res())
    while len(support) < Q and available.any():
        if max_res() < epsilon:
            return
        # Eq. (20): L^{n+1}(i) = -sum_m r_i,m^2 / (2 d_i); choose the smallest. A candidate
        # that is numerically dependent on S is dropped and the next best one is taken.
        score = np.where(available, (r * r).sum(axis=1) / d, -np.inf)
        n = len(support)
        for q in np.argsort(-score, kind="stable"):
            q = int(q)
            if not available[q]:
                break
            available[q] = False
            c_q = C[: n + 1, q]
            beta = U @ c_q                          # Eq. (16): beta = U^n [1^T k̂_q; K̂ k̂_q + k_q / gamma]
            beta += U @ (c_q - A @ beta)            # one step of iterative refinement against A_S
            schur = d[q] - c_q @ beta
            if schur > _DEPENDENT * d[q]:
                break
        else:
            return
        if not schur > _DEPENDENT * d[q]:
            return
        zeta = 1.0 / schur
        bvec = np.append(beta, -1.0)
        U_next = np.zeros((n + 2, n + 2))
        U_next[: n + 1, : n + 1] = U
        U_next += zeta * np.outer(bvec, bvec)       # Eq. (16)
        dtheta = zeta * np.outer(bvec, r[q])        # Eq. (17): zeta r_q [beta; -1]
        theta_next = np.vstack([theta, np.zeros((1, M))]) + dtheta
        # Adding a coordinate can only lower the objective (-sum_m g_m^T theta_m). When it does
        # not, the reduced system has reached the round-off floor (the remaining patterns are
        # numerically dependent on S): stop with the last good state instead of amplifying noise.
        obj_next = -float(np.einsum("im,im->", np.vstack([np.asarray(g), Yhat[q][None, :]]), theta_next))
        obj_now = objective()
        if not (np.isfinite(obj_next) and obj_next < obj_now - 1e-13 * abs(obj_now)):
            return
        theta = theta_next
        C[n + 1] = K @ K[:, q] + K[q] / gamma       # couplings of the new coordinate
        r += C[: n + 2].T @ dtheta                  # Eq. (19), updated for the new theta
        U = U_next
        support.append(q)
        g.append(Yhat[q])
        cols = np.array(support)
        A_next = np.empty((n + 2, n + 2))
        A_next[: n + 1, : n + 1] = A
        A_next[n + 1, 0] = A_next[0, n + 1] = C[0, q]
        A_next[n + 1, 1:] = A_next[1:, n + 1] = C[1 : n + 2, q]
        A_next[n + 1, n + 1] += jitter
        A = A_next
        # Numerical safeguard: with gamma = 2^18 the reduced system grows ill-conditioned and the
        # rank-one recursion of Eq. (16) drifts. When A_S theta = g is no longer met to
        # ``refresh_tol``, U, theta and r are recomputed directly from A_S (same algorithm, same
        # selection; counted in ``refreshes``). The test is the normwise backward error of theta.
        G = np.asarray(g)
        backward_error = np.abs(A @ theta - G).max() / (
            np.abs(A).sum(axis=1).max() * np.abs(theta).max() + np.abs(G).max())
        if backward_error > refresh_tol:
            U = _inverse_spd(A)
            theta = U @ G
            r = C[: n + 2].T @ theta - Yhat
            refreshes += 1
        yield ReducedStep(n + 1, cols, U, theta, r, objective(), max_res(),
                          gain=float(score[q]) / 2.0, refreshes=refreshes)


def _inverse_spd(A: np.ndarray) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix from its Cholesky factor (LAPACK
    potrf + potri); a pseudo-inverse if round-off made it indefinite."""
    from scipy.linalg import lapack

    c, info = lapack.dpotrf(A, lower=1, clean=1)
    if info == 0:
        inv, info = lapack.dpotri(c, lower=1)
        if info == 0:
            return np.tril(inv) + np.tril(inv, -1).T
    return np.linalg.pinv(A, hermitian=True)


def _validate_common(est) -> None:
    if not (isinstance(est.Q, (int, np.integer)) and est.Q >= 1):
        raise ValueError(f"Q (number of support vectors) must be a positive integer, got {est.Q!r}")
    if not (np.isfinite(est.epsilon) and est.epsilon >= 0):
        raise ValueError(f"epsilon must be >= 0, got {est.epsilon!r}")
    if not (np.isfinite(est.gamma) and est.gamma > 0):
        raise ValueError(f"gamma must be a positive number, got {est.gamma!r}")
    if not (np.isfinite(est.v) and est.v > 0):
        raise ValueError(f"v (kernel width) must be a positive number, got {est.v!r}")


def _run(K, T, est, progress, label) -> tuple[list[ReducedStep], ReducedStep]:
    path: list[tuple[np.ndarray, np.ndarray]] = []
    last = None
    for step in iter_recursive_reduced(K, T, float(est.gamma), int(est.Q), float(est.epsilon), float(est.jitter)):
        last = step
        if est.record_path and step.n > 0:
            path.append(step.theta.copy())
        if progress is not None:
            progress(label, step.n, int(est.Q))
    return path, last


class _RecursiveReduced(KernelExpansion):
    """Hyperparameters and the fitting prologue shared by MRR-LSSVR and RR-LSSVR."""

    def __init__(self, Q: int = 300, epsilon: float = 0.0, gamma: float = 2.0**18, v: float = 1.2,
                 jitter: float = 1e-8, input_scaling: str = "minmax", output_scaling: str = "standard",
                 record_path: bool = False, input_ranges=None):
        self.Q = Q
        self.epsilon = epsilon
        self.gamma = gamma
        self.v = v
        self.jitter = jitter
        self.input_scaling = input_scaling
        self.output_scaling = output_scaling
        self.record_path = record_path
        self.input_ranges = input_ranges

    def _prepare(self, X, Y, input_names, output_names, input_units, output_units):
        """Validate, record names and envelope, scale, and build the kernel matrix."""
        _validate_common(self)
        X, Y, self._y_was_1d = self._check_training_data(X, Y)
        if self.Q > len(X):
            raise ValueError(f"Q={self.Q} support vectors asked for, but only {len(X)} training samples")
        self._record_names(X, Y, input_names, output_names, input_units, output_units)
        xs = input_scaler(X, self)
        ys = AffineScaler.fit(Y, self.output_scaling)
        Z, T = xs.transform(X), ys.transform(Y)
        return Z, T, gaussian_kernel(Z, Z, self.v), xs, ys


class MRRLSSVR(_RecursiveReduced):
    """Multi-output recursive reduced LSSVR (the paper's section 3.3).

    Parameters (the paper's values as defaults)
    ----------
    Q : the number of support vectors to select (300).
    epsilon : stop early when max_P sum_m |r_i,m| falls below it (0: never).
    gamma : regularization constant (2^18).
    v : Gaussian kernel width in scaled input units (1.2).
    jitter : added to the diagonal of the reduced system (1e-8, as the paper).
    input_scaling, output_scaling : ``minmax`` | ``standard`` | ``none``.
    record_path : keep the coefficients after every step, for :meth:`staged_predict`.
    """

    def fit(self, X, Y, *, input_names=None, output_names=None, input_units=None, output_units=None,
            progress: Callable[[str, int, int], None] | None = None) -> "MRRLSSVR":
        """Select up to Q support vectors and fit all outputs on them. ``progress(label, n, Q)``
        is called after every step."""
        Z, T, K, xs, ys = self._prepare(X, Y, input_names, output_names, input_units, output_units)
        path, last = _run(K, T, self, progress, "MRR-LSSVR")
        self.support_indices_ = last.support.copy()
        self.n_support_ = int(last.n)
        self.objective_ = float(last.objective)
        self.max_residual_ = float(last.max_residual)
        self.path_coef_ = path if self.record_path else None
        self._set_expansion(Z[last.support], last.theta[1:], last.theta[0], xs, ys)
        return self

    def staged_predict(self, X) -> Iterator[np.ndarray]:
        """Yield batch predictions with the first 1, 2, ..., n_support_ support vectors
        (needs ``record_path=True``)."""
        if not self.path_coef_:
            raise ValueError("staged_predict needs a model fitted with record_path=True")
        X, _ = self._check_X(X)
        Kx = gaussian_kernel(self.x_scaler_.transform(X), self.support_vectors_, self.v)
        for theta in self.path_coef_:
            n = len(theta) - 1
            yield self.y_scaler_.inverse(Kx[:, :n] @ theta[1:] + theta[0])


class RRLSSVR(_RecursiveReduced):
    """Recursive reduced LSSVR for one output (Ref. 10 of the paper), fitted separately per
    output when Y has several columns: the baseline MRR-LSSVR improves on. Each output gets its
    own support set of up to Q patterns (``support_indices_`` is a list, one array per output).
    The recursion is that of :func:`iter_recursive_reduced` with M = 1."""

    def fit(self, X, Y, *, input_names=None, output_names=None, input_units=None, output_units=None,
            progress: Callable[[str, int, int], None] | None = None) -> "RRLSSVR":
        Z, T, K, xs, ys = self._prepare(X, Y, input_names, output_names, input_units, output_units)
        self.support_indices_, coefs = [], []
        self.path_coef_ = [] if self.record_path else None
        b = np.empty(Y.shape[1])
        for m in range(Y.shape[1]):
            path, last = _run(K, T[:, m : m + 1], self, progress, f"RR-LSSVR {self.output_names_[m]}")
            self.support_indices_.append(last.support.copy())
            coefs.append(last.theta[1:, 0].copy())
            b[m] = last.theta[0, 0]
            if self.record_path:
                self.path_coef_.append(path)
        self._set_outputs(Z, b, xs, ys, coefs)
        return self

    def _set_outputs(self, Z, b, xs, ys, coefs) -> None:
        """Stack the per-output expansions into one over the union of their support vectors, so
        that prediction is one kernel evaluation: ``dual_coef_`` is (n_union, M), zero where an
        output does not use a vector; ``support_indices_`` stays one array per output."""
        union = np.unique(np.concatenate(self.support_indices_))
        pos = {int(i): k for k, i in enumerate(union)}
        A = np.zeros((len(union), len(b)))
        for m, (idx, coef) in enumerate(zip(self.support_indices_, coefs)):
            A[[pos[int(i)] for i in idx], m] = coef
        self.union_indices_ = union
        self.n_support_ = [len(i) for i in self.support_indices_]
        self.support_vectors_per_output_ = [Z[i] for i in self.support_indices_]
        self._set_expansion(Z[union], A, b, xs, ys)

    def _model_arrays(self) -> dict[str, np.ndarray]:
        arrays = {
            "support_vectors": self.support_vectors_, "dual_coef": self.dual_coef_, "intercept": self.intercept_,
            "union_indices": np.asarray(self.union_indices_, dtype=np.int64),
        }
        for m, idx in enumerate(self.support_indices_):
            arrays[f"support_indices_{m}"] = np.asarray(idx, dtype=np.int64)
        return arrays

    def _load_arrays(self, arrays, x_scaler, y_scaler, path) -> None:
        from turboshaft.errors import ModelFileError

        union = arrays["union_indices"]
        arrays = dict(arrays, support_indices=union)
        KernelExpansion._load_arrays(self, arrays, x_scaler, y_scaler, path)
        if len(union) != len(self.support_vectors_):
            raise ModelFileError(f"{path}: union_indices has {len(union)} entries for {len(self.support_vectors_)} vectors")
        pos = {int(i): k for k, i in enumerate(union)}
        self.support_indices_, self.support_vectors_per_output_ = [], []
        for m in range(self.n_outputs_):
            key = f"support_indices_{m}"
            if key not in arrays:
                raise ModelFileError(f"{path}: missing {key}")
            idx = arrays[key]
            if not all(int(i) in pos for i in idx):
                raise ModelFileError(f"{path}: {key} names vectors that are not in union_indices")
            self.support_indices_.append(idx)
            self.support_vectors_per_output_.append(self.support_vectors_[[pos[int(i)] for i in idx]])
        self.union_indices_ = union
        self.n_support_ = [len(i) for i in self.support_indices_]
        self.path_coef_ = None

    def staged_predict_output(self, X, m: int) -> Iterator[np.ndarray]:
        """Yield predictions of output ``m`` with its first 1, 2, ... support vectors."""
        if not self.path_coef_:
            raise ValueError("staged_predict_output needs a model fitted with record_path=True")
        X, _ = self._check_X(X)
        Kx = gaussian_kernel(self.x_scaler_.transform(X), self.support_vectors_per_output_[m], self.v)
        s, o = self.y_scaler_.scale[m], self.y_scaler_.offset[m]
        for theta in self.path_coef_[m]:
            n = len(theta) - 1
            yield (Kx[:, :n] @ theta[1:, 0] + theta[0, 0]) * s + o
