"""Held-Np transients with a scheduled fuel flow (the report's open-loop validation, p. 25)."""

from __future__ import annotations

import numpy as np
import pytest

from turboshaft.engine import units as u
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient, FuelSchedule, run_fuel_schedule
from turboshaft.engine.engine import TurboshaftEngine

SLS = FlightCondition(0.0, 0.0)
WF_MID = 400.0 * u.LB_PER_HR


def test_held_np_at_constant_fuel_stays_at_its_trim():
    eng = TurboshaftEngine()
    start = eng.trim(SLS, wf=WF_MID, np_pct=100.0)
    tr = EngineTransient(eng, start, SLS, hold_np=True)
    for _ in range(20):
        st = tr.step(0.05, WF_MID)
    assert st.Np == 100.0
    assert st.Ng == pytest.approx(start.Ng, rel=1e-6) and st.torque == pytest.approx(start.torque, rel=1e-5)


def test_a_held_np_fuel_step_settles_on_the_direct_trim_at_the_new_fuel():
    """400 -> 775 lb/hr (the report's Fig. 9 step): after 20 s (the heat soak's lag is 3 s) the
    transient sits on the steady state the Newton solver finds directly at 775 lb/hr and Np 100 %."""
    wf1 = 775.0 * u.LB_PER_HR
    states = run_fuel_schedule(TurboshaftEngine(), SLS, FuelSchedule([0.0, 0.5, 0.5 + 1e-3], [WF_MID, WF_MID, wf1]),
                               duration=20.0)
    end = TurboshaftEngine().trim(SLS, wf=wf1, np_pct=100.0)
    assert all(s.Np == 100.0 for s in states)
    assert states[-1].Ng == pytest.approx(end.Ng, rel=5e-4)
    assert states[-1].p3 == pytest.approx(end.p3, rel=1e-3)
    assert states[-1].torque == pytest.approx(end.torque, rel=2e-3)
    assert states[5].Ng == pytest.approx(states[0].Ng, rel=1e-6)      # nothing moves before the step


def test_fuel_is_read_within_a_step_so_a_ramp_is_followed():
    """A 0.5 s fuel ramp: 50 ms steps reading the schedule inside each step agree with 5 ms
    steps far better than 50 ms steps holding each step's starting value."""
    ramp = FuelSchedule([0.0, 0.5], [WF_MID, 600.0 * u.LB_PER_HR])

    def ng_at_half_second(dt, wf):
        eng = TurboshaftEngine()
        tr = EngineTransient(eng, eng.trim(SLS, wf=WF_MID), SLS, hold_np=True)
        for _ in range(round(0.5 / dt)):
            st = tr.step(dt, wf(tr.time) if wf is not ramp else ramp)
        return st.Ng

    fine = ng_at_half_second(0.005, ramp)
    within = ng_at_half_second(0.05, ramp)
    held = ng_at_half_second(0.05, lambda t: ramp(t))           # a number per step: the start's value
    assert abs(within - fine) < 0.2 * abs(held - fine)
    assert abs(within - fine) / fine < 1e-4


def test_schedules_read_from_csv_convert_once_and_refuse_bad_files(tmp_path):
    f = tmp_path / "fuel.csv"
    f.write_text("time_s,wf_lb_per_hr\n0,400\n1,775\n")
    s = FuelSchedule.from_csv(f)
    assert s(0.0) == pytest.approx(400 * 0.45359237 / 3600) and s(0.5) == pytest.approx(587.5 * 0.45359237 / 3600)
    assert s(5.0) == s(1.0) and s.duration == 1.0
    bad = tmp_path / "bad.csv"
    for text, words in (("t,wf\n0,1\n", "columns must be"), ("time_s,wf_kg_per_s\n1,0.1\n0,0.1\n", "increasing"),
                        ("time_s,wf_kg_per_s\n0,-0.1\n", "positive"), ("time_s,wf_kg_per_s\n0,x\n", "not a number")):
        bad.write_text(text)
        with pytest.raises(ValueError, match=words):
            FuelSchedule.from_csv(bad)
    with pytest.raises(ValueError, match="cannot read"):
        FuelSchedule.from_csv(tmp_path / "none.csv")
    np.testing.assert_allclose(FuelSchedule([0, 1], [1e-2, 2e-2]).wf, [1e-2, 2e-2])


def test_simulate_fuel_writes_the_report_units_and_ends_on_the_trim(tmp_path):
    import csv

    from turboshaft.cli import main

    sched = tmp_path / "fig9.csv"
    sched.write_text("time_s,wf_lb_per_hr\n0,400\n0.5,400\n0.501,775\n20,775\n")   # heat soak: tau2 ~ 2.5 s
    out, png = tmp_path / "run.csv", tmp_path / "run.png"
    assert main(["simulate", "--fuel", str(sched), "--hold-np", "--out", str(out), "--plot", str(png)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 401 and float(rows[-1]["t_s"]) == pytest.approx(20.0)
    end = TurboshaftEngine().trim(SLS, wf=775.0 * u.LB_PER_HR, np_pct=100.0)
    last = rows[-1]
    assert float(last["WF_lb_per_hr"]) == pytest.approx(775.0)
    assert float(last["PCNG_pct"]) == pytest.approx(end.Ng, rel=5e-4)
    assert float(last["T45_R"]) == pytest.approx(end.T44 / u.RANKINE, rel=1e-3)    # report 4.5 = paper 44
    assert float(last["TORQ45_ftlbf"]) == pytest.approx(end.torque / u.FT_LBF, rel=2e-3)
    assert all(float(r["Np_pct"]) == 100.0 for r in rows)
    assert png.stat().st_size > 10_000
