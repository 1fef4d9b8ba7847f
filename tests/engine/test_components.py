"""Mass and energy balances of each component, map conversions and smoothness."""

import math

import numpy as np
import pytest

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.bleeds import bleeds
from turboshaft.engine.combustor import combustor
from turboshaft.engine.compressor import compressor
from turboshaft.engine.health import Health
from turboshaft.engine.maps import load_t700_maps
from turboshaft.engine.mixer import mix
from turboshaft.errors import EnvelopeError
from turboshaft.thermo import gas
from turboshaft.thermo.species_data import FUEL_LHV

MAPS = load_t700_maps()


def test_maps_pass_through_the_digitized_points_in_si():
    # f1, 100 % line, printed flat extension 10.1084 lbm/s (Figure A1, pdf p.56)
    w, slope = MAPS.compressor.flow(5.0, 100.0)
    assert w == pytest.approx(10.1084 * 0.45359237, rel=1e-4)
    assert slope == pytest.approx(0.0, abs=1e-4)
    # every printed point of every speed line is reproduced
    for speed, pts in MAPS.compressor.lines.items():
        for _, pr, wa2c in pts:
            assert MAPS.compressor.flow(pr, speed)[0] == pytest.approx(wa2c, rel=1e-9)
    # f7 at its first printed point, 48.2596 Btu/lbm at P45/P41 = 0.200044 (Figure A7)
    assert MAPS.gg_turbine_energy(0.200044) == pytest.approx(48.2596 * 2326.0, rel=1e-9)
    assert MAPS.pt_flow(0.30050) == pytest.approx(0.372143 * u.LBM / u.PSI, rel=1e-9)
    assert MAPS.exhaust_loss(200.0) == MAPS.exhaust_loss(100.0908)  # f10 holds its end value


def test_maps_are_smooth_for_newton():
    """C1: slopes just left and right of every breakpoint agree (no kinks), in the bridged gaps'
    joints too, across the compressor's speed lines too."""
    smooth = MAPS
    for table in (smooth.temperature_ratio, smooth.gg_turbine_energy, smooth.pt_energy, smooth.pt_flow,
                  smooth.seal_bleed):
        for xb in table.x[1:-1]:
            left, right = table.derivative(xb - 1e-9), table.derivative(xb + 1e-9)
            assert left == pytest.approx(right, rel=1e-5, abs=1e-9 * max(1.0, abs(left))), table.name
    # across speed lines: the flow is continuous and its speed derivative has no jump
    for ngc in (80.0, 89.0, 94.0):
        h = 1e-6
        below = (smooth.compressor.flow(10.0, ngc)[0] - smooth.compressor.flow(10.0, ngc - h)[0]) / h
        above = (smooth.compressor.flow(10.0, ngc + h)[0] - smooth.compressor.flow(10.0, ngc)[0]) / h
        assert below == pytest.approx(above, rel=1e-3)


def test_the_maps_follow_the_printed_straight_segment_across_their_sparse_gaps():
    """f7 has no printed point between P45/P41 0.23 and 0.35: the figure is straight there, and
    the default reading follows the straight segment (within its joint) where PCHIP bows away;
    f1 likewise between its 65 and 80 % speed lines. Where the points are dense, the default is
    PCHIP to the last bit; "linear" is straight between every pair of points."""
    pchip, linear = load_t700_maps("pchip"), load_t700_maps("linear")
    f7, f7p = MAPS.gg_turbine_energy, pchip.gg_turbine_energy
    (xa, xb), (ya, yb) = f7.x[-2:], f7.y[-2:]
    chord = lambda x: ya + (yb - ya) * (x - xa) / (xb - xa)  # noqa: E731
    mid = np.linspace(xa + 0.01, xb, 20)
    assert max(abs(f7(x) - chord(x)) for x in mid) < 1e-9 * abs(ya)
    assert max(abs(f7p(x) - chord(x)) for x in mid) > 0.01 * abs(ya - yb)           # PCHIP's bow
    for x in np.linspace(f7.x[0], xa, 30):                                           # the dense side
        assert f7(x) == f7p(x)
    for ngc in (82.0, 90.5, 97.0):
        assert MAPS.compressor.flow(8.0, ngc) == pchip.compressor.flow(8.0, ngc)
    w65, w80 = MAPS.compressor.knee(65.0)[1], MAPS.compressor.knee(80.0)[1]
    assert MAPS.compressor.knee(72.5)[1] == pytest.approx(0.5 * (w65 + w80), rel=1e-9)
    for table in (linear.temperature_ratio, linear.gg_turbine_energy, linear.pt_energy, linear.seal_bleed):
        for xa, xb, ya, yb in zip(table.x, table.x[1:], table.y, table.y[1:]):
            assert table(0.5 * (xa + xb)) == pytest.approx(0.5 * (ya + yb), rel=1e-12), table.name


def test_compressor_flow_and_temperature_from_the_maps():
    T2, p2 = 288.15, 101325.0
    c = compressor(T2, p2, 93.0, 12.0, Health(), MAPS)
    assert c.W2 == pytest.approx(c.wa2c)               # standard day: corrected = actual flow
    assert c.T3 == pytest.approx(T2 * MAPS.temperature_ratio(12.0))
    assert c.ps3 == pytest.approx(12.0 * p2) and c.p3 == pytest.approx(c.ps3 / k.K_PS3)
    hot = compressor(308.15, 0.9 * p2, 93.0, 12.0, Health(), MAPS)
    assert hot.W2 == pytest.approx(c.W2 * 0.9 / math.sqrt(308.15 / 288.15), rel=1e-12)


def test_bleeds_conserve_mass():
    b = bleeds(4.0, 4.0, 90.0, MAPS)
    assert b.W31 + b.W24 + b.W3bt == pytest.approx(4.0, rel=1e-14)
    assert b.W_reentry_43 + b.W_reentry_46 + b.W_overboard == pytest.approx(b.W24 + b.W3bt, rel=1e-14)


def test_combustor_energy_balance():
    W31, T3, p3, Wf = 3.3, 650.0, 1.25e6, 0.06
    cb = combustor(W31, T3, p3, gas.h(T3), Wf, MAPS)
    lhs = cb.W4 * gas.h(cb.T4, cb.far)
    rhs = W31 * gas.h(T3) + cb.eta * Wf * FUEL_LHV
    assert lhs == pytest.approx(rhs, rel=1e-10)
    assert cb.W4 == pytest.approx(W31 + Wf)
    # Eq. (18) pressure loss holds
    assert W31**2 == pytest.approx(p3 * (p3 - cb.p4) / (k.K_D * T3), rel=1e-12)
    with pytest.raises(EnvelopeError, match="fuel-air ratio"):
        combustor(W31, T3, p3, gas.h(T3), 1.0, MAPS)


def test_mixer_conserves_mass_fuel_and_energy():
    W, T, far = mix(3.4, 1100.0, 0.02, 0.25, 650.0)
    assert W == pytest.approx(3.65)
    fuel = 3.4 * 0.02 / 1.02
    assert far == pytest.approx(fuel / (W - fuel), rel=1e-12)
    assert W * gas.h(T, far) == pytest.approx(3.4 * gas.h(1100.0, 0.02) + 0.25 * gas.h(650.0), rel=1e-10)
    _, T_loss, _ = mix(3.4, 1100.0, 0.02, 0.25, 650.0, loss=0.02)
    assert T_loss < T


def test_engine_balances_at_a_trim(hover):
    eng, s = hover
    b = bleeds(s.W2, s.WA2c, s.NGc, eng.maps)
    assert s.W41 == pytest.approx(b.W31 + s.Wf, rel=1e-12)
    assert s.W44 == pytest.approx(s.W41 + b.W_reentry_43, rel=1e-12)
    assert s.W8 == pytest.approx(s.W2 + s.Wf - b.W_overboard, rel=1e-12)   # overall mass balance
    assert s.gg_turbine_power == pytest.approx(s.compressor_power, rel=1e-8)  # Eq. (45) at rest
    assert s.torque == pytest.approx(s.power / (s.Np / 100 * k.NP_RATED), rel=1e-12)
    # pressures fall along the gas path, temperatures behave
    assert s.p3 > s.p41 > s.p44 > s.p45 > s.p8
    assert s.T41 > s.T42 > s.T44 > s.T45 and s.T3 > s.T2
    assert 0.1 < s.SMC < 0.5


def test_straight_segment_tables_are_the_report_lookups():
    """kind="linear" is np.interp inside the points (the report's table lookups), linear beyond."""
    from turboshaft.engine.tables import Table1D

    x, y = [0.2, 0.215, 0.22, 0.35], [48.26, 40.41, 39.14, 24.61]
    t = Table1D(x, y, "f7-like", "1", "Btu/lbm", kind="linear")
    for q in np.linspace(0.2, 0.35, 37):
        assert t(q) == pytest.approx(np.interp(q, x, y), rel=1e-12)
    assert t.derivative(0.21) == pytest.approx((40.41 - 48.26) / 0.015)
    assert t(0.4) == pytest.approx(24.61 + (24.61 - 39.14) / 0.13 * 0.05)
    with pytest.raises(ValueError, match="kind"):
        Table1D(x, y, "bad", "1", "1", kind="cubic")
