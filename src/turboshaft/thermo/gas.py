"""Gas properties of air and of lean kerosene-combustion products, behind one interface.

Every component calls these functions; none computes cp or enthalpy itself. The working
fluid at fuel-air ratio ``far`` (kg fuel / kg air, 0 for air) is the complete-combustion
product of 1 kg of dry air and ``far`` kg of C12H23: CO2 and H2O formed, O2 consumed. Its
mass-specific properties are linear in the moles per kg of mixture, so each property is

    p(T, far) = (p_air(T) + far * p_fuel(T)) / (1 + far),

with ``p_air`` per kg of air and ``p_fuel`` the change per kg of fuel burnt; both are NASA
polynomials summed once at import. Valid 200-2200 K (the polynomials reach 6000 K; the range
is what the engine needs and what was checked) and 0 <= far <= stoichiometric.

Enthalpy ``h`` is sensible enthalpy relative to 298.15 K (J/kg): heat release enters through
the fuel's heating value in the combustor. ``phi`` is the entropy function
integral cp/T dT (J/(kg K)), so that an isentropic change obeys
phi(T2) - phi(T1) = R ln(p2 / p1).
"""

from __future__ import annotations

import math
from functools import lru_cache

from turboshaft.errors import EnvelopeError
from turboshaft.jit import GAS_INVERSION, GAS_RANGE, OK, kernel
from turboshaft.thermo.species_data import (
    AIR_MOLE_FRACTIONS,
    FUEL_C,
    FUEL_H,
    R_UNIVERSAL,
    SPECIES,
    T_MID,
)

T_MIN, T_MAX = 200.0, 2200.0   # K, range of validity
T_REF = 298.15                 # K, zero of the sensible enthalpy

_M_C, _M_H = 12.011e-3, 1.008e-3
FUEL_MOLAR_MASS = FUEL_C * _M_C + FUEL_H * _M_H  # kg/mol


def _moles_per_kg() -> tuple[dict[str, float], dict[str, float]]:
    """Moles of each species per kg of air, and their change per kg of fuel burnt."""
    total = sum(AIR_MOLE_FRACTIONS.values())
    x = {k: v / total for k, v in AIR_MOLE_FRACTIONS.items()}
    m_air = sum(x[k] * SPECIES[k][0] for k in x)
    air = {k: x.get(k, 0.0) / m_air for k in SPECIES}
    n_fuel = 1.0 / FUEL_MOLAR_MASS
    fuel = {k: 0.0 for k in SPECIES}
    fuel["CO2"] = FUEL_C * n_fuel
    fuel["H2O"] = FUEL_H / 2.0 * n_fuel
    fuel["O2"] = -(FUEL_C + FUEL_H / 4.0) * n_fuel
    return air, fuel


def _summed_coefficients(moles: dict[str, float]) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """R * sum_i n_i a_i for both ranges: coefficients of the mass-specific property."""
    lo = [0.0] * 7
    hi = [0.0] * 7
    for name, n in moles.items():
        for j in range(7):
            lo[j] += R_UNIVERSAL * n * SPECIES[name][1][j]
            hi[j] += R_UNIVERSAL * n * SPECIES[name][2][j]
    return tuple(lo), tuple(hi)


_N_AIR, _N_FUEL = _moles_per_kg()
_C_AIR = _summed_coefficients(_N_AIR)
_C_FUEL = _summed_coefficients(_N_FUEL)
#: stoichiometric fuel-air ratio: all O2 consumed
FAR_STOICH = _N_AIR["O2"] / -_N_FUEL["O2"]
R_AIR = R_UNIVERSAL * sum(_N_AIR.values())       # J/(kg K)
_R_FUEL = R_UNIVERSAL * sum(_N_FUEL.values())


@kernel
def _cp_poly(c, T):
    return c[0] + T * (c[1] + T * (c[2] + T * (c[3] + T * c[4])))


@kernel
def _h_poly(c, T):
    return T * (c[0] + T * (c[1] / 2 + T * (c[2] / 3 + T * (c[3] / 4 + T * c[4] / 5)))) + c[5]


@kernel
def _s_poly(c, T):
    return c[0] * math.log(T) + T * (c[1] + T * (c[2] / 2 + T * (c[3] / 3 + T * c[4] / 4))) + c[6]


# Every mass-specific property is linear in w = far / (1 + far): p = p_air + w (p_fuel - p_air).
_A_LO, _A_HI = _C_AIR
_D_LO = tuple(f - a for a, f in zip(_C_AIR[0], _C_FUEL[0]))
_D_HI = tuple(f - a for a, f in zip(_C_AIR[1], _C_FUEL[1]))


@kernel
def mixture_coefficients(far):
    """Mass-specific NASA coefficients of the mixture at ``far`` for both ranges (7 each) and
    its enthalpy at T_REF (a compiled kernel: the engine's passes call it)."""
    w = far / (1.0 + far)
    a, d = _A_LO, _D_LO
    lo = (a[0] + w * d[0], a[1] + w * d[1], a[2] + w * d[2], a[3] + w * d[3], a[4] + w * d[4], a[5] + w * d[5],
          a[6] + w * d[6])
    a, d = _A_HI, _D_HI
    hi = (a[0] + w * d[0], a[1] + w * d[1], a[2] + w * d[2], a[3] + w * d[3], a[4] + w * d[4], a[5] + w * d[5],
          a[6] + w * d[6])
    return lo, hi, _h_poly(lo, T_REF)


@kernel
def _enthalpy_coefficients(c, ref):
    """The enthalpy polynomial of one range with its divisions done: (a1, a2/2, a3/3, a4/4,
    a5/5, a6 - h_ref)."""
    return c[0], c[1] / 2, c[2] / 3, c[3] / 4, c[4] / 5, c[5] - ref


@lru_cache(maxsize=256)
def _mixture(far: float) -> tuple[tuple[float, ...], tuple[float, ...], float, tuple[float, ...], tuple[float, ...]]:
    """Mass-specific coefficients of the mixture at ``far`` for both ranges, its enthalpy at
    T_REF, and for both ranges the enthalpy polynomial with its divisions done (cached)."""
    lo, hi, ref = mixture_coefficients(far)
    return lo, hi, ref, _enthalpy_coefficients(lo, ref), _enthalpy_coefficients(hi, ref)


@kernel
def state_valid(T, far):
    """200 K <= T <= 2200 K and 0 <= far <= stoichiometric (a compiled kernel)."""
    return T_MIN <= T <= T_MAX and 0.0 <= far <= FAR_STOICH


def check_state(T: float, far: float) -> None:
    """Raise :class:`EnvelopeError` unless 200 K <= T <= 2200 K and 0 <= far <= stoichiometric."""
    if not (T_MIN <= T <= T_MAX):
        raise EnvelopeError(f"gas temperature {T!r} K is outside the property range {T_MIN:.0f}-{T_MAX:.0f} K")
    if not (0.0 <= far <= FAR_STOICH):
        raise EnvelopeError(f"fuel-air ratio {far!r} is outside 0-{FAR_STOICH:.4f} (lean products only)")


def R(far: float = 0.0) -> float:
    """Specific gas constant [J/(kg K)] at fuel-air ratio ``far`` [1]."""
    return (R_AIR + far * _R_FUEL) / (1.0 + far)


def cp(T: float, far: float = 0.0) -> float:
    """Specific heat at constant pressure [J/(kg K)] at temperature ``T`` [K]."""
    check_state(T, far)
    lo, hi, *_ = _mixture(far)
    return _cp_poly(lo if T < T_MID else hi, T)


@kernel
def enthalpy(T, far):
    """Sensible enthalpy [J/kg] at ``T`` [K] and ``far`` [1], unchecked (a compiled kernel:
    the caller checks :func:`state_valid`)."""
    lo, hi, ref = mixture_coefficients(far)
    b = _enthalpy_coefficients(lo if T < T_MID else hi, ref)
    return T * (b[0] + T * (b[1] + T * (b[2] + T * (b[3] + T * b[4])))) + b[5]


def h(T: float, far: float = 0.0) -> float:
    """Sensible specific enthalpy [J/kg] relative to 298.15 K, at ``T`` [K]."""
    check_state(T, far)
    return enthalpy(T, far)


def phi(T: float, far: float = 0.0) -> float:
    """Entropy function integral(cp/T dT) [J/(kg K)] at ``T`` [K] (arbitrary fixed zero)."""
    check_state(T, far)
    lo, hi, *_ = _mixture(far)
    return _s_poly(lo if T < T_MID else hi, T)


def gamma(T: float, far: float = 0.0) -> float:
    """Ratio of specific heats cp/cv [1] at ``T`` [K]."""
    c = cp(T, far)
    return c / (c - R(far))


@kernel
def invert(by_h, target, far, T_guess):
    """Newton on h(T) = target (slope cp; ``by_h``) or phi(T) = target (slope cp/T), to 1e-12
    relative: (T [K], status) with status :data:`~turboshaft.jit.OK`,
    :data:`~turboshaft.jit.GAS_RANGE` (``far`` outside the range) or
    :data:`~turboshaft.jit.GAS_INVERSION` (no temperature in the range)."""
    if not 0.0 <= far <= FAR_STOICH:
        return T_MIN, GAS_RANGE
    lo, hi, ref = mixture_coefficients(far)
    hlo, hhi = _enthalpy_coefficients(lo, ref), _enthalpy_coefficients(hi, ref)
    T = T_MIN if T_guess < T_MIN else (T_MAX if T_guess > T_MAX else T_guess)
    for _ in range(30):
        if T < T_MID:
            c, b = lo, hlo
        else:
            c, b = hi, hhi
        slope = c[0] + T * (c[1] + T * (c[2] + T * (c[3] + T * c[4])))
        if by_h:
            T_free = T - (T * (b[0] + T * (b[1] + T * (b[2] + T * (b[3] + T * b[4])))) + b[5] - target) / slope
        else:
            T_free = T - (_s_poly(c, T) - target) * T / slope
        T_new = T_MIN if T_free < T_MIN else (T_MAX if T_free > T_MAX else T_free)
        if T_new != T_free and T_new == T:  # pinned at a bound: the target lies outside the range
            break
        # Newton converges quadratically (error ~ (cp'/2cp) dT^2 with cp'/cp < 1e-3 /K): once a
        # step is below 1e-6 T (0.002 K at 2000 K) the new iterate is within 1e-12 of the root
        if abs(T_new - T) < 1e-6 * T:
            return T_new, OK
        T = T_new
    return T, GAS_INVERSION


def _invert(kind: str, target: float, far: float, T_guess: float) -> float:
    T, status = invert(kind == "h", float(target), float(far), float(T_guess))
    if status == GAS_RANGE:
        check_state(T_MIN, far)
    if status != OK:
        raise EnvelopeError(f"no temperature in {T_MIN:.0f}-{T_MAX:.0f} K gives {kind} = {float(target):.6g} "
                            f"at fuel-air ratio {float(far):.5f}")
    return T


def T_from_h(h_target: float, far: float = 0.0, T_guess: float = 1000.0) -> float:
    """Temperature [K] whose sensible enthalpy is ``h_target`` [J/kg]."""
    return _invert("h", h_target, far, T_guess)


def T_from_phi(phi_target: float, far: float = 0.0, T_guess: float = 1000.0) -> float:
    """Temperature [K] whose entropy function is ``phi_target`` [J/(kg K)]."""
    return _invert("phi", phi_target, far, T_guess)


def mass_fractions(far: float = 0.0) -> dict[str, float]:
    """Mass fractions of N2, O2, Ar, CO2, H2O in the mixture at ``far`` (for cross-checks)."""
    if not 0.0 <= far <= FAR_STOICH:
        raise EnvelopeError(f"fuel-air ratio {far!r} is outside 0-{FAR_STOICH:.4f}")
    return {k: (_N_AIR[k] + far * _N_FUEL[k]) * SPECIES[k][0] / (1.0 + far) for k in SPECIES}
