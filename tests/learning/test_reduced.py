import numpy as np
import pytest
import scipy.linalg

from turboshaft.learning import LSSVR, MRRLSSVR, RRLSSVR, iter_recursive_reduced
from turboshaft.learning.kernels import gaussian_kernel
from turboshaft.learning.reduced import stacked_system
from turboshaft.learning.scaling import AffineScaler
from turboshaft.learning.synthetic import smooth_problem


def _direct_eq12(K, T, S, gamma, jitter):
    """(R + Z Z^T + jitter I) [b; alpha] = Z Y for the subset S, built and solved densely."""
    N = len(K)
    Zm = np.vstack([np.ones(N), K[S]])              # Z = [1^T; K̂]
    R = np.zeros((len(S) + 1, len(S) + 1))
    R[1:, 1:] = K[np.ix_(S, S)] / gamma
    A = R + Zm @ Zm.T + jitter * np.eye(len(S) + 1)
    return np.linalg.solve(A, Zm @ T)


def _scaled(X, Y):
    return AffineScaler.fit(X, "minmax").transform(X), AffineScaler.fit(Y, "standard").transform(Y)


def test_first_20_steps_equal_a_direct_solve_of_eq12():
    X, Y = smooth_problem(n=400, d=8, seed=3)  # the paper's 8 inputs
    Z, T = _scaled(X, Y)
    gamma, jitter = 2.0**18, 1e-8
    K = gaussian_kernel(Z, Z, 1.2)
    checked = 0
    for step in iter_recursive_reduced(K, T, gamma, Q=20, jitter=jitter):
        if step.n == 0:
            continue
        theta = _direct_eq12(K, T, step.support, gamma, jitter)
        assert np.abs(step.theta - theta).max() <= 1e-8 * np.abs(theta).max(), step.n
        # Eq. (19) residuals agree with their definition r = C^T theta - ŷ for the new theta
        Zm = np.vstack([np.ones(len(K)), K[step.support]])
        C = Zm @ K
        C[1:] += K[step.support] / gamma
        r = C.T @ step.theta - K @ T
        assert np.abs(step.residual - r).max() <= 1e-8 * np.abs(r).max()
        checked += 1
    assert checked == 20


@pytest.mark.parametrize("jitter", [0.0, 1e-8])
def test_paper_size_coefficients_equal_a_dense_svd_solve(jitter):
    """N = 2160, 8 inputs, 3 outputs, gamma = 2^18, v = 1.2, Q = 300 (the paper's settings):
    the updated QR gives the coefficients of an SVD least-squares solve (LAPACK gelsd) of the
    same reduced problem within 1e-8 relative, and honours Q."""
    X, Y = smooth_problem(n=2160, d=8, seed=5)
    Z, T = _scaled(X, Y)
    gamma = 2.0**18
    K = gaussian_kernel(Z, Z, 1.2)
    last = None
    for last in iter_recursive_reduced(K, T, gamma, Q=300, jitter=jitter):
        pass
    assert last.n == 300 and len(set(last.support.tolist())) == 300
    B, rhs = stacked_system(K, T, last.support, gamma, jitter)
    theta = scipy.linalg.lstsq(B, rhs, lapack_driver="gelsd")[0]
    assert np.linalg.norm(last.theta - theta) <= 1e-8 * np.linalg.norm(theta)
    # and the normal equations of Eq. (12) hold for it (backward error of the solve)
    Zm = np.vstack([np.ones(len(K)), K[last.support]])
    A = Zm @ Zm.T + jitter * np.eye(301)
    A[1:, 1:] += K[np.ix_(last.support, last.support)] / gamma
    g = Zm @ T
    assert np.abs(A @ last.theta - g).max() <= 1e-9 * np.abs(A).max() * np.abs(last.theta).max()


def test_q_is_honoured_up_to_n():
    """The printed recursion stopped at its round-off floor (103 of 300 vectors on one draw):
    the stable one selects exactly Q, up to every pattern."""
    X, Y = smooth_problem(n=500, d=8, seed=6, noise=0.01)
    for Q in (100, 350, 500):
        m = MRRLSSVR(Q=Q, jitter=0.0).fit(X, Y)
        assert m.n_support_ == Q, (Q, m.n_support_)
        assert len(np.unique(m.support_indices_)) == Q


def test_selection_order_equals_the_criterion_in_arbitrary_precision():
    """Eqs. (18)-(20) evaluated directly at 50 significant digits (mpmath): at each step the
    dense normal equations of Eq. (12) are solved for the support set so far, r_i of Eq. (19)
    and d_i of Eq. (18) are formed for every candidate, and the candidate with the lowest
    L^{n+1} is taken. The float64 selection makes the same choices."""
    mpmath = pytest.importorskip("mpmath")
    mp = mpmath.mp
    mp.dps = 50
    rng = np.random.default_rng(21)
    N, M, Q, gamma, v = 28, 2, 10, 2.0**10, 0.45
    Z = rng.uniform(size=(N, 3))
    T = np.column_stack([np.sin(3 * Z[:, 0]) + Z[:, 1], np.cos(2 * Z[:, 2]) * Z[:, 0]])
    T = T - T.mean(axis=0)
    Km = mpmath.matrix(N, N)
    for i in range(N):
        for j in range(N):
            Km[i, j] = mpmath.exp(-sum((mpmath.mpf(Z[i, k]) - mpmath.mpf(Z[j, k])) ** 2 for k in range(3)) / (2 * mp.mpf(v) ** 2))
    Tm = mpmath.matrix(T.tolist())
    g_ = mp.mpf(gamma)
    S: list[int] = []
    for _ in range(Q):
        n = len(S)
        A = mpmath.matrix(n + 1, n + 1)
        rhs = mpmath.matrix(n + 1, M)
        A[0, 0] = N
        for m in range(M):
            rhs[0, m] = sum(Tm[i, m] for i in range(N))
        for a, s in enumerate(S):
            col = sum(Km[s, i] for i in range(N))
            A[0, a + 1] = A[a + 1, 0] = col
            for m in range(M):
                rhs[a + 1, m] = sum(Km[s, i] * Tm[i, m] for i in range(N))
            for b_, t in enumerate(S):
                A[a + 1, b_ + 1] = sum(Km[s, i] * Km[t, i] for i in range(N)) + Km[s, t] / g_
        theta = mpmath.matrix(n + 1, M)
        for m in range(M):
            col = mpmath.lu_solve(A, rhs.column(m))
            for a in range(n + 1):
                theta[a, m] = col[a]
        f = [[theta[0, m] + sum(theta[a + 1, m] * Km[s, i] for a, s in enumerate(S)) for m in range(M)] for i in range(N)]
        best, best_score = None, None
        for i in range(N):
            if i in S:
                continue
            d_i = Km[i, i] / g_ + sum(Km[j, i] ** 2 for j in range(N))
            score = 0
            for m in range(M):
                r = sum(Km[j, i] * (f[j][m] - Tm[j, m]) for j in range(N)) + \
                    sum(Km[s, i] * theta[a + 1, m] for a, s in enumerate(S)) / g_
                score += r**2 / d_i
            if best_score is None or score > best_score:
                best, best_score = i, score
        S.append(best)
    K = gaussian_kernel(Z, Z, v)
    last = None
    for last in iter_recursive_reduced(K, T, gamma, Q=Q, jitter=0.0):
        pass
    assert last.support.tolist() == S


def test_objective_falls_at_every_step():
    X, Y = smooth_problem(n=400, d=8, seed=3)
    Z, T = _scaled(X, Y)
    K = gaussian_kernel(Z, Z, 1.2)
    objs = [s.objective for s in iter_recursive_reduced(K, T, 2.0**18, Q=120)]
    assert len(objs) > 100
    assert np.all(np.diff(objs) < 0)


def test_with_all_patterns_it_predicts_like_the_full_lssvr():
    rng = np.random.default_rng(4)
    X = rng.uniform(size=(60, 2))
    Y = np.column_stack([np.sin(4 * X[:, 0]), X[:, 0] * X[:, 1]])
    kw = dict(gamma=20.0, v=0.1)
    full = LSSVR(**kw).fit(X, Y)
    reduced = MRRLSSVR(Q=60, jitter=0.0, **kw).fit(X, Y)
    assert reduced.n_support_ == 60
    Xt = rng.uniform(size=(100, 2))
    np.testing.assert_allclose(reduced.predict(Xt), full.predict(Xt), rtol=0, atol=1e-6)


def test_epsilon_stops_early_and_q_bounds(problem):
    X, Y = problem
    coarse = MRRLSSVR(Q=200, epsilon=50.0).fit(X, Y)
    assert coarse.n_support_ < 200
    assert coarse.max_residual_ < 50.0
    with pytest.raises(ValueError, match="Q=400 support vectors asked for, but only 300"):
        MRRLSSVR(Q=400).fit(X, Y)
    with pytest.raises(ValueError, match="Q .* must be a positive integer"):
        MRRLSSVR(Q=0).fit(X, Y)


def test_staged_predictions_end_at_the_final_model(problem):
    X, Y = problem
    m = MRRLSSVR(Q=40, record_path=True).fit(X, Y)
    stages = list(m.staged_predict(X[:10]))
    assert len(stages) == m.n_support_
    np.testing.assert_allclose(stages[-1], m.predict(X[:10]), rtol=1e-10, atol=1e-12)
    rr = RRLSSVR(Q=15, record_path=True).fit(X, Y)
    last = list(rr.staged_predict_output(X[:10], 1))[-1]
    np.testing.assert_allclose(last, rr.predict(X[:10])[:, 1], rtol=1e-10, atol=1e-12)


def test_rr_lssvr_fits_each_output_separately(problem):
    X, Y = problem
    rr = RRLSSVR(Q=30).fit(X, Y)
    assert rr.n_support_ == [30, 30, 30]
    for m in range(3):
        one = MRRLSSVR(Q=30).fit(X, Y[:, m])
        np.testing.assert_array_equal(np.sort(one.support_indices_), np.sort(rr.support_indices_[m]))
        np.testing.assert_allclose(rr.predict(X[:20])[:, m], one.predict(X[:20]), rtol=1e-9, atol=1e-9)


def _svs_to_reach(errors_by_stage, target):
    for n, err in enumerate(errors_by_stage, start=1):
        if err <= target:
            return n
    return None


def test_mrr_needs_fewer_support_vectors_than_rr_in_total():
    """The paper's claim: one shared support set serves all outputs with fewer vectors than
    one RR-LSSVR set per output. Target: test RMSE of every output <= 5 % of its spread."""
    X, Y = smooth_problem(n=600, d=6, seed=11, noise=0.002)
    Xt, Yt = smooth_problem(n=400, d=6, seed=12)
    target = 0.05 * Yt.std(axis=0)
    mrr = MRRLSSVR(Q=150, record_path=True).fit(X, Y)
    mrr_errs = [np.sqrt(((p - Yt) ** 2).mean(axis=0)) for p in mrr.staged_predict(Xt)]
    n_mrr = _svs_to_reach([np.max(e / target) for e in mrr_errs], 1.0)
    rr = RRLSSVR(Q=150, record_path=True).fit(X, Y)
    n_rr = []
    for m in range(3):
        errs = [np.sqrt(((p - Yt[:, m]) ** 2).mean()) / target[m] for p in rr.staged_predict_output(Xt, m)]
        n_rr.append(_svs_to_reach(errs, 1.0))
    assert n_mrr is not None and None not in n_rr
    assert n_mrr < sum(n_rr), (n_mrr, n_rr)
