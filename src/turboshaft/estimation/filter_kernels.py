"""The change-detecting mean's frame, compiled (:class:`~turboshaft.estimation.filters.ChangeDetectingMean`):
the array arithmetic of one frame on four numbers — the CUSUM, the onset's sums, the mean and
its scatter, the drift's line — some forty numpy calls of a microsecond each, 52 us a frame
(measured, the tracking loop's filter; 16 us with these kernels). The same operations in the same order
as the numpy they replace, element by element, so every output is the same to the last bit; the
scalars (the line's sums, the weights) and the rare branches (an alarm, a revert) stay in Python.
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
