"""Required power against its two published target sets (5 %), and the physics' limits."""

import math

import pytest

from turboshaft.errors import EnvelopeError
from turboshaft.helicopter.calibration import PAPER_HPP, TABLE_B1, table
from turboshaft.helicopter.rotor import TABLE_B1_WEIGHT, UH60A, glauert_inflow, required_power


@pytest.mark.parametrize("row", table(), ids=lambda r: r[0])
def test_power_within_5_percent_of_both_target_sets(row):
    case, model, target, err = row
    assert abs(err) <= 0.05, f"{case}: model {model / 1e3:.1f} kW vs {target / 1e3:.1f} kW ({100 * err:+.2f} %)"


def test_target_sets_are_the_published_ones():
    # NASA TM-100991 Table B.1 (pdf p.67): horsepower per engine 911.1, 552.6, 302.6 at 16,825 lb
    assert [round(t / 745.69987158227 / 2, 1) for *_, t in TABLE_B1] == [911.1, 552.6, 302.6]
    assert TABLE_B1_WEIGHT == pytest.approx(16825 * 4.4482216, rel=1e-6)
    # the paper's Tables 2 and 3, HPP_r in kW
    assert [kw for *_, kw in PAPER_HPP] == [584.77101, 498.34822, 356.27485, 328.55633, 334.47487, 357.22745]


def test_glauert_inflow_limits():
    assert glauert_inflow(10.0, 0.0, 0.0) == pytest.approx(10.0)               # hover: v = v_h
    V = 60.0
    assert glauert_inflow(10.0, V, 0.0) == pytest.approx(100.0 / V, rel=0.02)   # high speed: v_h^2 / V
    # axial climb: v = -Vc/2 + sqrt((Vc/2)^2 + v_h^2)
    Vc = 5.0
    assert glauert_inflow(10.0, 0.0, Vc) == pytest.approx(-Vc / 2 + math.sqrt(Vc**2 / 4 + 100.0), rel=1e-9)
    with pytest.raises(EnvelopeError, match="vortex-ring"):
        glauert_inflow(10.0, 2.0, -8.0)


def test_power_curve_shape_and_rotor_speed():
    p = [required_power(0.0, v).total for v in (0, 10, 20, 30, 40, 50, 60)]
    assert p[0] > p[3] and p[6] > p[3]                  # the bucket
    assert min(p) == min(p[2:5])
    hot = required_power(1000.0, 30.0)
    assert hot.total > required_power(0.0, 30.0).total   # thinner air costs induced power
    # profile power scales with the cube of rotor speed
    a = required_power(0.0, 0.0, omega=UH60A.omega)
    b = required_power(0.0, 0.0, omega=0.95 * UH60A.omega)
    assert b.profile == pytest.approx(a.profile * 0.95**3, rel=1e-9)
    climb = required_power(0.0, 30.0, climb_rate=2.0)
    assert climb.climb == pytest.approx(UH60A.paper_gross_weight * 2.0)


def test_bad_inputs():
    with pytest.raises(EnvelopeError, match="forward speed"):
        required_power(0.0, -1.0)
    with pytest.raises(EnvelopeError, match="altitude must be a finite"):
        required_power(float("nan"), 0.0)
    with pytest.raises(EnvelopeError, match="advance ratio"):
        required_power(0.0, 150.0)
