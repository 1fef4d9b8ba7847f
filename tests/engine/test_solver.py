"""The trim: Newton's Jacobian against central differences, convergence, clear failures."""

import numpy as np
import pytest

from turboshaft.engine.engine import FlightCondition, TurboshaftEngine
from turboshaft.engine.solver import fd_jacobian
from turboshaft.errors import ConvergenceError, EnvelopeError


def test_jacobian_matches_central_differences():
    eng = TurboshaftEngine()
    cond = FlightCondition(500.0, 20.0)
    eng.trim(cond, power=450e3)
    x = eng.solver.last_x
    fun = lambda z: eng.gas_path(cond, *z, 100.0, 450e3, full=False).residual  # noqa: E731
    typical = np.array([90.0, 10.0, 0.25, 0.05])
    J, _ = fd_jacobian(fun, x, fun(x), 1e-6 * typical)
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
