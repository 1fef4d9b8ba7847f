import pytest

from turboshaft.engine import units as u
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.helicopter.drivetrain import GEAR_RATIO, J_LOAD_PER_ENGINE, DriveTrain

# NASA TM-100991 Figure B1 (pdf p.68), hover: dNP/dt per Wf, rpm/s per lbm/s
B_NP = 0.2105e5


def test_gear_ratio_maps_100_percent_np_onto_the_nominal_rotor_speed():
    assert GEAR_RATIO == pytest.approx(20900 * u.RPM / 27.0)
    assert DriveTrain().rotor_speed(20900 * u.RPM) == pytest.approx(27.0)


def test_reflected_rotor_inertia_is_the_one_the_reports_linear_models_give():
    """J_LOAD_PER_ENGINE within 5 % of the inertia each of Figs B1, B3, B5 implies, and the
    fuel-to-Np gain at hover it gives within 3 % of Fig. B1's (measured -1 %)."""
    from turboshaft.engine.linear import identify_load, report_model
    from turboshaft.engine.report_tables import TABLE_B1, trim_b1

    for trim in TABLE_B1:
        eng, st = trim_b1(trim)
        J, _ = identify_load(eng, st, FlightCondition(0.0, 0.0, ram_recovery=0.0), report_model(trim))
        assert J_LOAD_PER_ENGINE == pytest.approx(J, rel=0.05), trim
    cond = FlightCondition(0.0, 0.0, ram_recovery=0.0)
    eng = TurboshaftEngine()
    s = eng.trim(cond, power=911.1 * u.HP)
    tr = EngineTransient(eng, s, cond, J_load=J_LOAD_PER_ENGINE)
    r0 = tr.rates(tr.w_gg, tr.w_pt, s.Wf, s.torque, cond)
    dwf = 1e-4 * s.Wf
    r1 = tr.rates(tr.w_gg, tr.w_pt, s.Wf + dwf, s.torque, cond)
    b_np = (r1.dNp - r0.dNp) / dwf / u.RPM * u.LBM
    assert b_np == pytest.approx(B_NP, rel=0.03)


def test_rotor_torque_falls_with_rotor_speed_at_fixed_flight_condition():
    d = DriveTrain()
    w = 20900 * u.RPM
    q_nom, p_nom = d.load(0.0, 20.0, 0.0, w)
    q_slow, p_slow = d.load(0.0, 20.0, 0.0, 0.97 * w)
    assert p_slow < p_nom             # profile power ~ Omega^3
    assert q_nom == pytest.approx(p_nom / w)
