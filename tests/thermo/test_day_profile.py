"""The day with height (issue 36, item 1): a lapse rate of its own and layers (an inversion) as an
ISA deviation that depends on altitude, altitudes being pressure altitudes. Checked against a
standard atmosphere with an inversion computed by hand, against a numerical integral of the lapse
rates (scipy), and through the plant: the engine breathes the day at the height it flies."""

from __future__ import annotations

import math

import pytest
from scipy.integrate import quad

from turboshaft.control.scenario import Scenario
from turboshaft.engine.condition import FlightCondition
from turboshaft.thermo.atmosphere import DayProfile, Layer, isa

INVERSION = DayProfile(layers=(Layer(200.0, 400.0, -10.0),))          # ISA's 6.5 K/km elsewhere


def test_the_standard_day_is_the_constant_deviation_exactly():
    assert all(DayProfile().offset(h) == 0.0 for h in (-500.0, 0.0, 123.4, 6000.0))


def test_an_inversion_against_the_hand_computed_atmosphere():
    # ISA+5 at the datum; 6.5 K/km up to 200 m: 293.15 - 1.30 = 291.85 K; then warming 10 K/km
    # for 100 m: 292.85 K at 300 m, against ISA's 288.15 - 1.95 = 286.20 K: ISA+6.65
    T_by_hand = 288.15 + 5.0 - 6.5 * 0.2 + 10.0 * 0.1
    assert T_by_hand == pytest.approx(292.85)
    cond = FlightCondition(300.0, 0.0, 5.0 + INVERSION.offset(300.0))
    assert cond.T0 == pytest.approx(T_by_hand, abs=1e-12)
    # pressure altitude: the standard day's pressure, 101325 (1 - 0.0065 x 300 / 288.15)^5.2559
    assert cond.p0 == pytest.approx(101325.0 * (1 - 0.0065 * 300.0 / 288.15) ** (9.80665 / (287.05 * 0.0065)),
                                    rel=2e-4)
    assert cond.p0 == isa(300.0).p
    # above the layer the day cools at ISA's rate again: the deviation stays
    assert INVERSION.offset(400.0) == pytest.approx(3.3) and INVERSION.offset(1000.0) == pytest.approx(3.3)


@pytest.mark.parametrize("day", [DayProfile(lapse_rate=9.8), INVERSION,
                                 DayProfile(lapse_rate=2.0, layers=(Layer(-200.0, 50.0, 0.0), Layer(300.0, 310.0, -25.0)))])
def test_the_offset_is_the_integral_of_the_lapse_rates(day):
    for h in (-300.0, 0.0, 75.0, 305.0, 1200.0):
        ref, _ = quad(lambda z: (6.5 - day.lapse_at(z)) / 1000.0, 0.0, h, limit=200,
                      points=[p for ly in day.layers for p in (ly.bottom, ly.top) if min(0, h) < p < max(0, h)] or None)
        assert day.offset(h) == pytest.approx(ref, abs=1e-9)


def test_a_climb_through_an_inversion_meets_warmer_air_in_the_plant():
    from turboshaft.plant import Plant
    from turboshaft.thermo.atmosphere import ram_inlet

    sc = Scenario.from_dict({"duration": 50.0, "initial": {"altitude": 100.0, "speed": 20.0, "delta_T": 5.0},
                             "day": {"layers": [{"bottom": 200.0, "top": 400.0, "lapse_rate": -10.0}]},
                             "events": [{"t": 5.0, "ramp": {"altitude": 500.0, "duration": 40.0}}]})
    assert sc.flight(25.0).altitude == pytest.approx(300.0) and sc.flight(25.0).delta_T == pytest.approx(6.65)
    plant = Plant(sc)
    for f in plant.run(25.0):
        pass
    T2, _ = ram_inlet(292.85, isa(300.0).p, 20.0)
    assert f.state.T2 == pytest.approx(T2, abs=1e-6) and f.delta_T == pytest.approx(6.65)


def test_a_bad_day_is_refused_with_its_reason():
    base = {"duration": 10.0, "initial": {"delta_T": 45.0}}
    for day, match in (({"lapse_rate": 50.0}, "outside -30..30 K/km"),
                       ({"layers": [{"bottom": 300.0, "top": 100.0, "lapse_rate": 1.0}]}, "bottom < top"),
                       ({"layers": [{"bottom": 0.0, "top": 300.0, "lapse_rate": 1.0},
                                    {"bottom": 200.0, "top": 400.0, "lapse_rate": 1.0}]}, "overlap"),
                       ({"lapse_rat": 3.0}, "did you mean 'lapse_rate'")):
        with pytest.raises(ValueError, match=match):
            Scenario.from_dict({**base, "day": day})
    # ISA+45 at the datum, the air warming 6.5 K/km with height: ISA+58 at 1000 m, beyond +50 K
    # where the flight goes; cooling at 26.5 K/km (ISA+45 at the datum, where it stays) is fine
    with pytest.raises(ValueError, match="the day at 1000 m"):
        Scenario.from_dict({**base, "day": {"lapse_rate": -6.5},
                            "events": [{"t": 1.0, "ramp": {"altitude": 1000.0, "duration": 5.0}}]})
    assert not math.isnan(Scenario.from_dict({**base, "day": {"lapse_rate": 26.5}}).flight(0.0).delta_T)
