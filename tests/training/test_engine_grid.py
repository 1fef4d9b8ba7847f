"""The envelope x health grid of the paper's section 3.4 converges everywhere."""

import pytest

from turboshaft.training import grid as engine_grid


@pytest.mark.slow
def test_every_grid_point_converges():
    pts = engine_grid.solve_grid(workers=2)
    s = engine_grid.summary(pts)
    assert s["points"] == 121 * 64
    assert s["failed"] == 0, s["failures"]
    assert s["iterations_max"] <= 10
    for p in pts[:: 97]:  # spot checks: the load is met and the residuals are tiny
        assert p.state["power"] == pytest.approx(p.power, rel=1e-7)
        assert p.state["residual_norm"] < 1e-9


def test_one_condition_solves_all_64_health_combinations():
    pts = engine_grid.solve_condition((700.0, 45.0, engine_grid.HEALTH_GRID))
    assert len(pts) == 64 and all(p.converged for p in pts)
    d_pow_up = [p for p in pts if p.health == (0.0, 0.0, 0.03)][0]
    new = [p for p in pts if p.health == (0.0, 0.0, 0.0)][0]
    assert d_pow_up.state["health"]["D_pow"] == 0.03 and new.state["SMC"] != d_pow_up.state["SMC"]
