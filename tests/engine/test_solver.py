"""The trim: Newton's Jacobian against central differences, convergence, clear failures."""

import numpy as np
import pytest

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.matching import TRIM_BY_POWER
from turboshaft.errors import ConvergenceError, EnvelopeError


def test_jacobian_matches_central_differences():
    eng = TurboshaftEngine()
    cond = FlightCondition(500.0, 20.0)
    eng.trim(cond, power=450e3)
    x = eng.solver.last_x
    fun = lambda z: eng.gas_path(cond, *z, 100.0, 450e3, full=False).residual  # noqa: E731
    typical = np.array([90.0, 10.0, 0.25, 0.05])
    # the compiled solve's forward differences (TRIM_BY_POWER: all four free, the load's residual)
    r, J = eng.jacobian(TRIM_BY_POWER, cond, {}, x, 100.0, load_power=450e3)
    assert np.allclose(r, fun(x), rtol=0, atol=1e-15)
    Jc = np.empty_like(J)
    for j in range(4):
        h = np.zeros(4)
        h[j] = 1e-5 * typical[j]
        Jc[:, j] = (fun(x + h) - fun(x - h)) / (2 * h[j])
    scale = np.abs(Jc).max(axis=0)
    assert np.all(np.abs(J - Jc) <= 1e-4 * scale + 1e-8)
    assert np.linalg.cond(J) < 1e5


def test_newton_converges_quadratically_from_a_nearby_point():
    eng = TurboshaftEngine()
    cond = FlightCondition(0.0, 0.0)
    a = eng.trim(cond, power=600e3)
    b = eng.trim(cond, power=620e3)           # warm start from a
    assert b.iterations <= 4 and b.residual_norm < 1e-9
    c = TurboshaftEngine().trim(cond, power=620e3)   # cold start
    assert c.Ng == pytest.approx(b.Ng, rel=1e-9)
    assert a.Ng < b.Ng


def test_fuel_mode_and_power_mode_agree():
    eng = TurboshaftEngine()
    cond = FlightCondition(800.0, 30.0)
    by_power = eng.trim(cond, power=400e3)
    by_fuel = TurboshaftEngine().trim(cond, wf=by_power.Wf)
    assert by_fuel.power == pytest.approx(400e3, rel=1e-7)
    assert by_fuel.T41 == pytest.approx(by_power.T41, rel=1e-8)


def test_bad_inputs_and_failures_are_explained():
    eng = TurboshaftEngine()
    cond = FlightCondition(0.0, 0.0)
    with pytest.raises(ValueError, match="positive number of watts"):
        eng.trim(cond, power=-5.0)
    with pytest.raises(ValueError, match="positive number of watts"):
        eng.trim(cond, power=float("nan"))
    with pytest.raises(ValueError, match="exactly one"):
        eng.trim(cond)
    with pytest.raises(EnvelopeError, match="altitude"):
        FlightCondition(50000.0, 0.0)
    with pytest.raises(ConvergenceError, match="did not converge at H=0 m.*power=20000.0 kW"):
        eng.trim(cond, power=20e6)   # far beyond what the engine can give


def test_one_residual_builder_serves_every_matching(hover, report_condition):
    """The trims' residual functions come from one builder: at a solved trim every matching's
    residuals vanish, whichever unknowns it frees."""
    from turboshaft.engine.matching import TRANSIENT_STEP, TRIM_AT_SPEED, TRIM_BY_FUEL, TRIM_BY_POWER, Matching

    eng, st = hover
    full = {"NGc": st.NGc, "PR": st.ps3 / st.p2, "PR_GT": st.p44 / st.p41, "Wf": st.Wf}
    for m in (TRIM_BY_POWER, TRIM_BY_FUEL, TRIM_AT_SPEED, TRANSIENT_STEP):
        held = {k: v for k, v in full.items() if k not in m.free}
        fun = eng.residuals(m, report_condition, held, st.Np, load_power=st.power)
        r = fun(np.array([full[k] for k in m.free]))
        assert len(r) == len(m.free) and np.max(np.abs(r)) < 1e-7, (m, r)
    with pytest.raises(ValueError, match="as many residuals"):
        Matching(("PR", "Wf"), ("gg_flow",))
    with pytest.raises(ValueError, match="neither free nor held"):
        eng.residuals(TRIM_AT_SPEED, report_condition, {}, 100.0)
    with pytest.raises(ValueError, match="load_power"):
        eng.residuals(TRIM_BY_POWER, report_condition, {}, 100.0)


def test_the_cold_solve_marches_from_the_report_s_hover_trim():
    """The continuation's anchor is Table B.1's hover power (911.1 shp), to the 0.1 kW it keeps."""
    from turboshaft.engine import units as u
    from turboshaft.engine.engine import ANCHOR_POWER
    from turboshaft.engine.report_tables import TABLE_B1

    assert abs(ANCHOR_POWER - TABLE_B1["hover"][0] * u.HP) < 50.0
