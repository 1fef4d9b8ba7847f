"""The Gaussian kernel of the paper, k(x, y) = exp(-||x - y||^2 / (2 v^2)) (its section 3.1).

Kernel matrices are built in row blocks so that a caller that only needs a reduction of an
N x N matrix (for example the squared norms of its columns) never holds all of it.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

#: Rows per block: 512 rows of a 2160-column matrix are 8.8 MB of float64.
DEFAULT_BLOCK_ROWS = 512


def _sq_norms(X: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", X, X)


def gaussian_kernel(A: np.ndarray, B: np.ndarray, v: float) -> np.ndarray:
    """Kernel matrix K[i, j] = exp(-||A[i] - B[j]||^2 / (2 v^2)).

    ``A`` is (n, d), ``B`` is (m, d), ``v`` > 0 is the kernel width (in the units of the
    scaled inputs). Uses ||a||^2 + ||b||^2 - 2 a.b, clipped at 0 against round-off.
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.atleast_2d(np.asarray(B, dtype=float))
    d2 = _sq_norms(A)[:, None] + _sq_norms(B)[None, :] - 2.0 * (A @ B.T)
    np.maximum(d2, 0.0, out=d2)
    d2 *= -1.0 / (2.0 * v * v)
    return np.exp(d2, out=d2)


def kernel_blocks(
    A: np.ndarray, B: np.ndarray, v: float, block_rows: int = DEFAULT_BLOCK_ROWS
) -> Iterator[tuple[slice, np.ndarray]]:
    """Yield ``(rows, K[rows, :])`` blocks of the kernel matrix of ``A`` against ``B``."""
    n = len(A)
    for start in range(0, n, block_rows):
        rows = slice(start, min(start + block_rows, n))
        yield rows, gaussian_kernel(A[rows], B, v)


def kernel_column_sq_norms(X: np.ndarray, v: float, block_rows: int = DEFAULT_BLOCK_ROWS) -> np.ndarray:
    """sum_j k(x_j, x_i)^2 for every i: the squared norm of each column of K(X, X), by blocks."""
    out = np.zeros(len(X))
    for _, K in kernel_blocks(X, X, v, block_rows):
        out += np.einsum("ij,ij->j", K, K)
    return out
