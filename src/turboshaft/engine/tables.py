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

Every reading is evaluated by the compiled kernels of :mod:`.table_kernels`, on a table packed
into one array (:attr:`Table1D.packed`): the engine's compiled pass reads the same arrays, so
the Python interface and the pass share one implementation.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.interpolate import PchipInterpolator

from turboshaft.engine.table_kernels import hermite_at, multi_value, pchip_slopes_into, table_slope, table_value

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
        #: the table as one array for the compiled kernels: [n, lo, hi, y(lo), y(hi), slope
        #: beyond lo, slope beyond hi, the n + 1 breakpoints, the n segments' cubic coefficients]
        self.packed = np.array([len(coeffs), self._lo, self._hi, self._ylo, self._yhi, self._dlo, self._dhi,
                                *xs, *(v for c in coeffs for v in c)], dtype=float)

    @property
    def domain(self) -> tuple[float, float]:
        return self._lo, self._hi

    def in_range(self, x: float) -> bool:
        return self._lo <= x <= self._hi

    def __call__(self, x: float) -> float:
        return table_value(self.packed, float(x))

    def derivative(self, x: float) -> float:
        return table_slope(self.packed, float(x))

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
        t0 = self.tables[0]
        self._lo, self._hi = t0._lo, t0._hi
        #: all columns as one array for the compiled kernels: [n, columns, lo, hi, per column
        #: y(lo), slope beyond lo, y(hi), slope beyond hi, the n + 1 breakpoints, per segment
        #: and column the cubic's coefficients]
        self.packed = np.array(
            [len(t0._c), len(self.tables), self._lo, self._hi, *(v for t in self.tables for v in (t._ylo, t._dlo)),
             *(v for t in self.tables for v in (t._yhi, t._dhi)), *t0._xs,
             *(v for i in range(len(t0._c)) for t in self.tables for v in t._c[i])], dtype=float)

    def __call__(self, x: float) -> list[float]:
        out = np.empty(len(self.tables))
        multi_value(self.packed, float(x), out)
        return out.tolist()


def pchip_slopes(x: Sequence[float], y: Sequence[float]) -> list[float]:
    """Fritsch-Carlson (PCHIP) slopes at the points (small runtime lines)."""
    d = np.empty(len(x))
    pchip_slopes_into(np.asarray(x, float), np.asarray(y, float), d)
    return d.tolist()


def hermite(x: Sequence[float], y: Sequence[float], d: Sequence[float], xq: float) -> tuple[float, float]:
    """Value and slope of the cubic Hermite interpolant at ``xq`` (linear beyond the ends)."""
    return hermite_at(np.asarray(x, float), np.asarray(y, float), np.asarray(d, float), float(xq))
