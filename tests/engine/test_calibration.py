"""Calibration against NASA TM-100991 Table B.1 (pdf p.67), the report's three trims."""

import pytest

from turboshaft.engine import units as u
from turboshaft.engine.engine import TurboshaftEngine

QUANTITIES = ("Ng [rpm]", "Wf [lbm/hr]", "Ps3 [psia]", "T41 [degR]", "P45 [psia]", "T45 [degR]")
TRIMS = ("hover", "level 80 kt", "descent 80 kt")


def _model_values(state):
    # the report's station 4.5 (power-turbine inlet) is the paper's 44
    return (state.Ng / 100.0 * 44700.0, state.Wf / u.LB_PER_HR, state.ps3 / u.PSI, state.T41 / u.RANKINE,
            state.p44 / u.PSI, state.T44 / u.RANKINE)


@pytest.mark.parametrize("trim", TRIMS)
def test_table_b1_within_half_a_percent(trim, report_condition, table_b1, np_table_b1):
    shp, printed = table_b1[trim]
    state = TurboshaftEngine().trim(report_condition, power=shp * u.HP, np_pct=np_table_b1)
    assert state.converged and not state.warnings
    for name, model, ref in zip(QUANTITIES, _model_values(state), printed):
        err = model / ref - 1.0
        assert abs(err) <= 0.005, f"{trim}: {name} model {model:.2f} vs report {ref:.2f} ({100 * err:+.2f} %)"
    assert state.power == pytest.approx(shp * u.HP, rel=1e-8)
