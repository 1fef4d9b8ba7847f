"""The maps' readings compiled: where each map sits in :attr:`~.maps.T700Maps.packed`
(``M_*``), the compressor's speed line at a corrected speed and its flow (f1), and the power
turbine's flow with its nozzle-law continuation (f9)."""

from __future__ import annotations

import math

import numpy as np

from turboshaft.engine.table_kernels import hermite_at, multi_value, pchip_slopes_into, table_value
from turboshaft.jit import OK, REVERSE_FLOW, kernel

#: where each map sits in :attr:`T700Maps.packed`; M_EXTRA holds [C, m, x1] of f9's nozzle
#: law and the printed f1 speed range (lowest, highest NGc %)
(M_F1, M_SURGE, M_F2, M_F3, M_F4, M_F5, M_F6, M_F7, M_F8, M_F9, M_F10, M_HS, M_EXTRA) = range(13)


@kernel
def speed_line(points, ngc, pr, w, d):
    """The f1 speed line at ``ngc`` [%] from the packed speed-line points: its 7 pressure ratios
    into ``pr`` (kept increasing even far outside the map), flows [kg/s] into ``w``, PCHIP slopes
    into ``d``."""
    v = np.empty(14)
    multi_value(points, ngc, v)
    for k in range(7):
        pr[k] = v[k]
        w[k] = v[7 + k]
    for k in range(1, 7):
        if pr[k] <= pr[k - 1]:
            pr[k] = pr[k - 1] + 1e-6
    pchip_slopes_into(pr, w, d)


@kernel
def compressor_flow(points, ngc, pr):
    """(WA2c [kg/s], d WA2c / d(Ps3/P2), the printed line's end Ps3/P2) at (pr, ngc [%])."""
    x, w, d = np.empty(7), np.empty(7), np.empty(7)
    speed_line(points, ngc, x, w, d)
    val, slope = hermite_at(x, w, d, pr)
    return val, slope, x[6]


@kernel
def pt_flow_value(table, params, x):
    """(W45c [kg/(s Pa)], status) at Ps9/P45 = ``x`` from f9's packed table and the nozzle
    law's [C, m, x1] (:class:`PowerTurbineFlow`); status REVERSE_FLOW at x >= 1."""
    if x <= params[2]:
        return table_value(table, x), OK
    if x >= 1.0:
        return 0.0, REVERSE_FLOW
    return params[0] * math.sqrt(1.0 - x ** params[1]), OK


@kernel
def map_at(maps, i):
    """Map ``i`` (an ``M_*`` constant) of :attr:`T700Maps.packed`: a view, no copy."""
    return maps[int(maps[i]):]


def line_cache() -> np.ndarray:
    """An empty cache of :func:`cached_flow`: [NGc %, then the line's 7 pressure ratios, flows
    and slopes], NaN (no line yet)."""
    return np.full(22, np.nan)


@kernel
def cached_flow(points, ngc, pr, cache):
    """:func:`compressor_flow` with the speed line kept in ``cache`` (:func:`line_cache`) while
    the corrected speed stays the same: a solve at fixed speeds builds it once."""
    if cache[0] != ngc:
        speed_line(points, ngc, cache[1:8], cache[8:15], cache[15:22])
        cache[0] = ngc
    val, slope = hermite_at(cache[1:8], cache[8:15], cache[15:22], pr)
    return val, slope, cache[7]
