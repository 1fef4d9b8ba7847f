"""The table readings compiled: :class:`~.tables.Table1D` and :class:`~.tables.MultiTable1D`
evaluated from their packed arrays, and the PCHIP slopes and cubic Hermite reading of a small
line built at run time (the compressor's speed line at a corrected speed)."""

from __future__ import annotations

from turboshaft.jit import kernel

_HEAD = 7      # Table1D.packed: n, lo, hi, y(lo), y(hi), slope beyond lo, slope beyond hi


@kernel
def _segment(p, off, n, x):
    """The segment i of breakpoints p[off:off + n + 1] with p[off + i] <= x < p[off + i + 1]
    (x strictly inside; the last of equal breakpoints, as bisect_right - 1)."""
    a, b = 0, n
    while b - a > 1:
        m = (a + b) // 2
        if p[off + m] <= x:
            a = m
        else:
            b = m
    return a


@kernel
def table_value(p, x):
    """A :class:`Table1D` reading at ``x`` from its packed array ``p``."""
    if x <= p[1]:
        return p[3] + p[5] * (x - p[1])
    if x >= p[2]:
        return p[4] + p[6] * (x - p[2])
    n = int(p[0])
    i = _segment(p, _HEAD, n, x)
    j = _HEAD + n + 1 + 4 * i
    t = x - p[_HEAD + i]
    return ((p[j] * t + p[j + 1]) * t + p[j + 2]) * t + p[j + 3]


@kernel
def table_slope(p, x):
    """A :class:`Table1D`'s slope at ``x`` from its packed array ``p``."""
    if x <= p[1]:
        return p[5]
    if x >= p[2]:
        return p[6]
    n = int(p[0])
    i = _segment(p, _HEAD, n, x)
    j = _HEAD + n + 1 + 4 * i
    t = x - p[_HEAD + i]
    return (3.0 * p[j] * t + 2.0 * p[j + 1]) * t + p[j + 2]


@kernel
def table_in_range(p, x):
    return p[1] <= x <= p[2]


@kernel
def multi_value(p, x, out):
    """A :class:`MultiTable1D` reading at ``x`` from its packed array ``p``, into ``out``."""
    n, m, lo, hi = int(p[0]), int(p[1]), p[2], p[3]
    if x <= lo:
        for k in range(m):
            out[k] = p[4 + 2 * k] + p[5 + 2 * k] * (x - lo)
        return
    if x >= hi:
        for k in range(m):
            out[k] = p[4 + 2 * m + 2 * k] + p[5 + 2 * m + 2 * k] * (x - hi)
        return
    xs = 4 + 4 * m
    i = _segment(p, xs, n, x)
    t = x - p[xs + i]
    j = xs + n + 1 + 4 * m * i
    for k in range(m):
        a, b, c, d = p[j], p[j + 1], p[j + 2], p[j + 3]
        out[k] = ((a * t + b) * t + c) * t + d
        j += 4


@kernel
def pchip_slopes_into(x, y, d):
    """Fritsch-Carlson (PCHIP) slopes of the points (x, y) into ``d``."""
    n = len(x)
    for i in range(n):
        d[i] = 0.0
    for i in range(1, n - 1):
        dl = (y[i] - y[i - 1]) / (x[i] - x[i - 1])
        dr = (y[i + 1] - y[i]) / (x[i + 1] - x[i])
        if dl * dr > 0.0:
            h0, h1 = x[i] - x[i - 1], x[i + 1] - x[i]
            w1 = 2.0 * h1 + h0
            w2 = h1 + 2.0 * h0
            d[i] = (w1 + w2) / (w1 / dl + w2 / dr)
    for end in range(2):
        if end == 0:
            hh0, hh1 = x[1] - x[0], x[2] - x[1]
            d0, d1 = (y[1] - y[0]) / hh0, (y[2] - y[1]) / hh1
        else:
            hh0, hh1 = x[n - 1] - x[n - 2], x[n - 2] - x[n - 3]
            d0, d1 = (y[n - 1] - y[n - 2]) / hh0, (y[n - 2] - y[n - 3]) / hh1
        s = ((2.0 * hh0 + hh1) * d0 - hh0 * d1) / (hh0 + hh1)
        if s * d0 <= 0.0:
            s = 0.0
        elif d0 * d1 <= 0.0 and abs(s) > abs(3.0 * d0):
            s = 3.0 * d0
        d[0 if end == 0 else n - 1] = s


@kernel
def hermite_at(x, y, d, xq):
    """Value and slope of the cubic Hermite interpolant through (x, y, slopes d) at ``xq``
    (linear beyond the ends)."""
    n = len(x)
    if xq <= x[0]:
        return y[0] + d[0] * (xq - x[0]), d[0]
    if xq >= x[n - 1]:
        return y[n - 1] + d[n - 1] * (xq - x[n - 1]), d[n - 1]
    i = _segment(x, 0, n - 1, xq)
    h = x[i + 1] - x[i]
    t = (xq - x[i]) / h
    t2, t3 = t * t, t * t * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    val = h00 * y[i] + h10 * h * d[i] + h01 * y[i + 1] + h11 * h * d[i + 1]
    dt = ((6 * t2 - 6 * t) * y[i] + (3 * t2 - 4 * t + 1) * h * d[i] + (-6 * t2 + 6 * t) * y[i + 1]
          + (3 * t2 - 2 * t) * h * d[i + 1])
    return val, dt / h
