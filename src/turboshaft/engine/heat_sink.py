"""The station-4.1 heat sink (NASA TM-100991 Eqs. 48-53, pdf pp. 11-12; Figure A11).

The metal downstream of the combustor takes heat from the gas in a transient. As the report
writes it, a lumped metal temperature T_m [K] obeys

    c_m M dT_m/dt = hA (T41 - T_m),                      (Eq. 48)
    c_p W41 (T41ss - T41) = c_m M dT_m/dt,               (Eq. 49)

with T41ss the combustor's outlet temperature (no heat sink) and T41 the gas that reaches the
gas-generator turbine. Eliminating T_m gives the lead-lag of Eq. (50),

    T41 / T41ss = (tau1 s + 1) / (tau2 s + 1),   tau1 = c_m M / hA,   tau2 = tau1 + tau_c,

where tau_c = c_m M / (c_p W41) = T41sgn / W41 with T41sgn = f_hs(NGc) (Eqs. 52-53; Figure A11,
printed without a unit: with W41 in lbm/s it gives seconds, 1.0-1.5 s at the Table B.1
trims), and tau1 = c_m M / hA = TCT41 sqrt(T41) / W41 (Eq. 51 with Table A.1's TCT41 = 0.29,
T41 in degR; 1.9-2.5 s at the trims; :data:`~turboshaft.engine.constants.TCT41` says how the
illegible part of Eq. 51 was read). T41 there is the gas entering the heat sink, T41ss.

This module keeps the report's physical form: the state is the metal temperature T_m, and
at each instant the gas temperature is the weighted mean that Eqs. (48)-(49) give,

    T41 = (tau1 T41ss + tau_c T_m) / tau2,    dT_m/dt = (T41 - T_m) / tau1,

which is Eq. (50) exactly when the time constants are frozen, needs no derivative of the
fuel flow (the lead-lag's direct feed-through is in the weighting), and is at rest in steady
state (T_m = T41 = T41ss), so trims are unchanged by it. The time constants depend on the
instantaneous W41 and NGc, the report's "slowly varying coefficients" (Eq. 23).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.map_kernels import M_HS, map_at
from turboshaft.engine.maps import T700Maps
from turboshaft.engine.table_kernels import table_value
from turboshaft.jit import kernel


class HeatSinkTimes(NamedTuple):
    """The heat sink's time constants at one operating point [s] (a named tuple: built at
    every gas-path pass of a transient, so it is kept cheap)."""

    tau1: float    # c_m M / hA, the lead (Eq. 51)
    tau_c: float   # c_m M / (c_p W41) (Eq. 53)

    @property
    def tau2(self) -> float:
        """The lag, tau1 + tau_c [s] (Eq. 50)."""
        return self.tau1 + self.tau_c


def time_constants(maps: T700Maps, W41: float, ngc: float, T41: float, tct41: float = k.TCT41) -> HeatSinkTimes:
    """Time constants at gas-generator turbine flow ``W41`` [kg/s], corrected speed ``ngc`` [%]
    and gas temperature ``T41`` [K]: tau_c = f_hs(NGc) / W41 with W41 in lbm/s (Eq. 53),
    tau1 = ``tct41`` sqrt(T41) / W41 (Eq. 51, SI)."""
    if not W41 > 0.0:
        raise ValueError(f"the heat sink needs a positive turbine flow, got W41 = {W41!r} kg/s")
    if not T41 > 0.0:
        raise ValueError(f"the heat sink needs a positive gas temperature, got T41 = {T41!r} K")
    return HeatSinkTimes(*times_kernel(maps.packed, float(W41), float(ngc), float(T41), float(tct41)))


@kernel
def times_kernel(maps, W41, ngc, T41, tct41):
    """:func:`time_constants` compiled (``maps``: :attr:`T700Maps.packed`; positive W41 and
    T41 assumed): (tau1, tau_c) [s]."""
    return tct41 * math.sqrt(T41) / W41, table_value(map_at(maps, M_HS), ngc) / (W41 / u.LBM)


@kernel
def gas_temperature_kernel(T41ss, T_metal, tau1, tau_c):
    """:func:`gas_temperature` compiled, from the time constants [s]."""
    return (tau1 * T41ss + tau_c * T_metal) / (tau1 + tau_c)


def gas_temperature(T41ss: float, T_metal: float, times: HeatSinkTimes) -> float:
    """Gas temperature T41 [K] entering the turbine, from the combustor's ``T41ss`` [K] and the
    metal temperature ``T_metal`` [K] (Eqs. 48-49 with dT_m/dt eliminated)."""
    return gas_temperature_kernel(float(T41ss), float(T_metal), times.tau1, times.tau_c)


def metal_rate(T41: float, T_metal: float, times: HeatSinkTimes) -> float:
    """dT_m/dt [K/s] at gas temperature ``T41`` [K] (Eq. 48 divided by c_m M)."""
    return (T41 - T_metal) / times.tau1
