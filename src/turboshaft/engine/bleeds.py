"""Compressor bleeds and their routing (NASA TM-100991 Eqs. 12-17, 44; Figures A3-A5).

* B1 (f3, seal pressurization) and B2 (f4, power-turbine balance piston) leave at stage 4
  (station 2.4): WA24bl = WA2 (B1 + B2), Eq. (15).
* The diffuser bleed WA3bt = WA2 (B3 + Kb3), Eq. (16), cools the combustor liner and the
  gas-generator turbine; Kb1 B3 WA2 of it re-enters the gas path ahead of the power turbine
  (Eq. 44; the paper's station 43).
* The report routes no other bleed back. Here the balance-piston flow B2 and the rest of the
  cooling air, ((1 - Kb1) B3 + Kb3) WA2, rejoin behind the power turbine (the paper's station
  46) and the seal flow B1 vents overboard. This sets only T46, T8 and the exhaust flow,
  nothing that feeds back into the matching.
"""

from __future__ import annotations

from dataclasses import dataclass

from turboshaft.engine import constants as k
from turboshaft.engine.map_kernels import M_F3, M_F4, M_F5, map_at
from turboshaft.engine.maps import T700Maps
from turboshaft.engine.table_kernels import table_value
from turboshaft.jit import kernel


@dataclass
class Bleeds:
    B1: float          # seal bleed fraction [1]
    B2: float          # balance-piston bleed fraction [1]
    B3: float          # tip-leakage and cooling bleed fraction [1]
    W24: float         # stage-4 bleed flow [kg/s]
    W3bt: float        # diffuser bleed flow [kg/s]
    W31: float         # combustor air flow [kg/s]
    W_reentry_43: float  # cooling air re-entering ahead of the power turbine [kg/s]
    W_reentry_46: float  # bleed air re-entering behind the power turbine [kg/s]
    W_overboard: float   # seal air vented overboard [kg/s]


def bleeds(W2: float, wa2c: float, ngc: float, maps: T700Maps) -> Bleeds:
    """Bleed flows for inlet flow ``W2`` [kg/s], corrected flow ``wa2c`` [kg/s], speed ``ngc`` [%]."""
    return Bleeds(*bleeds_kernel(float(W2), float(wa2c), float(ngc), maps.packed))


@kernel
def bleeds_kernel(W2, wa2c, ngc, maps):
    """:func:`bleeds` compiled (``maps``: :attr:`T700Maps.packed`): the fields of :class:`Bleeds`."""
    B1 = table_value(map_at(maps, M_F3), ngc)             # Eq. (12)
    B2 = table_value(map_at(maps, M_F4), wa2c)            # Eq. (13)
    B3 = table_value(map_at(maps, M_F5), wa2c)            # Eq. (14)
    W24 = W2 * (B1 + B2)                          # Eq. (15)
    W3bt = W2 * (B3 + k.K_B3)                     # Eq. (16)
    W31 = W2 - W24 - W3bt                         # Eqs. (17), (42) at equilibrium
    W43 = k.K_B1 * B3 * W2                        # Eq. (44)
    return B1, B2, B3, W24, W3bt, W31, W43, W2 * B2 + (W3bt - W43), W2 * B1
