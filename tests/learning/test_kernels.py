import numpy as np
from scipy.spatial.distance import cdist

from turboshaft.learning.kernels import gaussian_kernel, kernel_blocks, kernel_column_sq_norms


def test_gaussian_kernel_matches_scipy_distances():
    rng = np.random.default_rng(1)
    A, B = rng.normal(size=(37, 5)), rng.normal(size=(23, 5))
    v = 1.2
    ref = np.exp(-cdist(A, B, "sqeuclidean") / (2 * v * v))
    np.testing.assert_allclose(gaussian_kernel(A, B, v), ref, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(np.diag(gaussian_kernel(A, A, v)), 1.0)


def test_blocks_cover_the_matrix_and_column_norms():
    rng = np.random.default_rng(2)
    X = rng.uniform(size=(101, 3))
    full = gaussian_kernel(X, X, 0.7)
    rows = np.vstack([blk for _, blk in kernel_blocks(X, X, 0.7, block_rows=17)])
    np.testing.assert_allclose(rows, full, rtol=1e-13)
    np.testing.assert_allclose(kernel_column_sq_norms(X, 0.7, block_rows=17), (full**2).sum(axis=0), rtol=1e-12)
