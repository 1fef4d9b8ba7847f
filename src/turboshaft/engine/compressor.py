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
from turboshaft.engine.gas_model import REAL_GAS
from turboshaft.engine.health import Health
from turboshaft.engine.maps import T700Maps
from turboshaft.engine.units import P_STD, T_STD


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


def corrected_speed_pct(Ng: float, T2: float) -> float:
    """NGc [% of 44700 rpm] for gas-generator speed ``Ng`` [rad/s] and inlet ``T2`` [K] (Eqs. 5-6)."""
    return 100.0 * Ng / math.sqrt(T2 / T_STD) / k.NG_RATED


def compressor(T2: float, p2: float, ngc: float, pr: float, health: Health, maps: T700Maps,
               props=REAL_GAS) -> CompressorResult:
    """Compressor at inlet ``T2`` [K], ``p2`` [Pa], corrected speed ``ngc`` [%] and static
    pressure ratio ``pr`` = Ps3/P2 [1], enthalpies from ``props`` (:mod:`.gas_model`)."""
    cmap = maps.compressor
    wa2c_map, _ = cmap.flow(pr, ngc)
    wa2c = wa2c_map * (1.0 + health.D_com)
    W2 = wa2c * (p2 / P_STD) / math.sqrt(T2 / T_STD)                       # Eqs. (8)-(9)
    T3_map = T2 * maps.temperature_ratio(pr)                                # Eq. (10)
    h2 = props.h("2", T2)
    h3_map = props.h("3", T3_map)
    if health.D_com_eff:
        h3 = h2 + (h3_map - h2) / (1.0 + health.D_com_eff)
        T3 = props.T("3", h3, 0.0, T_guess=T3_map)
    else:
        h3, T3 = h3_map, T3_map
    ps3 = pr * p2
    p3 = ps3 / k.K_PS3                                                      # Eq. (4)
    smc = cmap.surge_pressure_ratio(wa2c / (1.0 + health.D_com)) / pr - 1.0
    return CompressorResult(wa2c, W2, T3, p3, ps3, h2, h3, smc, cmap.in_map(pr, ngc))


def compressor_power(W2: float, W24: float, h2: float, h3: float, h24: float) -> float:
    """Power absorbed [W]: the through-flow to station 3 and the stage-4 bleed (Eq. 39)."""
    return (W2 - W24) * (h3 - h2) + W24 * (h24 - h2)
