import numpy as np
import pytest

from turboshaft.errors import DimensionError, NotFittedError
from turboshaft.learning import LSSVR
from turboshaft.learning.kernels import gaussian_kernel


def _direct_eq4(Z, T, gamma, v):
    """Dense solve of the bordered system of Eq. (4), one output at a time."""
    N = len(Z)
    A = np.zeros((N + 1, N + 1))
    A[0, 1:] = A[1:, 0] = 1.0
    A[1:, 1:] = gaussian_kernel(Z, Z, v) + np.eye(N) / gamma
    sol = np.column_stack([np.linalg.solve(A, np.concatenate([[0.0], T[:, m]])) for m in range(T.shape[1])])
    return sol[1:], sol[0]


@pytest.mark.parametrize("gamma", [10.0, 1e3])
def test_equals_direct_dense_solve_of_eq4(problem, gamma):
    X, Y = problem
    model = LSSVR(gamma=gamma, v=1.2, input_scaling="none", output_scaling="none").fit(X, Y)
    alpha, b = _direct_eq4(X, Y, gamma, 1.2)
    np.testing.assert_allclose(model.dual_coef_, alpha, rtol=1e-8, atol=1e-8 * np.abs(alpha).max())
    np.testing.assert_allclose(model.intercept_, b, rtol=1e-8)
    # KKT: sum_i alpha_i,m = 0 (Eq. 3)
    np.testing.assert_allclose(model.dual_coef_.sum(axis=0), 0.0, atol=1e-8 * np.abs(alpha).sum())


def test_without_bias_equals_kernel_ridge(problem):
    KernelRidge = pytest.importorskip("sklearn.kernel_ridge").KernelRidge
    X, Y = problem
    gamma, v = 50.0, 0.8
    ours = LSSVR(gamma=gamma, v=v, fit_intercept=False, input_scaling="none", output_scaling="none").fit(X, Y)
    ref = KernelRidge(alpha=1.0 / gamma, kernel="rbf", gamma=1.0 / (2 * v * v)).fit(X, Y)
    Xt = np.random.default_rng(5).uniform(size=(50, X.shape[1]))
    np.testing.assert_allclose(ours.predict(Xt), ref.predict(Xt), rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(ours.dual_coef_, ref.dual_coef_, rtol=1e-7, atol=1e-9)


def test_one_sample_and_one_output_paths(problem):
    X, Y = problem
    model = LSSVR(gamma=100.0).fit(X, Y)
    batch = model.predict(X[:7])
    assert batch.shape == (7, 3)
    for i in range(7):
        np.testing.assert_allclose(model.predict(X[i]), batch[i], rtol=1e-10, atol=1e-12)
    single = LSSVR(gamma=100.0).fit(X, Y[:, 0])
    assert single.predict(X[:4]).shape == (4,)
    assert isinstance(single.predict(X[0]), float)
    np.testing.assert_allclose(single.predict(X[:4]), batch[:4, 0], rtol=1e-9)


def test_generalizes_on_a_smooth_problem(problem):
    X, Y = problem
    from turboshaft.learning.synthetic import smooth_problem

    Xt, Yt = smooth_problem(n=200, seed=9)
    model = LSSVR(gamma=2.0**18, v=1.2).fit(X, Y)
    assert np.abs(model.predict(Xt) - Yt).max() < 0.02


def test_errors(problem):
    X, Y = problem
    with pytest.raises(NotFittedError, match="not fitted"):
        LSSVR().predict(X[0])
    with pytest.raises(ValueError, match="gamma must be a positive"):
        LSSVR(gamma=-1).fit(X, Y)
    with pytest.raises(DimensionError, match="Y must have"):
        LSSVR().fit(X, Y[:-1])
    Xn = X.copy()
    Xn[3, 2] = np.nan
    with pytest.raises(ValueError, match="non-finite values.*row 3, column 2"):
        LSSVR().fit(Xn, Y)
    model = LSSVR(gamma=10.0).fit(X, Y, input_names=["H", "Vx", "Ng", "Np"])
    with pytest.raises(DimensionError, match="fitted on 4 inputs"):
        model.predict(X[:2, :3])
    with pytest.raises(ValueError, match="non-finite value \\(Ng"):
        model.predict(np.array([0.1, 0.2, np.nan, 0.3]))


def test_get_set_params():
    m = LSSVR(gamma=3.0)
    assert m.get_params()["gamma"] == 3.0
    assert m.set_params(v=0.5) is m and m.v == 0.5
    with pytest.raises(ValueError, match="no parameter 'Q'"):
        m.set_params(Q=3)
