"""Smooth 1-D tables for component maps: monotone piecewise-cubic Hermite (PCHIP) fits of
digitized points, evaluated in pure Python for scalar speed.

PCHIP passes through every digitized point, keeps monotone data monotone (no overshoot
between points) and is C1, so Newton's method sees no kinks. Outside the digitized range a
table either continues linearly with its end slope (C1 across the end) or holds its end
value; either way :meth:`Table1D.in_range` tells the caller, who reports it.

Three readings (``kind``): "pchip"; "linear", straight segments between the points (the
report's own table lookups); and "bridged", PCHIP where the printed points are dense and a
straight bridge across every gap longer than :data:`GAP_FACTOR` times the median spacing where
PCHIP bows more than :data:`BOW` of the table's range away from the straight segment (the
printed figure is straight there, and PCHIP, matching the steep dense side's slope, bows away
from it), joined C1 to its neighbours within :data:`BLEND` of the gap. Outside the bridged gaps
"bridged" is "pchip" to the last bit.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence

import numpy as np
from scipy.interpolate import PchipInterpolator

#: a gap between printed points this many times the median spacing is bridged straight
GAP_FACTOR = 4.0
#: ... and where PCHIP departs from the straight segment by more than this fraction of the
#: table's range (a nearly flat gap, f3's 89-100 % NGc, is left as it is)
BOW = 0.005
#: the C1 joints of a bridge take at most this fraction of the gap at each end (and at most
#: the neighbouring segment's width)
BLEND = 0.25


def bowed_gaps(x, y) -> np.ndarray:
    """Which segments of the PCHIP fit of (x, y) are bridged (see the module docstring)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    h = np.diff(x)
    if len(h) < 2:
        return np.zeros(len(h), bool)
    p = PchipInterpolator(x, y, extrapolate=False)
    span = max(float(np.ptp(y)), 1e-300)
    out = np.zeros(len(h), bool)
    for i in np.nonzero(h > GAP_FACTOR * float(np.median(h)))[0]:
        s = np.linspace(x[i], x[i + 1], 41)
        chord = y[i] + (y[i + 1] - y[i]) * (s - x[i]) / h[i]
        out[i] = float(np.abs(p(s) - chord).max()) > BOW * span
    return out


def _hermite_coeffs(w: float, y0: float, s0: float, y1: float, s1: float) -> tuple:
    """Cubic a t^3 + b t^2 + c t + d on [0, w] from (y0, slope s0) to (y1, slope s1)."""
    dy = (y1 - y0) / w
    return ((s0 + s1 - 2.0 * dy) / w**2, (3.0 * dy - 2.0 * s0 - s1) / w, s0, y0)


def _bridge(x, y, coeffs, slopes, wide):
    """The "bridged" reading: (breakpoints, per-segment coefficients, left and right end slopes)
    with the segments ``wide`` of the PCHIP fit replaced by joint - straight line - joint."""
    h = np.diff(x)
    xs, cs = [], []
    n = len(h)
    d_lo, d_hi = slopes[0], slopes[-1]
    for i in range(n):
        if not wide[i]:
            xs.append(float(x[i]))
            cs.append(coeffs[i])
            continue
        m = float((y[i + 1] - y[i]) / h[i])
        dl = 0.0 if i == 0 else min(BLEND * h[i], h[i - 1])
        dr = 0.0 if i == n - 1 else min(BLEND * h[i], h[i + 1])
        a, b = float(x[i]), float(x[i + 1])
        if dl:
            xs.append(a)
            cs.append(_hermite_coeffs(dl, float(y[i]), float(slopes[i]), float(y[i]) + m * dl, m))
        else:
            d_lo = m if i == 0 else d_lo
        xs.append(a + dl)
        cs.append((0.0, 0.0, m, float(y[i]) + m * dl))
        if dr:
            xs.append(b - dr)
            cs.append(_hermite_coeffs(dr, float(y[i + 1]) - m * dr, m, float(y[i + 1]), float(slopes[i + 1])))
        else:
            d_hi = m if i == n - 1 else d_hi
    xs.append(float(x[-1]))                # the breakpoints end with the last point, as PCHIP's
    return xs, cs, d_lo, d_hi


class Table1D:
    """y = f(x) through digitized points, with a stated extrapolation rule; ``kind`` "pchip"
    (default: C1, what Newton wants) or "linear" (straight segments between the points, as the
    report's table lookups are)."""

    def __init__(self, x: Sequence[float], y: Sequence[float], name: str, x_unit: str, y_unit: str,
                 extrapolate: str = "linear", kind: str = "pchip", bridge=None):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        order = np.argsort(x)
        x, y = x[order], y[order]
        if len(x) < 2 or np.any(np.diff(x) <= 0):
            raise ValueError(f"table {name}: needs at least 2 points with distinct x")
        if extrapolate not in ("linear", "hold"):
            raise ValueError(f"table {name}: extrapolate must be 'linear' or 'hold'")
        if kind not in ("pchip", "linear", "bridged"):
            raise ValueError(f"table {name}: kind must be 'pchip', 'linear' or 'bridged'")
        self.name, self.x_unit, self.y_unit, self.extrapolate = name, x_unit, y_unit, extrapolate
        self.x = x
        self.y = y
        if len(x) == 2 or kind == "linear":
            slopes = np.diff(y) / np.diff(x)
            coeffs = [(0.0, 0.0, float(s), float(y0)) for s, y0 in zip(slopes, y[:-1])]
            d_lo, d_hi = float(slopes[0]), float(slopes[-1])
        else:
            p = PchipInterpolator(x, y, extrapolate=False)
            coeffs = [tuple(map(float, p.c[:, i])) for i in range(len(x) - 1)]
            dp = p.derivative()
            d_lo, d_hi = float(dp(x[0])), float(dp(x[-1]))
        xs = [float(v) for v in x]
        if kind == "bridged" and len(x) > 2:
            wide = bowed_gaps(x, y) if bridge is None else np.asarray(bridge, bool)
            if wide.any():
                xs, coeffs, d_lo, d_hi = _bridge(x, y, coeffs, [float(v) for v in dp(x)], wide)
        self._xs = xs
        self._c = coeffs
        self._lo, self._hi = float(x[0]), float(x[-1])
        self._ylo, self._yhi = float(y[0]), float(y[-1])
        self._dlo, self._dhi = (d_lo, d_hi) if extrapolate == "linear" else (0.0, 0.0)

    @property
    def domain(self) -> tuple[float, float]:
        return self._lo, self._hi

    def in_range(self, x: float) -> bool:
        return self._lo <= x <= self._hi

    def __call__(self, x: float) -> float:
        if x <= self._lo:
            return self._ylo + self._dlo * (x - self._lo)
        if x >= self._hi:
            return self._yhi + self._dhi * (x - self._hi)
        i = bisect_right(self._xs, x) - 1
        a, b, c, d = self._c[i]
        t = x - self._xs[i]
        return ((a * t + b) * t + c) * t + d

    def derivative(self, x: float) -> float:
        if x <= self._lo:
            return self._dlo
        if x >= self._hi:
            return self._dhi
        i = bisect_right(self._xs, x) - 1
        a, b, c, _ = self._c[i]
        t = x - self._xs[i]
        return (3.0 * a * t + 2.0 * b) * t + c

    def __repr__(self) -> str:
        return (f"Table1D({self.name}: {len(self.x)} points, x in [{self._lo:g}, {self._hi:g}] {self.x_unit}, "
                f"y in {self.y_unit}, extrapolate={self.extrapolate})")


class MultiTable1D:
    """Several tables sharing one set of breakpoints, evaluated together (one bisection), linear
    beyond the ends; ``kind`` as :class:`Table1D`'s."""

    def __init__(self, x: Sequence[float], columns: Sequence[Sequence[float]], name: str, kind: str = "pchip"):
        # "bridged": the same gaps in every column (a gap any column bows across), so that the
        # columns keep one set of breakpoints
        bridge = np.any([bowed_gaps(x, col) for col in columns], axis=0) if kind == "bridged" else None
        self.tables = [Table1D(x, col, f"{name}[{j}]", "", "", kind=kind, bridge=bridge)
                       for j, col in enumerate(columns)]
        self._xs = self.tables[0]._xs
        self._c = list(zip(*[t._c for t in self.tables]))     # per segment: one tuple per column
        self._lo, self._hi = self._xs[0], self._xs[-1]
        self._ends_lo = [(t._ylo, t._dlo) for t in self.tables]
        self._ends_hi = [(t._yhi, t._dhi) for t in self.tables]

    def __call__(self, x: float) -> list[float]:
        if x <= self._lo:
            return [y + d * (x - self._lo) for y, d in self._ends_lo]
        if x >= self._hi:
            return [y + d * (x - self._hi) for y, d in self._ends_hi]
        i = bisect_right(self._xs, x) - 1
        t = x - self._xs[i]
        return [((a * t + b) * t + c) * t + d for a, b, c, d in self._c[i]]


def pchip_slopes(x: Sequence[float], y: Sequence[float]) -> list[float]:
    """Fritsch-Carlson (PCHIP) slopes at the points, in pure Python (small runtime lines)."""
    n = len(x)
    h = [x[i + 1] - x[i] for i in range(n - 1)]
    delta = [(y[i + 1] - y[i]) / h[i] for i in range(n - 1)]
    d = [0.0] * n
    for i in range(1, n - 1):
        if delta[i - 1] * delta[i] > 0.0:
            w1 = 2.0 * h[i] + h[i - 1]
            w2 = h[i] + 2.0 * h[i - 1]
            d[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i])
    for end, (hh0, hh1, d0, d1) in ((0, (h[0], h[1], delta[0], delta[1])),
                                    (n - 1, (h[-1], h[-2], delta[-1], delta[-2]))):
        s = ((2.0 * hh0 + hh1) * d0 - hh0 * d1) / (hh0 + hh1)
        if s * d0 <= 0.0:
            s = 0.0
        elif d0 * d1 <= 0.0 and abs(s) > abs(3.0 * d0):
            s = 3.0 * d0
        d[end] = s
    return d


def hermite(x: Sequence[float], y: Sequence[float], d: Sequence[float], xq: float) -> tuple[float, float]:
    """Value and slope of the cubic Hermite interpolant at ``xq`` (linear beyond the ends)."""
    if xq <= x[0]:
        return y[0] + d[0] * (xq - x[0]), d[0]
    if xq >= x[-1]:
        return y[-1] + d[-1] * (xq - x[-1]), d[-1]
    i = bisect_right(x, xq) - 1
    h = x[i + 1] - x[i]
    t = (xq - x[i]) / h
    t2, t3 = t * t, t * t * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    val = h00 * y[i] + h10 * h * d[i] + h01 * y[i + 1] + h11 * h * d[i + 1]
    dt = ((6 * t2 - 6 * t) * y[i] + (3 * t2 - 4 * t + 1) * h * d[i] + (-6 * t2 + 6 * t) * y[i + 1]
          + (3 * t2 - 2 * t) * h * d[i + 1])
    return val, dt / h
