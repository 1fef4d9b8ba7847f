"""ISA atmosphere and the engine inlet (stations 0 and 2 of the paper's Table 1).

International Standard Atmosphere, troposphere (ISO 2533:1975; identical to the U.S.
Standard Atmosphere 1976 below 11 km): T = T0 - L H, p = p0 (T / T0)^(g0 / (R L)).
The inlet raises total temperature by the ram (total enthalpy conserved: h(T2) = h(T0) + Vx^2/2)
and total pressure by the isentropic ram rise times a recovery factor (1: isentropic,
0: no ram pressure recovery, the convention of NASA TM-100991 Table B.1, where P2 = 14.696 psia
at 80 kt).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.errors import EnvelopeError
from turboshaft.thermo import gas

T_SL = 288.15        # K, sea-level standard temperature
P_SL = 101325.0      # Pa, sea-level standard pressure
LAPSE = 0.0065       # K/m, tropospheric lapse rate
G0 = 9.80665         # m/s^2, standard gravity
H_MIN, H_MAX = -500.0, 11000.0  # m, validity of the tropospheric formula here


@dataclass(frozen=True)
class Atmosphere:
    """Ambient static conditions at one altitude."""

    altitude: float     # m
    T: float            # static temperature, K
    p: float            # static pressure, Pa
    rho: float          # density, kg/m^3
    speed_of_sound: float  # m/s


def isa(altitude: float, delta_T: float = 0.0) -> Atmosphere:
    """Ambient conditions at ``altitude`` [m] above sea level; ``delta_T`` [K] offsets the
    temperature (ISA+dT day; pressure stays that of the standard day)."""
    if not math.isfinite(altitude) or not H_MIN <= altitude <= H_MAX:
        raise EnvelopeError(f"altitude {altitude!r} m is outside the troposphere model range {H_MIN:.0f}..{H_MAX:.0f} m")
    if not math.isfinite(delta_T):
        raise EnvelopeError(f"temperature offset {delta_T!r} K is not a number")
    T_std = T_SL - LAPSE * altitude
    p = P_SL * (T_std / T_SL) ** (G0 / (gas.R_AIR * LAPSE))
    T = T_std + delta_T
    rho = p / (gas.R_AIR * T)
    return Atmosphere(altitude, T, p, rho, math.sqrt(gas.gamma(T) * gas.R_AIR * T))


def ram_inlet(T0: float, p0: float, speed: float, recovery: float = 1.0) -> tuple[float, float]:
    """Inlet total temperature T2 [K] and total pressure p2 [Pa] for ambient static ``T0`` [K],
    ``p0`` [Pa] and flight speed ``speed`` [m/s]; ``recovery`` [1] is the fraction of the
    isentropic ram pressure rise recovered."""
    if not math.isfinite(speed) or speed < 0.0:
        raise EnvelopeError(f"forward speed {speed!r} m/s must be a finite non-negative number")
    if not 0.0 <= recovery <= 1.0:
        raise ValueError(f"ram recovery {recovery!r} must lie in [0, 1]")
    T2 = _ram_T2(T0, speed)
    p2_isentropic = p0 * math.exp((gas.phi(T2) - gas.phi(T0)) / gas.R_AIR)
    return T2, p0 + recovery * (p2_isentropic - p0)


def _ram_T2(T0: float, speed: float) -> float:
    """The inlet total temperature [K] of :func:`ram_inlet` alone (the pressure not computed)."""
    return gas.T_from_h(gas.h(T0) + 0.5 * speed * speed, 0.0, T_guess=T0)


def delta_T_from_inlet(altitude: float, speed: float, T2: float) -> float:
    """The ISA temperature offset [K] under which the inlet total temperature at ``altitude``
    [m] and forward ``speed`` [m/s] is ``T2`` [K] (what a measured T2 says about the day):
    the inverse of :func:`isa` and :func:`ram_inlet` in the temperature. Fixed-point
    iteration on dT2/dT0 = cp(T0)/cp(T2) ~ 1 (converged to 1e-9 K in three steps at 50 m/s)."""
    if not math.isfinite(T2) or T2 <= 0.0:
        raise EnvelopeError(f"inlet temperature {T2!r} K is not a positive number")
    if not math.isfinite(speed) or speed < 0.0:
        raise EnvelopeError(f"forward speed {speed!r} m/s must be a finite non-negative number")
    T_std = isa(altitude).T
    dT = T2 - _ram_T2(T_std, speed)
    for _ in range(3):
        T0 = T_std + dT
        if T0 <= 0.0:
            raise EnvelopeError(f"inlet temperature {T2} K implies a static temperature below 0 K")
        dT += T2 - _ram_T2(T0, speed)
    return dT
