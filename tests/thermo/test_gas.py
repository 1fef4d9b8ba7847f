"""Gas properties against Cantera (an independent implementation, test-only dependency)."""

import math

import numpy as np
import pytest

from turboshaft.errors import EnvelopeError
from turboshaft.thermo import gas

ct = pytest.importorskip("cantera")

TEMPS = np.linspace(200.0, 2200.0, 41)
FARS = [0.0, 0.01, 0.02, 0.035, 0.05, gas.FAR_STOICH]


@pytest.fixture(scope="module")
def cantera_gas():
    species = {s.name: s for s in ct.Species.list_from_file("nasa_gas.yaml")}
    return ct.Solution(thermo="ideal-gas", species=[species[k] for k in ("N2", "O2", "Ar", "CO2", "H2O")])


@pytest.mark.parametrize("far", FARS)
def test_properties_match_cantera_within_0p3_percent(cantera_gas, far):
    g = cantera_gas
    Y = gas.mass_fractions(far)
    g.TPY = gas.T_REF, 101325.0, Y
    h_ref = g.h
    g.TPY = 1000.0, 101325.0, Y
    s_1000 = g.s
    for T in TEMPS:
        g.TPY = T, 101325.0, Y
        assert gas.cp(T, far) == pytest.approx(g.cp_mass, rel=3e-3)
        assert gas.gamma(T, far) == pytest.approx(g.cp_mass / g.cv_mass, rel=3e-3)
        assert gas.R(far) == pytest.approx(ct.gas_constant / g.mean_molecular_weight, rel=1e-4)
        # sensible enthalpy relative to 298.15 K (absolute tolerance near the zero)
        assert gas.h(T, far) == pytest.approx(g.h - h_ref, rel=3e-3, abs=300.0)
        # entropy function: differences at fixed pressure and composition
        assert gas.phi(T, far) - gas.phi(1000.0, far) == pytest.approx(g.s - s_1000, rel=3e-3, abs=1.0)


def test_dry_air_facts():
    # R of dry air 287.05 J/(kg K) and cp(300 K) ~ 1005 J/(kg K) (standard tables)
    assert gas.R_AIR == pytest.approx(287.05, rel=2e-4)
    assert gas.cp(300.0) == pytest.approx(1005.0, rel=3e-3)
    assert gas.gamma(300.0) == pytest.approx(1.400, rel=2e-3)
    assert 0.066 < gas.FAR_STOICH < 0.070


def test_inverse_functions_round_trip():
    for far in (0.0, 0.03):
        for T in (250.0, 700.0, 999.0, 1001.0, 1800.0):
            assert gas.T_from_h(gas.h(T, far), far) == pytest.approx(T, rel=1e-9)
            assert gas.T_from_phi(gas.phi(T, far), far, T_guess=500.0) == pytest.approx(T, rel=1e-9)


def test_enthalpy_is_continuous_and_smooth_at_1000K():
    for far in (0.0, 0.04):
        assert gas.h(1000.0 - 1e-6, far) == pytest.approx(gas.h(1000.0 + 1e-6, far), abs=0.5)
        assert gas.cp(999.999, far) == pytest.approx(gas.cp(1000.001, far), rel=1e-3)


def test_out_of_range_is_refused():
    with pytest.raises(EnvelopeError, match="outside the property range 200-2200 K"):
        gas.cp(2500.0)
    with pytest.raises(EnvelopeError, match="fuel-air ratio"):
        gas.h(1000.0, 0.1)
    with pytest.raises(EnvelopeError, match="outside the property range"):
        gas.h(math.nan)
    with pytest.raises(EnvelopeError, match="no temperature"):
        gas.T_from_h(1e9)
