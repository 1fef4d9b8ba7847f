"""Combustor, stations 3 to 4 (NASA TM-100991 Eqs. 18-22; Figure A6).

Energy: (1 + FAR) h(T4, FAR) = h(T3) + eta FAR LHV, Eq. (21) with real-gas sensible
enthalpies (fuel enters at 298.15 K); eta = f6(FAR) times a calibrated scale
(``constants.COMBUSTOR_EFFICIENCY_SCALE``). Pressure loss: the report's
flow-pressure relation Eq. (18), WA31^2 = P3 (P3 - P41) / (Kd T3), solved for P41.
"""

from __future__ import annotations

from dataclasses import dataclass

from turboshaft.engine import constants as k
from turboshaft.engine.gas_model import REAL, REAL_GAS, S41, gas_T
from turboshaft.engine.map_kernels import M_F6, map_at
from turboshaft.engine.maps import T700Maps
from turboshaft.engine.table_kernels import table_value
from turboshaft.errors import EnvelopeError
from turboshaft.jit import COMBUSTOR_FLOW, COMBUSTOR_LOSS, FUEL_AIR, OK, envelope_error, kernel
from turboshaft.thermo import gas
from turboshaft.thermo.species_data import FUEL_LHV


@dataclass
class CombustorResult:
    far: float     # fuel-air ratio [1]
    eta: float     # combustion efficiency [1]
    T4: float      # outlet total temperature [K]
    p4: float      # outlet total pressure [Pa]
    W4: float      # outlet mass flow [kg/s]


def combustor(W31: float, T3: float, p3: float, h3: float, Wf: float, maps: T700Maps,
              T4_guess: float | None = None, props=REAL_GAS) -> CombustorResult:
    """Burn fuel flow ``Wf`` [kg/s] in air flow ``W31`` [kg/s] at ``T3`` [K], ``p3`` [Pa],
    enthalpy ``h3`` [J/kg] on the scale of ``props`` (:mod:`.gas_model`)."""
    *v, status = combustor_kernel(float(W31), float(T3), float(p3), float(h3), float(Wf), maps.packed,
                                  props.code, float(T4_guess or 0.0))
    if status == COMBUSTOR_FLOW:
        raise EnvelopeError(f"combustor air flow {W31!r} kg/s is not positive")
    if status == FUEL_AIR:
        raise EnvelopeError(f"fuel-air ratio {Wf / W31:.4f} is outside 0-{gas.FAR_STOICH:.4f}")
    if status == COMBUSTOR_LOSS:
        raise EnvelopeError(f"combustor pressure loss exceeds the inlet pressure (flow {W31:.3f} kg/s)")
    if status != OK:
        raise envelope_error(status, f"combustor outlet at Wf {Wf:.5f} kg/s in {W31:.3f} kg/s of air")
    return CombustorResult(*v)


@kernel
def combustor_kernel(W31, T3, p3, h3, Wf, maps, model, T4_guess):
    """:func:`combustor` compiled (``maps``: :attr:`T700Maps.packed`, ``model`` the gas model's
    code, ``T4_guess`` 0 for none): the fields of :class:`CombustorResult`, then a status."""
    if W31 <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, COMBUSTOR_FLOW
    far = Wf / W31                                                     # Eq. (19)
    if not 0.0 <= far <= gas.FAR_STOICH:
        return far, 0.0, 0.0, 0.0, 0.0, FUEL_AIR
    scale = k.COMBUSTOR_EFFICIENCY_SCALE if model == REAL else 1.0
    eta = table_value(map_at(maps, M_F6), far) * scale                         # Eq. (20)
    h4 = (h3 + eta * far * FUEL_LHV) / (1.0 + far)                     # Eq. (21)
    T4, status = gas_T(model, S41, h4, far, T4_guess if T4_guess != 0.0 else 1200.0)   # Eq. (22)
    p4 = p3 - k.K_D * T3 * W31 * W31 / p3                              # Eq. (18)
    if status == OK and p4 <= 0.0:
        status = COMBUSTOR_LOSS
    return far, eta, T4, p4, W31 + Wf, status
