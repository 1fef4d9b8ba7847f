"""Gas-generator turbine (stations 41 to 42) and free power turbine (44 to 45)
(NASA TM-100991 Eqs. 25-28, 31-36, 38; Figures A7-A10).

Both are maps of enthalpy drop per "critical-velocity" temperature parameter
theta = KTH1 T + KTH2 (Eqs. 25, 31) against pressure ratio. The gas-generator turbine is a
choked nozzle, W41 = KWGT P41 / sqrt(theta41) (Eq. 28); the power turbine's flow is
W45 = f9(Ps9 / P45) P45 / sqrt(theta45) (Eqs. 33-34), and its exit total pressure follows the
exhaust loss, P49 = Ps9 f10(NGc) (Eqs. 37-38). Health: the flow modifiers scale the flow
capacity, the efficiency modifiers scale the enthalpy drop at a given pressure ratio.

The report neglects power-turbine efficiency against its speed (pdf p.20): the maps have no
speed dependence.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.engine import constants as k
from turboshaft.engine.gas_model import REAL_GAS, S41, S42, S44, S45, gas_h, gas_T
from turboshaft.engine.health import Health
from turboshaft.engine.map_kernels import M_EXTRA, M_F7, M_F8, M_F9, M_F10, map_at, pt_flow_value
from turboshaft.engine.maps import T700Maps
from turboshaft.engine.table_kernels import table_in_range, table_value
from turboshaft.jit import OK, envelope_error, kernel


@dataclass
class TurbineResult:
    flow_capacity: float  # mass flow the turbine passes at its inlet state [kg/s]
    dh: float             # specific enthalpy drop [J/kg]
    T_out: float          # exit total temperature [K]
    p_out: float          # exit total pressure [Pa]
    in_map: bool          # pressure ratio within the digitized map
    h_out: float          # exit enthalpy [J/kg], on the gas model's scale


@kernel
def theta(T: float) -> float:
    """The report's critical-velocity temperature parameter [1] at ``T`` [K] (Eqs. 25, 31)."""
    return k.K_TH1 * T + k.K_TH2


@kernel
def gg_capacity(T41, p41, D_gas_flow):
    """Mass flow [kg/s] the choked gas-generator turbine nozzle passes at ``T41`` [K], ``p41``
    [Pa] with flow modifier ``D_gas_flow`` [1] (Eq. 28)."""
    return k.K_WGT * (1.0 + D_gas_flow) * p41 / math.sqrt(theta(T41))


def gg_flow_capacity(T41: float, p41: float, health: Health) -> float:
    """Mass flow [kg/s] the choked gas-generator turbine nozzle passes at ``T41`` [K], ``p41`` [Pa] (Eq. 28)."""
    return gg_capacity(float(T41), float(p41), health.D_gas_flow)


def _result(v, where: str) -> TurbineResult:
    *fields, status = v
    if status != OK:
        raise envelope_error(status, where)
    return TurbineResult(*fields)


def gas_generator_turbine(T41: float, p41: float, far: float, p44: float, health: Health,
                          maps: T700Maps, T_guess: float | None = None, props=REAL_GAS) -> TurbineResult:
    """Gas-generator turbine from inlet ``T41`` [K], ``p41`` [Pa] to exit pressure ``p44`` [Pa]
    (the report's P45: the cooling re-entry behind it has no pressure loss)."""
    return _result(gg_turbine_kernel(float(T41), float(p41), float(far), float(p44), health.values, maps.packed,
                                     props.code, float(T_guess or 0.0)),
                   f"gas-generator turbine at T41 {T41:.1f} K, P44/P41 {p44 / p41:.4f}")


@kernel
def gg_turbine_kernel(T41, p41, far, p44, hl, maps, gas, T_guess):
    """:func:`gas_generator_turbine` compiled (``hl`` :attr:`Health.values`, ``maps``
    :attr:`T700Maps.packed`, ``gas`` the gas model's code, ``T_guess`` 0 for none): the
    fields of :class:`TurbineResult`, then a status."""
    th = theta(T41)
    capacity = gg_capacity(T41, p41, hl[2])                                         # Eq. (28)
    pr = p44 / p41
    dh = th * table_value(map_at(maps, M_F7), pr) * (1.0 + hl[3])                           # Eq. (26)
    h41, status = gas_h(gas, S41, T41, far)
    h_out = h41 - dh                                                                # Eq. (27)
    T_out, s2 = gas_T(gas, S42, h_out, far, T_guess if T_guess != 0.0 else T41 - dh / 1200.0)
    return capacity, dh, T_out, p44, table_in_range(map_at(maps, M_F7), pr), h_out, status if status != OK else s2


def power_turbine(T44: float, p44: float, far: float, ps9: float, ngc: float, health: Health,
                  maps: T700Maps, T_guess: float | None = None, props=REAL_GAS) -> TurbineResult:
    """Power turbine from inlet ``T44`` [K], ``p44`` [Pa], exhausting to ambient static ``ps9`` [Pa]."""
    return _result(power_turbine_kernel(float(T44), float(p44), float(far), float(ps9), float(ngc), health.values,
                                        maps.packed, props.code, float(T_guess or 0.0)),
                   f"power turbine at T44 {T44:.1f} K, Ps9/P45 {ps9 / p44:.4f}")


@kernel
def power_turbine_kernel(T44, p44, far, ps9, ngc, hl, maps, gas, T_guess):
    """:func:`power_turbine` compiled (arguments as :func:`gg_turbine_kernel`'s): the fields of
    :class:`TurbineResult`, then a status."""
    th = theta(T44)
    pr_flow = ps9 / p44
    w45c, status = pt_flow_value(map_at(maps, M_F9), map_at(maps, M_EXTRA), pr_flow)
    capacity = w45c * (1.0 + hl[4]) * p44 / math.sqrt(th)                          # Eqs. (33)-(34)
    p49 = ps9 * table_value(map_at(maps, M_F10), ngc)                                       # Eq. (38)
    pr = p49 / p44
    dh = th * table_value(map_at(maps, M_F8), pr) * (1.0 + hl[5])                           # Eq. (32)
    h44, s2 = gas_h(gas, S44, T44, far)
    h_out = h44 - dh                                                                # Eq. (35)
    T_out, s3 = gas_T(gas, S45, h_out, far, T_guess if T_guess != 0.0 else T44 - dh / 1150.0)   # Eq. (36)
    in_map = table_in_range(map_at(maps, M_F9), pr_flow) and table_in_range(map_at(maps, M_F8), pr)
    status = status if status != OK else (s2 if s2 != OK else s3)
    return capacity, dh, T_out, p49, in_map, h_out, status
