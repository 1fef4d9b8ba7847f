"""ISA against the published standard-atmosphere table, and the inlet ram rise."""

import math

import pytest

from turboshaft.errors import EnvelopeError
from turboshaft.thermo import gas
from turboshaft.thermo.atmosphere import isa, ram_inlet

# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I, geopotential altitude:
# H [m], T [K], p [Pa], rho [kg/m^3]
USSA76 = [
    (0.0, 288.150, 101325.0, 1.2250),
    (500.0, 284.900, 95461.0, 1.1673),
    (1000.0, 281.650, 89876.0, 1.1117),
    (3000.0, 268.650, 70121.0, 0.90925),
    (10000.0, 223.150, 26436.0, 0.41271),
]


@pytest.mark.parametrize("H,T,p,rho", USSA76)
def test_isa_matches_ussa76(H, T, p, rho):
    a = isa(H)
    assert a.T == pytest.approx(T, abs=0.01)
    assert a.p == pytest.approx(p, rel=2e-4)
    assert a.rho == pytest.approx(rho, rel=5e-4)


def test_sea_level_speed_of_sound():
    assert isa(0.0).speed_of_sound == pytest.approx(340.29, rel=1e-3)


def test_ram_rise_matches_the_isentropic_formula():
    a = isa(0.0)
    V = 50.0
    T2, p2 = ram_inlet(a.T, a.p, V)
    M = V / a.speed_of_sound
    k = gas.gamma(a.T)
    assert T2 == pytest.approx(a.T * (1 + (k - 1) / 2 * M * M), rel=1e-4)
    assert p2 == pytest.approx(a.p * (1 + (k - 1) / 2 * M * M) ** (k / (k - 1)), rel=1e-4)
    assert ram_inlet(a.T, a.p, 0.0) == pytest.approx((a.T, a.p))
    assert ram_inlet(a.T, a.p, V, recovery=0.0)[1] == a.p


def test_bad_inputs():
    with pytest.raises(EnvelopeError, match="altitude nan m"):
        isa(math.nan)
    with pytest.raises(EnvelopeError, match="outside the troposphere"):
        isa(20000.0)
    with pytest.raises(EnvelopeError, match="forward speed -1"):
        ram_inlet(288.15, 101325.0, -1.0)
