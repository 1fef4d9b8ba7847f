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
from turboshaft.engine.gas_model import REAL_GAS
from turboshaft.engine.health import Health
from turboshaft.engine.maps import T700Maps


@dataclass
class TurbineResult:
    flow_capacity: float  # mass flow the turbine passes at its inlet state [kg/s]
    dh: float             # specific enthalpy drop [J/kg]
    T_out: float          # exit total temperature [K]
    p_out: float          # exit total pressure [Pa]
    in_map: bool          # pressure ratio within the digitized map
    h_out: float          # exit enthalpy [J/kg], on the gas model's scale


def theta(T: float) -> float:
    """The report's critical-velocity temperature parameter [1] at ``T`` [K] (Eqs. 25, 31)."""
    return k.K_TH1 * T + k.K_TH2


def gg_flow_capacity(T41: float, p41: float, health: Health) -> float:
    """Mass flow [kg/s] the choked gas-generator turbine nozzle passes at ``T41`` [K], ``p41`` [Pa] (Eq. 28)."""
    return k.K_WGT * (1.0 + health.D_gas_flow) * p41 / math.sqrt(theta(T41))


def gas_generator_turbine(T41: float, p41: float, far: float, p44: float, health: Health,
                          maps: T700Maps, T_guess: float | None = None, props=REAL_GAS) -> TurbineResult:
    """Gas-generator turbine from inlet ``T41`` [K], ``p41`` [Pa] to exit pressure ``p44`` [Pa]
    (the report's P45: the cooling re-entry behind it has no pressure loss)."""
    th = theta(T41)
    capacity = gg_flow_capacity(T41, p41, health)                                 # Eq. (28)
    pr = p44 / p41
    dh = th * maps.gg_turbine_energy(pr) * (1.0 + health.D_gas)                     # Eq. (26)
    h_out = props.h("41", T41, far) - dh                                            # Eq. (27)
    T_out = props.T("42", h_out, far, T_guess=T_guess or T41 - dh / 1200.0)
    return TurbineResult(capacity, dh, T_out, p44, maps.gg_turbine_energy.in_range(pr), h_out)


def power_turbine(T44: float, p44: float, far: float, ps9: float, ngc: float, health: Health,
                  maps: T700Maps, T_guess: float | None = None, props=REAL_GAS) -> TurbineResult:
    """Power turbine from inlet ``T44`` [K], ``p44`` [Pa], exhausting to ambient static ``ps9`` [Pa]."""
    th = theta(T44)
    pr_flow = ps9 / p44
    capacity = maps.pt_flow(pr_flow) * (1.0 + health.D_pow) * p44 / math.sqrt(th)  # Eqs. (33)-(34)
    p49 = ps9 * maps.exhaust_loss(ngc)                                              # Eq. (38)
    pr = p49 / p44
    dh = th * maps.pt_energy(pr) * (1.0 + health.D_pow_eff)                         # Eq. (32)
    h_out = props.h("44", T44, far) - dh                                            # Eq. (35)
    T_out = props.T("45", h_out, far, T_guess=T_guess or T44 - dh / 1150.0)          # Eq. (36)
    in_map = maps.pt_flow.in_range(pr_flow) and maps.pt_energy.in_range(pr)
    return TurbineResult(capacity, dh, T_out, p49, in_map, h_out)
