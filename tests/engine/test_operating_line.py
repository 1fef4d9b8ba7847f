"""The engine from below ground idle to maximum power (sea level static, Np 100 %), the maps'
continuations that make it possible, and the report's fuel steps of Figs 9-10."""

from __future__ import annotations

import math

import numpy as np
import pytest

from turboshaft.engine import units as u
from turboshaft.engine.dynamics import run_fuel_schedule
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.maps import load_t700_maps
from turboshaft.engine.report_tables import FUEL_STEP_TIME, fuel_step, report_condition
from turboshaft.errors import EnvelopeError
from turboshaft.reports.engine_report import OPERATING_LINE_NG, OPERATING_LINE_WF, operating_line

MAPS = load_t700_maps()


@pytest.fixture(scope="module")
def line():
    return operating_line()


#: the whole-range rms [%] each of the report's steady curves must be met within (issue #24:
#: 0.5 / 1.0 / 1.0; an independent replication of the report reaches 0.24 / 0.64 / 0.43), and
#: the upper range's (Wf >= 250 lb/hr, Ng >= 80 %: no worse than 0.05 point above the 0.27 /
#: 0.75 / 0.63 % of the smooth maps before)
CURVE_RMS = {"fig6": 0.5, "fig7": 1.0, "fig8": 1.0}
UPPER_RMS = {"fig6": 0.32, "fig7": 0.80, "fig8": 0.68}


@pytest.mark.parametrize("fig", ["fig6", "fig7", "fig8"])
def test_the_reports_steady_curves_from_ground_idle_to_maximum(fig):
    """Figs 6-8 (the report's real-time model, sea level static, Np 100 %) at every digitized
    point: Ng and shaft power against fuel flow by cold-start trims by fuel, Ps3 against Ng by
    trims at speed. Measured: rms 0.34 / 0.93 / 0.54 % whole range, 0.27 / 0.75 / 0.65 % upper
    (the smooth PCHIP maps before: 1.60 / 1.47 / 1.30 and 0.27 / 0.75 / 0.63 %)."""
    from turboshaft.engine.report_tables import UPPER_RANGE, steady_curve_errors

    pts = np.array(steady_curve_errors(fig))
    assert len(pts) >= 15
    rms = float(np.sqrt(np.mean(pts[:, 2] ** 2)))
    up = pts[pts[:, 0] >= UPPER_RANGE[fig]]
    assert rms <= CURVE_RMS[fig], (fig, rms, pts.tolist())
    assert float(np.sqrt(np.mean(up[:, 2] ** 2))) <= UPPER_RMS[fig]
    assert np.abs(pts[:, 2]).max() < 2.5                  # no point far off (Fig. 7's 250 lb/hr: -2.3 %)


def test_every_cold_start_on_the_operating_line_converges_and_the_line_is_monotone(line):
    """30 fuel flows 120-900 lb/hr and 30 speeds 63-101 %, each from a fresh engine."""
    assert len(OPERATING_LINE_WF) == 30 and len(OPERATING_LINE_NG) == 30
    assert line["converged_fuel"] == 30, [r for r in line["by_fuel"] if not r["ok"]]
    assert line["converged_speed"] == 30, [r for r in line["by_speed"] if not r["ok"]]
    assert all(line["monotone"].values()), line["monotone"]
    ng = [r["Ng_pct"] for r in line["by_fuel"]]
    assert ng[0] < 65.0 and ng[-1] > 100.0                # below ground idle (Fig. 6: 70 %) to maximum
    # below about 165 lb/hr the power turbine, held at 100 %, absorbs power: negative torque
    assert line["by_fuel"][0]["shp"] < 0 < line["by_fuel"][-1]["shp"]


def test_trim_by_fuel_and_trim_at_speed_agree_along_the_line(line):
    """Two different solves of the same steady state: the speed the fuel trim finds, given to
    trim-at-speed from a cold start, gives back the fuel flow."""
    cond = report_condition()
    for r in line["by_fuel"][::6]:
        s = TurboshaftEngine().trim_at_speed(cond, r["Ng_pct"], 100.0)
        assert s.Wf / u.LB_PER_HR == pytest.approx(r["Wf_lb_hr"], rel=1e-6)


def test_points_off_the_printed_maps_are_counted(line):
    w = line["warnings"]
    assert w.get("compressor outside the f1 map", 0) >= 3                      # below 65 % NGc
    assert w.get("power turbine outside the f8/f9 maps", 0) >= 5               # low power and top end


def test_the_compressor_map_continues_below_its_lowest_line_smoothly():
    cmap = MAPS.compressor
    assert cmap.ngc_range == (65.0, 100.0) and not cmap.in_map(3.0, 60.0)
    # C1 across the lowest printed line, and the flow keeps falling with speed down to 30 %
    h = 1e-5
    for pr in (2.0, 3.0, 3.3):
        below = (cmap.flow(pr, 65.0)[0] - cmap.flow(pr, 65.0 - h)[0]) / h
        above = (cmap.flow(pr, 65.0 + h)[0] - cmap.flow(pr, 65.0)[0]) / h
        assert below == pytest.approx(above, rel=1e-3)
    knee_flow = [cmap._line(n)[1][1] for n in (30.0, 40.0, 50.0, 60.0, 65.0)]
    assert all(w > 0 for w in knee_flow) and np.all(np.diff(knee_flow) > 0)
    # the similarity law: the knee's flow at 50 % follows the 65-80 % power law
    (_, pr65, w65), (_, pr80, w80) = cmap.lines[65.0][1], cmap.lines[80.0][1]
    a = math.log(w80 / w65) / math.log(80 / 65)
    b = math.log((pr80 - 1) / (pr65 - 1)) / math.log(80 / 65)
    assert cmap._line(50.0)[1][1] == pytest.approx(w65 * (50 / 65) ** a, rel=1e-6)
    assert cmap._line(50.0)[0][1] == pytest.approx(1 + (pr65 - 1) * (50 / 65) ** b, rel=1e-6)


def test_the_power_turbine_flow_vanishes_at_no_pressure_drop():
    f9 = MAPS.pt_flow
    x1 = f9.table.domain[1]
    assert f9(x1 + 1e-9) == pytest.approx(f9(x1), rel=1e-6)
    assert f9.derivative(x1 + 1e-9) == pytest.approx(f9.derivative(x1 - 1e-9), rel=1e-5)
    assert f9(0.999) < 0.15 * f9(x1) and f9(0.95) < f9(0.9) < f9(x1)
    with pytest.raises(EnvelopeError, match="no forward flow"):
        f9(1.0)
    assert f9(0.1) == f9(0.2) == f9(f9.table.domain[0])          # choked: held below the printed range


def _history(name, heat_sink):
    cond = report_condition()
    sched = fuel_step(name)
    states = run_fuel_schedule(TurboshaftEngine(), cond, sched, dt=0.05, heat_sink=heat_sink)
    t = np.arange(len(states)) * 0.05
    end = TurboshaftEngine().trim(cond, wf=sched(sched.duration), np_pct=100.0)
    return t, states, end


def test_fig9_acceleration_the_heat_sink_takes_the_temperature_overshoot_and_soaks_ng():
    t, hs, end = _history("fig9", True)
    _, bare, _ = _history("fig9", False)
    T41 = np.array([s.T41 for s in hs])
    T45 = np.array([s.T44 for s in hs])
    # without the heat sink T41 overshoots its new steady value by some 210 K (380 degR measured);
    # the heat sink passes only its lead's share of the combustor's jump at once, and the metal
    # takes the rest: 82 degR measured (T45: 71 degR against 302)
    over, over_bare = T41.max() - end.T41, max(s.T41 for s in bare) - end.T41
    assert over_bare > 150.0 and over < 0.25 * over_bare
    assert T45.max() - end.T44 < 0.3 * (max(s.T44 for s in bare) - end.T44)
    ng = np.array([s.Ng for s in hs])
    # the heat soak: Ng still 1-2 points short at 1.5 s, within 0.4 at 5 s (report p. 25, Fig. 9)
    at = lambda x: float(np.interp(x, t, ng))  # noqa: E731
    assert 1.0 < end.Ng - at(1.5 + FUEL_STEP_TIME) < 2.5
    assert end.Ng - ng[-1] < 0.4
    assert np.all(np.diff(ng) >= -1e-9)


def test_fig10_deceleration_below_idle_runs_through_zero_torque():
    t, hs, end = _history("fig10", True)
    _, bare, _ = _history("fig10", False)
    q = np.array([s.torque for s in hs])
    assert q[0] > 0 > q[-1]                                   # negative torque: valid while decelerating
    ng, ng0 = np.array([s.Ng for s in hs]), np.array([s.Ng for s in bare])
    # the heat sink slows the deceleration by 3-5 points of Ng between 1 and 4.5 s
    for x in (1.0, 2.0, 3.0, 4.5):
        d = float(np.interp(x, t, ng) - np.interp(x, t, ng0))
        assert 2.5 < d < 5.5, (x, d)
    assert ng[-1] > end.Ng and np.all(np.diff(ng) <= 1e-9)


def test_engine_report_command_writes_its_figures(tmp_path):
    from turboshaft.cli import main

    assert main(["engine-report", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "engine.md").read_text()
    assert "**30/30** by fuel flow" in text and "**30/30** by gas-generator speed" in text
    for png in ("operating_line.png", "fig9.png", "fig10.png"):
        assert (tmp_path / png).stat().st_size > 10_000
