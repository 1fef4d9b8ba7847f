"""The estimation filters' frames, compiled.

**The change-detecting mean** (:class:`~turboshaft.estimation.filters.ChangeDetectingMean`):
the array arithmetic of one frame on four numbers — the CUSUM, the onset's sums, the mean and
its scatter, the drift's line — some forty numpy calls of a microsecond each, 52 us a frame
(measured, the tracking loop's filter; 16 us with these kernels). The same operations in the same order
as the numpy they replace, element by element, so every output is the same to the last bit; the
scalars (the line's sums, the weights) and the rare branches (an alarm, a revert) stay in Python.

**The EKF's measurement update** (:func:`ekf_update`, of
:class:`~turboshaft.estimation.ekf.ExtendedKalmanFilter`): R, the innovation covariance, the
gate's normalized innovation squared, the gain and the Joseph-form covariance on a 4-state,
6-measurement filter — a dozen numpy calls and two LU solves, some 45 us a frame, in one call.
The innovation covariance is solved by its Cholesky factor (it is symmetric positive definite:
H P H' plus a positive R), not by LU: the same numbers to some 1e-15 relative, not to the last bit.
"""

from __future__ import annotations

import numpy as np

from turboshaft.jit import kernel


@kernel
def cusum_frame(x, y, var, gp, gm, S, N, m, k, clip, h, onset):
    """The CUSUM's step on frame ``x`` against the mean ``y`` and scatter ``var`` (their first
    ``m`` judged): the innovations e = (x - y) / sqrt(var), clipped at +-``clip`` (0: not), the
    sums g+ = max(0, g+ + e - k), g- = max(0, g- - e - k), and with ``onset`` the sums ``S``,
    counts ``N`` of the frames since each side's sum left 0 (rows g+ then g-). New arrays.

    Returns (sqrt(var), the largest |e| before the clip, g+, g-, S, N, whether a sum is over ``h``)."""
    n = len(x)
    s = np.sqrt(var)
    gp2, gm2 = np.empty(m), np.empty(m)
    emax = 0.0
    alarm = False
    for i in range(m):
        e = (x[i] - y[i]) / s[i]
        if abs(e) > emax:
            emax = abs(e)
        if clip > 0.0:
            e = min(max(e, -clip), clip)
        a = gp[i] + e - k
        b = gm[i] - e - k
        gp2[i] = a if a > 0.0 else 0.0
        gm2[i] = b if b > 0.0 else 0.0
        alarm = alarm or gp2[i] > h or gm2[i] > h
    S2, N2 = np.zeros((2 * m, n)), np.zeros(2 * m)
    if onset:
        for j in range(2 * m):
            live = 1.0 if (gp2[j] if j < m else gm2[j - m]) > 0.0 else 0.0
            for i in range(n):
                S2[j, i] = (S[j, i] + x[i]) * live
            N2[j] = (N[j] + 1.0) * live
    return s, emax, gp2, gm2, S2, N2, alarm


@kernel
def mean_frame(x, y, var, s, b, a):
    """The mean's and the scatter's step without an alarm: the innovation x - y clipped at 3 s
    into var + b (ec^2 - var), and y + (x - y) a. Returns (var, y), new arrays."""
    n = len(x)
    var2, y2 = np.empty(n), np.empty(n)
    for i in range(n):
        d = x[i] - y[i]
        s3 = 3.0 * s[i]
        ec = min(max(d, -s3), s3)
        var2[i] = var[i] + b * (ec * ec - var[i])
        y2[i] = y[i] + d * a
    return var2, y2


@kernel
def line_frame(x, sy, say, lam, y, var, m, s0, s1, s2, det, coef, trend_z, fit):
    """The drift's line with frame ``x`` added: the weighted sums of x and of its age, every frame
    one older (sy lam + x, (say + sy) lam); with ``fit``, its level and slope per output from the
    scalar sums (``s0``, ``s1``, ``s2``, ``det``), an output trending where its slope is beyond
    ``trend_z`` of its standard deviation (sqrt(``coef`` var)), and then the line's level, not the
    mean ``y``, its output. Returns (sy, say, the output, which trend, the levels), new arrays."""
    n = len(x)
    sy2, say2 = np.empty(n), np.empty(n)
    for i in range(n):
        say2[i] = lam * (say[i] + sy[i])
        sy2[i] = lam * sy[i] + x[i]
    out, level, trending = y.copy(), np.zeros(n), np.zeros(m, np.bool_)
    if fit:
        for i in range(n):
            level[i] = (s2 * sy2[i] - s1 * say2[i]) / det
        for i in range(m):
            slope = (s1 * sy2[i] - s0 * say2[i]) / det
            trending[i] = abs(slope) > trend_z * np.sqrt(coef * var[i])
            if trending[i]:
                out[i] = level[i]
    return sy2, say2, out, trending, level


@kernel
def _cholesky_solve(L, b):
    """x of L L' x = b, for the lower-triangular ``L`` (m x m) and ``b`` (m): two substitutions."""
    m = len(b)
    y = np.empty(m)
    for i in range(m):
        acc = b[i]
        for k in range(i):
            acc -= L[i, k] * y[k]
        y[i] = acc / L[i, i]
    x = np.empty(m)
    for i in range(m - 1, -1, -1):
        acc = y[i]
        for k in range(i + 1, m):
            acc -= L[k, i] * x[k]
        x[i] = acc / L[i, i]
    return x


@kernel
def _product(A, B, b_transposed):
    """A B, or A B' where ``b_transposed``: plain loops over k in order (the sizes are four to six)."""
    p, q = A.shape
    r = B.shape[0] if b_transposed else B.shape[1]
    out = np.zeros((p, r))
    for i in range(p):
        for j in range(r):
            acc = 0.0
            for k in range(q):
                acc += A[i, k] * (B[j, k] if b_transposed else B[k, j])
            out[i, j] = acc
    return out


@kernel
def ekf_update(x, P, hx, H, z, sd, relative, x_out, P_out):
    """The EKF's measurement update for state ``x`` (n), covariance ``P`` (n x n), the model's
    measurements ``hx`` (m) and their Jacobian ``H`` (m x n) against the readings ``z`` (m),
    whose noise is ``sd`` (or ``sd`` times the reading's size where ``relative``): R = diag(r^2),
    S = H P H' + R, nu = z - hx, K = P H' S^-1, x + K nu into ``x_out`` and the Joseph form
    (I - K H) P (I - K H)' + K R K' into ``P_out``.

    Returns (nu' S^-1 nu, the last innovation over its standard deviation nu_m / sqrt(S_mm),
    status: 0, or 1 where S is not positive definite — then the outputs are not written)."""
    m, n = H.shape
    R = np.zeros((m, m))
    for i in range(m):
        s = sd[i] * abs(z[i]) if relative[i] else sd[i]
        R[i, i] = s * s
    HP = _product(H, P, False)
    S = _product(HP, H, True) + R
    L = np.zeros((m, m))
    for j in range(m):
        d = S[j, j]
        for k in range(j):
            d -= L[j, k] * L[j, k]
        if not d > 0.0:
            return 0.0, 0.0, 1
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, m):
            acc = S[i, j]
            for k in range(j):
                acc -= L[i, k] * L[j, k]
            L[i, j] = acc / L[j, j]
    nu = z - hx
    w = _cholesky_solve(L, nu)
    nis = 0.0
    for i in range(m):
        nis += nu[i] * w[i]
    # K' = S^-1 H P, a column of H P at a time
    K = np.empty((n, m))
    for j in range(n):
        col = _cholesky_solve(L, HP[:, j].copy())
        for i in range(m):
            K[j, i] = col[i]
    for j in range(n):
        acc = x[j]
        for i in range(m):
            acc += K[j, i] * nu[i]
        x_out[j] = acc
    A = np.eye(n) - _product(K, H, False)
    P_out[:, :] = _product(_product(A, P, False), A, True) + _product(_product(K, R, False), K, True)
    return nis, nu[m - 1] / np.sqrt(S[m - 1, m - 1]), 0
