"""Mixing of a hot gas stream with bleed air at constant pressure: the cooling-air re-entry
between the turbines (paper's station 43) and behind the power turbine (46).

Behind the power turbine the mixing is adiabatic. Between the turbines the report's own
relation, Eq. (29) H45 = KH45 H44, carries more enthalpy away than adiabatic mixing of its
Kb1 B3 cooling flow would; there a calibrated fraction of the mixed enthalpy is lost
(``constants.STATION43_ENTHALPY_LOSS``, applied by :class:`.gas_model.RealGas`).

Mass: W = W_gas + W_air; fuel-air ratio of the mixture = fuel / (all air);
energy: W h(T, far_mix) = (1 - loss) [W_gas h(T_gas, far_gas) + W_air h(T_air, 0)].
"""

from __future__ import annotations

from turboshaft.jit import GAS_RANGE, OK, envelope_error, kernel
from turboshaft.thermo import gas


@kernel
def mix_streams(W_gas, T_gas, far_gas, W_air, T_air, loss, T_guess):
    """:func:`mix` as a compiled kernel: (W, T, far, status); ``T_guess`` 0 for none."""
    if W_air <= 0.0:
        return W_gas, T_gas, far_gas, OK
    air_gas = W_gas / (1.0 + far_gas)
    far = far_gas * air_gas / (air_gas + W_air)
    W = W_gas + W_air
    if not (gas.state_valid(T_gas, far_gas) and gas.state_valid(T_air, 0.0)):
        return W, T_gas, far, GAS_RANGE
    h = (1.0 - loss) * (W_gas * gas.enthalpy(T_gas, far_gas) + W_air * gas.enthalpy(T_air, 0.0)) / W
    T, status = gas.invert(True, h, far, T_guess if T_guess != 0.0 else (W_gas * T_gas + W_air * T_air) / W)
    return W, T, far, status


def mix(W_gas: float, T_gas: float, far_gas: float, W_air: float, T_air: float,
        loss: float = 0.0, T_guess: float | None = None) -> tuple[float, float, float]:
    """Mix gas (``W_gas`` [kg/s], ``T_gas`` [K], ``far_gas`` [1]) with air (``W_air`` [kg/s],
    ``T_air`` [K]), losing the fraction ``loss`` [1] of the sensible enthalpy; return
    (W [kg/s], T [K], far [1]) of the mixed stream."""
    W, T, far, status = mix_streams(float(W_gas), float(T_gas), float(far_gas), float(W_air), float(T_air),
                                    float(loss), float(T_guess or 0.0))
    if status == GAS_RANGE:
        gas.check_state(T_gas, far_gas)
        gas.check_state(T_air, 0.0)
    if status != OK:
        raise envelope_error(status, f"mixing {W_gas:.4g} kg/s at {T_gas:.1f} K with {W_air:.4g} kg/s at {T_air:.1f} K")
    return W, T, far

