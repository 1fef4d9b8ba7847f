"""Recursive reduced LSSVR: the paper's MRR-LSSVR (Eqs. 11-20) and the single-output RR-LSSVR.

Notation (the paper's): N training patterns, M outputs, S the selected support set with
|S| = n, P the rest. K is the full N x N kernel matrix; its column i is k̂_i. The reduced
problem Eq. (11), with the paper's small ``jitter`` delta on the diagonal of its normal matrix
(Eq. 12: "R + Z Z^T + 1e-8 I"), is

    min_theta  sum_m || Y_m - b_m 1 - K̂^T alpha_m ||^2 + alpha_m^T K_SS alpha_m / gamma
               + delta (b_m^2 + ||alpha_m||^2),                 theta_m = [b_m; alpha_m],

whose normal equations are Eqs. (12)/(15):  A_S theta = g,  A_S = R + Z Z^T + delta I,
g_m = [ô_m; Ŷ_S,m]. The greedy selection (Eqs. 18-20) takes next the pattern i of P whose
single-coordinate step, the others fixed, lowers the summed objective most:
L^{n+1}(i) = -sum_m r_i,m^2 / (2 d_i), d_i = k_ii / gamma + k̂_i^T k̂_i + delta, with r^n the
gradient of Eq. (19).

Why the printed recursion is not used as printed
-------------------------------------------------
Eqs. (16)-(17) grow U^n = A_S^-1, the inverse of the *normal* matrix. A_S squares the
conditioning of the reduced least-squares problem: with a Gaussian kernel at v = 1.2 on eight
scaled inputs and gamma = 2^18 its condition number passes 1e11 within a hundred support
vectors, so the rank-one updates of U lose every digit the coefficients need (measured on
main: U off by 1e-3 at 100 vectors, blow-up by 200, and the round-off then looked like a
converged objective, so Q was not honoured). The same quantities are computed here from the
*stacked* least-squares form of the same problem,

    min || B theta_m - [Y_m; 0] ||,   B = [[1, K̂^T], [sqrt(delta), 0], [0, L^T / sqrt(gamma)]],

where L L^T = K_SS + gamma delta I is grown by one row per step (the penalty
alpha^T (K_SS/gamma + delta I) alpha written as a sum of squares; delta b^2 is the second
block row). B gains one column per selected pattern (its kernel column above, the new row of
L below; the old columns are zero in the new row), so a thin QR factorization B = V R is
updated by one Gram-Schmidt step with re-orthogonalization ("twice is enough", Giraud et
al. 2005), which is backward stable: errors scale with cond(B), not cond(B)^2. Then

* theta = R^-1 z, z = V^T [Y; 0] (one new entry of z per step);
* the residual of the stacked system shrinks by the new direction: rho <- rho - v z_new;
* the gradient r_i = c_i^T (B theta - [Y; 0]) of every candidate column c_i, the quantity of
  Eq. (19), is updated with r <- r + (c_i^T v) z_new, where c_i^T v needs the kernel matrix
  times v and the rows G = L^-1 K[S, :] of every pattern's penalty block (an incomplete
  Cholesky of K, one row per step);
* d_i = ||c_i||^2 exactly, so Eqs. (18)-(20) select the same pattern the paper's recursion
  would in exact arithmetic (test: the order equals an arbitrary-precision evaluation).

The objective L^n of Eq. (14) at the optimum is -sum_m g_m^T theta_m = ||rho||^2 - ||Y||^2; it
falls at every step. A pattern is skipped only if it is numerically dependent on S (its new
direction is below ``dependent_tol`` of its norm), so Q is honoured up to N unless epsilon
stops the selection. Cost per step: one N x N matrix-vector product plus O((N + n) n).

Before the first pattern, S is empty and the model is the bias alone. Eq. (19) writes
r^0 = -ŷ, which is the same thing when the outputs are centred (the default output scaling
standardizes them).

Why one file of 400 lines: MRR-LSSVR and RR-LSSVR are one algorithm (RR is MRR with one
output per support set); the greedy selection and its stable QR update serve both, and the
notation above is what their code reads by.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
from scipy.linalg import solve_triangular

from turboshaft.learning.base import KernelExpansion
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.model_file import register_estimator
from turboshaft.learning.scaling import AffineScaler, input_scaler

#: A candidate whose new direction (the part of its stacked column orthogonal to the columns
#: already chosen) is below this fraction of the column's norm is numerically dependent on S.
DEPENDENT_TOL = 1e-10


class ReducedStep:
    """The state after step n of the selection. ``residual`` is the live array (copy to keep);
    ``theta`` = [b; alpha] (n+1, M) of Eq. (17) is solved from the QR factors when first read
    (the factors' leading block never changes afterwards, so it may be read at any time)."""

    __slots__ = ("n", "support", "residual", "objective", "max_residual", "gain", "skipped", "_R", "_z", "_theta")

    def __init__(self, n, support, residual, objective, max_residual, gain, skipped, R, z):
        self.n = n                          # support vectors selected so far
        self.support = support              # (n,) indices into the training set, in selection order
        self.residual = residual            # (N, M) r^n of Eq. (19) for every pattern
        self.objective = objective          # L^n of Eq. (14) at the optimum, = -sum_m g_m^T theta_m
        self.max_residual = max_residual    # max over P of sum_m |r_i,m| (the stopping test)
        self.gain = gain                    # -L^{n+1} of Eq. (20) for the pattern just added
        self.skipped = skipped              # candidates refused so far as numerically dependent on S
        self._R, self._z, self._theta = R, z, None

    @property
    def theta(self) -> np.ndarray:
        if self._theta is None:
            k = self.n + 1
            self._theta = solve_triangular(np.array(self._R[:k, :k], order="F"), self._z[:k], lower=False,
                                           check_finite=False)
        return self._theta


def stacked_system(K: np.ndarray, T: np.ndarray, support, gamma: float, jitter: float = 1e-8):
    """The stacked least-squares matrix B and right-hand side of the reduced problem on the
    subset ``support`` (see the module docstring): theta = argmin ||B theta - rhs||. Dense,
    for reference solves and tests."""
    S = np.asarray(support, dtype=int)
    N, M = T.shape
    n = len(S)
    L = np.linalg.cholesky(K[np.ix_(S, S)] + gamma * jitter * np.eye(n)) if n else np.zeros((0, 0))
    B = np.zeros((N + 1 + n, n + 1))
    B[:N, 0] = 1.0
    B[:N, 1:] = K[:, S]
    B[N, 0] = math.sqrt(jitter)
    B[N + 1:, 1:] = L.T / math.sqrt(gamma)
    rhs = np.zeros((N + 1 + n, M))
    rhs[:N] = T
    return B, rhs


def iter_recursive_reduced(
    K: np.ndarray, T: np.ndarray, gamma: float, Q: int, epsilon: float = 0.0, jitter: float = 1e-8,
    dependent_tol: float = DEPENDENT_TOL,
) -> Iterator[ReducedStep]:
    """Greedy selection of Eqs. (18)-(20) with the coefficients of Eq. (17), on kernel matrix
    ``K`` (N, N) and scaled targets ``T`` (N, M), computed by an updated QR factorization of
    the stacked reduced problem (module docstring).

    Yields the state before the first selection (n = 0) and after every added pattern; stops
    at ``Q`` support vectors (at most N), when max_P sum_m |r| < ``epsilon``, or when every
    remaining pattern is numerically dependent on S.
    """
    N, M = T.shape
    Q = int(min(Q, N))
    sg = math.sqrt(gamma)
    shift = gamma * jitter                          # L L^T = K_SS + gamma delta I
    rows = N + 1 + Q                                # data rows, the bias-jitter row, penalty rows
    P0 = N + 1                                      # first penalty row
    V = np.zeros((Q + 1, rows))                     # orthonormal basis of B's columns, one per row
    R = np.zeros((Q + 1, Q + 1))                    # B = V^T R (upper triangular R)
    z = np.zeros((Q + 1, M))                        # V [Y; 0]
    G = np.zeros((Q, N))                            # L^-1 K[S, :]: penalty block of every column
    kdiag = np.diag(K).copy()
    d = np.einsum("ij,ij->j", K, K) + (kdiag + shift) / gamma   # ||c_i||^2 = d_i of Eq. (18)
    T2 = float(np.einsum("im,im->", T, T))

    c0 = np.zeros(rows)
    c0[:N], c0[N] = 1.0, math.sqrt(jitter)
    R[0, 0] = np.linalg.norm(c0)
    V[0] = c0 / R[0, 0]
    z[0] = V[0, :N] @ T
    rho = np.zeros((rows, M))                       # residual of the stacked system
    rho[:N] = T
    rho -= np.outer(V[0], z[0])
    r = -(K @ rho[:N])                              # Eq. (19): r_i = c_i^T (B theta - [Y; 0])
    support: list[int] = []
    available = np.ones(N, dtype=bool)
    skipped = 0

    def state(n: int, gain: float = np.nan) -> ReducedStep:
        objective = float(np.einsum("im,im->", rho, rho)) - T2
        max_res = float(np.abs(r[available]).sum(axis=1).max()) if available.any() else 0.0
        return ReducedStep(n, np.array(support, dtype=int), r, objective, max_res, gain, skipped, R, z)

    step = state(0)
    yield step
    while len(support) < Q and available.any():
        if step.max_residual < epsilon:
            return
        n = len(support)
        score = np.where(available, (r * r).sum(axis=1) / d, -np.inf)
        found, refused = _next_column(score, available, K, G, V, kdiag, d, n, sg, shift, dependent_tol)
        skipped += refused
        if found is None:
            return
        q, gain, lq, lam2, h, w, norm_w = found
        lam = math.sqrt(lam2)
        V[n + 1, : P0 + n + 1] = w / norm_w
        R[: n + 1, n + 1] = h
        R[n + 1, n + 1] = norm_w
        G[n] = (K[q] - lq @ G[:n]) / lam              # new row of L^-1 K[S, :]
        z[n + 1] = V[n + 1, :N] @ T
        rho -= np.outer(V[n + 1], z[n + 1])
        cv = K @ V[n + 1, :N] + (V[n + 1, P0:P0 + n + 1] @ G[: n + 1]) / sg
        r += np.outer(cv, z[n + 1])
        available[q] = False
        support.append(q)
        step = state(n + 1, gain=gain / 2.0)
        yield step


def _next_column(score, available, K, G, V, kdiag, d, n: int, sg: float, shift: float, dependent_tol: float):
    """The next support vector of Eq. (18): the available pattern of best ``score`` whose stacked
    column is not numerically dependent on the ``n`` chosen (its penalty pivot lam2 and its new
    direction w, orthogonalized twice against the basis ``V``). Refused candidates are marked
    unavailable. Returns ((q, gain, lq, lam2, h, w, |w|) or None, how many were refused)."""
    N = K.shape[0]
    P0 = N + 1
    refused = 0
    while True:
        q = int(np.argmax(score))
        if not available[q]:
            return None, refused
        gain = float(score[q])
        score[q] = -np.inf                      # taken or refused: not offered again
        lq = G[:n, q]
        lam2 = kdiag[q] + shift - float(lq @ lq)
        if lam2 <= dependent_tol * (kdiag[q] + shift):
            available[q] = False
            refused += 1
            continue
        c = np.zeros(P0 + n + 1)                # rows beyond are zero in every column so far
        c[:N] = K[:, q]
        c[P0:P0 + n] = lq / sg
        c[P0 + n] = math.sqrt(lam2) / sg
        Vn = V[: n + 1, : P0 + n + 1]
        h = Vn @ c
        w = c - h @ Vn
        h2 = Vn @ w                              # re-orthogonalize once
        w -= h2 @ Vn
        h += h2
        norm_w = float(np.linalg.norm(w))
        if norm_w > dependent_tol * math.sqrt(d[q]):
            return (q, gain, lq, lam2, h, w, norm_w), refused
        available[q] = False
        refused += 1


def _validate_common(est) -> None:
    """The hyperparameters of MRR-LSSVR and RR-LSSVR (also checked when a model file is loaded)."""
    if not (isinstance(est.Q, (int, np.integer)) and est.Q >= 1):
        raise ValueError(f"Q (number of support vectors) must be a positive integer, got {est.Q!r}")
    if not (np.isfinite(est.epsilon) and est.epsilon >= 0):
        raise ValueError(f"epsilon must be >= 0, got {est.epsilon!r}")
    if not (np.isfinite(est.gamma) and est.gamma > 0):
        raise ValueError(f"gamma must be a positive number, got {est.gamma!r}")
    if not (np.isfinite(est.v) and est.v > 0):
        raise ValueError(f"v (kernel width) must be a positive number, got {est.v!r}")
    if not (np.isfinite(est.jitter) and est.jitter >= 0):
        raise ValueError(f"jitter must be >= 0, got {est.jitter!r}")


def _run(K, T, est, progress, label, keep_at=()) -> tuple[list[np.ndarray], ReducedStep, dict[int, np.ndarray]]:
    path: list[np.ndarray] = []
    kept: dict[int, np.ndarray] = {}
    keep_at = {int(q) for q in keep_at}
    last = None
    for step in iter_recursive_reduced(K, T, float(est.gamma), int(est.Q), float(est.epsilon), float(est.jitter)):
        last = step
        if est.record_path and step.n > 0:
            path.append(step.theta.copy())
        if step.n in keep_at:
            kept[step.n] = step.theta.copy()
        if progress is not None:
            progress(label, step.n, int(est.Q))
    return path, last, kept


class _RecursiveReduced(KernelExpansion):
    """Hyperparameters and the fitting prologue shared by MRR-LSSVR and RR-LSSVR."""

    def __init__(self, Q: int = 300, epsilon: float = 0.0, gamma: float = 2.0**18, v: float = 1.2,
                 jitter: float = 0.0, input_scaling: str = "minmax", output_scaling: str = "standard",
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

    def _validate_params(self) -> None:
        _validate_common(self)

    def _prepare(self, X, Y, input_names, output_names, input_units, output_units):
        """Validate, record names and envelope, scale, and build the kernel matrix."""
        self._validate_params()
        X, Y, self._y_was_1d = self._check_training_data(X, Y)
        if self.Q > len(X):
            raise ValueError(f"Q={self.Q} support vectors asked for, but only {len(X)} training samples")
        self._record_names(X, Y, input_names, output_names, input_units, output_units)
        xs = input_scaler(X, self)
        ys = AffineScaler.fit(Y, self.output_scaling)
        Z, T = xs.transform(X), ys.transform(Y)
        return Z, T, gaussian_kernel(Z, Z, self.v), xs, ys


@register_estimator
class MRRLSSVR(_RecursiveReduced):
    """Multi-output recursive reduced LSSVR (the paper's section 3.3).

    Parameters (the paper's values as defaults)
    ----------
    Q : the number of support vectors to select (300).
    epsilon : stop early when max_P sum_m |r_i,m| falls below it (0: never).
    gamma : regularization constant (2^18).
    v : Gaussian kernel width in scaled input units (1.2).
    jitter : delta added to the diagonal of the normal matrix (default 0). The paper adds 1e-8
        "if R + Z Z^T is singular"; the stacked QR form never is, and on the training grid the
        1e-8 (a ridge of gamma * 1e-8 = 2.6e-3 on K_SS at gamma = 2^18) doubles the held-out
        error of D_com (17.2 against 9.0 per mille of full scale).
    input_scaling, output_scaling : ``minmax`` | ``standard`` | ``none``.
    record_path : keep the coefficients after every step, for :meth:`staged_predict`.
    """

    def fit(self, X, Y, *, input_names=None, output_names=None, input_units=None, output_units=None,
            progress: Callable[[str, int, int], None] | None = None, keep_coef_at=()) -> "MRRLSSVR":
        """Select up to Q support vectors and fit all outputs on them. ``progress(label, n, Q)``
        is called after every step. ``keep_coef_at``: support-set sizes at which to keep the
        coefficients [b; alpha] (in ``coef_at_``, scaled units; the first n support vectors
        are those of a fit with Q = n)."""
        Z, T, K, xs, ys = self._prepare(X, Y, input_names, output_names, input_units, output_units)
        path, last, self.coef_at_ = _run(K, T, self, progress, "MRR-LSSVR", keep_coef_at)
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


@register_estimator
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
            path, last, _ = _run(K, T[:, m : m + 1], self, progress, f"RR-LSSVR {self.output_names_[m]}")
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
