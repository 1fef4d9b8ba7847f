"""The parity space of the onboard model's residuals (issue 35): what no health and no day can
explain, checked against direct computations."""

import numpy as np
import pytest

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.estimation.parity import CH, ParitySpace, ln_gas, residual_covariance, sensitivities
from turboshaft.plant import coupled_trim


@pytest.fixture(scope="module")
def point():
    state, _ = coupled_trim(300.0, 25.0)
    cond = FlightCondition(300.0, 25.0, 0.0)
    s = sensitivities(TurboshaftEngine(), cond, state.Ng, state.Np)
    return cond, state, s, ParitySpace(s.J, residual_covariance(s.y, s.J_op), s.J_op)


def test_no_health_and_no_day_shows_in_the_parity_space(point):
    cond, state, s, ps = point
    assert ps.dim == len(CH) - 4
    # a real deterioration, solved anew (not the linearization): its residuals leave ~nothing there
    engine = TurboshaftEngine()
    base = ln_gas(engine.trim_at_speed(cond, state.Ng, state.Np, health=Health()))
    moved = ln_gas(engine.trim_at_speed(cond, state.Ng, state.Np, health=Health(D_com=-0.01, D_gas=-0.01, D_pow=0.01)))
    r = moved - base
    assert np.linalg.norm(ps.z(r)) < 0.02 * np.linalg.norm(np.linalg.solve(ps.L, r))
    for j in range(4):
        assert np.linalg.norm(ps.z(s.J[:, j])) < 1e-9 * np.linalg.norm(np.linalg.solve(ps.L, s.J[:, j]))


def test_parity_residuals_of_sensor_noise_are_white_and_unit(point):
    _, _, s, ps = point
    cov = residual_covariance(s.y, s.J_op)
    r = np.random.default_rng(0).multivariate_normal(np.zeros(len(CH)), cov, size=20000)
    z = np.array([ps.z(x) for x in r])
    np.testing.assert_allclose(np.cov(z.T), np.eye(ps.dim), atol=0.03)


def test_a_bias_direction_is_its_column_projected(point):
    _, _, s, ps = point
    # independent: the W-weighted least-squares residual of the column, whitened, has the same norm
    W = np.linalg.inv(residual_covariance(s.y, s.J_op))
    for c in (*CH, "Ng"):
        col = ps.column(c)
        fit = s.J @ np.linalg.solve(s.J.T @ W @ s.J, s.J.T @ W @ col)
        left = col - fit
        assert np.linalg.norm(ps.direction(c)) == pytest.approx(np.sqrt(left @ W @ left), rel=1e-9)
    with pytest.raises(ValueError, match="no residual direction"):
        ps.column("H")
