"""Compressor, stations 2 to 3 (NASA TM-100991 Eqs. 4-11, 39; Figures A1, A2).

The six-stage axial-centrifugal compressor is one map: corrected flow against static
pressure ratio Ps3/P2 and corrected speed (f1), and temperature ratio against pressure ratio
(f2). Health: ``D_com`` scales the map's flow (and the surge line's), ``D_com_eff`` divides
the map's enthalpy rise by (1 + D_com_eff). Stall margin (SMC) is measured at constant
corrected flow against the surge line of :class:`~turboshaft.engine.maps.CompressorMap`:

    SMC = PR_surge(WA2c) / PR - 1,   PR = Ps3/P2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.engine import constants as k
from turboshaft.engine.gas_model import REAL_GAS, S2, S3, gas_h, gas_T
from turboshaft.engine.health import Health
from turboshaft.engine.map_kernels import M_EXTRA, M_F1, M_F2, M_SURGE, cached_flow, line_cache, map_at
from turboshaft.engine.maps import T700Maps
from turboshaft.engine.table_kernels import table_value
from turboshaft.engine.units import P_STD, T_STD
from turboshaft.jit import OK, envelope_error, kernel


@dataclass
class CompressorResult:
    wa2c: float      # corrected inlet flow [kg/s]
    W2: float        # inlet mass flow [kg/s]
    T3: float        # outlet total temperature [K]
    p3: float        # outlet total pressure [Pa]
    ps3: float       # outlet static pressure [Pa]
    h2: float        # inlet sensible enthalpy [J/kg]
    h3: float        # outlet sensible enthalpy [J/kg]
    smc: float       # stall margin [1]
    in_map: bool     # operating point inside the printed speed lines


@kernel
def corrected_speed_pct(Ng: float, T2: float) -> float:
    """NGc [% of 44700 rpm] for gas-generator speed ``Ng`` [rad/s] and inlet ``T2`` [K] (Eqs. 5-6)."""
    return 100.0 * Ng / math.sqrt(T2 / T_STD) / k.NG_RATED


def compressor(T2: float, p2: float, ngc: float, pr: float, health: Health, maps: T700Maps,
               props=REAL_GAS) -> CompressorResult:
    """Compressor at inlet ``T2`` [K], ``p2`` [Pa], corrected speed ``ngc`` [%] and static
    pressure ratio ``pr`` = Ps3/P2 [1], enthalpies from ``props`` (:mod:`.gas_model`)."""
    *v, status = compressor_kernel(float(T2), float(p2), float(ngc), float(pr), health.values, maps.packed,
                                   props.code, line_cache())
    if status != OK:
        raise envelope_error(status, f"compressor at T2 {T2:.1f} K, NGc {ngc:.2f} %, Ps3/P2 {pr:.3f}")
    return CompressorResult(*v)


@kernel
def compressor_kernel(T2, p2, ngc, pr, hl, maps, gas, line):
    """:func:`compressor` compiled: ``hl`` the six health values (:attr:`Health.values`),
    ``maps`` :attr:`T700Maps.packed`, ``gas`` the gas model's code, ``line`` the speed line's
    cache (:func:`~.map_kernels.line_cache`); the result's fields, then a status."""
    wa2c_map, _, pr_end = cached_flow(map_at(maps, M_F1), ngc, pr, line)
    wa2c = wa2c_map * (1.0 + hl[0])
    W2 = wa2c * (p2 / P_STD) / math.sqrt(T2 / T_STD)                       # Eqs. (8)-(9)
    T3_map = T2 * table_value(map_at(maps, M_F2), pr)                               # Eq. (10)
    h2, status = gas_h(gas, S2, T2, 0.0)
    h3_map, s3 = gas_h(gas, S3, T3_map, 0.0)
    status = status if status != OK else s3
    if hl[1] != 0.0:
        h3 = h2 + (h3_map - h2) / (1.0 + hl[1])
        T3, s3 = gas_T(gas, S3, h3, 0.0, T3_map)
        status = status if status != OK else s3
    else:
        h3, T3 = h3_map, T3_map
    ps3 = pr * p2
    p3 = ps3 / k.K_PS3                                                      # Eq. (4)
    smc = table_value(map_at(maps, M_SURGE), wa2c / (1.0 + hl[0])) / pr - 1.0
    extra = map_at(maps, M_EXTRA)
    in_map = extra[3] <= ngc <= extra[4] and pr <= pr_end
    return wa2c, W2, T3, p3, ps3, h2, h3, smc, in_map, status


@kernel
def compressor_power(W2: float, W24: float, h2: float, h3: float, h24: float) -> float:
    """Power absorbed [W]: the through-flow to station 3 and the stage-4 bleed (Eq. 39)."""
    return (W2 - W24) * (h3 - h2) + W24 * (h24 - h2)
