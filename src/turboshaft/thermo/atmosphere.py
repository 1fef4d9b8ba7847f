"""ISA atmosphere and the engine inlet (stations 0 and 2 of the paper's Table 1).

International Standard Atmosphere, troposphere (ISO 2533:1975; identical to the U.S.
Standard Atmosphere 1976 below 11 km): T = T0 - L H, p = p0 (T / T0)^(g0 / (R L)).
The inlet raises total temperature by the ram (total enthalpy conserved: h(T2) = h(T0) + Vx^2/2)
and total pressure by the isentropic ram rise times a recovery factor (1: isentropic,
0: no ram pressure recovery, the convention of NASA TM-100991 Table B.1, where P2 = 14.696 psia
at 80 kt).

A real day is neither ISA's lapse rate nor a constant deviation from it: :class:`DayProfile`
gives the deviation with height — its own lapse rate and layers (an inversion, an isothermal
layer) — as the ISA deviation at each altitude. Altitudes are pressure altitudes (what an
altimeter set to 1013.25 hPa reads, the convention of every ISA+dT day here): the pressure at an
altitude is the standard day's whatever the temperature, and the day shows in the temperature.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from turboshaft.errors import EnvelopeError
from turboshaft.jit import GAS_RANGE, OK, kernel
from turboshaft.thermo import gas
from turboshaft.thermo.species_data import T_MID

T_SL = 288.15        # K, sea-level standard temperature
P_SL = 101325.0      # Pa, sea-level standard pressure
LAPSE = 0.0065       # K/m, tropospheric lapse rate
G0 = 9.80665         # m/s^2, standard gravity
H_MIN, H_MAX = -500.0, 11000.0  # m, validity of the tropospheric formula here
#: ISA's lapse rate in the unit a day's profile is given in [K/km] (cooler with height: positive)
ISA_LAPSE_K_PER_KM = LAPSE * 1000.0


@dataclass(frozen=True)
class Layer:
    """A layer of the day with its own lapse rate: from ``bottom`` to ``top`` [m, pressure
    altitude], ``lapse_rate`` [K/km] (positive: cooler with height; negative: an inversion; 0:
    isothermal)."""

    bottom: float
    top: float
    lapse_rate: float


@dataclass(frozen=True)
class DayProfile:
    """The day's temperature with height, as an ISA deviation that depends on altitude: the
    lapse rate ``lapse_rate`` [K/km] everywhere but in ``layers`` (each its own), the deviation
    :meth:`offset` being 0 at altitude 0 (the datum: a scenario's ``delta_T`` is the deviation
    there). ISA's lapse and no layer (the default) is the constant deviation, exactly."""

    lapse_rate: float = ISA_LAPSE_K_PER_KM
    layers: tuple[Layer, ...] = ()

    def __post_init__(self):
        if not math.isfinite(self.lapse_rate):
            raise ValueError(f"lapse rate {self.lapse_rate!r} K/km is not a number")
        ordered = sorted(self.layers, key=lambda ly: ly.bottom)
        for ly in ordered:
            if not (math.isfinite(ly.bottom) and math.isfinite(ly.top) and ly.bottom < ly.top):
                raise ValueError(f"a layer must have bottom < top [m], got {ly.bottom!r}..{ly.top!r}")
            if not math.isfinite(ly.lapse_rate):
                raise ValueError(f"the layer's lapse rate {ly.lapse_rate!r} K/km is not a number")
        for a, b in zip(ordered, ordered[1:]):
            if b.bottom < a.top:
                raise ValueError(f"layers {a.bottom:g}..{a.top:g} m and {b.bottom:g}..{b.top:g} m overlap")
        object.__setattr__(self, "layers", tuple(ordered))

    @property
    def standard(self) -> bool:
        """True for ISA's own lapse and no layer: the deviation the same at every altitude."""
        return self.lapse_rate == ISA_LAPSE_K_PER_KM and not self.layers

    def lapse_at(self, altitude: float) -> float:
        """The lapse rate [K/km] at ``altitude`` [m] (a layer's bottom belongs to it, its top not)."""
        for ly in self.layers:
            if ly.bottom <= altitude < ly.top:
                return ly.lapse_rate
        return self.lapse_rate

    def offset(self, altitude: float) -> float:
        """The ISA deviation [K] at ``altitude`` [m] less the one at 0: the integral from 0 of
        (ISA's lapse - the day's) [K/m], piecewise linear in the altitude."""
        if self.standard:
            return 0.0
        lo, hi, sign = (0.0, altitude, 1.0) if altitude >= 0.0 else (altitude, 0.0, -1.0)
        cuts = sorted({lo, hi, *(h for ly in self.layers for h in (ly.bottom, ly.top) if lo < h < hi)})
        total = 0.0
        for a, b in zip(cuts, cuts[1:]):
            total += (ISA_LAPSE_K_PER_KM - self.lapse_at(0.5 * (a + b))) * (b - a) / 1000.0
        return sign * total


@dataclass(frozen=True)
class Atmosphere:
    """Ambient static conditions at one altitude."""

    altitude: float     # m
    T: float            # static temperature, K
    p: float            # static pressure, Pa
    rho: float          # density, kg/m^3
    speed_of_sound: float  # m/s


def _check_day(altitude: float, delta_T: float) -> None:
    """:func:`isa`'s arguments: an altitude [m] within the model's range, a finite offset [K]."""
    if not math.isfinite(altitude) or not H_MIN <= altitude <= H_MAX:
        raise EnvelopeError(f"altitude {altitude!r} m is outside the troposphere model range {H_MIN:.0f}..{H_MAX:.0f} m")
    if not math.isfinite(delta_T):
        raise EnvelopeError(f"temperature offset {delta_T!r} K is not a number")


def _check_ram(speed: float, recovery: float) -> None:
    """:func:`ram_inlet`'s arguments: a finite non-negative speed [m/s], a recovery in [0, 1]."""
    if not math.isfinite(speed) or speed < 0.0:
        raise EnvelopeError(f"forward speed {speed!r} m/s must be a finite non-negative number")
    if not 0.0 <= recovery <= 1.0:
        raise ValueError(f"ram recovery {recovery!r} must lie in [0, 1]")


def inlet_conditions(altitude: float, delta_T: float, speed: float, recovery: float = 1.0) -> tuple:
    """(T0 [K], p0 [Pa], T2 [K], p2 [Pa]) at ``altitude`` [m] on a day ``delta_T`` [K] off ISA at
    forward ``speed`` [m/s] with ram ``recovery`` [1]: :func:`isa` then :func:`ram_inlet`, the
    same numbers and errors in the same order, from their two kernels without the records between
    (what every :class:`FlightCondition` is made of: several a frame)."""
    _check_day(altitude, delta_T)
    T0, p0, _, _, status = isa_kernel(float(altitude), float(delta_T))
    if status != OK:                 # the checked function names what failed
        atm = isa(altitude, delta_T)
        T0, p0 = atm.T, atm.p
    _check_ram(speed, recovery)
    T2, p2, status = ram_kernel(T0, p0, float(speed), float(recovery))
    if status != OK:
        T2, p2 = ram_inlet(T0, p0, speed, recovery)
    return T0, p0, T2, p2


def density(altitude: float, delta_T: float = 0.0) -> float:
    """:func:`isa`'s density [kg/m^3] alone (the rotor's, every frame of the plant), the same
    number and errors."""
    _check_day(altitude, delta_T)
    _, _, rho, _, status = isa_kernel(float(altitude), float(delta_T))
    return rho if status == OK else isa(altitude, delta_T).rho


def isa(altitude: float, delta_T: float = 0.0) -> Atmosphere:
    """Ambient conditions at ``altitude`` [m] above sea level; ``delta_T`` [K] offsets the
    temperature (ISA+dT day; pressure stays that of the standard day)."""
    _check_day(altitude, delta_T)
    T, p, rho, a, status = isa_kernel(float(altitude), float(delta_T))
    if status != OK:
        gas.check_state(T, 0.0)
    return Atmosphere(altitude, T, p, rho, a)


@kernel
def isa_kernel(altitude, delta_T):
    """:func:`isa` compiled, unchecked: (T [K], p [Pa], rho [kg/m^3], speed of sound [m/s],
    status: GAS_RANGE where T leaves the gas properties' range)."""
    T_std = T_SL - LAPSE * altitude
    p = P_SL * (T_std / T_SL) ** (G0 / (gas.R_AIR * LAPSE))
    T = T_std + delta_T
    rho = p / (gas.R_AIR * T)
    if not gas.state_valid(T, 0.0):
        return T, p, rho, 0.0, GAS_RANGE
    lo, hi, _ = gas.mixture_coefficients(0.0)
    cp = gas._cp_poly(lo if T < T_MID else hi, T)
    gamma = cp / (cp - gas.R_AIR)
    return T, p, rho, math.sqrt(gamma * gas.R_AIR * T), OK


def ram_inlet(T0: float, p0: float, speed: float, recovery: float = 1.0) -> tuple[float, float]:
    """Inlet total temperature T2 [K] and total pressure p2 [Pa] for ambient static ``T0`` [K],
    ``p0`` [Pa] and flight speed ``speed`` [m/s]; ``recovery`` [1] is the fraction of the
    isentropic ram pressure rise recovered."""
    _check_ram(speed, recovery)
    T2, p2, status = ram_kernel(float(T0), float(p0), float(speed), float(recovery))
    if status != OK:
        gas.check_state(T0, 0.0)
        gas.check_state(T2, 0.0)
        raise EnvelopeError(f"no inlet temperature in the gas properties' range at T0 {T0!r} K, {speed!r} m/s")
    return T2, p2


@kernel
def ram_T2(T0, speed):
    """(inlet total temperature [K], status) of :func:`ram_inlet` alone (the pressure not
    computed): h(T2) = h(T0) + Vx^2/2."""
    if not gas.state_valid(T0, 0.0):
        return T0, GAS_RANGE
    return gas.invert(True, gas.enthalpy(T0, 0.0) + 0.5 * speed * speed, 0.0, T0)


@kernel
def ram_kernel(T0, p0, speed, recovery):
    """:func:`ram_inlet` compiled, unchecked: (T2 [K], p2 [Pa], status)."""
    T2, status = ram_T2(T0, speed)
    if status != OK or not gas.state_valid(T2, 0.0):
        return T2, p0, GAS_RANGE if status == OK else status
    lo, hi, _ = gas.mixture_coefficients(0.0)
    phi2 = gas._s_poly(lo if T2 < T_MID else hi, T2)
    phi0 = gas._s_poly(lo if T0 < T_MID else hi, T0)
    p2_isentropic = p0 * math.exp((phi2 - phi0) / gas.R_AIR)
    return T2, p0 + recovery * (p2_isentropic - p0), OK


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
    dT, status = delta_T_kernel(T_std, float(speed), float(T2))
    if status == -1:
        raise EnvelopeError(f"inlet temperature {T2} K implies a static temperature below 0 K")
    if status != OK:
        raise EnvelopeError(f"inlet temperature {T2} K at {speed!r} m/s: no static temperature in the gas "
                            f"properties' range")
    return dT


@kernel
def delta_T_kernel(T_std, speed, T2):
    """:func:`delta_T_from_inlet` compiled from the standard day's static temperature
    ``T_std`` [K]: (dT [K], status; -1 where the static temperature would fall below 0 K)."""
    T, status = ram_T2(T_std, speed)
    if status != OK:
        return 0.0, status
    dT = T2 - T
    for _ in range(3):
        T0 = T_std + dT
        if T0 <= 0.0:
            return dT, -1
        T, status = ram_T2(T0, speed)
        if status != OK:
            return dT, status
        dT += T2 - T
    return dT, OK
