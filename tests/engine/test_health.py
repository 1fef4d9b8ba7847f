"""Each health parameter moves the engine the way the physics says."""

import pytest

from turboshaft.engine.compressor import compressor
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import NAMES, Health
from turboshaft.engine.maps import load_t700_maps

COND = FlightCondition(300.0, 25.0)
POWER = 450e3


def _trim(**health):
    return TurboshaftEngine(Health(**health)).trim(COND, power=POWER)


def test_compressor_flow_loss_lowers_corrected_flow_at_the_same_speed():
    maps = load_t700_maps()
    new = compressor(288.15, 101325.0, 92.0, 10.0, Health(), maps)
    worn = compressor(288.15, 101325.0, 92.0, 10.0, Health(D_com=-0.03), maps)
    assert worn.wa2c == pytest.approx(0.97 * new.wa2c, rel=1e-12)


def test_compressor_efficiency_loss_raises_T3_at_the_same_pressure_ratio():
    maps = load_t700_maps()
    new = compressor(288.15, 101325.0, 92.0, 10.0, Health(), maps)
    worn = compressor(288.15, 101325.0, 92.0, 10.0, Health(D_com_eff=-0.02), maps)
    assert worn.T3 > new.T3 and worn.h3 - worn.h2 == pytest.approx((new.h3 - new.h2) / 0.98, rel=1e-9)


def test_deteriorations_at_the_same_power():
    new = _trim()
    com = _trim(D_com=-0.03)
    gas = _trim(D_gas=-0.03)
    pow_ = _trim(D_pow=0.03)
    # compressor flow loss: more gas-generator speed for the same power
    assert com.Ng > new.Ng
    # gas-turbine efficiency loss: hotter (T41, T45) and more fuel for the same power
    assert gas.T44 > new.T44 and gas.T41 > new.T41 and gas.Wf > new.Wf
    # power-turbine flow capacity up: less back pressure on the gas-generator turbine, whose
    # expansion ratio rises
    assert pow_.p41 / pow_.p44 > new.p41 / new.p44
    for s in (com, gas, pow_):
        assert s.power == pytest.approx(POWER, rel=1e-7)


@pytest.mark.parametrize("name", NAMES)
def test_every_parameter_changes_the_measurements(name):
    value = 0.02 if name == "D_pow" else -0.02
    new, worn = _trim(), _trim(**{name: value})
    measured = ("Ng", "p3", "p44", "T44", "T45")
    assert max(abs(getattr(worn, m) / getattr(new, m) - 1) for m in measured) > 1e-3


def test_health_validation():
    with pytest.raises(ValueError, match="unknown health parameter.*D_foo"):
        Health.from_mapping({"D_foo": 0.1})
    with pytest.raises(ValueError, match="beyond"):
        Health(D_com=-0.5)
    with pytest.raises(ValueError, match="finite"):
        Health(D_gas=float("nan"))


def test_names_are_the_fields_in_their_order():
    """NAMES is what the validation checks and the compiled kernels index (Health.values)."""
    from dataclasses import fields

    assert tuple(f.name for f in fields(Health)) == NAMES
    h = Health(D_com=-0.01, D_gas_flow=0.002, D_pow_eff=-0.003)
    assert h.values == tuple(getattr(h, n) for n in NAMES)
    for name in NAMES:
        with pytest.raises(ValueError, match=name):
            Health(**{name: 0.3})
